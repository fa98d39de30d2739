// shape_motif_train: train the dictionary and the motif hierarchy ensemble on
// a dataset folder DIR/<category>/*.pcd and save the model (atomically).

#include "common/model_io.h"

#include "common/atomic_file.h"

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

namespace po = boost::program_options;
using namespace shape_motif_apps;

namespace
{
const char* kApp = "shape_motif_train";

void
printDistribution (const nlohmann::json& summary)
{
  const auto& cats = summary["categories"];
  std::cout << "word category distribution (training segments per word):\n";
  for (const auto& level : summary["description_levels"])
  {
    if (level["level"].get<unsigned> () > 3)
      break;
    std::cout << "  description level " << level["level"] << " (" << level["words"] << " words)\n";
    std::size_t w = 0;
    for (const auto& row : level["category_distribution"])
    {
      std::size_t total = 0;
      for (const auto& c : row)
        total += c.get<std::size_t> ();
      std::cout << "    word " << std::setw (2) << w++ << " n=" << std::setw (5) << total << " ";
      for (std::size_t c = 0; c < row.size (); ++c)
        if (total > 0 && row[c].get<std::size_t> () > 0)
          std::cout << " " << cats[c].get<std::string> () << " " << std::fixed << std::setprecision (1)
                    << 100.0 * row[c].get<double> () / total << "%";
      std::cout << "\n";
    }
  }
}

/// The command line; the defaults are those of the library.
struct Options
{
  std::string dataset_dir, model_path, levels_text, summary_path, dictionary_from, incremental_from;
  unsigned threads = 0, dictionary_levels = 7;
  ModelFlags model;
  double fpfh_radius = pcl::shape_motif::ShapeMotifParameters ().fpfh_radius;
  double rejection_quantile = pcl::shape_motif::ShapeMotifModel::kDefaultRejectionQuantile;
  std::uint64_t seed = 1;
  bool skip_bad = false, verbose = false, segments_from_label = false;
  /// The first model-parameter flag given explicitly, empty when none.
  std::string model_flag;
  /// --rejection-quantile given explicitly.
  bool rejection_quantile_given = false;
  /// --description-levels, parsed by checkOptions.
  std::vector<unsigned> levels;
};

/// Parses the command line into \a opt. Returns -1 to go on, or the exit code
/// (--help, parse error).
int
parseOptions (int argc, char** argv, Options& opt)
{
  po::options_description opts (
      "Usage: shape_motif_train --dataset DIR --model FILE [options]\n"
      "Trains the hierarchical dictionary and one motif hierarchy per description level\n"
      "on DIR/<category>/*.pcd (one object candidate per file) and saves the model.\n"
      "Objects are segmented by the front end; a `label` field is ignored unless --segments-from-label.\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("dataset", po::value (&opt.dataset_dir), "dataset folder DIR/<category>/*.pcd")
    ("model", po::value (&opt.model_path), "output model file (written atomically)")
    ("description-levels", po::value (&opt.levels_text)->default_value ("1,2,3"), "hierarchies of the ensemble, e.g. 1,2,3")
    ("dictionary-levels", po::value (&opt.dictionary_levels)->default_value (7), "levels of the dictionary (2^f words at level f)")
    ("dictionary-from", po::value (&opt.dictionary_from), "reuse the dictionary and parameters of this model (for shards to merge)")
    ("incremental-from", po::value (&opt.incremental_from), "learn the dataset's objects incrementally into a copy of this trained model (the paper's incremental learning: dictionary and parameters kept, categories matched by name)")
    ("threads", po::value (&opt.threads)->default_value (0), "threads (0 = all cores); the model does not depend on it")
    ("seed", po::value (&opt.seed)->default_value (1), "seed of the dictionary's k-means++")
    ("sigma", po::value (&opt.model.sigma)->default_value (opt.model.sigma), "kernel bandwidth of Eq. 1 (the paper: 0.025)")
    ("whole-object-levels", po::value (&opt.model.whole_object_levels)->default_value (opt.model.whole_object_levels), "motif levels 1..N at which a constellation that is the whole object is its own motif (0: the paper's hierarchy)")
    ("condense-radius", po::value (&opt.model.condense_radius)->default_value (opt.model.condense_radius), "condensation radius R (Jensen-Shannon distance): the training descriptions of each motif vertex and category are replaced by weighted representatives within R of them, so the model and its training memory stop growing with the data; 0 keeps every description (exact)")
    ("max-prototypes", po::value (&opt.model.max_prototypes)->default_value (opt.model.max_prototypes), "prototype budget K per motif vertex and category: a larger set is cut to K weighted representatives (k-centre); 0: no budget")
    ("fpfh-radius", po::value (&opt.fpfh_radius)->default_value (opt.fpfh_radius), "radius (m) of the per-point FPFH descriptors, in (normal radius, 0.2]")
    ("scatter-weight", po::value (&opt.model.scatter_weight)->default_value (opt.model.scatter_weight), "share of every segment description given to the eigenvalues of its normals' scatter (the curvature of the whole segment), in [0, 1); 0: the paper's mean FPFH alone")
    ("min-flat-border-points", po::value (&opt.model.min_flat_border_points)->default_value (opt.model.min_flat_border_points), "refinement's crease guard: the fewest flat points a border needs before its mean normal stands for its face (else the segment's flat mean); 3 keeps real cans' lids and sides apart more often than 1 (any flat point, as older models read)")
    ("min-face-alignment", po::value (&opt.model.min_face_alignment)->default_value (opt.model.min_face_alignment), "refinement's face guard: a plane face (30 flat points whose normals agree) merges only with a segment whose flat normals have a mean squared cosine with its normal of at least this, in [0, 1], so that no chain of border steps round a rounded rim joins a can's lid and side; 0: no guard (as older models read)")
    ("curvature-noise-factor", po::value (&opt.model.curvature_noise_factor)->default_value (opt.model.curvature_noise_factor), "refinement's flatness relative to the candidate's noise: a point is flat when its curvature is at most this times the 0.1 quantile of the candidate's curvatures (or the absolute 0.01, the larger), so that the crease and face guards still find the planes of a noisier sensor, >= 0; 0: the absolute threshold alone (as older models read)")
    ("point-budget", po::value (&opt.model.point_budget)->default_value (opt.model.point_budget), "point budget of a candidate after the voxel grid: one with more points (a wall, a room corner) is gridded with a coarser leaf until it fits, so its cost stays that of the largest objects; 0: no budget")
    ("shape-distribution-weight", po::value (&opt.model.shape_distribution_weight)->default_value (opt.model.shape_distribution_weight), "weight of the whole-object shape distribution (ESF) evidence beside the motif hierarchies, >= 0; 0: the paper's ensemble alone")
    ("shape-distribution-samples", po::value (&opt.model.shape_distribution_samples)->default_value (opt.model.shape_distribution_samples), "point triples sampled for a shape distribution, > 0 (PCL's ESF: 20 000); fewer are faster and noisier")
    ("shape-distribution-floor", po::value (&opt.model.shape_distribution_floor)->default_value (opt.model.shape_distribution_floor), "floor of the motif ensemble's scores before the shape distribution weighs them, in [0, 1]: the hierarchies alone favour one category over another at most about 1/floor : 1; 0: their scores as they are")
    ("shape-distribution-bound", po::value (&opt.model.shape_distribution_bound)->default_value (opt.model.shape_distribution_bound), "familiarity bound of the shape distribution, in units of the training objects' median nearest-signature distance, in [0, 1000]: a candidate whose nearest training signature of its label's category is farther is less familiar (a heap of clutter whose parts look familiar is rejected); 0: no bound (as older models read)")
    ("shape-distribution-single-segment-weight", po::value (&opt.model.shape_distribution_single_segment_weight)->default_value (opt.model.shape_distribution_single_segment_weight), "weight of the shape distribution evidence for an object refined into a single segment, whose motif evidence is then one word, in [0, 1000]; 0: the shape distribution weight for every object (as older models read)")
    ("rejection-quantile", po::value (&opt.rejection_quantile)->default_value (opt.rejection_quantile), ("share of the training objects (leave one out) the learned familiarity threshold would reject, in " + rejectionQuantileRange () + "; candidates less familiar are labelled unknown").c_str ())
    ("summary", po::value (&opt.summary_path), "write the training summary JSON here")
    ("skip-bad-files", po::bool_switch (&opt.skip_bad), "skip unreadable PCD files with a warning instead of failing")
    ("segments-from-label", po::bool_switch (&opt.segments_from_label), "use a file's `label` field as pre-computed segments (default: the model's own over-segmentation; labels ignored)")
    ("verbose", po::bool_switch (&opt.verbose), "show PCL's errors and warnings (the details behind a failure)");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  // The flags that set model parameters: a shard or an incremental run takes
  // them from its source model instead.
  for (const char* flag :
       {"sigma", "fpfh-radius", "scatter-weight", "whole-object-levels", "max-prototypes", "condense-radius",
        "point-budget", "shape-distribution-weight", "shape-distribution-samples", "shape-distribution-floor",
        "shape-distribution-bound", "shape-distribution-single-segment-weight", "min-flat-border-points",
        "min-face-alignment", "curvature-noise-factor", "description-levels", "dictionary-levels", "seed"})
    if (opt.model_flag.empty () && !vm[flag].defaulted ())
      opt.model_flag = flag;
  opt.rejection_quantile_given = !vm["rejection-quantile"].defaulted ();
  return -1;
}

/// The checks that need no model: required flags, levels, sigma. Returns -1
/// to go on, or the exit code.
int
checkOptions (Options& opt)
{
  if (opt.dataset_dir.empty () || opt.model_path.empty ())
    return fail (kApp, "--dataset and --model are required (see --help)", kExitBadInput);
  if (!parseLevels (opt.levels_text, opt.levels))
    return fail (kApp, "--description-levels '" + opt.levels_text + "' is not a list of distinct levels like 1,2,3",
                 kExitBadInput);
  // The outputs are checked before minutes of training.
  if (const int code = checkOutputFile (kApp, "--model", opt.model_path); code >= 0)
    return code;
  return checkOutputFile (kApp, "--summary", opt.summary_path);
}

/// --incremental-from: \a model becomes a copy of the trained source model.
int
loadIncrementalSource (const Options& opt, Classifier& model)
{
  if (!opt.dictionary_from.empty () || !opt.model_flag.empty ())
    return fail (kApp,
                 "--incremental-from keeps the model's parameters: no --dictionary-from and no --" +
                     (opt.model_flag.empty () ? std::string ("dictionary-from") : opt.model_flag),
                 kExitBadInput);
  std::string err;
  if (!model.load (opt.incremental_from, &err))
    return fail (kApp, err, kExitBadInput);
  if (!model.isTrained ())
    return fail (kApp, "'" + opt.incremental_from + "': not a trained model", kExitBadInput);
  return -1;
}

/// --dictionary-from: \a model takes the source model's dictionary and
/// parameters; only the levels and the seed may be given besides.
int
adoptSourceDictionary (const Options& opt, Classifier& model)
{
  if (!opt.model_flag.empty () && opt.model_flag != "description-levels" && opt.model_flag != "dictionary-levels" &&
      opt.model_flag != "seed")
    return fail (kApp,
                 "--" + opt.model_flag +
                     " cannot be combined with --dictionary-from (the shard takes the source model's parameters)",
                 kExitBadInput);
  Classifier source;
  std::string err;
  if (!source.load (opt.dictionary_from, &err))
    return fail (kApp, err, kExitBadInput);
  model.adoptDictionary (source);
  return -1;
}

/// A fresh model: its parameters from the flags, checked.
int
setFreshParameters (const Options& opt, Classifier& model)
{
  pcl::shape_motif::ShapeMotifParameters params;
  params.description_levels = opt.levels;
  params.dictionary_levels = opt.dictionary_levels;
  params.seed = opt.seed;
  params.fpfh_radius = opt.fpfh_radius;
  if (const int code = applyModelFlags (kApp, opt.model, params); code >= 0)
    return code;
  if (!model.setParameters (params))
    return fail (kApp, "invalid parameters (--verbose says why)", kExitBadInput);
  return -1;
}

/// The model before training: incremental source, shard dictionary or fresh
/// parameters, then the rejection quantile. Returns -1 to go on, or the exit code.
int
prepareModel (const Options& opt, Classifier& model)
{
  model.setNumberOfThreads (opt.threads);
  const int code = !opt.incremental_from.empty ()  ? loadIncrementalSource (opt, model)
                   : !opt.dictionary_from.empty () ? adoptSourceDictionary (opt, model)
                                                   : setFreshParameters (opt, model);
  if (code >= 0)
    return code;
  if (!pcl::shape_motif::ShapeMotifModel::isValidRejectionQuantile (opt.rejection_quantile))
    return fail (kApp, "--rejection-quantile must be in " + rejectionQuantileRange (), kExitBadInput);
  // An incremental run keeps the source model's quantile unless given.
  if (opt.incremental_from.empty () || opt.rejection_quantile_given)
    model.setRejectionQuantile (opt.rejection_quantile);
  return -1;
}

/// The described training objects and their labels (indices into
/// dataset.categories).
struct TrainingSet
{
  pcl::shape_motif::Dataset dataset;
  std::vector<pcl::shape_motif::ObjectDescription> objects;
  std::vector<int> labels;
};

/// A category whose files were all skipped is left out, as loadDataset does.
void
dropEmptyCategories (const Options& opt, TrainingSet& set)
{
  auto& categories = set.dataset.categories;
  std::vector<int> remap (categories.size (), -1);
  std::vector<std::string> kept;
  std::vector<bool> used (categories.size (), false);
  for (const int y : set.labels)
    used[static_cast<std::size_t> (y)] = true;
  for (std::size_t c = 0; c < categories.size (); ++c)
    if (used[c])
    {
      remap[c] = static_cast<int> (kept.size ());
      kept.push_back (categories[c]);
    }
    else if (opt.skip_bad)
      std::cerr << kApp << ": warning: skipped category folder '" << opt.dataset_dir << "/" << categories[c]
                << "': no usable .pcd files\n";
  if (kept.size () != categories.size () && opt.skip_bad)
  {
    for (auto& y : set.labels)
      y = remap[static_cast<std::size_t> (y)];
    categories = kept;
  }
}

/// Lists the dataset and describes its objects with \a model's front end; bad
/// files fail the run unless --skip-bad-files. Returns -1 to go on, or the exit code.
int
loadAndDescribe (const Options& opt, const Classifier& model, TrainingSet& set)
{
  pcl::shape_motif::DatasetLoadOptions load_options;
  load_options.skip_bad_files = opt.skip_bad;
  load_options.min_points = 3;
  load_options.segments_from_label = opt.segments_from_label;
  load_options.load_clouds = false; // loaded and released one by one while describing
  std::string err;
  if (!pcl::shape_motif::loadDataset (opt.dataset_dir, set.dataset, load_options, &err))
    return fail (kApp, err, kExitBadInput);
  for (const auto& w : set.dataset.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";

  std::vector<char> ok;
  std::vector<std::string> problems, reasons;
  auto described = describeDataset (model, set.dataset, opt.threads, ok, "describing", &problems,
                                    load_options.min_points, opt.segments_from_label, &reasons);
  for (std::size_t i = 0; i < described.size (); ++i)
  {
    if (!problems[i].empty ())
    {
      if (!opt.skip_bad)
        return fail (kApp, problems[i], kExitBadInput);
      std::cerr << kApp << ": warning: skipped " << problems[i] << "\n";
      continue;
    }
    if (!ok[i])
    {
      std::cerr << kApp << ": warning: '" << set.dataset.objects[i].path << "': could not be described: " << reasons[i]
                << " Skipped.\n";
      continue;
    }
    set.objects.push_back (std::move (described[i]));
    set.labels.push_back (static_cast<int> (set.dataset.objects[i].category));
  }
  if (set.objects.empty ())
    return fail (kApp, "'" + opt.dataset_dir + "': no object could be described", kExitBadInput);
  dropEmptyCategories (opt, set);
  return -1;
}

/// --incremental-from: the dataset's categories matched to the model's by
/// name, then one object at a time, in dataset order; the labels become the
/// model's. Returns -1 when trained, or the exit code.
int
learnIncrementally (const Options& opt, Classifier& model, TrainingSet& set)
{
  const auto& names = model.getCategoryNames ();
  const auto& categories = set.dataset.categories;
  std::vector<int> to_model (categories.size (), -1);
  for (std::size_t c = 0; c < categories.size (); ++c)
  {
    const auto it = std::find (names.begin (), names.end (), categories[c]);
    if (it == names.end ())
      return fail (kApp,
                   "category '" + categories[c] + "' of '" + opt.dataset_dir + "' is not a category of '" +
                       opt.incremental_from + "'",
                   kExitBadInput);
    to_model[c] = static_cast<int> (it - names.begin ());
  }
  bool trained = true;
  for (std::size_t i = 0; i < set.objects.size () && trained; ++i)
  {
    set.labels[i] = to_model[static_cast<std::size_t> (set.labels[i])];
    trained = model.addTrainingInstance (set.objects[i], set.labels[i]);
  }
  return trained ? -1 : fail (kApp, "training failed on '" + opt.dataset_dir + "' (--verbose says why)", kExitFailure);
}

/// Trains \a model on \a set: incrementally, with the adopted dictionary, or
/// from scratch. Returns -1 when trained, or the exit code.
int
trainModel (const Options& opt, Classifier& model, TrainingSet& set)
{
  if (!opt.incremental_from.empty ())
    return learnIncrementally (opt, model, set);
  const bool trained = opt.dictionary_from.empty ()
                           ? model.train (set.objects, set.labels, set.dataset.categories)
                           : model.trainWithCurrentDictionary (set.objects, set.labels, set.dataset.categories);
  return trained ? -1 : fail (kApp, "training failed on '" + opt.dataset_dir + "' (--verbose says why)", kExitFailure);
}

/// Per hierarchy: vertices and edges per motif level and the prototypes
/// (with the kernel error bound when condensed).
void
printHierarchies (const nlohmann::json& summary)
{
  for (const auto& h : summary["hierarchies"])
  {
    std::cout << "hierarchy H_" << h["description_level"] << ":";
    std::size_t prototypes = 0, descriptions = 0;
    for (const auto& l : h["motif_levels"])
    {
      std::cout << " l" << l["level"] << " " << l["vertices"] << "v/" << l["edges"] << "e";
      prototypes += l["prototypes"].get<std::size_t> ();
      descriptions += l["descriptions"].get<std::size_t> ();
    }
    std::cout << "; " << prototypes << " prototypes";
    if (prototypes != descriptions)
      std::cout << " for " << descriptions << " descriptions (alpha within " << std::setprecision (3)
                << h["kernel_error_bound"].get<double> () << " of the exact model's)";
    std::cout << "\n";
  }
}

/// The training report on stdout.
void
printTrainingReport (const Options& opt, const Classifier& model, const TrainingSet& set, const nlohmann::json& summary,
                     double seconds)
{
  std::cout << "trained on " << set.objects.size () << " objects (" << summary["training_segments"] << " segments) of "
            << set.dataset.categories.size () << " categories in " << std::fixed << std::setprecision (1) << seconds
            << " s; model written to " << opt.model_path << "\n";
  printDistribution (summary);
  std::cout << "familiarity threshold " << std::setprecision (3) << model.getFamiliarityThreshold () << " (rejects "
            << std::setprecision (1) << 100.0 * model.getRejectionQuantile ()
            << " % of the training objects, each left out of the model)\n";
  printHierarchies (summary);
  std::cout << summary["distinct_prototypes"] << " distinct prototypes stored"
            << (model.getEnsemble ().getPoolsPrototypes () ? " (each once, for every hierarchy)" : "") << "\n";
}
} // namespace

int
main (int argc, char** argv)
{
  Options opt;
  if (const int code = parseOptions (argc, argv, opt); code >= 0)
    return code;
  if (const int code = checkOptions (opt); code >= 0)
    return code;
  // Bad input gets one line of ours naming the file and the problem; PCL's own
  // messages (several lines, no file name) only with --verbose.
  pcl::console::setVerbosityLevel (opt.verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);

  Classifier model;
  if (const int code = prepareModel (opt, model); code >= 0)
    return code;
  // The reported time covers loading, describing and training.
  const auto t0 = std::chrono::steady_clock::now ();
  TrainingSet set;
  if (const int code = loadAndDescribe (opt, model, set); code >= 0)
    return code;
  if (const int code = trainModel (opt, model, set); code >= 0)
    return code;
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count ();
  std::string err;
  if (!model.save (opt.model_path, &err))
    return fail (kApp, err, kExitFailure);

  const nlohmann::json summary = trainingSummary (model, set.objects, set.labels);
  printTrainingReport (opt, model, set, summary, seconds);
  if (!opt.summary_path.empty () &&
      !pcl::shape_motif::writeFileAtomic (opt.summary_path, summary.dump (2) + "\n", &err))
    return fail (kApp, err, kExitFailure);
  return kExitOk;
}
