// shape_motif_deep: the evaluation's deep baselines (cnn_range, pointnet) as a
// user runs them on their own objects: train a network on a dataset folder
// and save it, or classify PCD files with a saved one, in the lines (or JSON)
// of shape_motif_classify. Built only with libtorch (component deep), so that
// the core apps never need torch.

#include "common/app_util.h"
#include "common/model_io.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/deep/deep_classifier.h>

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <iomanip>
#include <iostream>

namespace po = boost::program_options;
namespace dp = pcl::shape_motif::deep;
using namespace shape_motif_apps;

namespace
{
const char* kApp = "shape_motif_deep";

int
train (const std::string& dataset_dir, const std::string& network, const std::string& model_path,
       dp::DeepParameters params)
{
  if (network != "cnn_range" && network != "pointnet")
    return fail (kApp, "--network must be cnn_range or pointnet (got '" + network + "')", kExitBadInput);
  params.network = network == "cnn_range" ? dp::DeepNetwork::CNN_RANGE : dp::DeepNetwork::POINTNET;
  std::string why;
  if (!dp::validateDeepParameters (params, &why))
    return fail (kApp, asFlagMessage (why), kExitBadInput);
  if (const int code = checkOutputFile (kApp, "--model", model_path); code >= 0)
    return code;
  pcl::shape_motif::Dataset dataset;
  pcl::shape_motif::DatasetLoadOptions load;
  load.min_categories = 2;
  if (!pcl::shape_motif::loadDataset (dataset_dir, dataset, load, &why))
    return fail (kApp, why, kExitBadInput);
  for (const auto& w : dataset.warnings)
    std::cerr << kApp << ": warning: " << w << "\n";
  std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr> clouds;
  for (const auto& o : dataset.objects)
    clouds.push_back (o.cloud);
  dp::DeepClassifier classifier;
  if (!classifier.train (clouds, dataset.getLabels (), dataset.categories, params, &why))
    return fail (kApp, why, kExitBadInput);
  for (const auto& e : classifier.getTrainingLog ())
    std::cout << "epoch " << e.epoch << ": training loss " << std::fixed << std::setprecision (4) << e.train_loss
              << ", validation loss " << e.validation_loss << ", validation error " << std::setprecision (1)
              << 100.0 * e.validation_error << " %, " << e.seconds << " s\n";
  if (!classifier.save (model_path, &why))
    return fail (kApp, why, kExitFailure);
  std::cout << "wrote " << model_path << " (" << network << ", " << dataset.objects.size () << " objects, "
            << dataset.categories.size () << " categories, rejection threshold " << std::setprecision (3)
            << classifier.getRejectionThreshold () << "; BLAS " << dp::blasLibrary () << ")\n";
  return kExitOk;
}

int
classify (const std::string& model_path, const std::vector<std::string>& files, bool json, int threads)
{
  dp::DeepClassifier classifier;
  std::string why;
  if (!classifier.load (model_path, &why))
    return fail (kApp, why, kExitBadInput);
  // Torch parallelizes inside a candidate; candidates run one after another.
  classifier.setThreads (threads);
  const auto& categories = classifier.getCategories ();
  int code = kExitOk;
  for (const auto& file : files)
  {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    std::vector<std::uint32_t> labels;
    Eigen::VectorXd p;
    std::string error;
    if (!pcl::shape_motif::loadObjectCloud (file, cloud, labels, &error) || !classifier.classify (cloud, p, &error))
    {
      if (error.find (file) == std::string::npos)
        error = "'" + file + "': could not be classified: " + error;
      std::cerr << kApp << ": " << error << "\n";
      if (json)
        std::cout << nlohmann::json ({{"file", file}, {"error", error}}).dump () << "\n";
      code = kExitBadInput;
      continue;
    }
    Eigen::Index best = 0;
    const double top = p.maxCoeff (&best);
    const bool rejected = top < classifier.getRejectionThreshold ();
    const std::string label = rejected ? "unknown" : categories[static_cast<std::size_t> (best)];
    if (json)
    {
      nlohmann::json j;
      j["file"] = file;
      j["label"] = label;
      j["confidence"] = top;
      j["responses"] = responsesJson (categories, std::vector<double> (p.data (), p.data () + p.size ()));
      j["familiarity"] = top;
      j["familiarity_threshold"] = classifier.getRejectionThreshold ();
      if (rejected)
        j["rejected_label"] = categories[static_cast<std::size_t> (best)];
      std::cout << j.dump () << "\n";
    }
    else
      std::cout << file << " " << label << " " << std::fixed << std::setprecision (3) << top << " familiarity=" << top
                << "\n";
  }
  return code;
}
} // namespace

int
main (int argc, char** argv)
{
  std::string dataset, network = "pointnet", model;
  std::vector<std::string> files;
  bool json = false, verbose = false;
  int threads = 1;
  dp::DeepParameters params;
  po::options_description opts (
      "Usage: shape_motif_deep --dataset DIR --network cnn_range|pointnet --model FILE [options]\n"
      "       shape_motif_deep --model FILE [--json] PCD...\n"
      "The evaluation's deep baselines on a user's own objects (doc/deep_baselines.md). With --dataset:\n"
      "trains the network from scratch on DIR/<category>/*.pcd (a share held out for the validation\n"
      "loss and the rejection threshold) and writes it to --model. Without: classifies each PCD with\n"
      "the saved network, one line per input as shape_motif_classify prints them (file, label,\n"
      "confidence = top softmax, familiarity = the same), `unknown` under the learned threshold.\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("dataset", po::value (&dataset), "train on this dataset folder")
    ("network", po::value (&network)->default_value ("pointnet"), "cnn_range | pointnet")
    ("model", po::value (&model), "the network file to write (with --dataset) or to read")
    ("epochs", po::value (&params.epochs)->default_value (0), "training epochs (0: the network's default)")
    ("points", po::value (&params.points)->default_value (params.points), "pointnet: points per candidate")
    ("seed", po::value (&params.seed)->default_value (params.seed), "weights, shuffling, augmentation, sampling")
    ("threads", po::value (&threads)->default_value (1), "torch threads; results depend on it only through float rounding order, see doc/deep_baselines.md")
    ("json", po::bool_switch (&json), "one JSON object per line")
    ("verbose", po::bool_switch (&verbose), "show PCL's errors and warnings");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm, files); code >= 0)
    return code;
  pcl::console::setVerbosityLevel (verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);
  if (model.empty ())
    return fail (kApp, "--model FILE is required (see --help)", kExitBadInput);
  if (threads < 1 || threads > 256)
    return fail (kApp, "--threads must be in [1, 256]", kExitBadInput);
  params.threads = threads;
  if (!dataset.empty ())
  {
    if (!files.empty ())
      return fail (kApp, "give --dataset (train) or PCD files (classify), not both", kExitBadInput);
    return train (dataset, network, model, params);
  }
  if (files.empty ())
    return fail (kApp, "give --dataset DIR to train or PCD files to classify (see --help)", kExitBadInput);
  return classify (model, files, json, threads);
}
