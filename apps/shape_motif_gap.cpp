// shape_motif_gap: compares synthetic scans with real objects of the same
// categories, stage by stage (points, voxel grid, segments, noise on the
// surfaces, extents and range, segment descriptions and their words), so that
// a user can see where a sensor's objects leave the training distribution.

#include "common/gap_report.h"
#include "common/model_io.h"

#include "common/atomic_file.h"

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <iostream>

namespace po = boost::program_options;
using namespace shape_motif_apps;

int
main (int argc, char** argv)
{
  const char* kApp = "shape_motif_gap";
  std::string synthetic_dir, real_dir, model_path, json_path, html_path;
  unsigned threads = 0;
  bool verbose = false;
  po::options_description opts (
      "Usage: shape_motif_gap --synthetic DIR --real DIR [--model FILE] [--json FILE] [--html FILE]\n"
      "Compares the objects of two datasets DIR/<category>/*.pcd category by category (categories\n"
      "matched by folder name), stage by stage of the front end: raw points, points after the voxel\n"
      "grid, patches and segments after refinement, local surface noise (RMS to the local plane and\n"
      "curvature at the normal radius), PCA extents and range, the distance of every real segment\n"
      "description to its nearest synthetic one (against the synthetic objects' own nearest-other-\n"
      "object distances), the category of that nearest synthetic segment, and the word histograms of\n"
      "description levels 1-3. Front end and dictionary: the model's (--model), or the defaults and a\n"
      "dictionary trained on the synthetic segments. Labels fields are ignored (x y z only).\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("synthetic", po::value (&synthetic_dir), "synthetic dataset folder")
    ("real", po::value (&real_dir), "real dataset folder (same category names)")
    ("model", po::value (&model_path), "trained model: its front-end parameters and dictionary")
    ("json", po::value (&json_path), "write the report as JSON here (atomically)")
    ("html", po::value (&html_path), "write a self-contained HTML report with plots here (atomically)")
    ("threads", po::value (&threads)->default_value (0), "threads (0 = all cores); results do not depend on it")
    ("verbose", po::bool_switch (&verbose), "show PCL's errors and warnings");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  if (synthetic_dir.empty () || real_dir.empty ())
    return fail (kApp, "--synthetic and --real are required (see --help)", kExitBadInput);
  pcl::console::setVerbosityLevel (verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);
  for (const auto& [flag, path] : {std::make_pair ("--json", &json_path), std::make_pair ("--html", &html_path)})
    if (const int code = checkOutputFile (kApp, flag, *path); code >= 0)
      return code;
  std::string err;

  Classifier model;
  model.setNumberOfThreads (threads);
  if (!model_path.empty () && !model.load (model_path, &err))
    return fail (kApp, err, kExitBadInput);

  pcl::shape_motif::DatasetLoadOptions load_options;
  load_options.min_points = 3;
  load_options.skip_bad_files = true;
  pcl::shape_motif::Dataset synthetic, real;
  if (!pcl::shape_motif::loadDataset (synthetic_dir, synthetic, load_options, &err) ||
      !pcl::shape_motif::loadDataset (real_dir, real, load_options, &err))
    return fail (kApp, err, kExitBadInput);
  for (const auto* ds : {&synthetic, &real})
    for (const std::string& w : ds->warnings)
      std::cerr << kApp << ": " << w << "\n";

  GapReport report;
  if (!computeGapReport (model, synthetic, real, threads, report, &err))
    return fail (kApp, err, kExitBadInput);
  printGapReport (report, std::cout);
  if (!json_path.empty () &&
      !pcl::shape_motif::writeFileAtomic (json_path, gapReportJson (report).dump (2) + "\n", &err))
    return fail (kApp, err, kExitFailure);
  if (!html_path.empty () && !pcl::shape_motif::writeFileAtomic (html_path, gapReportHtml (report), &err))
    return fail (kApp, err, kExitFailure);
  return kExitOk;
}
