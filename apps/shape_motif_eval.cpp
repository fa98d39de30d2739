// shape_motif_eval: the paper's protocol on a PCD dataset, for every method of
// the registry (apps/common/eval_methods.h) on the same stratified splits.

#include "common/app_util.h"
#include "common/eval_methods.h"

#include <pcl/console/print.h>

#include <pcl_shape_motif/atomic_file.h>
#include <pcl_shape_motif/evaluation/report.h>

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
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
} // namespace

/// Where the extra-test objects of no training category go (apples, walls):
/// per such category and method, the two most frequent labels.
void
printOutOfCategory (const ev::EvaluationReport& report, const sm::Dataset& extra, std::size_t first_extra_id)
{
  bool header = false;
  for (const auto& r : report.methods)
  {
    std::map<std::string, std::map<std::string, std::size_t>> where;
    for (const auto& t : r.extra_records)
      if (t.truth >= report.categories.size () && t.object >= first_extra_id &&
          t.object - first_extra_id < extra.objects.size ())
      {
        const std::string& cat = extra.categories[extra.objects[t.object - first_extra_id].category];
        where[cat][t.predicted >= 0 ? report.categories[static_cast<std::size_t> (t.predicted)] : "none"]++;
      }
    if (where.empty ())
      continue;
    if (!header)
      std::printf ("extra-test objects of no training category, most frequent labels (all repetitions):\n");
    header = true;
    std::printf ("  %-16s", r.name.c_str ());
    for (const auto& [cat, labels] : where)
    {
      std::vector<std::pair<std::size_t, std::string>> v;
      std::size_t n = 0;
      for (const auto& [label, count] : labels)
      {
        v.emplace_back (count, label);
        n += count;
      }
      std::sort (v.begin (), v.end (), [] (const auto& a, const auto& b) { return a.first > b.first; });
      std::printf (" %s:", cat.c_str ());
      for (std::size_t i = 0; i < v.size () && i < 2; ++i)
        std::printf ("%s%s %s", i ? "," : "", v[i].second.c_str (),
                     pct (static_cast<double> (v[i].first) / n).c_str ());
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

int
main (int argc, char** argv)
{
  const auto registry = registeredMethods ();
  std::string all_names;
  for (const auto& e : registry)
    all_names += (all_names.empty () ? "" : ",") + e.name;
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
    ("scatter-weight", po::value<double> ()->default_value (sm::ShapeMotifParameters ().scatter_weight), "shape_motif: share of every segment description given to its normal scatter eigenvalues, in [0, 1) (0: the paper's mean FPFH alone)")
    ("max-prototypes", po::value<unsigned> ()->default_value (sm::ShapeMotifParameters ().max_prototypes), "shape_motif: prototype budget per motif vertex and category (0: none)")
    ("test-fraction", po::value<double> ()->default_value (0.25), "test share of every category")
    ("seed", po::value<std::uint64_t> ()->default_value (42), "seed of the splits and of the methods")
    ("methods", po::value<std::string> (), "comma-separated methods (default: every method available in this build)")
    ("report", po::value<std::string> (), "write the JSON report here")
    ("html", po::value<std::string> (), "write the self-contained HTML report here")
    ("extra-test", po::value<std::string> (), "a second dataset classified by the models trained on the first (categories matched by name)")
    ("unknown", po::value<std::string> (), "objects of no category (DIR/<kind>/*.pcd, e.g. from shape_motif_synth --unknown) classified with the extra-test objects: the report gives where they go and, for methods with a familiarity, how many are rejected against how many correctly labelled objects are kept (ROC)")
    ("extra-train", po::value<std::string> (), "a dataset added to the training side of every split, never tested (e.g. synthetic scans beside real objects); its categories join the dataset's")
    ("k", po::value<int> ()->default_value (1), "neighbours of vfh_nn/esf_nn")
    ("threads", po::value<int> ()->default_value (0), "threads for descriptor computation (0: OpenMP default)")
    ("skip-bad-files", "skip unreadable object files with a warning instead of failing")
    ("verbose", "show PCL's errors and warnings (RANSAC's degenerate samples, undescribed segments, ...)")
    ("segments-from-label", "use a file's `label` field as pre-computed segments (default: every object is over-segmented by the front end and a label field is ignored)")
    ("group-by-scene", "keep the objects of one scene on one side of every split: the scene of <scene>_<object>.pcd (the names shape_motif_extract writes) is the file name up to its last '_'");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, desc, vm); code >= 0)
    return code;
  if (!vm.count ("dataset"))
    return fail (kApp, "--dataset DIR is required (see --help)", kExitBadInput);
  // The eval's own warnings name the object; PCL's messages (no file name,
  // often hundreds) only with --verbose.
  pcl::console::setVerbosityLevel (vm.count ("verbose") ? pcl::console::L_WARN : pcl::console::L_ALWAYS);
  if (vm["k"].as<int> () < 1)
    return fail (kApp, "--k must be at least 1", kExitBadInput);

  sm::DatasetLoadOptions lopt;
  lopt.skip_bad_files = vm.count ("skip-bad-files") > 0;
  lopt.min_points = 3;
  lopt.min_categories = 2;
  lopt.segments_from_label = vm.count ("segments-from-label") > 0;
  sm::Dataset main_ds, extra_ds;
  std::string error;
  if (!sm::loadDataset (vm["dataset"].as<std::string> (), main_ds, lopt, &error))
    return fail (kApp, error, kExitBadInput);
  for (const auto& w : main_ds.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  // --extra-train: its objects join the main dataset after the main objects,
  // its categories join the main categories (sorted union); the splits are
  // made on the main objects only and the extra-train objects are added to the
  // training side of each.
  // A second dataset (--extra-train, --extra-test): any number of categories.
  sm::DatasetLoadOptions second_options = lopt;
  second_options.min_categories = 1;
  auto loadSecond = [&] (const char* option, sm::Dataset& ds) {
    if (!sm::loadDataset (vm[option].as<std::string> (), ds, second_options, &error))
      return false;
    for (const auto& w : ds.warnings)
      std::cerr << kApp << ": warning: " << w << "\n";
    return true;
  };
  const std::size_t main_objects = main_ds.objects.size ();
  std::vector<std::size_t> main_only_labels = main_ds.getLabels ();
  const std::size_t main_categories = main_ds.categories.size ();
  if (vm.count ("extra-train"))
  {
    sm::Dataset train_ds;
    if (!loadSecond ("extra-train", train_ds))
      return fail (kApp, error, kExitBadInput);
    std::vector<std::string> names = main_ds.categories;
    names.insert (names.end (), train_ds.categories.begin (), train_ds.categories.end ());
    std::sort (names.begin (), names.end ());
    names.erase (std::unique (names.begin (), names.end ()), names.end ());
    auto index = [&names] (const std::string& n) {
      return static_cast<std::size_t> (std::lower_bound (names.begin (), names.end (), n) - names.begin ());
    };
    for (auto& o : main_ds.objects)
      o.category = index (main_ds.categories[o.category]);
    for (auto& o : train_ds.objects)
    {
      o.category = index (train_ds.categories[o.category]);
      main_ds.objects.push_back (std::move (o));
    }
    main_ds.categories = names;
  }
  if (vm.count ("extra-test") && !loadSecond ("extra-test", extra_ds))
    return fail (kApp, error, kExitBadInput);
  // --unknown: after the extra-test objects, under categories that no training category can match.
  std::vector<char> extra_unknown (extra_ds.objects.size (), 0);
  if (vm.count ("unknown"))
  {
    sm::Dataset unknown_ds;
    if (!loadSecond ("unknown", unknown_ds))
      return fail (kApp, error, kExitBadInput);
    const std::size_t offset = extra_ds.categories.size ();
    for (const auto& c : unknown_ds.categories)
      extra_ds.categories.push_back ("unknown:" + c);
    for (auto& o : unknown_ds.objects)
    {
      o.category += offset;
      extra_ds.objects.push_back (std::move (o));
      extra_unknown.push_back (1);
    }
  }
  const bool have_extra = !extra_ds.objects.empty ();

  // Methods: explicit list (all must be available) or every available one.
  EvalContext ctx;
  ctx.main = &main_ds;
  ctx.extra = have_extra ? &extra_ds : nullptr;
  auto pool = std::make_shared<ev::CloudPool> ();
  for (const auto& o : main_ds.objects)
    pool->push_back (o.cloud);
  for (const auto& o : extra_ds.objects)
    pool->push_back (o.cloud);
  ctx.clouds = pool;
  ctx.seed = vm["seed"].as<std::uint64_t> ();
  ctx.threads = vm["threads"].as<int> ();
  ctx.k = vm["k"].as<int> ();
  if (!parseLevels (vm["description-levels"].as<std::string> (), ctx.params.description_levels))
    return fail (kApp,
                 "--description-levels '" + vm["description-levels"].as<std::string> () +
                     "' is not a list of distinct levels like 1,2,3",
                 kExitBadInput);
  ctx.params.sigma = vm["sigma"].as<double> ();
  ctx.params.whole_object_levels = vm["whole-object-levels"].as<unsigned> ();
  ctx.params.condense_radius = vm["condense-radius"].as<double> ();
  ctx.params.max_prototypes = vm["max-prototypes"].as<unsigned> ();
  ctx.params.scatter_weight = vm["scatter-weight"].as<double> ();
  if (!(ctx.params.condense_radius >= 0.0 && ctx.params.condense_radius < 1.0))
    return fail (kApp, "--condense-radius must be in [0, 1)", kExitBadInput);
  if (!(ctx.params.scatter_weight >= 0.0 && ctx.params.scatter_weight < 1.0))
    return fail (kApp, "--scatter-weight must be in [0, 1)", kExitBadInput);
  if (ctx.params.whole_object_levels > ctx.params.max_motif_level)
    return fail (kApp, "--whole-object-levels must be <= " + std::to_string (ctx.params.max_motif_level),
                 kExitBadInput);
  if (!(ctx.params.sigma > 0.0) || !std::isfinite (ctx.params.sigma))
    return fail (kApp, "--sigma must be a positive number", kExitBadInput);
  for (const auto f : ctx.params.description_levels)
    if (f < 1 || f > ctx.params.dictionary_levels)
      return fail (kApp,
                   "--description-levels: level " + std::to_string (f) + " is outside 1.." +
                       std::to_string (ctx.params.dictionary_levels),
                   kExitBadInput);
  // shape_motif, fpfh_nn and vocabulary_tree share one front end: the same
  // refined segments and descriptions kappa for all three. It runs once, up
  // front; its time per object is added to each of the three methods.
  const std::vector<std::string> requested =
      vm.count ("methods") ? splitList (vm["methods"].as<std::string> (), true) : std::vector<std::string>{};
  auto wants = [&] (const std::string& n) {
    return requested.empty () || std::find (requested.begin (), requested.end (), n) != requested.end ();
  };
  std::vector<std::string> notes;
  const bool need_front = wants ("shape_motif") || wants ("fpfh_nn") || wants ("vocabulary_tree");
  std::shared_ptr<FrontEnd> front;
  if (need_front)
  {
    front = std::make_shared<FrontEnd> ();
    front->run (main_ds, have_extra ? &extra_ds : nullptr, static_cast<unsigned> (std::max (ctx.threads, 0)));
    std::size_t failed = 0;
    for (std::size_t i = 0; i < front->ok.size (); ++i)
      if (!front->ok[i])
      {
        ++failed;
        const auto& path =
            i < main_ds.objects.size () ? main_ds.objects[i].path : extra_ds.objects[i - main_ds.objects.size ()].path;
        std::cerr << kApp << ": warning: '" << path << "': could not be segmented and described; counted as an error\n";
      }
    if (failed > 0)
      notes.push_back (std::to_string (failed) + " objects could not be described (counted as errors)");
    ctx.front = front;
    ctx.descriptions = front->descriptions;
  }
  std::vector<ev::Method::Ptr> methods;
  if (vm.count ("methods"))
  {
    const auto names = splitList (vm["methods"].as<std::string> (), true);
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
  }
  else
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

  ev::EvaluationSetup setup;
  setup.labels = main_ds.getLabels ();
  setup.num_categories = main_ds.categories.size ();
  std::vector<std::string> split_warnings;
  bool split_ok = false;
  if (vm.count ("group-by-scene"))
  {
    std::map<std::string, std::size_t> scene_ids;
    std::vector<std::size_t> groups;
    for (std::size_t i = 0; i < main_objects; ++i)
    {
      const auto& o = main_ds.objects[i];
      const std::string name = o.path.substr (o.path.find_last_of ('/') + 1);
      const auto us = name.find_last_of ('_');
      const std::string scene = us == std::string::npos ? name : name.substr (0, us);
      groups.push_back (scene_ids.emplace (scene, scene_ids.size ()).first->second);
    }
    split_ok = ev::makeGroupedStratifiedSplits (main_only_labels, groups, main_categories,
                                                vm["test-fraction"].as<double> (), vm["repetitions"].as<std::size_t> (),
                                                ctx.seed, setup.splits, &error, &split_warnings);
  }
  else
    split_ok = ev::makeStratifiedSplits (main_only_labels, main_categories, vm["test-fraction"].as<double> (),
                                         vm["repetitions"].as<std::size_t> (), ctx.seed, setup.splits, &error,
                                         &split_warnings);
  if (!split_ok)
    return fail (kApp, "'" + vm["dataset"].as<std::string> () + "': " + error, kExitBadInput);
  if (vm.count ("group-by-scene"))
    notes.push_back ("splits keep the objects of one scene together (--group-by-scene)");
  if (main_ds.objects.size () > main_objects)
  {
    for (auto& split : setup.splits)
      for (std::size_t i = main_objects; i < main_ds.objects.size (); ++i)
        split.train.push_back (i);
    notes.push_back ("every split's training side also holds the " +
                     std::to_string (main_ds.objects.size () - main_objects) + " objects of --extra-train " +
                     vm["extra-train"].as<std::string> ());
  }
  for (const auto& w : split_warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  for (std::size_t j = 0; j < extra_ds.objects.size (); ++j)
  {
    setup.extra_objects.push_back (main_ds.objects.size () + j);
    const std::string& cat = extra_ds.categories[extra_ds.objects[j].category];
    int label = -1;
    for (std::size_t c = 0; c < main_ds.categories.size (); ++c)
      if (main_ds.categories[c] == cat)
        label = static_cast<int> (c);
    setup.extra_labels.push_back (label);
  }
  setup.extra_unknown = extra_unknown;

  ev::EvaluationReport report;
  report.categories = main_ds.categories;
  report.dataset = vm["dataset"].as<std::string> ();
  report.repetitions = setup.splits.size ();
  report.test_fraction = vm["test-fraction"].as<double> ();
  report.seed = ctx.seed;
  report.notes = notes;
  if (have_extra)
  {
    report.extra_dataset = vm.count ("extra-test") ? vm["extra-test"].as<std::string> () : std::string ();
    if (vm.count ("unknown"))
      report.extra_dataset +=
          (report.extra_dataset.empty () ? "" : " + ") + std::string ("unknown ") + vm["unknown"].as<std::string> ();
    report.extra_categories = extra_ds.categories;
  }
  std::vector<std::string> hierarchy_lines;
  if (front)
    report.notes.push_back ("front end (voxel grid, segmentation, refinement, FPFH, descriptions) shared by "
                            "shape_motif, fpfh_nn and vocabulary_tree: " +
                            std::to_string (front->seconds_per_object) + " s per object, included in their s/object");
  for (auto& m : methods)
  {
    ProgressBar bar (m->getName ());
    setup.progress = [&bar] (std::size_t d, std::size_t t) { bar.update (d, t); };
    ev::MethodResult res;
    if (!ev::runEvaluation (*m, setup, res, &error))
      return fail (kApp, error, kExitFailure);
    bar.finish ();
    if (front && (res.name == "shape_motif" || res.name == "fpfh_nn" || res.name == "vocabulary_tree"))
      res.seconds_per_object += front->seconds_per_object;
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
    report.methods.push_back (std::move (res));
  }

  // The error table.
  std::printf ("%zu objects, %zu categories, %zu repetitions, test fraction %.2f, seed %llu\n", main_objects,
               main_ds.categories.size (), setup.splits.size (), report.test_fraction,
               static_cast<unsigned long long> (ctx.seed));
  std::printf ("%-16s %-20s %-9s %-9s %-10s%s\n", "method", "error (mean +- std)", "rank-1", "rank-2", "s/object",
               have_extra ? " extra-test error" : "");
  for (const auto& r : report.methods)
  {
    std::printf ("%-16s %s +- %s  %s  %s  %-10.4f", r.name.c_str (), pct (r.error_mean).c_str (),
                 pct (r.error_std).c_str (), pct (r.rank1_rate).c_str (), pct (r.rank2_rate).c_str (),
                 r.seconds_per_object);
    if (have_extra)
      std::printf (" %s +- %s", pct (r.extra_error_mean).c_str (), pct (r.extra_error_std).c_str ());
    std::printf ("\n");
  }

  if (have_extra)
  {
    // Per extra-test category: the share labelled with its own category, over
    // all repetitions (each repetition's model classifies every extra object).
    std::printf ("extra-test (%s) correct per category, all repetitions:\n", report.extra_dataset.c_str ());
    for (const auto& r : report.methods)
    {
      std::printf ("  %-16s", r.name.c_str ());
      for (std::size_t c = 0; c < main_ds.categories.size (); ++c)
      {
        std::size_t n = 0, right = 0;
        for (const auto& t : r.extra_records)
          if (t.truth == c)
          {
            ++n;
            right += t.predicted == static_cast<int> (c);
          }
        if (n > 0)
          std::printf (" %s %s", main_ds.categories[c].c_str (), pct (static_cast<double> (right) / n).c_str ());
      }
      std::printf ("\n");
    }
  }
  if (have_extra)
    printOutOfCategory (report, extra_ds, main_ds.objects.size ());
  printCalibrationAndRejection (report);
  for (const auto& l : hierarchy_lines)
    std::printf ("%s\n", l.c_str ());
  if (report.levels.count ("shape_motif"))
  {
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

  if (vm.count ("report") && !sm::writeFileAtomic (vm["report"].as<std::string> (), ev::toJson (report), &error))
    return fail (kApp, error, kExitFailure);
  if (vm.count ("html"))
  {
    // Stimuli-response space of every method: the score vectors of the test
    // objects of the first repetition (and of the extra-test objects).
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
      rs.responses.resize (static_cast<Eigen::Index> (recs.size ()), static_cast<Eigen::Index> (setup.num_categories));
      for (std::size_t i = 0; i < recs.size (); ++i)
      {
        rs.responses.row (static_cast<Eigen::Index> (i)) = recs[i]->scores.transpose ();
        const bool extra = recs[i]->object >= main_ds.objects.size ();
        rs.extra.push_back (extra);
        rs.truth.push_back (recs[i]->truth < setup.num_categories ? static_cast<int> (recs[i]->truth) : -1);
      }
      report.response_spaces.push_back (std::move (rs));
    }
    if (!sm::writeFileAtomic (vm["html"].as<std::string> (), ev::toHtml (report), &error))
      return fail (kApp, error, kExitFailure);
  }
  return kExitOk;
}
