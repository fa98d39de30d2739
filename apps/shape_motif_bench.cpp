// shape_motif_bench: speed and scale of the whole pipeline (issue 7).
//
// - Per object of --dataset (one thread): wall time of every stage (load,
//   downsample, normals, over-segmentation, refinement, FPFH pass, segment
//   descriptions, word assignment, propagation, stimuli, fusion), medians and
//   p90; objects per second with 1 and N threads; peak RSS; model load time
//   and file size.
// - Training: time and peak RSS to train on the default synthetic dataset
//   (462 scans), each training run in a child process (its own peak RSS).
// - Scaling: classify time per object with models trained on k x the data,
//   and with objects cut into 5, 20, 50 segments.
// Timings are wall clock; on a shared machine, state medians and ratios of one run.

#include "common/stats.h"
#include "common/model_io.h"

#include <pcl_shape_motif/atomic_file.h>
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/synthetic_dataset.h>

#include <pcl_shape_motif/impl/segment_description.hpp> // internal::computeFPFHFromNeighbourhoods, for the A/B check
#include <pcl_shape_motif/point_neighbourhoods.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/features/fpfh_omp.h>

#include <boost/program_options.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace shape_motif_apps;

namespace
{
const char* kApp = "shape_motif_bench";
using Clock = std::chrono::steady_clock;

/// CPU time of the calling thread [ms]: on a shared, loaded machine the wall
/// times include waiting for a core; this does not.
double
threadCpuMs ()
{
  timespec ts{};
  clock_gettime (CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double> (ts.tv_sec) + 1e-6 * static_cast<double> (ts.tv_nsec);
}

double
selfPeakMiB ()
{
  rusage ru{};
  getrusage (RUSAGE_SELF, &ru);
  return static_cast<double> (ru.ru_maxrss) / 1024.0;
}

bool
parseList (const std::string& text, std::vector<unsigned>& out)
{
  out.clear ();
  if (text == "none")
    return true;
  for (const std::string& item : splitList (text))
  {
    if (item.empty () || item.size () > 6 || item.find_first_not_of ("0123456789") != std::string::npos)
      return false;
    const auto v = static_cast<unsigned> (std::stoul (item));
    if (v == 0)
      return false;
    out.push_back (v);
  }
  return !out.empty ();
}

/// Result of a job run in a child process.
struct ChildResult
{
  bool ok = false;
  double seconds = 0.0;
  double cpu_seconds = 0.0; ///< user + system time of the child
  double peak_mib = 0.0;
  std::string message;
};

/// Runs \a job in a forked child (its own peak RSS, measured by wait4); the
/// job returns its wall seconds or a negative value on failure. Must be called
/// before the parent starts OpenMP threads (libgomp is not fork-safe).
template <typename Job>
ChildResult
runInChild (Job job)
{
  ChildResult r;
  int fds[2];
  if (pipe (fds) != 0)
  {
    r.message = "pipe failed";
    return r;
  }
  std::fflush (nullptr);
  const pid_t pid = fork ();
  if (pid < 0)
  {
    r.message = "fork failed";
    return r;
  }
  if (pid == 0)
  {
    close (fds[0]);
    std::string message;
    double seconds = -1.0;
    try
    {
      seconds = job (message);
    }
    catch (const std::exception& e)
    {
      message = e.what ();
    }
    std::ostringstream os;
    os << std::setprecision (17) << seconds << "\n" << message;
    const std::string s = os.str ();
    if (write (fds[1], s.data (), s.size ()) < 0)
      _exit (3);
    close (fds[1]);
    std::fflush (nullptr);
    _exit (seconds >= 0.0 ? 0 : 1);
  }
  close (fds[1]);
  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = read (fds[0], buf, sizeof (buf))) > 0)
    text.append (buf, static_cast<std::size_t> (n));
  close (fds[0]);
  int status = 0;
  rusage ru{};
  wait4 (pid, &status, 0, &ru);
  r.peak_mib = static_cast<double> (ru.ru_maxrss) / 1024.0;
  r.cpu_seconds = static_cast<double> (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                  1e-6 * static_cast<double> (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  std::istringstream is (text);
  is >> r.seconds;
  std::getline (is, r.message);
  std::getline (is, r.message, '\0');
  r.ok = WIFEXITED (status) && WEXITSTATUS (status) == 0 && r.seconds >= 0.0;
  if (!r.ok && r.message.empty ())
    r.message = "child process failed";
  return r;
}

/// Generates (once, cached in \a dir) the synthetic dataset with \a per_category
/// scans per category and \a seed.
/// True if the cached dataset in \a dir is what today's generator writes: the
/// first scan of every category is generated again and compared byte for
/// byte (the manifest alone cannot tell that the generator's code changed).
bool
cachedSyntheticIsCurrent (const std::string& dir, std::uint64_t seed)
{
  if (!fs::exists (fs::path (dir) / pcl::shape_motif::kSyntheticManifestName) ||
      !pcl::shape_motif::isSyntheticDataset (dir))
    return false;
  const pcl::shape_motif::SyntheticDatasetOptions defaults;
  pcl::shape_motif::SyntheticScanGenerator gen;
  gen.setSeed (seed);
  gen.setMaxOcclusion (defaults.occlusion);
  for (const auto category : defaults.categories)
  {
    const auto id = pcl::shape_motif::syntheticScanId (category, 0, defaults.instances_per_category);
    pcl::shape_motif::SyntheticScan scan;
    std::string cached;
    if (!gen.generate (id, scan) ||
        !pcl::shape_motif::readFile ((fs::path (dir) / pcl::shape_motif::syntheticScanPath (id)).string (), cached) ||
        cached != pcl::shape_motif::pcdBinaryBytes (*scan.cloud))
      return false;
  }
  return true;
}

bool
ensureSynthetic (const std::string& dir, int per_category, std::uint64_t seed, unsigned threads, std::string& error)
{
  if (cachedSyntheticIsCurrent (dir, seed))
    return true;
  if (fs::exists (dir))
    std::cerr << kApp << ": the cached dataset '" << dir
              << "' is not what the generator writes today; regenerating it\n";
  std::error_code ec;
  fs::remove_all (dir, ec);
  const auto r = runInChild ([&] (std::string& message) -> double {
    const auto t0 = Clock::now ();
    pcl::shape_motif::SyntheticDatasetOptions opt;
    opt.output_dir = dir;
    opt.scans_per_category = per_category;
    opt.seed = seed;
    opt.threads = static_cast<int> (threads);
    ProgressBar bar ("generating " + fs::path (dir).filename ().string ());
    const auto status =
        pcl::shape_motif::writeSyntheticDataset (opt, message, nullptr, [&] (std::size_t d, std::size_t t) {
          bar.update (d, t);
          return true;
        });
    bar.finish ();
    return status == pcl::shape_motif::SyntheticDatasetStatus::OK ? msSince (t0) / 1000.0 : -1.0;
  });
  if (!r.ok)
    error = "generating '" + dir + "': " + r.message;
  return r.ok;
}

/// Trains a model on \a dir with \a threads in a child process and saves it
/// to \a model_path. seconds = load + describe + train (not the save).
ChildResult
trainInChild (const std::string& dir, const std::string& model_path, unsigned threads,
              const pcl::shape_motif::ShapeMotifParameters& params)
{
  return runInChild ([&] (std::string& message) -> double {
    const auto t0 = Clock::now ();
    Classifier model;
    model.setNumberOfThreads (threads);
    if (!model.setParameters (params))
    {
      message = "invalid training parameters";
      return -1.0;
    }
    pcl::shape_motif::Dataset dataset;
    pcl::shape_motif::DatasetLoadOptions load_options;
    load_options.min_points = 3;
    load_options.load_clouds = false; // as shape_motif_train: one cloud at a time
    if (!pcl::shape_motif::loadDataset (dir, dataset, load_options, &message))
      return -1.0;
    std::vector<char> ok;
    std::vector<std::string> problems;
    auto described =
        describeDataset (model, dataset, threads, ok, "training: describing", &problems, load_options.min_points);
    std::vector<pcl::shape_motif::ObjectDescription> objects;
    std::vector<int> labels;
    for (std::size_t i = 0; i < described.size (); ++i)
      if (ok[i])
      {
        objects.push_back (std::move (described[i]));
        labels.push_back (static_cast<int> (dataset.objects[i].category));
      }
    if (objects.empty () || !model.train (objects, labels, dataset.categories))
    {
      message = "training on '" + dir + "' failed";
      return -1.0;
    }
    const double seconds = msSince (t0) / 1000.0;
    if (!model.save (model_path, &message))
      return -1.0;
    return seconds;
  });
}

/// Deterministic spatial k-means (farthest-point seeds, 15 Lloyd steps) of
/// \a cloud into \a k patches, for objects of a chosen segment count.
std::vector<pcl::Indices>
kmeansPatches (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& points, unsigned k)
{
  std::vector<Eigen::Vector3f> centers;
  std::vector<float> d2 (points.size (), std::numeric_limits<float>::max ());
  std::size_t next = 0;
  for (unsigned c = 0; c < k; ++c)
  {
    centers.push_back (cloud[points[next]].getVector3fMap ());
    float best = -1.f;
    for (std::size_t i = 0; i < points.size (); ++i)
    {
      d2[i] = std::min (d2[i], (cloud[points[i]].getVector3fMap () - centers.back ()).squaredNorm ());
      if (d2[i] > best)
      {
        best = d2[i];
        next = i;
      }
    }
  }
  std::vector<unsigned> assign (points.size (), 0);
  for (int it = 0; it < 15; ++it)
  {
    for (std::size_t i = 0; i < points.size (); ++i)
    {
      float best = std::numeric_limits<float>::max ();
      for (unsigned c = 0; c < k; ++c)
      {
        const float d = (cloud[points[i]].getVector3fMap () - centers[c]).squaredNorm ();
        if (d < best)
        {
          best = d;
          assign[i] = c;
        }
      }
    }
    std::vector<Eigen::Vector3f> sum (k, Eigen::Vector3f::Zero ());
    std::vector<std::size_t> cnt (k, 0);
    for (std::size_t i = 0; i < points.size (); ++i)
    {
      sum[assign[i]] += cloud[points[i]].getVector3fMap ();
      ++cnt[assign[i]];
    }
    for (unsigned c = 0; c < k; ++c)
      if (cnt[c] > 0)
        centers[c] = sum[c] / static_cast<float> (cnt[c]);
  }
  std::vector<pcl::Indices> patches (k);
  for (std::size_t i = 0; i < points.size (); ++i)
    patches[assign[i]].push_back (points[i]);
  patches.erase (std::remove_if (patches.begin (), patches.end (), [] (const pcl::Indices& p) { return p.empty (); }),
                 patches.end ());
  return patches;
}

struct ObjectTiming
{
  std::map<std::string, double> stages;
  double total_ms = 0.0;
  double cpu_ms = 0.0;
  double fpfh_ms = 0.0;
  int label = -1;
  double confidence = 0.0;
  bool ok = false;
};

const std::vector<std::string> kStages = {"load",        "downsample", "normals",      "over_segmentation",
                                          "refinement",  "fpfh",       "descriptions", "words",
                                          "propagation", "stimulus",   "fusion"};

/// describe + classify of one cloud; fills the stage times (load excluded).
ObjectTiming
classifyTimed (const Classifier& model, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
               const std::shared_ptr<const std::vector<std::uint32_t>>& labels)
{
  ObjectTiming t;
  const double c0 = threadCpuMs ();
  const auto t0 = Clock::now ();
  pcl::shape_motif::ObjectDescription od;
  pcl::shape_motif::ShapeMotifResult result;
  t.ok = model.describe (cloud, od, nullptr, labels) && model.ShapeMotifModel::classify (od, result);
  t.total_ms = msSince (t0);
  t.cpu_ms = threadCpuMs () - c0;
  const auto& tm = od.timings;
  t.stages["downsample"] = tm.downsample_ms;
  t.stages["normals"] = tm.normals_ms;
  t.stages["over_segmentation"] = tm.over_segmentation_ms;
  t.stages["refinement"] = tm.refinement_ms;
  t.stages["fpfh"] = tm.fpfh_ms;
  t.stages["descriptions"] = std::max (0.0, tm.description_ms - tm.fpfh_ms);
  t.stages["words"] = tm.words_ms;
  t.stages["propagation"] = tm.propagation_ms;
  t.stages["stimulus"] = tm.stimulus_ms;
  t.stages["fusion"] = tm.fusion_ms;
  t.fpfh_ms = tm.fpfh_ms;
  t.label = result.label;
  t.confidence = result.confidence;
  return t;
}

const pcl::shape_motif::ShapeMotifParameters&
params_of (const Classifier& model)
{
  return model.getParameters ();
}

std::string
fmt (double v, int prec = 1)
{
  std::ostringstream os;
  os << std::fixed << std::setprecision (prec) << v;
  return os.str ();
}
} // namespace

int
main (int argc, char** argv)
{
  std::string model_path, dataset_dir, json_path, work_dir, train_dir, scaling_text, segments_text;
  unsigned fpfh_check = 10;
  pcl::shape_motif::ShapeMotifParameters train_params;
  double fpfh_radius = train_params.fpfh_radius;
  float voxel_leaf = train_params.voxel_leaf;
  double condense_radius = train_params.condense_radius;
  double scatter_weight = train_params.scatter_weight;
  unsigned max_prototypes = train_params.max_prototypes;
  std::string over_segmentation = "sv";
  unsigned threads = 2, scaling_base = 66, scaling_objects = 30, max_objects = 0, train_per_category = 66;
  std::uint64_t train_seed = 1, scaling_seed = 1;
  bool no_train = false, verbose = false, segments_from_label = false, ignore_labels = false;
  po::options_description opts (
      "Usage: shape_motif_bench --model FILE --dataset DIR [--threads N] [--json FILE] [options]\n"
      "Times every stage of the classifier per object of DIR/<category>/*.pcd (one thread; medians and p90),\n"
      "batch throughput with 1 and N threads, peak memory, model load time and size; trains on the default\n"
      "synthetic dataset (462 scans) and on k x the data (scaling), and classifies objects of 5/20/50 segments.\n"
      "Synthetic training sets are generated once and cached in --work-dir.\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("model", po::value (&model_path), "trained model to classify with")
    ("dataset", po::value (&dataset_dir), "dataset folder DIR/<category>/*.pcd to classify")
    ("threads", po::value (&threads)->default_value (2), "N of the N-thread runs (training, batch throughput)")
    ("json", po::value (&json_path), "write the results as JSON here")
    ("max-objects", po::value (&max_objects)->default_value (0), "classify at most this many objects (0 = all; spread over the dataset)")
    ("work-dir", po::value (&work_dir)->default_value ("/tmp/shape_motif_bench"), "cache of generated datasets and trained models")
    ("train-dataset", po::value (&train_dir), "training benchmark on this folder instead of the generated synthetic one")
    ("train-scans-per-category", po::value (&train_per_category)->default_value (66), "synthetic training set size (66 x 7 = 462)")
    ("train-seed", po::value (&train_seed)->default_value (1), "seed of the synthetic training set")
    ("no-train", po::bool_switch (&no_train), "skip the training benchmark and the data scaling run")
    ("segments-from-label", po::bool_switch (&segments_from_label), "use a `label` field of the dataset's clouds as pre-computed segments (default: the full over-segmentation, labels ignored)")
    ("ignore-segment-labels", po::bool_switch (&ignore_labels), "the default now (labels are ignored unless --segments-from-label); accepted for old scripts")
    ("scaling", po::value (&scaling_text)->default_value ("1,4,16"), "data multiples k of the scaling run, or none")
    ("scaling-base", po::value (&scaling_base)->default_value (66), "scans per category of the 1x model")
    ("scaling-seed", po::value (&scaling_seed)->default_value (1), "seed of the scaling training sets")
    ("scaling-objects", po::value (&scaling_objects)->default_value (30), "objects classified per scaling / segment-count point")
    ("segments", po::value (&segments_text)->default_value ("5,20,50"), "segment counts of the segment run, or none")
    ("fpfh-radius", po::value (&fpfh_radius)->default_value (train_params.fpfh_radius), "FPFH radius [m] of the models trained here")
    ("voxel-leaf", po::value (&voxel_leaf)->default_value (train_params.voxel_leaf), "voxel grid leaf [m] of the models trained here")
    ("condense-radius", po::value (&condense_radius)->default_value (train_params.condense_radius), "prototype condensation radius of the models trained here (0: exact)")
    ("scatter-weight", po::value (&scatter_weight)->default_value (train_params.scatter_weight), "normal scatter share of the descriptions of the models trained here, in [0, 1) (0: the paper's mean FPFH alone)")
    ("max-prototypes", po::value (&max_prototypes)->default_value (train_params.max_prototypes), "prototype budget per motif vertex and category of the models trained here (0: none)")
    ("over-segmentation", po::value (&over_segmentation)->default_value ("sv"), "over-segmentation of the models trained here: sv (supervoxels) | sg (seeded growing) | rg (region growing)")
    ("fpfh-check", po::value (&fpfh_check)->default_value (10), "objects on which pcl::FPFHEstimationOMP and the package's FPFH pass (shared search + FPFH) are timed and compared, and PCL's normals with the ones from the shared search")
    ("verbose", po::bool_switch (&verbose), "show PCL's warnings");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  if (model_path.empty () || dataset_dir.empty ())
    return fail (kApp, "--model and --dataset are required (see --help)", kExitBadInput);
  std::vector<unsigned> scaling, segment_counts;
  if (!parseList (scaling_text, scaling))
    return fail (kApp, "--scaling '" + scaling_text + "' is not a list like 1,4,16 (or none)", kExitBadInput);
  if (!parseList (segments_text, segment_counts))
    return fail (kApp, "--segments '" + segments_text + "' is not a list like 5,20,50 (or none)", kExitBadInput);
  if (threads == 0 || train_per_category == 0 || scaling_base == 0 || scaling_objects == 0)
    return fail (kApp, "--threads, --train-scans-per-category, --scaling-base and --scaling-objects must be >= 1",
                 kExitBadInput);
  // A missing --model is the training benchmark's output (then classified).
  const bool model_from_training = !fs::exists (model_path) && !no_train;
  if (!model_from_training && !fs::is_regular_file (model_path))
    return fail (kApp, "'" + model_path + "': no such model file", kExitBadInput);
  if (!fs::is_directory (dataset_dir))
    return fail (kApp, "'" + dataset_dir + "': no such dataset folder", kExitBadInput);
  {
    // Cheap check before minutes of training: some DIR/<category>/*.pcd exists.
    bool any = false;
    std::error_code dir_ec;
    for (const auto& c : fs::directory_iterator (dataset_dir, dir_ec))
      if (c.is_directory ())
        for (const auto& f : fs::directory_iterator (c.path (), dir_ec))
          if (f.path ().extension () == ".pcd")
          {
            any = true;
            break;
          }
    if (!any)
      return fail (kApp, "'" + dataset_dir + "': no DIR/<category>/*.pcd file", kExitBadInput);
  }
  if (no_train)
    scaling.clear ();
  train_params.fpfh_radius = fpfh_radius;
  train_params.voxel_leaf = voxel_leaf;
  if (!(condense_radius >= 0.0 && condense_radius < 1.0))
    return fail (kApp, "--condense-radius must be in [0, 1)", kExitBadInput);
  train_params.condense_radius = condense_radius;
  train_params.max_prototypes = max_prototypes;
  if (!(scatter_weight >= 0.0 && scatter_weight < 1.0))
    return fail (kApp, "--scatter-weight must be in [0, 1)", kExitBadInput);
  train_params.scatter_weight = scatter_weight;
  if (over_segmentation == "sv")
    train_params.segmentation.method = pcl::shape_motif::OverSegmentationMethod::SUPERVOXELS;
  else if (over_segmentation == "sg")
    train_params.segmentation.method = pcl::shape_motif::OverSegmentationMethod::SEEDED_GROWING;
  else if (over_segmentation == "rg")
    train_params.segmentation.method = pcl::shape_motif::OverSegmentationMethod::REGION_GROWING;
  else
    return fail (kApp, "--over-segmentation must be sv, sg or rg (got '" + over_segmentation + "')", kExitBadInput);
  pcl::console::setVerbosityLevel (verbose ? pcl::console::L_WARN : pcl::console::L_ERROR);
  std::error_code ec;
  fs::create_directories (work_dir, ec);
  if (ec)
    return fail (kApp, "cannot create --work-dir '" + work_dir + "': " + ec.message (), kExitBadInput);

  nlohmann::json out;
  // ---- training jobs first, each in a child process (before any OpenMP use here)
  std::string err;
  ChildResult train;
  std::map<unsigned, std::string> scaling_models;   // k -> model path
  std::map<unsigned, ChildResult> scaling_training; // k -> its training run
  if (!no_train)
  {
    std::string tdir = train_dir;
    if (tdir.empty ())
    {
      tdir = work_dir + "/synth_" + std::to_string (train_per_category) + "_s" + std::to_string (train_seed);
      if (!ensureSynthetic (tdir, static_cast<int> (train_per_category), train_seed, threads, err))
        return fail (kApp, err, kExitFailure);
    }
    const std::string tmodel = model_from_training ? model_path : work_dir + "/train_bench.smh";
    std::cerr << kApp << ": training on '" << tdir << "' with " << threads << " threads\n";
    train = trainInChild (tdir, tmodel, threads, train_params);
    if (!train.ok)
      return fail (kApp, "training benchmark: " + train.message, kExitFailure);
    std::cerr << kApp << ": trained in " << fmt (train.seconds) << " s (CPU " << fmt (train.cpu_seconds) << " s), peak "
              << fmt (train.peak_mib) << " MiB\n";
    for (const unsigned k : scaling)
    {
      const unsigned per = scaling_base * k;
      if (train_dir.empty () && per == train_per_category && scaling_seed == train_seed)
      {
        scaling_models[k] = tmodel;
        scaling_training[k] = train;
        continue;
      }
      const std::string sdir = work_dir + "/synth_" + std::to_string (per) + "_s" + std::to_string (scaling_seed);
      if (!ensureSynthetic (sdir, static_cast<int> (per), scaling_seed, threads, err))
        return fail (kApp, err, kExitFailure);
      const std::string smodel = work_dir + "/scaling_" + std::to_string (per) + "_s" + std::to_string (scaling_seed) +
                                 "_r" + fmt (1000.0 * fpfh_radius, 1) + "_v" + fmt (1000.0 * voxel_leaf, 1) +
                                 (over_segmentation == "sv" ? "" : "_" + over_segmentation) + "_c" +
                                 fmt (1000.0 * condense_radius, 1) + "_k" + std::to_string (max_prototypes) + "_w" +
                                 fmt (100.0 * scatter_weight, 0) + ".smh";
      std::cerr << kApp << ": scaling " << k << "x: training on " << per << " scans per category\n";
      const auto r = trainInChild (sdir, smodel, threads, train_params);
      if (!r.ok)
        return fail (kApp, "scaling " + std::to_string (k) + "x: " + r.message, kExitFailure);
      std::cerr << kApp << ": scaling " << k << "x trained in " << fmt (r.seconds) << " s, peak " << fmt (r.peak_mib)
                << " MiB\n";
      scaling_models[k] = smodel;
      scaling_training[k] = r;
    }
  }

  // ---- model load
  Classifier model;
  auto t0 = Clock::now ();
  if (!model.load (model_path, &err))
    return fail (kApp, err, kExitBadInput);
  const double load_model_ms = msSince (t0);
  const double model_mib = static_cast<double> (fs::file_size (model_path)) / (1024.0 * 1024.0);
  model.setNumberOfThreads (1);

  pcl::shape_motif::Dataset dataset;
  pcl::shape_motif::DatasetLoadOptions load_options;
  load_options.min_points = 3;
  load_options.segments_from_label = segments_from_label;
  if (!pcl::shape_motif::loadDataset (dataset_dir, dataset, load_options, &err))
    return fail (kApp, err, kExitBadInput);
  std::vector<std::size_t> pick (dataset.objects.size ());
  std::iota (pick.begin (), pick.end (), 0);
  if (max_objects > 0 && pick.size () > max_objects)
  {
    std::vector<std::size_t> spread;
    for (unsigned i = 0; i < max_objects; ++i)
      spread.push_back (i * pick.size () / max_objects);
    pick = spread;
  }
  const std::size_t n = pick.size ();
  if (n == 0)
    return fail (kApp, "'" + dataset_dir + "': no object", kExitBadInput);
  // Label of each dataset category in the model (by name), -1 if absent.
  std::vector<int> model_label (dataset.categories.size (), -1);
  for (std::size_t c = 0; c < dataset.categories.size (); ++c)
    model_label[c] = model.getEnsemble ().getCategoryIndex (dataset.categories[c]);

  // ---- per-object stage times, one thread
  std::vector<ObjectTiming> timings (n);
  std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr> clouds (n);
  std::vector<std::shared_ptr<const std::vector<std::uint32_t>>> labels (n);
  {
    ProgressBar bar ("classifying (1 thread)");
    double wall = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const auto& obj = dataset.objects[pick[i]];
      t0 = Clock::now ();
      auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
      auto lab = std::make_shared<std::vector<std::uint32_t>> ();
      if (!pcl::shape_motif::loadObjectCloud (obj.path, *cloud, *lab, &err))
        return fail (kApp, err, kExitBadInput);
      const double load_ms = msSince (t0);
      clouds[i] = cloud;
      if (!lab->empty () && segments_from_label)
        labels[i] = lab;
      timings[i] = classifyTimed (model, clouds[i], labels[i]);
      timings[i].stages["load"] = load_ms;
      wall += timings[i].total_ms;
      bar.update (i + 1, n);
    }
    bar.finish ();
    out["objects_per_second"]["1"] = wall > 0.0 ? 1000.0 * static_cast<double> (n) / wall : 0.0;
  }
  // ---- batch throughput, N threads (describe + classify, clouds in memory)
  std::vector<ObjectTiming> batch (n);
  {
    t0 = Clock::now ();
    const int nt = static_cast<int> (threads);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (long i = 0; i < static_cast<long> (n); ++i)
      batch[static_cast<std::size_t> (i)] =
          classifyTimed (model, clouds[static_cast<std::size_t> (i)], labels[static_cast<std::size_t> (i)]);
    const double wall = msSince (t0);
    out["objects_per_second"]["N"] = wall > 0.0 ? 1000.0 * static_cast<double> (n) / wall : 0.0;
  }
  bool same = true;
  std::size_t correct = 0, known = 0, failed = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    same = same && batch[i].ok == timings[i].ok && batch[i].label == timings[i].label &&
           std::memcmp (&batch[i].confidence, &timings[i].confidence, sizeof (double)) == 0;
    failed += timings[i].ok ? 0 : 1;
    const int truth = model_label[dataset.objects[pick[i]].category];
    if (truth >= 0)
    {
      ++known;
      correct += timings[i].label == truth ? 1 : 0;
    }
  }

  out["objects"] = n;
  std::vector<double> totals, fpfh, ratio, cpu;
  for (const auto& s : kStages)
  {
    std::vector<double> v;
    for (const auto& t : timings)
      if (t.ok)
        v.push_back (t.stages.at (s));
    out["stages_ms"][s] = {{"median", median (v)}, {"p90", quantile (v, 0.9)}};
  }
  for (const auto& t : timings)
    if (t.ok)
    {
      totals.push_back (t.total_ms);
      cpu.push_back (t.cpu_ms);
      fpfh.push_back (t.fpfh_ms);
      if (t.fpfh_ms > 0.0)
        ratio.push_back (t.total_ms / t.fpfh_ms);
    }
  out["stages_ms"]["total"] = {{"median", median (totals)}, {"p90", quantile (totals, 0.9)}};
  out["classify_ms_median"] = median (totals);
  out["fpfh_ms_median"] = median (fpfh);
  const double ops1 = out["objects_per_second"]["1"].get<double> ();
  const double opsn = out["objects_per_second"]["N"].get<double> ();
  out["threads_speedup"] = ops1 > 0.0 ? opsn / ops1 : 0.0;
  out["train_seconds"] = no_train ? nlohmann::json (nullptr) : nlohmann::json (train.seconds);
  out["train_peak_mib"] = no_train ? nlohmann::json (nullptr) : nlohmann::json (train.peak_mib);
  out["model_mib"] = model_mib;

  // Objects for the scaling and segment runs: spread over the picked ones.
  std::vector<std::size_t> sub;
  for (std::size_t i = 0; i < std::min<std::size_t> (scaling_objects, n); ++i)
    sub.push_back (i * n / std::min<std::size_t> (scaling_objects, n));

  // ---- scaling with the training set size
  out["scaling_ms_median"] = nlohmann::json::object ();
  out["scaling"] = nlohmann::json::object ();
  for (const auto& [k, path] : scaling_models)
  {
    Classifier m;
    if (!m.load (path, &err))
      return fail (kApp, err, kExitFailure);
    m.setNumberOfThreads (1);
    std::vector<double> v;
    ProgressBar bar ("scaling " + std::to_string (k) + "x");
    for (std::size_t j = 0; j < sub.size (); ++j)
    {
      const auto t = classifyTimed (m, clouds[sub[j]], labels[sub[j]]);
      if (t.ok)
        v.push_back (t.cpu_ms); // CPU: the runs are minutes apart on a shared machine
      bar.update (j + 1, sub.size ());
    }
    bar.finish ();
    out["scaling_ms_median"][std::to_string (k) + "x"] = median (v);
    const auto& tr = scaling_training[k];
    std::size_t prototypes = 0, descriptions = 0;
    const auto& ens = m.getEnsemble ();
    for (std::size_t h = 0; h < ens.getNumberOfHierarchies (); ++h)
      for (std::size_t l = 1; l <= ens.getHierarchy (h).getNumberOfLevels (); ++l)
      {
        prototypes += ens.getHierarchy (h).getLevelSize (l).prototypes;
        descriptions += ens.getHierarchy (h).getLevelSize (l).descriptions;
      }
    out["scaling"][std::to_string (k) + "x"] = {
        {"scans", scaling_base * k * m.getCategoryNames ().size ()},
        {"classify_ms_median", median (v)},
        {"model_mib", static_cast<double> (fs::file_size (path)) / (1024.0 * 1024.0)},
        {"train_seconds", tr.seconds},
        {"train_cpu_seconds", tr.cpu_seconds},
        {"train_peak_mib", tr.peak_mib},
        {"prototypes", prototypes},
        {"descriptions", descriptions},
        {"kernel_error_bound", ens.getKernelErrorBound ()}};
  }

  // ---- objects of k segments: spatial k-means patches (no refinement), then
  // graph, descriptions, words and motifs. Timed: graph + descriptions + classify.
  out["segments_ms_median"] = nlohmann::json::object ();
  std::map<unsigned, double> segments_actual, segments_motif;
  std::map<unsigned, std::pair<double, double>> segments_split; // propagation, stimulus (wall)
  const auto& params = model.getParameters ();
  const unsigned max_k =
      segment_counts.empty () ? 0u : *std::max_element (segment_counts.begin (), segment_counts.end ());
  for (const unsigned k : segment_counts)
  {
    std::vector<double> v, got, motif, prop, stim;
    ProgressBar bar ("segments " + std::to_string (k));
    for (std::size_t j = 0; j < sub.size (); ++j)
    {
      pcl::shape_motif::ObjectDescription base;
      if (!model.describe (clouds[sub[j]], base, nullptr, nullptr) || !base.cloud || base.cloud->size () < 10u * max_k)
        continue;
      pcl::PointCloud<pcl::Normal> normals;
      pcl::Indices all (base.cloud->size ());
      std::iota (all.begin (), all.end (), 0);
      pcl::shape_motif::internal::computeNormals (base.cloud, all, params.segmentation.normal_radius, normals);
      pcl::Indices valid;
      for (const auto i : all)
        if (std::isfinite (normals[i].normal_x))
          valid.push_back (i);
      const auto patches = kmeansPatches (*base.cloud, valid, k);
      const double cs = threadCpuMs ();
      auto graph = std::make_shared<pcl::shape_motif::SegmentGraph> ();
      if (!pcl::shape_motif::buildSegmentGraph (*base.cloud, patches, params.segmentation.contact_radius, *graph))
        continue;
      pcl::shape_motif::SegmentDescriptionEstimation<pcl::PointXYZ, pcl::Normal> est;
      est.setInputCloud (base.cloud);
      est.setInputNormals (std::make_shared<const pcl::PointCloud<pcl::Normal>> (normals));
      est.setSegmentGraph (graph);
      est.setFPFHRadius (params.fpfh_radius);
      est.setScatterWeight (params.scatter_weight);
      est.setNumberOfThreads (1);
      pcl::shape_motif::ObjectDescription od;
      pcl::shape_motif::ShapeMotifResult result;
      if (!est.compute (od.graph) || est.hasUndescribedSegments ())
        continue;
      if (!model.ShapeMotifModel::classify (od, result))
        continue;
      v.push_back (threadCpuMs () - cs);
      motif.push_back (od.timings.words_ms + od.timings.motif_ms);
      prop.push_back (od.timings.propagation_ms);
      stim.push_back (od.timings.stimulus_ms);
      got.push_back (static_cast<double> (od.graph.size ()));
      bar.update (j + 1, sub.size ());
    }
    bar.finish ();
    out["segments_ms_median"][std::to_string (k)] = v.empty () ? nlohmann::json (nullptr) : nlohmann::json (median (v));
    segments_actual[k] = median (got);
    segments_motif[k] = median (motif);
    segments_split[k] = {median (prop), median (stim)};
  }
  // ---- A/B: PCL's normals and FPFH pass against the package's path (one
  // radius search at the FPFH radius, shared: normals from its 1.5 cm part,
  // FPFH from all of it), as describe() runs it.
  std::vector<double> pcl_fpfh, own_fpfh;
  bool fpfh_identical = true, normals_identical = true;
  for (std::size_t j = 0; j < std::min<std::size_t> (fpfh_check, n); ++j)
  {
    pcl::shape_motif::ObjectDescription base;
    if (!model.describe (clouds[j], base, nullptr, nullptr) || !base.cloud)
      continue;
    const auto& p = params_of (model);
    pcl::PointCloud<pcl::Normal> normals, shared_normals;
    pcl::Indices all (base.cloud->size ()), valid;
    std::iota (all.begin (), all.end (), 0);
    pcl::shape_motif::internal::computeNormals (base.cloud, all, p.segmentation.normal_radius, normals);
    for (const auto i : all)
      if (std::isfinite (normals[i].normal_x))
        valid.push_back (i);
    auto surface = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    auto surface_normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
    pcl::copyPointCloud (*base.cloud, valid, *surface);
    pcl::copyPointCloud (normals, valid, *surface_normals);
    pcl::PointCloud<pcl::FPFHSignature33> a, b;
    t0 = Clock::now ();
    pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> ref (1);
    ref.setInputCloud (surface);
    ref.setInputNormals (surface_normals);
    ref.setSearchMethod (pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ());
    ref.setRadiusSearch (p.fpfh_radius);
    ref.compute (a);
    pcl_fpfh.push_back (msSince (t0));
    // The package: the shared search (part of its FPFH pass), then the FPFH
    // from the lists; the normals from the same lists are compared apart.
    t0 = Clock::now ();
    pcl::shape_motif::PointNeighbourhoods nbh;
    const double search_radius = std::max ({p.fpfh_radius, static_cast<double> (p.segmentation.normal_radius),
                                            static_cast<double> (p.segmentation.contact_radius)});
    pcl::shape_motif::computePointNeighbourhoods (base.cloud, search_radius, nbh);
    const double search_ms = msSince (t0);
    pcl::shape_motif::computeNormalsFromNeighbourhoods (*base.cloud, nbh, p.segmentation.normal_radius, shared_normals);
    normals_identical = normals_identical && shared_normals.size () == normals.size ();
    for (std::size_t k = 0; normals_identical && k < normals.size (); ++k)
    {
      const float x[4] = {normals[k].normal_x, normals[k].normal_y, normals[k].normal_z, normals[k].curvature};
      const float y[4] = {shared_normals[k].normal_x, shared_normals[k].normal_y, shared_normals[k].normal_z,
                          shared_normals[k].curvature};
      normals_identical = std::memcmp (x, y, sizeof (x)) == 0; // NaN patterns included
    }
    t0 = Clock::now ();
    std::vector<pcl::Indices> nn;
    std::vector<std::vector<float>> nd;
    pcl::shape_motif::internal::restrictNeighbourhoods (nbh, valid, p.fpfh_radius, nn, nd);
    pcl::shape_motif::internal::computeFPFHFromNeighbourhoods<pcl::PointXYZ, pcl::Normal> (*surface, *surface_normals,
                                                                                           nn, nd, 1, b);
    own_fpfh.push_back (search_ms + msSince (t0));
    fpfh_identical = fpfh_identical && a.size () == b.size () &&
                     (a.empty () || std::memcmp (&a[0], &b[0], a.size () * sizeof (pcl::FPFHSignature33)) == 0);
  }
  const double peak_mib = selfPeakMiB ();

  // ---- report
  std::cout << "objects " << n << " (" << failed << " failed), accuracy " << correct << "/" << known
            << ", results identical with " << threads << " threads: " << (same ? "yes" : "NO") << "\n";
  std::cout << "| stage | median ms | p90 ms |\n|---|---|---|\n";
  for (const auto& s : kStages)
    std::cout << "| " << s << " | " << fmt (out["stages_ms"][s]["median"].get<double> (), 2) << " | "
              << fmt (out["stages_ms"][s]["p90"].get<double> (), 2) << " |\n";
  std::cout << "| **total (describe + classify)** | " << fmt (median (totals), 2) << " | "
            << fmt (quantile (totals, 0.9), 2) << " |\n\n";
  std::cout << "total CPU time per object (this thread): median " << fmt (median (cpu), 2) << " ms, p90 "
            << fmt (quantile (cpu, 0.9), 2) << " ms (wall/CPU median "
            << fmt (median (totals) / std::max (1e-9, median (cpu)), 2) << ")\n";
  std::cout << "total / FPFH pass per object: median " << fmt (median (ratio), 2) << ", p90 "
            << fmt (quantile (ratio, 0.9), 2) << "\n";
  std::cout << "objects/s: 1 thread " << fmt (ops1, 2) << ", " << threads << " threads " << fmt (opsn, 2)
            << " (speedup " << fmt (out["threads_speedup"].get<double> (), 2) << ")\n";
  std::cout << "model: " << fmt (model_mib, 2) << " MiB, load " << fmt (load_model_ms, 1)
            << " ms; peak RSS (this process) " << fmt (peak_mib, 1) << " MiB\n";
  if (!no_train)
    std::cout << "training: " << fmt (train.seconds, 1) << " s wall with " << threads << " threads (CPU "
              << fmt (train.cpu_seconds, 1) << " s: load + describe + train + save), peak RSS "
              << fmt (train.peak_mib, 1) << " MiB\n";
  for (const auto& entry : scaling_models) // numeric order (the JSON object's is alphabetical)
  {
    const std::string k = std::to_string (entry.first) + "x";
    const auto& v = out["scaling"][k];
    std::cout << "scaling " << k << " (" << v["scans"] << " scans): classify median "
              << fmt (v["classify_ms_median"].get<double> (), 1) << " ms CPU; model "
              << fmt (v["model_mib"].get<double> (), 2) << " MiB (" << v["prototypes"] << " prototypes for "
              << v["descriptions"] << " descriptions); training " << fmt (v["train_seconds"].get<double> (), 1)
              << " s, peak " << fmt (v["train_peak_mib"].get<double> (), 1) << " MiB\n";
  }
  for (const auto& [k, v] : out["segments_ms_median"].items ())
    std::cout << "segments " << k << " (median " << fmt (segments_actual[static_cast<unsigned> (std::stoul (k))], 0)
              << " after graph): graph + descriptions + classify median "
              << (v.is_null () ? std::string ("n/a") : fmt (v.get<double> (), 1)) << " ms CPU; words + motifs "
              << fmt (segments_motif[static_cast<unsigned> (std::stoul (k))], 2) << " ms wall (propagation "
              << fmt (segments_split[static_cast<unsigned> (std::stoul (k))].first, 2) << ", stimuli "
              << fmt (segments_split[static_cast<unsigned> (std::stoul (k))].second, 2) << ")\n";

  if (!pcl_fpfh.empty ())
    std::cout << "FPFH pass on " << pcl_fpfh.size () << " objects: pcl::FPFHEstimationOMP (1 thread) median "
              << fmt (median (pcl_fpfh), 1) << " ms, shared-search pass (search + FPFH) " << fmt (median (own_fpfh), 1)
              << " ms, identical histograms: " << (fpfh_identical ? "yes" : "NO")
              << "; normals from the shared search identical to pcl::NormalEstimation: "
              << (normals_identical ? "yes" : "NO") << "\n";
  if (!json_path.empty ())
  {
    if (!pcl::shape_motif::writeFileAtomic (json_path, out.dump (2) + "\n", &err))
      return fail (kApp, err, kExitFailure);
  }
  if (failed == n)
    return fail (kApp, "no object could be classified", kExitFailure);
  return kExitOk;
}
