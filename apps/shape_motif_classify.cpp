// shape_motif_classify: classify object candidates (PCD files) with a model.

#include "common/model_io.h"

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <iomanip>
#include <iostream>

namespace po = boost::program_options;
using namespace shape_motif_apps;

int
main (int argc, char** argv)
{
  const char* kApp = "shape_motif_classify";
  std::string model_path;
  std::vector<std::string> files;
  unsigned threads = 0;
  bool json = false, verbose = false, segments_from_label = false;
  double familiarity_threshold = -1.0;
  po::options_description opts ("Usage: shape_motif_classify --model FILE [--json] [--threads N] PCD...\n"
                                "One line per input: file, label, confidence, familiarity, segments (with --json one\n"
                                "JSON object; {\"file\": ..., \"error\": ...} for an input that failed).\n"
                                "A candidate whose familiarity (how much its segment descriptions,\n"
                                "its size and its whole shape resemble the training objects', in [0, 1]) is below\n"
                                "the model's learned threshold is labelled unknown; its responses are still given.\n"
                                "Every candidate is segmented by the model's own front end; a `label` field is\n"
                                "ignored unless --segments-from-label is given. Points may be in any frame: each\n"
                                "is described in the frame of its sensor, the file's VIEWPOINT.\n"
                                "Exit codes: 0 ok, 2 bad usage or input (any file), 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("model", po::value (&model_path), "trained model file")
    ("json", po::bool_switch (&json), "one JSON object per line")
    ("segments-from-label", po::bool_switch (&segments_from_label), "use a file's `label` field as pre-computed segments (refined by Alg. 1) instead of the over-segmentation")
    ("familiarity-threshold", po::value (&familiarity_threshold), "reject candidates whose familiarity is below this, in [0, 1], instead of the model's learned threshold; 0 rejects nothing")
    ("threads", po::value (&threads)->default_value (0), "threads (0 = all cores); results do not depend on it")
    ("verbose", po::bool_switch (&verbose), "show PCL's errors and warnings (the details behind a failure)");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm, files); code >= 0)
    return code;
  if (model_path.empty () || files.empty ())
    return fail (kApp, "--model and at least one PCD file are required (see --help)", kExitBadInput);
  // Bad input gets one line of ours naming the file and the problem; PCL's own
  // messages (several lines, no file name) only with --verbose.
  pcl::console::setVerbosityLevel (verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);

  if (vm.count ("familiarity-threshold") && !(familiarity_threshold >= 0.0 && familiarity_threshold <= 1.0))
    return fail (kApp, "--familiarity-threshold must be in [0, 1]", kExitBadInput);
  Classifier model;
  std::string err;
  if (!model.load (model_path, &err))
    return fail (kApp, err, kExitBadInput);
  if (vm.count ("familiarity-threshold"))
    model.setFamiliarityThreshold (familiarity_threshold);

  struct Outcome
  {
    bool loaded = false, classified = false;
    std::string error;
    pcl::shape_motif::ShapeMotifResult result;
  };
  std::vector<Outcome> outcomes (files.size ());
  ProgressBar bar ("classifying");
  std::size_t done = 0;
  const int n = static_cast<int> (files.size ());
  const int nthreads = threads > 0 ? static_cast<int> (threads) : 2;
#pragma omp parallel for schedule(dynamic) num_threads(nthreads)
  for (int i = 0; i < n; ++i)
  {
    auto& o = outcomes[static_cast<std::size_t> (i)];
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    auto labels = std::make_shared<std::vector<std::uint32_t>> ();
    o.loaded = pcl::shape_motif::loadObjectCloud (files[static_cast<std::size_t> (i)], *cloud, *labels, &o.error);
    if (o.loaded)
    {
      std::string why;
      o.classified =
          model.classify (cloud, o.result, nullptr, segments_from_label && !labels->empty () ? labels : nullptr, &why);
      if (!o.classified)
        o.error = "'" + files[static_cast<std::size_t> (i)] + "': could not be classified: " + why;
    }
#pragma omp critical
    bar.update (++done, files.size ());
  }
  bar.finish ();

  int code = kExitOk;
  const auto& cats = model.getCategoryNames ();
  for (std::size_t i = 0; i < files.size (); ++i)
  {
    const auto& o = outcomes[i];
    if (!o.loaded || !o.classified)
    {
      // A failed input keeps its record: a script reading the JSON lines
      // sees every file, in input order.
      std::cerr << kApp << ": " << o.error << "\n";
      if (json)
        std::cout << nlohmann::json ({{"file", files[i]}, {"error", o.error}}).dump () << "\n";
      code = kExitBadInput;
      continue;
    }
    if (json)
    {
      nlohmann::json j;
      j["file"] = files[i];
      j["label"] = o.result.name;
      j["confidence"] = o.result.confidence;
      j["responses"] = responsesJson (cats, o.result.responses);
      j["segments"] = o.result.segments;
      j["familiarity"] = o.result.familiarity;
      j["description_familiarity"] = o.result.description_familiarity;
      j["size_familiarity"] = o.result.size_familiarity;
      j["shape_distribution_familiarity"] = o.result.shape_distribution_familiarity;
      j["familiarity_threshold"] = model.getFamiliarityThreshold ();
      if (o.result.rejected)
        j["rejected_label"] = o.result.rejected_name;
      std::cout << j.dump () << "\n";
    }
    else
      std::cout << files[i] << " " << o.result.name << " " << std::fixed << std::setprecision (3) << o.result.confidence
                << " familiarity=" << o.result.familiarity << " segments=" << o.result.segments << "\n";
  }
  return code;
}
