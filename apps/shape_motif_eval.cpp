// shape_motif_eval: the paper's protocol on a PCD dataset, for every method of
// the registry (apps/common/eval_methods.h) on the same stratified splits.

#include "common/app_util.h"
#include "common/eval_methods.h"
#include "common/incremental_curve.h"

#include <pcl/console/print.h>

#include "common/atomic_file.h"
#include <pcl_shape_motif/evaluation/report.h>

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace po = boost::program_options;
using namespace shape_motif_apps;
namespace sm = pcl::shape_motif;

namespace
{
const char* kApp = "shape_motif_eval";

std::string
pct (double v)
{
  char buf[32];
  std::snprintf (buf, sizeof buf, "%5.1f %%", 100.0 * v);
  return buf;
}

/// Where the extra-test objects of no training category go (apples, walls):
/// per such category and method, the share rejected as unknown (for methods
/// with a familiarity) and the two most frequent labels of the others.
void
printOutOfCategory (const ev::EvaluationReport& report, const sm::Dataset& extra, std::size_t first_extra_id)
{
  bool header = false;
  for (const auto& r : report.methods)
  {
    struct Fate
    {
      std::size_t objects = 0, rejected = 0;
      std::map<std::string, std::size_t> labels; ///< of the objects not rejected
    };
    std::map<std::string, Fate> where;
    for (const auto& t : r.extra_records)
      if (t.truth >= report.categories.size () && t.object >= first_extra_id &&
          t.object - first_extra_id < extra.objects.size ())
      {
        Fate& f = where[extra.categories[extra.objects[t.object - first_extra_id].category]];
        ++f.objects;
        if (ev::isRejected (t))
          ++f.rejected;
        else
          f.labels[t.predicted >= 0 ? report.categories[static_cast<std::size_t> (t.predicted)] : "none"]++;
      }
    if (where.empty ())
      continue;
    if (!header)
      std::printf ("extra-test objects of no training category (all repetitions): the share rejected as unknown,\n"
                   "then the most frequent labels of those not rejected, as shares of them:\n");
    header = true;
    std::printf ("  %-16s", r.name.c_str ());
    const bool rejects = ev::rejection (r).available;
    for (const auto& [cat, fate] : where)
    {
      std::vector<std::pair<std::size_t, std::string>> v;
      for (const auto& [label, count] : fate.labels)
        v.emplace_back (count, label);
      std::sort (v.begin (), v.end (), [] (const auto& a, const auto& b) { return a.first > b.first; });
      std::printf (" %s:", cat.c_str ());
      if (rejects)
        std::printf ("rejected %s%s", pct (static_cast<double> (fate.rejected) / fate.objects).c_str (),
                     v.empty () ? "" : ", else ");
      for (std::size_t i = 0; i < v.size () && i < 2; ++i)
        std::printf ("%s%s %s", i ? "," : "", v[i].second.c_str (),
                     pct (static_cast<double> (v[i].first) / (fate.objects - fate.rejected)).c_str ());
    }
    std::printf ("\n");
  }
}

/// ECE of every method and, for methods with a familiarity, the rejection at
/// each model's learned threshold.
void
printCalibrationAndRejection (const ev::EvaluationReport& report)
{
  std::printf ("calibration of the confidence (ECE, test splits%s):",
               report.extra_dataset.empty () ? "" : " / extra test");
  for (const auto& r : report.methods)
  {
    const ev::CalibrationSummary test = ev::calibration (r.records);
    if (test.records == 0)
    {
      std::printf (" %s n/a", r.name.c_str ()); // its scores are not a distribution
      continue;
    }
    std::printf (" %s %.3f", r.name.c_str (), test.ece);
    const ev::CalibrationSummary extra = ev::calibration (r.extra_records);
    if (extra.records > 0)
      std::printf (" / %.3f", extra.ece);
  }
  std::printf ("\n");
  for (const auto& r : report.methods)
  {
    const ev::RejectionSummary s = ev::rejection (r);
    if (!s.available)
      continue;
    std::printf ("%s rejection at the learned threshold: kept %s of %zu correct test objects", r.name.c_str (),
                 pct (s.accepted_correct_test).c_str (), s.correct_test);
    if (s.correct_extra)
      std::printf (", %s of %zu correct extra-test objects", pct (s.accepted_correct_extra).c_str (), s.correct_extra);
    if (s.unknown)
      std::printf ("; rejected %s of %zu unknown objects (AUC %.3f)", pct (s.rejected_unknown).c_str (), s.unknown,
                   s.auc);
    if (s.other)
      std::printf ("; rejected %s of %zu objects of other categories", pct (s.rejected_other).c_str (), s.other);
    std::printf ("\n");
  }
}

/// The command line; an optional string is unset when its flag is not given.
struct Options
{
  std::optional<std::string> dataset, methods, report, html, extra_test, unknown, extra_train, incremental;
  std::string levels_text;
  std::size_t repetitions = 5;
  double test_fraction = 0.25;
  std::uint64_t seed = 42;
  int k = 1, threads = 0;
  int deep_epochs = 0, deep_points = 256;
  std::string deep_normalization = "metric";
  ModelFlags model;
  double rejection_quantile = sm::ShapeMotifModel::kDefaultRejectionQuantile;
  bool skip_bad = false, verbose = false, segments_from_label = false, group_by_scene = false;
};

std::optional<std::string>
optionalString (const po::variables_map& vm, const char* name)
{
  if (!vm.count (name))
    return std::nullopt;
  return vm[name].as<std::string> ();
}

/// Parses the command line into \a opt; \a all_names (the registry) is part
/// of --help. Returns -1 to go on, or the exit code (--help, parse error).
int
parseOptions (int argc, char** argv, const std::string& all_names, Options& opt)
{
  po::options_description desc (
      "Usage: shape_motif_eval --dataset DIR [options]\n"
      "The paper's protocol: stratified random splits per category (repeated), test error mean +- std,\n"
      "per-category rates, confusion matrices, rank-1/rank-2 rates, for every method on the same splits.\n"
      "Dataset layout: DIR/<category>/*.pcd, one object per file (a `label` field is ignored unless\n"
      "--segments-from-label). Methods: " +
      all_names +
      ".\n"
      "Exit codes: 0 ok, 2 bad usage or bad input, 1 other failure.\nOptions");
  // clang-format off
  desc.add_options ()
    ("help,h", "show this help")
    ("dataset", po::value<std::string> (), "dataset folder")
    ("repetitions", po::value<std::size_t> ()->default_value (5), "number of random splits")
    ("description-levels", po::value<std::string> ()->default_value ("1,2,3"), "shape_motif: one motif hierarchy per description level listed")
    ("sigma", po::value<double> ()->default_value (sm::ShapeMotifParameters ().sigma), "shape_motif: kernel bandwidth of Eq. 1 (the paper: 0.025)")
    ("whole-object-levels", po::value<unsigned> ()->default_value (sm::ShapeMotifParameters ().whole_object_levels), "shape_motif: motif levels 1..N with whole-object motifs (0: the paper's hierarchy)")
    ("condense-radius", po::value<double> ()->default_value (sm::ShapeMotifParameters ().condense_radius), "shape_motif: prototype condensation radius, Jensen-Shannon distance (0: exact)")
    ("point-budget", po::value<unsigned> ()->default_value (sm::ShapeMotifParameters ().point_budget), "shape_motif: point budget of a candidate after the voxel grid (a larger one is gridded coarser; 0: none)")
    ("scatter-weight", po::value<double> ()->default_value (sm::ShapeMotifParameters ().scatter_weight), "shape_motif: share of every segment description given to its normal scatter eigenvalues, in [0, 1) (0: the paper's mean FPFH alone)")
    ("min-flat-border-points", po::value<unsigned> ()->default_value (sm::ShapeMotifParameters ().segmentation.refinement.min_flat_border_points), "shape_motif: the fewest flat points a border needs before its mean normal stands for its face in the refinement's crease guard (1: any flat point, as older models read)")
    ("min-face-alignment", po::value<double> ()->default_value (sm::ShapeMotifParameters ().segmentation.refinement.min_face_alignment), "shape_motif: the refinement's face guard, the least mean squared cosine in [0, 1] between a plane face's normal and the flat normals of a segment it merges with (0: no guard, as older models read)")
    ("curvature-noise-factor", po::value<double> ()->default_value (sm::ShapeMotifParameters ().segmentation.refinement.curvature_noise_factor), "shape_motif: the refinement's flatness relative to the candidate's noise: a point is flat when its curvature is at most this times the 0.1 quantile of the candidate's curvatures (or the absolute 0.01, the larger), >= 0 (0: the absolute threshold alone, as older models read)")
    ("max-prototypes", po::value<unsigned> ()->default_value (sm::ShapeMotifParameters ().max_prototypes), "shape_motif: prototype budget per motif vertex and category (0: none)")
    ("shape-distribution-weight", po::value<double> ()->default_value (sm::ShapeMotifParameters ().shape_distribution_weight), "shape_motif: weight of the whole-object shape distribution (ESF) evidence beside the motif hierarchies, >= 0 (0: the paper's ensemble alone)")
    ("shape-distribution-floor", po::value<double> ()->default_value (sm::ShapeMotifParameters ().shape_distribution_floor), "shape_motif: floor of the motif ensemble's scores before the shape distribution weighs them, in [0, 1]: the hierarchies alone favour one category over another at most about 1/floor : 1; 0: their scores as they are")
    ("shape-distribution-bound", po::value<double> ()->default_value (sm::ShapeMotifParameters ().shape_distribution_bound), "shape_motif: familiarity bound of the shape distribution, in units of the training objects' median nearest-signature distance, in [0, 1000]: a candidate whose nearest training signature of its label's category is farther is less familiar (a heap of clutter whose parts look familiar is rejected); 0: no bound (as older models read)")
    ("shape-distribution-single-segment-weight", po::value<double> ()->default_value (sm::ShapeMotifParameters ().shape_distribution_single_segment_weight), "shape_motif: weight of the shape distribution evidence for an object refined into a single segment, whose motif evidence is then one word, in [0, 1000]; 0: the shape distribution weight for every object (as older models read)")
    ("rejection-quantile", po::value<double> ()->default_value (sm::ShapeMotifModel::kDefaultRejectionQuantile), ("shape_motif: share of the training objects (leave one out) the learned familiarity threshold would reject, in " + rejectionQuantileRange () + " (the rejection figures of --unknown)").c_str ())
    ("test-fraction", po::value<double> ()->default_value (0.25), "test share of every category")
    ("seed", po::value<std::uint64_t> ()->default_value (42), "seed of the splits and of the methods")
    ("methods", po::value<std::string> (), "comma-separated methods (default: every method available in this build)")
    ("report", po::value<std::string> (), "write the JSON report here")
    ("html", po::value<std::string> (), "write the self-contained HTML report here")
    ("extra-test", po::value<std::string> (), "a second dataset classified by the models trained on the first (categories matched by name)")
    ("unknown", po::value<std::string> (), "objects of no category (DIR/<kind>/*.pcd, e.g. from shape_motif_synth --unknown) classified with the extra-test objects: the report gives where they go and, for methods with a familiarity, how many are rejected against how many correctly labelled objects are kept (ROC)")
    ("extra-train", po::value<std::string> (), "a dataset added to the training side of every split, never tested (e.g. synthetic scans beside real objects); its categories join the dataset's")
    ("k", po::value<int> ()->default_value (1), "neighbours of vfh_nn/esf_nn")
    ("threads", po::value<int> ()->default_value (0), "threads for descriptor computation (0: OpenMP default); the deep baselines' torch threads (0: 1)")
    ("deep-epochs", po::value<int> ()->default_value (0), "cnn_range, pointnet: training epochs per split (0: each network's default, doc/deep_baselines.md)")
    ("deep-points", po::value<int> ()->default_value (256), "pointnet: points per candidate, in [16, 8192]")
    ("deep-normalization", po::value<std::string> ()->default_value ("metric"), "pointnet: metric (centred, metres / 0.25) | unit_sphere (centred, scaled into the unit sphere)")
    ("skip-bad-files", "skip unreadable object files with a warning instead of failing")
    ("verbose", "show PCL's errors and warnings (RANSAC's degenerate samples, undescribed segments, ...)")
    ("segments-from-label", "use a file's `label` field as pre-computed segments (default: every object is over-segmented by the front end and a label field is ignored)")
    ("incremental-curve", po::value<std::string> (), "shape_motif: with --extra-test, the paper's incremental learning as a curve: each repetition's model learns K extra-test objects per category from one half of the extra-test scenes (scene = file name up to its last '_') and labels the other half, for every K of the list (e.g. 1,3,10; 0 is always measured)")
    ("group-by-scene", "keep the objects of one scene on one side of every split: the scene of <scene>_<object>.pcd (the names shape_motif_extract writes) is the file name up to its last '_'");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, desc, vm); code >= 0)
    return code;
  opt.dataset = optionalString (vm, "dataset");
  opt.methods = optionalString (vm, "methods");
  opt.report = optionalString (vm, "report");
  opt.html = optionalString (vm, "html");
  for (const auto& [flag, path] : {std::make_pair ("--report", opt.report), std::make_pair ("--html", opt.html)})
    if (path)
      if (const int code = checkOutputFile (kApp, flag, *path); code >= 0)
        return code;
  opt.extra_test = optionalString (vm, "extra-test");
  opt.unknown = optionalString (vm, "unknown");
  opt.extra_train = optionalString (vm, "extra-train");
  opt.incremental = optionalString (vm, "incremental-curve");
  opt.levels_text = vm["description-levels"].as<std::string> ();
  opt.repetitions = vm["repetitions"].as<std::size_t> ();
  opt.test_fraction = vm["test-fraction"].as<double> ();
  opt.seed = vm["seed"].as<std::uint64_t> ();
  opt.k = vm["k"].as<int> ();
  opt.threads = vm["threads"].as<int> ();
  opt.deep_epochs = vm["deep-epochs"].as<int> ();
  opt.deep_points = vm["deep-points"].as<int> ();
  opt.deep_normalization = vm["deep-normalization"].as<std::string> ();
  if (opt.deep_epochs < 0 || opt.deep_epochs > 10000)
    return fail (kApp, "--deep-epochs must be in [0, 10000] (got " + std::to_string (opt.deep_epochs) + ")",
                 kExitBadInput);
  if (opt.deep_points < 16 || opt.deep_points > 8192)
    return fail (kApp, "--deep-points must be in [16, 8192] (got " + std::to_string (opt.deep_points) + ")",
                 kExitBadInput);
  if (opt.deep_normalization != "metric" && opt.deep_normalization != "unit_sphere")
    return fail (kApp, "--deep-normalization must be metric or unit_sphere (got '" + opt.deep_normalization + "')",
                 kExitBadInput);
  opt.model.sigma = vm["sigma"].as<double> ();
  opt.model.condense_radius = vm["condense-radius"].as<double> ();
  opt.model.scatter_weight = vm["scatter-weight"].as<double> ();
  opt.model.whole_object_levels = vm["whole-object-levels"].as<unsigned> ();
  opt.model.max_prototypes = vm["max-prototypes"].as<unsigned> ();
  opt.model.point_budget = vm["point-budget"].as<unsigned> ();
  opt.model.min_flat_border_points = vm["min-flat-border-points"].as<unsigned> ();
  opt.model.min_face_alignment = vm["min-face-alignment"].as<double> ();
  opt.model.curvature_noise_factor = vm["curvature-noise-factor"].as<double> ();
  opt.model.shape_distribution_weight = vm["shape-distribution-weight"].as<double> ();
  opt.model.shape_distribution_floor = vm["shape-distribution-floor"].as<double> ();
  opt.model.shape_distribution_bound = vm["shape-distribution-bound"].as<double> ();
  opt.model.shape_distribution_single_segment_weight = vm["shape-distribution-single-segment-weight"].as<double> ();
  opt.rejection_quantile = vm["rejection-quantile"].as<double> ();
  opt.skip_bad = vm.count ("skip-bad-files") > 0;
  opt.verbose = vm.count ("verbose") > 0;
  opt.segments_from_label = vm.count ("segments-from-label") > 0;
  opt.group_by_scene = vm.count ("group-by-scene") > 0;
  return -1;
}

/// The datasets of a run. Object ids: main objects, then the --extra-train
/// objects (training side only), then the extra-test and --unknown objects.
struct Datasets
{
  sm::Dataset main, extra;
  /// Objects and categories of --dataset alone, before --extra-train joins.
  std::size_t main_objects = 0, main_categories = 0;
  std::vector<std::size_t> main_only_labels;
  /// Per extra object: 1 for an --unknown object.
  std::vector<char> extra_unknown;

  bool
  haveExtra () const
  {
    return !extra.objects.empty ();
  }
};

/// Loads a second dataset (--extra-train, --extra-test, --unknown): any number
/// of categories. Its warnings go to stderr.
bool
loadSecondDataset (const std::string& dir, const sm::DatasetLoadOptions& options, sm::Dataset& ds, std::string& error)
{
  sm::DatasetLoadOptions second_options = options;
  second_options.min_categories = 1;
  if (!sm::loadDataset (dir, ds, second_options, &error))
    return false;
  for (const auto& w : ds.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  return true;
}

/// --extra-train: its objects join the main dataset after the main objects,
/// its categories join the main categories (sorted union); the splits are
/// made on the main objects only and the extra-train objects are added to the
/// training side of each.
void
joinExtraTrain (sm::Dataset& main, sm::Dataset& train)
{
  std::vector<std::string> names = main.categories;
  names.insert (names.end (), train.categories.begin (), train.categories.end ());
  std::sort (names.begin (), names.end ());
  names.erase (std::unique (names.begin (), names.end ()), names.end ());
  auto index = [&names] (const std::string& n) {
    return static_cast<std::size_t> (std::lower_bound (names.begin (), names.end (), n) - names.begin ());
  };
  for (auto& o : main.objects)
    o.category = index (main.categories[o.category]);
  for (auto& o : train.objects)
  {
    o.category = index (train.categories[o.category]);
    main.objects.push_back (std::move (o));
  }
  main.categories = names;
}

/// --unknown: after the extra-test objects, under categories that no training
/// category can match.
void
appendUnknown (Datasets& ds, sm::Dataset& unknown)
{
  const std::size_t offset = ds.extra.categories.size ();
  for (const auto& c : unknown.categories)
    ds.extra.categories.push_back ("unknown:" + c);
  for (auto& o : unknown.objects)
  {
    o.category += offset;
    ds.extra.objects.push_back (std::move (o));
    ds.extra_unknown.push_back (1);
  }
}

/// Loads --dataset, --extra-train, --extra-test and --unknown, in this order.
/// Returns -1 to go on, or the exit code.
int
loadDatasets (const Options& opt, Datasets& ds)
{
  sm::DatasetLoadOptions lopt;
  lopt.skip_bad_files = opt.skip_bad;
  lopt.min_points = 3;
  lopt.min_categories = 2;
  lopt.segments_from_label = opt.segments_from_label;
  std::string error;
  if (!sm::loadDataset (*opt.dataset, ds.main, lopt, &error))
    return fail (kApp, error, kExitBadInput);
  for (const auto& w : ds.main.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  ds.main_objects = ds.main.objects.size ();
  ds.main_only_labels = ds.main.getLabels ();
  ds.main_categories = ds.main.categories.size ();
  if (opt.extra_train)
  {
    sm::Dataset train;
    if (!loadSecondDataset (*opt.extra_train, lopt, train, error))
      return fail (kApp, error, kExitBadInput);
    joinExtraTrain (ds.main, train);
  }
  if (opt.extra_test && !loadSecondDataset (*opt.extra_test, lopt, ds.extra, error))
    return fail (kApp, error, kExitBadInput);
  ds.extra_unknown.assign (ds.extra.objects.size (), 0);
  if (opt.unknown)
  {
    sm::Dataset unknown;
    if (!loadSecondDataset (*opt.unknown, lopt, unknown, error))
      return fail (kApp, error, kExitBadInput);
    appendUnknown (ds, unknown);
  }
  return -1;
}

/// The context the methods are built from: the object pool, the shared
/// settings and the checked shape_motif parameters. Returns -1 to go on, or
/// the exit code.
int
makeContext (const Options& opt, const Datasets& ds, EvalContext& ctx)
{
  ctx.main = &ds.main;
  ctx.extra = ds.haveExtra () ? &ds.extra : nullptr;
  auto pool = std::make_shared<ev::CloudPool> ();
  for (const auto& o : ds.main.objects)
    pool->push_back (o.cloud);
  for (const auto& o : ds.extra.objects)
    pool->push_back (o.cloud);
  ctx.clouds = pool;
  ctx.seed = opt.seed;
  ctx.threads = opt.threads;
  ctx.deep_epochs = opt.deep_epochs;
  ctx.deep_points = opt.deep_points;
  ctx.deep_unit_sphere = opt.deep_normalization == "unit_sphere";
  ctx.k = opt.k;
  if (!sm::ShapeMotifModel::isValidRejectionQuantile (opt.rejection_quantile))
    return fail (kApp, "--rejection-quantile must be in " + rejectionQuantileRange (), kExitBadInput);
  ctx.rejection_quantile = opt.rejection_quantile;
  auto& params = ctx.params;
  if (!parseLevels (opt.levels_text, params.description_levels))
    return fail (kApp, "--description-levels '" + opt.levels_text + "' is not a list of distinct levels like 1,2,3",
                 kExitBadInput);
  return applyModelFlags (kApp, opt.model, params);
}

/// The methods that take their input from the shared front end.
bool
usesFrontEnd (const std::string& name)
{
  return name == "shape_motif" || name == "fpfh_nn" || name == "vocabulary_tree";
}

/// shape_motif, fpfh_nn and vocabulary_tree share one front end: the same
/// refined segments and descriptions kappa for all three. It runs once, up
/// front (when one of them is asked for); its time per object is added to
/// each of the three methods.
void
runFrontEnd (const Options& opt, const Datasets& ds, EvalContext& ctx, std::vector<std::string>& notes)
{
  const std::vector<std::string> requested = opt.methods ? splitList (*opt.methods, true) : std::vector<std::string>{};
  auto wants = [&] (const std::string& n) {
    return requested.empty () || std::find (requested.begin (), requested.end (), n) != requested.end ();
  };
  if (!(wants ("shape_motif") || wants ("fpfh_nn") || wants ("vocabulary_tree")))
    return;
  auto front = std::make_shared<FrontEnd> ();
  front->run (ds.main, ds.haveExtra () ? &ds.extra : nullptr, static_cast<unsigned> (std::max (ctx.threads, 0)));
  std::size_t failed = 0;
  for (std::size_t i = 0; i < front->ok.size (); ++i)
    if (!front->ok[i])
    {
      ++failed;
      const auto& path =
          i < ds.main.objects.size () ? ds.main.objects[i].path : ds.extra.objects[i - ds.main.objects.size ()].path;
      std::cerr << kApp << ": warning: '" << path << "': could not be segmented and described; counted as an error\n";
    }
  if (failed > 0)
    notes.push_back (std::to_string (failed) + " objects could not be described (counted as errors)");
  ctx.front = front;
  ctx.descriptions = front->descriptions;
}

/// Methods: the --methods list (all must be available) or every available
/// one (the others noted). Returns -1 to go on, or the exit code.
int
buildMethods (const Options& opt, const std::vector<MethodEntry>& registry, const std::string& all_names,
              const EvalContext& ctx, std::vector<ev::Method::Ptr>& methods, std::vector<std::string>& notes)
{
  if (!opt.methods)
  {
    for (const auto& e : registry)
    {
      std::string why;
      if (auto m = e.make (ctx, why))
        methods.push_back (m);
      else
      {
        notes.push_back ("not run: " + e.name + " (" + why + ")");
        std::cerr << kApp << ": note: " << notes.back () << "\n";
      }
    }
    return -1;
  }
  const auto names = splitList (*opt.methods, true);
  if (names.empty ())
    return fail (kApp, "--methods is empty", kExitBadInput);
  for (const auto& n : names)
  {
    const MethodEntry* entry = nullptr;
    for (const auto& e : registry)
      if (e.name == n)
        entry = &e;
    if (!entry)
      return fail (kApp, "unknown method '" + n + "' (known: " + all_names + ")", kExitBadInput);
    std::string why;
    auto m = entry->make (ctx, why);
    if (!m)
      return fail (kApp, "method '" + n + "' is not available in this build: " + why, kExitBadInput);
    methods.push_back (m);
  }
  return -1;
}

/// The scene of an object file: its name up to the last '_' (the names
/// shape_motif_extract writes, <scene>_<object>.pcd), numbered in order of
/// appearance in \a scene_ids.
std::size_t
sceneId (const std::string& path, std::map<std::string, std::size_t>& scene_ids)
{
  const std::string name = path.substr (path.find_last_of ('/') + 1);
  const auto us = name.find_last_of ('_');
  const std::string scene = us == std::string::npos ? name : name.substr (0, us);
  return scene_ids.emplace (scene, scene_ids.size ()).first->second;
}

/// Per main object, the id of its scene.
std::vector<std::size_t>
sceneGroups (const Datasets& ds)
{
  std::map<std::string, std::size_t> scene_ids;
  std::vector<std::size_t> groups;
  for (std::size_t i = 0; i < ds.main_objects; ++i)
    groups.push_back (sceneId (ds.main.objects[i].path, scene_ids));
  return groups;
}

/// --incremental-curve: the extra-test objects of a training category that
/// the front end described, with their scenes; checked before the methods
/// run, so that a curve that cannot be drawn fails at once. Returns -1 to go
/// on, or the exit code.
int
makeIncrementalSetup (const Options& opt, const Datasets& ds, const EvalContext& ctx, const ev::EvaluationSetup& setup,
                      const std::vector<ev::Method::Ptr>& methods, IncrementalSetup& inc)
{
  if (!opt.incremental)
    return -1;
  std::vector<unsigned> ks;
  if (!parseLevels (*opt.incremental, ks) || std::find (ks.begin (), ks.end (), 0u) != ks.end ())
    return fail (kApp,
                 "--incremental-curve '" + *opt.incremental +
                     "' is not a list of distinct object counts from 1 to 999 like 1,3,10",
                 kExitBadInput);
  std::sort (ks.begin (), ks.end ());
  if (!opt.extra_test)
    return fail (kApp, "--incremental-curve learns extra-test objects: give --extra-test DIR", kExitBadInput);
  bool have_shape_motif = false;
  for (const auto& m : methods)
    have_shape_motif = have_shape_motif || dynamic_cast<ShapeMotifMethod*> (m.get ()) != nullptr;
  if (!have_shape_motif || !ctx.front)
    return fail (kApp, "--incremental-curve needs the shape_motif method", kExitBadInput);
  inc.objects_per_category.assign (ks.begin (), ks.end ());
  inc.num_categories = setup.num_categories;
  inc.seed = opt.seed;
  std::map<std::string, std::size_t> scene_ids;
  for (std::size_t j = 0; j < setup.extra_objects.size (); ++j)
  {
    const std::size_t id = setup.extra_objects[j];
    if (setup.extra_labels[j] < 0 || (j < setup.extra_unknown.size () && setup.extra_unknown[j]) || !ctx.front->ok[id])
      continue;
    inc.objects.push_back (id);
    inc.labels.push_back (static_cast<std::size_t> (setup.extra_labels[j]));
    inc.scenes.push_back (sceneId (ds.extra.objects[j].path, scene_ids));
  }
  std::vector<ev::Split> halves;
  std::string error;
  if (!incrementalHalves (inc, setup.splits.size (), halves, &error))
    return fail (
        kApp, "--incremental-curve: the extra-test objects of training categories cannot be halved by scene: " + error,
        kExitBadInput);
  return -1;
}

/// The protocol's input: the splits of the main objects (with the
/// --extra-train objects on every training side) and the extra-test objects
/// with their labels in the training categories (-1: none). Returns -1 to go
/// on, or the exit code.
int
makeSetup (const Options& opt, const Datasets& ds, ev::EvaluationSetup& setup, std::vector<std::string>& notes)
{
  setup.labels = ds.main.getLabels ();
  setup.num_categories = ds.main.categories.size ();
  std::vector<std::string> split_warnings;
  std::string error;
  const bool split_ok =
      opt.group_by_scene ? ev::makeGroupedStratifiedSplits (ds.main_only_labels, sceneGroups (ds), ds.main_categories,
                                                            opt.test_fraction, opt.repetitions, opt.seed, setup.splits,
                                                            &error, &split_warnings)
                         : ev::makeStratifiedSplits (ds.main_only_labels, ds.main_categories, opt.test_fraction,
                                                     opt.repetitions, opt.seed, setup.splits, &error, &split_warnings);
  if (!split_ok)
    return fail (kApp, "'" + *opt.dataset + "': " + error, kExitBadInput);
  if (opt.group_by_scene)
    notes.push_back ("splits keep the objects of one scene together (--group-by-scene)");
  if (ds.main.objects.size () > ds.main_objects)
  {
    for (auto& split : setup.splits)
      for (std::size_t i = ds.main_objects; i < ds.main.objects.size (); ++i)
        split.train.push_back (i);
    notes.push_back ("every split's training side also holds the " +
                     std::to_string (ds.main.objects.size () - ds.main_objects) + " objects of --extra-train " +
                     *opt.extra_train);
  }
  for (const auto& w : split_warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  for (std::size_t j = 0; j < ds.extra.objects.size (); ++j)
  {
    setup.extra_objects.push_back (ds.main.objects.size () + j);
    const std::string& cat = ds.extra.categories[ds.extra.objects[j].category];
    int label = -1;
    for (std::size_t c = 0; c < ds.main.categories.size (); ++c)
      if (ds.main.categories[c] == cat)
        label = static_cast<int> (c);
    setup.extra_labels.push_back (label);
  }
  setup.extra_unknown = ds.extra_unknown;
  return -1;
}

/// The report's header: datasets, protocol settings and the notes so far.
ev::EvaluationReport
makeReport (const Options& opt, const Datasets& ds, const ev::EvaluationSetup& setup, const EvalContext& ctx,
            const std::vector<std::string>& notes)
{
  ev::EvaluationReport report;
  report.categories = ds.main.categories;
  report.dataset = *opt.dataset;
  report.repetitions = setup.splits.size ();
  report.test_fraction = opt.test_fraction;
  report.seed = ctx.seed;
  report.notes = notes;
  for (const auto& o : ds.main.objects)
    report.object_names.push_back (o.path);
  for (const auto& o : ds.extra.objects)
    report.object_names.push_back (o.path);
  if (ds.haveExtra ())
  {
    report.extra_dataset = opt.extra_test ? *opt.extra_test : std::string ();
    if (opt.unknown)
      report.extra_dataset += (report.extra_dataset.empty () ? "" : " + ") + std::string ("unknown ") + *opt.unknown;
    report.extra_categories = ds.extra.categories;
  }
  if (ctx.front)
    report.notes.push_back ("front end (voxel grid, segmentation, refinement, FPFH, descriptions) shared by "
                            "shape_motif, fpfh_nn and vocabulary_tree: " +
                            std::to_string (ctx.front->seconds_per_object) +
                            " s per object, included in their s/object");
  return report;
}

/// Runs the protocol for every method, in order, into \a report; the
/// shape_motif summary lines (also notes of the report) go to
/// \a hierarchy_lines. Returns -1 to go on, or the exit code.
int
runMethods (const std::vector<ev::Method::Ptr>& methods, const EvalContext& ctx, ev::EvaluationSetup& setup,
            ev::EvaluationReport& report, std::vector<std::string>& hierarchy_lines)
{
  for (const auto& m : methods)
  {
    ProgressBar bar (m->getName ());
    setup.progress = [&bar] (std::size_t d, std::size_t t) { bar.update (d, t); };
    ev::MethodResult res;
    std::string error;
    if (!ev::runEvaluation (*m, setup, res, &error))
      return fail (kApp, error, kExitFailure);
    bar.finish ();
    if (ctx.front && usesFrontEnd (res.name))
      res.seconds_per_object += ctx.front->seconds_per_object;
    if (auto* smm = dynamic_cast<ShapeMotifMethod*> (m.get ()))
    {
      report.levels["shape_motif"] = smm->levelTable ();
      report.word_distributions = smm->wordDistributions ();
      char sigma_text[32];
      std::snprintf (sigma_text, sizeof (sigma_text), "%g", ctx.params.sigma);
      report.notes.push_back (std::string ("shape_motif kernel bandwidth sigma (Eq. 1): ") + sigma_text);
      std::string line = "shape_motif single hierarchies (test error, all repetitions):";
      for (const auto& [f, e] : smm->hierarchyErrors ())
        line += " H" + std::to_string (f) + " " + pct (e);
      line += "; ensemble " + pct (res.error_mean);
      report.notes.push_back (line);
      hierarchy_lines.push_back (line);
    }
    for (const auto& line : methodNotes (*m, res))
    {
      report.notes.push_back (line);
      hierarchy_lines.push_back (line);
    }
    report.methods.push_back (std::move (res));
  }
  // The bar the callback refers to is gone.
  setup.progress = nullptr;
  return -1;
}

/// The error table: one row per method.
void
printErrorTable (const ev::EvaluationReport& report, std::size_t main_objects, bool have_extra)
{
  std::printf ("%zu objects, %zu categories, %zu repetitions, test fraction %.2f, seed %llu\n", main_objects,
               report.categories.size (), report.repetitions, report.test_fraction,
               static_cast<unsigned long long> (report.seed));
  std::printf ("%-16s %-20s %-9s %-9s %-10s %-9s%s\n", "method", "error (mean +- std)", "rank-1", "rank-2", "s/object",
               "train s", have_extra ? " extra-test error" : "");
  for (const auto& r : report.methods)
  {
    std::printf ("%-16s %s +- %s  %s  %s  %-10.4f %-9.1f", r.name.c_str (), pct (r.error_mean).c_str (),
                 pct (r.error_std).c_str (), pct (r.rank1_rate).c_str (), pct (r.rank2_rate).c_str (),
                 r.seconds_per_object, r.train_seconds);
    if (have_extra)
      std::printf (" %s +- %s", pct (r.extra_error_mean).c_str (), pct (r.extra_error_std).c_str ());
    std::printf ("\n");
  }
}

/// Per extra-test category: the share labelled with its own category, over
/// all repetitions (each repetition's model classifies every extra object).
void
printExtraTestPerCategory (const ev::EvaluationReport& report)
{
  std::printf ("extra-test (%s) correct per category, all repetitions:\n", report.extra_dataset.c_str ());
  for (const auto& r : report.methods)
  {
    std::printf ("  %-16s", r.name.c_str ());
    for (std::size_t c = 0; c < report.categories.size (); ++c)
    {
      std::size_t n = 0, right = 0;
      for (const auto& t : r.extra_records)
        if (t.truth == c)
        {
          ++n;
          right += t.predicted == static_cast<int> (c);
        }
      if (n > 0)
        std::printf (" %s %s", report.categories[c].c_str (), pct (static_cast<double> (right) / n).c_str ());
    }
    std::printf ("\n");
  }
}

/// shape_motif's test error per description level x motif level (the
/// paper's Fig. 8), when shape_motif ran.
void
printLevelTable (const ev::EvaluationReport& report)
{
  if (!report.levels.count ("shape_motif"))
    return;
  const auto& t = report.levels.at ("shape_motif");
  std::printf ("shape_motif test error per description level (rows) x motif level (columns), '-' = no result:\n   ");
  for (const int l : t.motif_levels)
    std::printf ("   l%-4d", l);
  std::printf ("\n");
  for (Eigen::Index r = 0; r < t.error.rows (); ++r)
  {
    std::printf ("d%-2d", t.description_levels[static_cast<std::size_t> (r)]);
    for (Eigen::Index c = 0; c < t.error.cols (); ++c)
      if (std::isnan (t.error (r, c)))
        std::printf ("   %5s ", "-");
      else
        std::printf ("  %5.1f%%", 100.0 * t.error (r, c));
    std::printf ("\n");
  }
}

/// Stimuli-response space of every method for the HTML report: the score
/// vectors of the test objects of the first repetition (and of the
/// extra-test objects); object ids from \a first_extra_id on are extra.
void
addResponseSpaces (ev::EvaluationReport& report, std::size_t num_categories, std::size_t first_extra_id)
{
  for (const auto& r : report.methods)
  {
    ev::ResponseSpace rs;
    rs.title = r.name + " (score vectors, repetition 1)";
    std::vector<const ev::TestRecord*> recs;
    for (const auto& t : r.records)
      if (t.repetition == 0 && t.scores.size () > 0)
        recs.push_back (&t);
    for (const auto& t : r.extra_records)
      if (t.repetition == 0 && t.scores.size () > 0)
        recs.push_back (&t);
    rs.responses.resize (static_cast<Eigen::Index> (recs.size ()), static_cast<Eigen::Index> (num_categories));
    for (std::size_t i = 0; i < recs.size (); ++i)
    {
      rs.responses.row (static_cast<Eigen::Index> (i)) = recs[i]->scores.transpose ();
      const bool extra = recs[i]->object >= first_extra_id;
      rs.extra.push_back (extra);
      rs.truth.push_back (recs[i]->truth < num_categories ? static_cast<int> (recs[i]->truth) : -1);
    }
    report.response_spaces.push_back (std::move (rs));
  }
}

/// The --incremental-curve table: mean accuracy per category (smallest to
/// largest run) against the objects added per category.
void
printIncrementalCurve (const ev::IncrementalCurve& curve)
{
  const std::size_t runs = curve.overall.empty () ? 0 : curve.overall.front ().size ();
  std::printf ("incremental learning of extra-test objects (%zu runs, scene-disjoint halves; mean, smallest - largest "
               "run):\n  added per category",
               runs);
  for (const auto& c : curve.categories)
    std::printf (" | %-27s", c.c_str ());
  std::printf (" | %-27s | labels changed\n", "all");
  auto cell = [] (const std::vector<double>& r) {
    const ev::Spread s = ev::spreadOverRuns (r);
    std::printf (" | %6s (%6s - %6s)", pct (s.mean).c_str (), pct (s.min).c_str (), pct (s.max).c_str ());
  };
  for (std::size_t p = 0; p < curve.objects_per_category.size (); ++p)
  {
    std::printf ("  %18zu", curve.objects_per_category[p]);
    for (const auto& a : curve.accuracy)
      cell (a[p]);
    cell (curve.overall[p]);
    std::printf (" | %zu\n", curve.labels_changed[p]);
  }
  for (std::size_t c = 0; c < curve.learn_objects.size (); ++c)
    if (curve.learn_objects[c] < curve.objects_per_category.back ())
      std::printf ("  (%s: a learning half held only %zu objects; larger counts add them all)\n",
                   curve.categories[c].c_str (), curve.learn_objects[c]);
}

/// --report (JSON) then --html (the JSON's content plus the response spaces).
/// Returns -1 when written, or the exit code.
int
writeReports (const Options& opt, const Datasets& ds, const ev::EvaluationSetup& setup, ev::EvaluationReport& report)
{
  std::string error;
  if (opt.report && !sm::writeFileAtomic (*opt.report, ev::toJson (report), &error))
    return fail (kApp, error, kExitFailure);
  if (!opt.html)
    return -1;
  addResponseSpaces (report, setup.num_categories, ds.main.objects.size ());
  if (!sm::writeFileAtomic (*opt.html, ev::toHtml (report), &error))
    return fail (kApp, error, kExitFailure);
  return -1;
}

} // namespace

int
main (int argc, char** argv)
{
  const auto registry = registeredMethods ();
  std::string all_names;
  for (const auto& e : registry)
    all_names += (all_names.empty () ? "" : ",") + e.name;
  Options opt;
  if (const int code = parseOptions (argc, argv, all_names, opt); code >= 0)
    return code;
  if (!opt.dataset)
    return fail (kApp, "--dataset DIR is required (see --help)", kExitBadInput);
  // The eval's own warnings name the object; PCL's messages (no file name,
  // often hundreds) only with --verbose.
  pcl::console::setVerbosityLevel (opt.verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);
  if (opt.k < 1)
    return fail (kApp, "--k must be at least 1", kExitBadInput);

  Datasets ds;
  if (const int code = loadDatasets (opt, ds); code >= 0)
    return code;
  EvalContext ctx;
  if (const int code = makeContext (opt, ds, ctx); code >= 0)
    return code;
  std::vector<std::string> notes;
  runFrontEnd (opt, ds, ctx, notes);
  std::vector<ev::Method::Ptr> methods;
  if (const int code = buildMethods (opt, registry, all_names, ctx, methods, notes); code >= 0)
    return code;
  ev::EvaluationSetup setup;
  if (const int code = makeSetup (opt, ds, setup, notes); code >= 0)
    return code;
  IncrementalSetup incremental;
  if (const int code = makeIncrementalSetup (opt, ds, ctx, setup, methods, incremental); code >= 0)
    return code;
  for (const auto& m : methods)
    if (auto* smm = dynamic_cast<ShapeMotifMethod*> (m.get ()))
      smm->setKeepModels (opt.incremental.has_value ());

  ev::EvaluationReport report = makeReport (opt, ds, setup, ctx, notes);
  std::vector<std::string> hierarchy_lines;
  if (const int code = runMethods (methods, ctx, setup, report, hierarchy_lines); code >= 0)
    return code;

  printErrorTable (report, ds.main_objects, ds.haveExtra ());
  if (ds.haveExtra ())
  {
    printExtraTestPerCategory (report);
    printOutOfCategory (report, ds.extra, ds.main.objects.size ());
  }
  printCalibrationAndRejection (report);
  for (const auto& l : hierarchy_lines)
    std::printf ("%s\n", l.c_str ());
  printLevelTable (report);
  if (opt.incremental)
  {
    for (const auto& m : methods)
      if (auto* smm = dynamic_cast<ShapeMotifMethod*> (m.get ()))
      {
        std::string error;
        if (!incrementalCurve (smm->repetitionModels (), *ctx.front, incremental, ds.main.categories,
                               report.incremental, &error))
          return fail (kApp, "--incremental-curve: " + error, kExitFailure);
      }
    printIncrementalCurve (report.incremental);
  }
  if (const int code = writeReports (opt, ds, setup, report); code >= 0)
    return code;
  return kExitOk;
}
