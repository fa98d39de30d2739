// shape_motif_train: train the dictionary and the motif hierarchy ensemble on
// a dataset folder DIR/<category>/*.pcd and save the model (atomically).

#include "common/model_io.h"

#include <pcl_shape_motif/atomic_file.h>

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
} // namespace

int
main (int argc, char** argv)
{
  std::string dataset_dir, model_path, levels_text, summary_path, dictionary_from, incremental_from;
  unsigned threads = 0, dictionary_levels = 7;
  double sigma = pcl::shape_motif::ShapeMotifParameters ().sigma;
  double fpfh_radius = pcl::shape_motif::ShapeMotifParameters ().fpfh_radius;
  double rejection_quantile = pcl::shape_motif::FamiliarityModel ().rejection_quantile;
  unsigned whole_object_levels = pcl::shape_motif::ShapeMotifParameters ().whole_object_levels;
  unsigned max_prototypes = pcl::shape_motif::ShapeMotifParameters ().max_prototypes;
  double condense_radius = pcl::shape_motif::ShapeMotifParameters ().condense_radius;
  double scatter_weight = pcl::shape_motif::ShapeMotifParameters ().scatter_weight;
  std::uint64_t seed = 1;
  bool skip_bad = false, verbose = false, segments_from_label = false;
  po::options_description opts (
      "Usage: shape_motif_train --dataset DIR --model FILE [options]\n"
      "Trains the hierarchical dictionary and one motif hierarchy per description level\n"
      "on DIR/<category>/*.pcd (one object candidate per file) and saves the model.\n"
      "Objects are segmented by the front end; a `label` field is ignored unless --segments-from-label.\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("dataset", po::value (&dataset_dir), "dataset folder DIR/<category>/*.pcd")
    ("model", po::value (&model_path), "output model file (written atomically)")
    ("description-levels", po::value (&levels_text)->default_value ("1,2,3"), "hierarchies of the ensemble, e.g. 1,2,3")
    ("dictionary-levels", po::value (&dictionary_levels)->default_value (7), "levels of the dictionary (2^f words at level f)")
    ("dictionary-from", po::value (&dictionary_from), "reuse the dictionary and parameters of this model (for shards to merge)")
    ("incremental-from", po::value (&incremental_from), "learn the dataset's objects incrementally into a copy of this trained model (the paper's incremental learning: dictionary and parameters kept, categories matched by name)")
    ("threads", po::value (&threads)->default_value (0), "threads (0 = all cores); the model does not depend on it")
    ("seed", po::value (&seed)->default_value (1), "seed of the dictionary's k-means++")
    ("sigma", po::value (&sigma)->default_value (sigma), "kernel bandwidth of Eq. 1 (the paper: 0.025)")
    ("whole-object-levels", po::value (&whole_object_levels)->default_value (whole_object_levels), "motif levels 1..N at which a constellation that is the whole object is its own motif (0: the paper's hierarchy)")
    ("condense-radius", po::value (&condense_radius)->default_value (condense_radius), "condensation radius R (Jensen-Shannon distance): the training descriptions of each motif vertex and category are replaced by weighted representatives within R of them, so the model and its training memory stop growing with the data; 0 keeps every description (exact)")
    ("max-prototypes", po::value (&max_prototypes)->default_value (max_prototypes), "prototype budget K per motif vertex and category: a larger set is cut to K weighted representatives (k-centre); 0: no budget")
    ("fpfh-radius", po::value (&fpfh_radius)->default_value (fpfh_radius), "radius (m) of the per-point FPFH descriptors, in (normal radius, 0.2]")
    ("scatter-weight", po::value (&scatter_weight)->default_value (scatter_weight), "share of every segment description given to the eigenvalues of its normals' scatter (the curvature of the whole segment), in [0, 1); 0: the paper's mean FPFH alone")
    ("rejection-quantile", po::value (&rejection_quantile)->default_value (rejection_quantile), "share of the training objects (leave one out) the learned familiarity threshold would reject, in [0, 0.5]; candidates less familiar are labelled unknown")
    ("summary", po::value (&summary_path), "write the training summary JSON here")
    ("skip-bad-files", po::bool_switch (&skip_bad), "skip unreadable PCD files with a warning instead of failing")
    ("segments-from-label", po::bool_switch (&segments_from_label), "use a file's `label` field as pre-computed segments (default: the model's own over-segmentation; labels ignored)")
    ("verbose", po::bool_switch (&verbose), "show PCL's errors and warnings (the details behind a failure)");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  if (dataset_dir.empty () || model_path.empty ())
    return fail (kApp, "--dataset and --model are required (see --help)", kExitBadInput);
  // Bad input gets one line of ours naming the file and the problem; PCL's own
  // messages (several lines, no file name) only with --verbose.
  pcl::console::setVerbosityLevel (verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);

  Classifier model;
  model.setNumberOfThreads (threads);
  std::vector<unsigned> levels;
  if (!parseLevels (levels_text, levels))
    return fail (kApp, "--description-levels '" + levels_text + "' is not a list of distinct levels like 1,2,3",
                 kExitBadInput);
  if (!(sigma > 0.0) || !std::isfinite (sigma))
    return fail (kApp, "--sigma must be a positive number", kExitBadInput);
  // The flags that set model parameters: a shard or an incremental run takes
  // them from its source model instead.
  std::string model_flag;
  for (const char* flag : {"sigma", "fpfh-radius", "scatter-weight", "whole-object-levels", "max-prototypes",
                           "condense-radius", "description-levels", "dictionary-levels", "seed"})
    if (model_flag.empty () && !vm[flag].defaulted ())
      model_flag = flag;
  if (!incremental_from.empty ())
  {
    if (!dictionary_from.empty () || !model_flag.empty ())
      return fail (kApp,
                   "--incremental-from keeps the model's parameters: no --dictionary-from and no --" +
                       (model_flag.empty () ? std::string ("dictionary-from") : model_flag),
                   kExitBadInput);
    std::string err;
    if (!model.load (incremental_from, &err))
      return fail (kApp, err, kExitBadInput);
    if (!model.isTrained ())
      return fail (kApp, "'" + incremental_from + "': not a trained model", kExitBadInput);
  }
  else if (!dictionary_from.empty ())
  {
    if (!model_flag.empty () && model_flag != "description-levels" && model_flag != "dictionary-levels" &&
        model_flag != "seed")
      return fail (kApp,
                   "--" + model_flag +
                       " cannot be combined with --dictionary-from (the shard takes the source model's parameters)",
                   kExitBadInput);
    Classifier source;
    std::string err;
    if (!source.load (dictionary_from, &err))
      return fail (kApp, err, kExitBadInput);
    model.adoptDictionary (source);
  }
  else
  {
    pcl::shape_motif::ShapeMotifParameters params;
    params.description_levels = levels;
    params.dictionary_levels = dictionary_levels;
    params.seed = seed;
    params.sigma = sigma;
    params.fpfh_radius = fpfh_radius;
    params.whole_object_levels = whole_object_levels;
    params.max_prototypes = max_prototypes;
    params.condense_radius = condense_radius;
    params.scatter_weight = scatter_weight;
    if (!(condense_radius >= 0.0 && condense_radius < 1.0))
      return fail (kApp, "--condense-radius must be in [0, 1)", kExitBadInput);
    if (!(scatter_weight >= 0.0 && scatter_weight < 1.0))
      return fail (kApp, "--scatter-weight must be in [0, 1)", kExitBadInput);
    if (whole_object_levels > params.max_motif_level)
      return fail (kApp, "--whole-object-levels must be <= " + std::to_string (params.max_motif_level), kExitBadInput);
    if (!(fpfh_radius > params.segmentation.normal_radius && fpfh_radius <= 0.2))
      return fail (kApp,
                   "--fpfh-radius must lie in (" + std::to_string (params.segmentation.normal_radius) + ", 0.2] m",
                   kExitBadInput);
    if (!model.setParameters (params))
      return fail (kApp,
                   "invalid parameters (description levels must lie within the dictionary levels 1.." +
                       std::to_string (dictionary_levels) + ")",
                   kExitBadInput);
  }

  if (!(rejection_quantile >= 0.0 && rejection_quantile <= 0.5))
    return fail (kApp, "--rejection-quantile must be in [0, 0.5]", kExitBadInput);
  if (incremental_from.empty () || !vm["rejection-quantile"].defaulted ())
    model.setRejectionQuantile (rejection_quantile);

  pcl::shape_motif::Dataset dataset;
  pcl::shape_motif::DatasetLoadOptions load_options;
  load_options.skip_bad_files = skip_bad;
  load_options.min_points = 3;
  load_options.segments_from_label = segments_from_label;
  load_options.load_clouds = false; // loaded and released one by one while describing
  std::string err;
  const auto t0 = std::chrono::steady_clock::now ();
  if (!pcl::shape_motif::loadDataset (dataset_dir, dataset, load_options, &err))
    return fail (kApp, err, kExitBadInput);
  for (const auto& w : dataset.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";

  std::vector<char> ok;
  std::vector<std::string> problems;
  auto described = describeDataset (model, dataset, threads, ok, "describing", &problems, load_options.min_points,
                                    segments_from_label);
  std::vector<pcl::shape_motif::ObjectDescription> objects;
  std::vector<int> labels;
  for (std::size_t i = 0; i < described.size (); ++i)
  {
    if (!problems[i].empty ())
    {
      if (!skip_bad)
        return fail (kApp, problems[i], kExitBadInput);
      std::cerr << kApp << ": warning: skipped " << problems[i] << "\n";
      continue;
    }
    if (!ok[i])
    {
      std::cerr << kApp << ": warning: '" << dataset.objects[i].path
                << "': could not be described (too few valid points or normals); skipped\n";
      continue;
    }
    objects.push_back (std::move (described[i]));
    labels.push_back (static_cast<int> (dataset.objects[i].category));
  }
  if (objects.empty ())
    return fail (kApp, "'" + dataset_dir + "': no object could be described", kExitBadInput);
  // A category whose files were all skipped is left out, as loadDataset does.
  {
    std::vector<int> remap (dataset.categories.size (), -1);
    std::vector<std::string> kept;
    std::vector<bool> used (dataset.categories.size (), false);
    for (const int y : labels)
      used[static_cast<std::size_t> (y)] = true;
    for (std::size_t c = 0; c < dataset.categories.size (); ++c)
      if (used[c])
      {
        remap[c] = static_cast<int> (kept.size ());
        kept.push_back (dataset.categories[c]);
      }
      else if (skip_bad)
        std::cerr << kApp << ": warning: skipped category folder '" << dataset_dir << "/" << dataset.categories[c]
                  << "': no usable .pcd files\n";
    if (kept.size () != dataset.categories.size () && skip_bad)
    {
      for (auto& y : labels)
        y = remap[static_cast<std::size_t> (y)];
      dataset.categories = kept;
    }
  }
  bool trained = false;
  if (!incremental_from.empty ())
  {
    // Dataset categories -> the model's, by name; then one object at a time, in dataset order.
    const auto& names = model.getCategoryNames ();
    std::vector<int> to_model (dataset.categories.size (), -1);
    for (std::size_t c = 0; c < dataset.categories.size (); ++c)
    {
      const auto it = std::find (names.begin (), names.end (), dataset.categories[c]);
      if (it == names.end ())
        return fail (kApp,
                     "category '" + dataset.categories[c] + "' of '" + dataset_dir + "' is not a category of '" +
                         incremental_from + "'",
                     kExitBadInput);
      to_model[c] = static_cast<int> (it - names.begin ());
    }
    trained = true;
    for (std::size_t i = 0; i < objects.size () && trained; ++i)
    {
      labels[i] = to_model[static_cast<std::size_t> (labels[i])];
      trained = model.addTrainingInstance (objects[i], labels[i]);
    }
  }
  else
    trained = dictionary_from.empty () ? model.train (objects, labels, dataset.categories)
                                       : model.trainWithCurrentDictionary (objects, labels, dataset.categories);
  if (!trained)
    return fail (kApp, "training failed on '" + dataset_dir + "' (--verbose says why)", kExitFailure);
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count ();
  if (!model.save (model_path, &err))
    return fail (kApp, err, kExitFailure);

  const nlohmann::json summary = trainingSummary (model, objects, labels);
  std::cout << "trained on " << objects.size () << " objects (" << summary["training_segments"] << " segments) of "
            << dataset.categories.size () << " categories in " << std::fixed << std::setprecision (1) << seconds
            << " s; model written to " << model_path << "\n";
  printDistribution (summary);
  std::cout << "familiarity threshold " << std::setprecision (3) << model.getFamiliarityThreshold () << " (rejects "
            << std::setprecision (1) << 100.0 * model.getFamiliarityModel ().rejection_quantile
            << " % of the training objects, each left out of the model)\n";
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
  if (!summary_path.empty () && !pcl::shape_motif::writeFileAtomic (summary_path, summary.dump (2) + "\n", &err))
    return fail (kApp, err, kExitFailure);
  return kExitOk;
}
