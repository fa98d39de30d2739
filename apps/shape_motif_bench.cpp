// shape_motif_bench: speed and scale of the whole pipeline.
//
// - Per object of --dataset (one thread): wall time of every stage (load,
//   downsample, normals, over-segmentation, refinement, FPFH pass, segment
//   descriptions, word assignment, propagation, stimuli, fusion), medians and
//   p90; objects per second with 1 and N threads; peak RSS; model load time
//   and file size.
// - Training: time and peak RSS to train on the default synthetic dataset
//   (1 848 scans), each training run in a child process (its own peak RSS).
// - Scaling: classify time per object with models trained on k x the data,
//   and with objects cut into 5, 20, 50 segments.
// Timings are wall clock; on a shared machine, state medians and ratios of one run.

#include "common/app_util.h"
#include "common/model_io.h"
#include "common/work_floor.h"
#include "common/stats.h"

#include "common/atomic_file.h"
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/synthetic_dataset.h>

#include <pcl_shape_motif/point_neighbourhoods.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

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
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

/// Generates (once, cached in \a dir) the synthetic dataset with \a per_category
/// scans per category and \a seed.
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
                                          "propagation", "stimulus",   "fusion",       "shape_distribution"};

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
  t.stages["shape_distribution"] = tm.shape_distribution_ms;
  t.fpfh_ms = tm.fpfh_ms;
  t.label = result.label;
  t.confidence = result.confidence;
  return t;
}

std::string
fmt (double v, int prec = 1)
{
  std::ostringstream os;
  os << std::fixed << std::setprecision (prec) << v;
  return os.str ();
}

/// The command line, checked by parseOptions.
struct BenchOptions
{
  std::string model_path, dataset_dir, json_path, work_dir, train_dir, scaling_text, segments_text;
  std::string over_segmentation = "sv";
  unsigned fpfh_check = 10;
  unsigned threads = 2, scaling_base = 66, scaling_objects = 30, max_objects = 0;
  /// Scans per category of the training benchmark: the default synthetic dataset's.
  unsigned train_per_category = static_cast<unsigned> (pcl::shape_motif::SyntheticDatasetOptions ().scans_per_category);
  std::uint64_t train_seed = 1, scaling_seed = 1;
  bool no_train = false, verbose = false, segments_from_label = false, ignore_labels = false;
  pcl::shape_motif::ShapeMotifParameters train_params; ///< of the models trained here
  std::vector<unsigned> scaling;                       ///< data multiples k (none with --no-train)
  std::vector<unsigned> segment_counts;
  bool model_from_training = false; ///< --model does not exist yet: the training benchmark writes it
};

/// Checks the parsed options and the input paths, in the order their errors
/// are reported; fills the lists and the training parameters. Returns -1 to
/// go on, or the exit code.
int
checkOptions (BenchOptions& o)
{
  if (o.model_path.empty () || o.dataset_dir.empty ())
    return fail (kApp, "--model and --dataset are required (see --help)", kExitBadInput);
  if (!parseList (o.scaling_text, o.scaling))
    return fail (kApp, "--scaling '" + o.scaling_text + "' is not a list like 1,4,16 (or none)", kExitBadInput);
  if (!parseList (o.segments_text, o.segment_counts))
    return fail (kApp, "--segments '" + o.segments_text + "' is not a list like 5,20,50 (or none)", kExitBadInput);
  if (o.threads == 0 || o.train_per_category == 0 || o.scaling_base == 0 || o.scaling_objects == 0)
    return fail (kApp, "--threads, --train-scans-per-category, --scaling-base and --scaling-objects must be >= 1",
                 kExitBadInput);
  // A missing --model is the training benchmark's output (then classified).
  o.model_from_training = !fs::exists (o.model_path) && !o.no_train;
  if (!o.model_from_training && !fs::is_regular_file (o.model_path))
    return fail (kApp, "'" + o.model_path + "': no such model file", kExitBadInput);
  if (!fs::is_directory (o.dataset_dir))
    return fail (kApp, "'" + o.dataset_dir + "': no such dataset folder", kExitBadInput);
  {
    // Cheap check before minutes of training: some DIR/<category>/*.pcd exists.
    bool any = false;
    std::error_code dir_ec;
    for (const auto& c : fs::directory_iterator (o.dataset_dir, dir_ec))
      if (c.is_directory ())
        for (const auto& f : fs::directory_iterator (c.path (), dir_ec))
          if (f.path ().extension () == ".pcd")
          {
            any = true;
            break;
          }
    if (!any)
      return fail (kApp, "'" + o.dataset_dir + "': no DIR/<category>/*.pcd file", kExitBadInput);
  }
  if (o.no_train)
    o.scaling.clear ();
  auto& p = o.train_params;
  std::string why;
  if (!pcl::shape_motif::validateParameters (p, &why))
    return fail (kApp, asFlagMessage (why), kExitBadInput);
  if (o.over_segmentation == "sv")
    p.segmentation.method = pcl::shape_motif::OverSegmentationMethod::SUPERVOXELS;
  else if (o.over_segmentation == "sg")
    p.segmentation.method = pcl::shape_motif::OverSegmentationMethod::SEEDED_GROWING;
  else if (o.over_segmentation == "rg")
    p.segmentation.method = pcl::shape_motif::OverSegmentationMethod::REGION_GROWING;
  else
    return fail (kApp, "--over-segmentation must be sv, sg or rg (got '" + o.over_segmentation + "')", kExitBadInput);
  return -1;
}

/// Parses and checks the command line into \a o. Returns -1 to go on, or the
/// exit code (0 after --help, 2 on bad usage or input).
int
parseOptions (int argc, char** argv, BenchOptions& o)
{
  auto& p = o.train_params; // the parameter options write the training parameters directly
  po::options_description opts (
      "Usage: shape_motif_bench --model FILE --dataset DIR [--threads N] [--json FILE] [options]\n"
      "Times every stage of the classifier per object of DIR/<category>/*.pcd (one thread; medians and p90),\n"
      "batch throughput with 1 and N threads, peak memory, model load time and size; trains on the default\n"
      "synthetic dataset and on k x --scaling-base scans per category (scaling), and classifies objects of\n"
      "5/20/50 segments.\n"
      "Synthetic training sets are generated once and cached in --work-dir.\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\nOptions");
  // clang-format off
  opts.add_options ()
    ("help,h", "show this help")
    ("model", po::value (&o.model_path), "trained model to classify with")
    ("dataset", po::value (&o.dataset_dir), "dataset folder DIR/<category>/*.pcd to classify")
    ("threads", po::value (&o.threads)->default_value (2), "N of the N-thread runs (training, batch throughput)")
    ("json", po::value (&o.json_path), "write the results as JSON here")
    ("max-objects", po::value (&o.max_objects)->default_value (0), "classify at most this many objects (0 = all; spread over the dataset)")
    ("work-dir", po::value (&o.work_dir)->default_value ("/tmp/shape_motif_bench"), "cache of generated datasets and trained models")
    ("train-dataset", po::value (&o.train_dir), "training benchmark on this folder instead of the generated synthetic one")
    ("train-scans-per-category", po::value (&o.train_per_category)->default_value (o.train_per_category), "synthetic training set size per category (the default dataset's)")
    ("train-seed", po::value (&o.train_seed)->default_value (1), "seed of the synthetic training set")
    ("no-train", po::bool_switch (&o.no_train), "skip the training benchmark and the data scaling run")
    ("segments-from-label", po::bool_switch (&o.segments_from_label), "use a `label` field of the dataset's clouds as pre-computed segments (default: the full over-segmentation, labels ignored)")
    ("ignore-segment-labels", po::bool_switch (&o.ignore_labels), "the default now (labels are ignored unless --segments-from-label); accepted for old scripts")
    ("scaling", po::value (&o.scaling_text)->default_value ("1,4,16"), "data multiples k of the scaling run, or none")
    ("scaling-base", po::value (&o.scaling_base)->default_value (66), "scans per category of the 1x model")
    ("scaling-seed", po::value (&o.scaling_seed)->default_value (1), "seed of the scaling training sets")
    ("scaling-objects", po::value (&o.scaling_objects)->default_value (30), "objects classified per scaling / segment-count point")
    ("segments", po::value (&o.segments_text)->default_value ("5,20,50"), "segment counts of the segment run, or none")
    ("fpfh-radius", po::value (&p.fpfh_radius)->default_value (p.fpfh_radius), "FPFH radius [m] of the models trained here")
    ("voxel-leaf", po::value (&p.voxel_leaf)->default_value (p.voxel_leaf), "voxel grid leaf [m] of the models trained here")
    ("condense-radius", po::value (&p.condense_radius)->default_value (p.condense_radius), "prototype condensation radius of the models trained here (0: exact)")
    ("scatter-weight", po::value (&p.scatter_weight)->default_value (p.scatter_weight), "normal scatter share of the descriptions of the models trained here, in [0, 1) (0: the paper's mean FPFH alone)")
    ("max-prototypes", po::value (&p.max_prototypes)->default_value (p.max_prototypes), "prototype budget per motif vertex and category of the models trained here (0: none)")
    ("shape-distribution-weight", po::value (&p.shape_distribution_weight)->default_value (p.shape_distribution_weight), "weight of the shape distribution evidence of the models trained here (0: the paper's ensemble alone)")
    ("shape-distribution-floor", po::value (&p.shape_distribution_floor)->default_value (p.shape_distribution_floor), "floor of the ensemble's scores before the shape distribution weighs them, of the models trained here, in [0, 1]")
    ("over-segmentation", po::value (&o.over_segmentation)->default_value ("sv"), "over-segmentation of the models trained here: sv (supervoxels) | sg (seeded growing) | rg (region growing)")
    ("fpfh-check", po::value (&o.fpfh_check)->default_value (10), "objects on which pcl::FPFHEstimationOMP and the package's FPFH pass (shared search + FPFH) are timed and compared, PCL's normals with the ones from the shared search, and the pass's work counted and its floor timed (the arithmetic alone; JSON work_floor)")
    ("verbose", po::bool_switch (&o.verbose), "show PCL's warnings");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  if (const int code = checkOutputFile (kApp, "--json", o.json_path); code >= 0)
    return code;
  return checkOptions (o);
}

/// The training runs, each in its own child process.
struct TrainingRuns
{
  ChildResult train;                                ///< the training benchmark (none with --no-train)
  std::map<unsigned, std::string> scaling_models;   ///< k -> model path
  std::map<unsigned, ChildResult> scaling_training; ///< k -> its training run
};

/// Cache path of the scaling model trained on \a per scans per category with
/// the options' training parameters.
std::string
scalingModelPath (const BenchOptions& o, unsigned per)
{
  const auto& p = o.train_params;
  return o.work_dir + "/scaling_" + std::to_string (per) + "_s" + std::to_string (o.scaling_seed) + "_r" +
         fmt (1000.0 * p.fpfh_radius, 1) + "_v" + fmt (1000.0 * p.voxel_leaf, 1) +
         (o.over_segmentation == "sv" ? "" : "_" + o.over_segmentation) + "_c" + fmt (1000.0 * p.condense_radius, 1) +
         "_k" + std::to_string (p.max_prototypes) + "_w" + fmt (100.0 * p.scatter_weight, 0) + "_e" +
         fmt (100.0 * p.shape_distribution_weight, 0) + "_f" + fmt (1000.0 * p.shape_distribution_floor, 1) + "_o" +
         fmt (100.0 * p.shape_distribution_single_segment_weight, 0) + ".smh";
}

/// The training benchmark, then one model per data multiple k (the 1x model
/// is the benchmark's when it is the same training set). Every job runs in a
/// child process, so this must run before any OpenMP use in this process.
/// Returns -1 to go on, or the exit code.
int
runTrainingJobs (const BenchOptions& o, TrainingRuns& runs)
{
  if (o.no_train)
    return -1;
  std::string err;
  std::string tdir = o.train_dir;
  if (tdir.empty ())
  {
    tdir = o.work_dir + "/synth_" + std::to_string (o.train_per_category) + "_s" + std::to_string (o.train_seed);
    if (!ensureSynthetic (tdir, static_cast<int> (o.train_per_category), o.train_seed, o.threads, err))
      return fail (kApp, err, kExitFailure);
  }
  const std::string tmodel = o.model_from_training ? o.model_path : o.work_dir + "/train_bench.smh";
  std::cerr << kApp << ": training on '" << tdir << "' with " << o.threads << " threads\n";
  runs.train = trainInChild (tdir, tmodel, o.threads, o.train_params);
  const ChildResult& train = runs.train;
  if (!train.ok)
    return fail (kApp, "training benchmark: " + train.message, kExitFailure);
  std::cerr << kApp << ": trained in " << fmt (train.seconds) << " s (CPU " << fmt (train.cpu_seconds) << " s), peak "
            << fmt (train.peak_mib) << " MiB\n";
  for (const unsigned k : o.scaling)
  {
    const unsigned per = o.scaling_base * k;
    if (o.train_dir.empty () && per == o.train_per_category && o.scaling_seed == o.train_seed)
    {
      runs.scaling_models[k] = tmodel;
      runs.scaling_training[k] = train;
      continue;
    }
    const std::string sdir = o.work_dir + "/synth_" + std::to_string (per) + "_s" + std::to_string (o.scaling_seed);
    if (!ensureSynthetic (sdir, static_cast<int> (per), o.scaling_seed, o.threads, err))
      return fail (kApp, err, kExitFailure);
    const std::string smodel = scalingModelPath (o, per);
    std::cerr << kApp << ": scaling " << k << "x: training on " << per << " scans per category\n";
    const auto r = trainInChild (sdir, smodel, o.threads, o.train_params);
    if (!r.ok)
      return fail (kApp, "scaling " + std::to_string (k) + "x: " + r.message, kExitFailure);
    std::cerr << kApp << ": scaling " << k << "x trained in " << fmt (r.seconds) << " s, peak " << fmt (r.peak_mib)
              << " MiB\n";
    runs.scaling_models[k] = smodel;
    runs.scaling_training[k] = r;
  }
  return -1;
}

/// The model under test and the objects of --dataset it classifies.
struct BenchInput
{
  Classifier model;       ///< one thread
  double load_ms = 0.0;   ///< model load time
  double model_mib = 0.0; ///< model file size
  pcl::shape_motif::Dataset dataset;
  std::vector<std::size_t> pick; ///< the objects classified: indices into dataset.objects
  std::vector<int> model_label;  ///< label of each dataset category in the model (by name), -1 if absent
};

/// Loads the model (timed) and the dataset listing, and picks the objects
/// (--max-objects spread over the dataset). Returns -1 to go on, or the exit code.
int
loadInputs (const BenchOptions& o, BenchInput& in)
{
  std::string err;
  const auto t0 = Clock::now ();
  if (!in.model.load (o.model_path, &err))
    return fail (kApp, err, kExitBadInput);
  in.load_ms = msSince (t0);
  in.model_mib = static_cast<double> (fs::file_size (o.model_path)) / (1024.0 * 1024.0);
  in.model.setNumberOfThreads (1);

  pcl::shape_motif::DatasetLoadOptions load_options;
  load_options.min_points = 3;
  load_options.segments_from_label = o.segments_from_label;
  if (!pcl::shape_motif::loadDataset (o.dataset_dir, in.dataset, load_options, &err))
    return fail (kApp, err, kExitBadInput);
  in.pick.resize (in.dataset.objects.size ());
  std::iota (in.pick.begin (), in.pick.end (), 0);
  if (o.max_objects > 0 && in.pick.size () > o.max_objects)
  {
    std::vector<std::size_t> spread;
    for (unsigned i = 0; i < o.max_objects; ++i)
      spread.push_back (i * in.pick.size () / o.max_objects);
    in.pick = spread;
  }
  if (in.pick.empty ())
    return fail (kApp, "'" + o.dataset_dir + "': no object", kExitBadInput);
  in.model_label.assign (in.dataset.categories.size (), -1);
  for (std::size_t c = 0; c < in.dataset.categories.size (); ++c)
    in.model_label[c] = in.model.getEnsemble ().getCategoryIndex (in.dataset.categories[c]);
  return -1;
}

/// The picked objects' clouds, in memory for the later runs; the segment
/// labels only with --segments-from-label (null otherwise).
struct LoadedObjects
{
  std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr> clouds;
  std::vector<std::shared_ptr<const std::vector<std::uint32_t>>> labels;
};

/// Per-object stage times, one thread: loads every picked object (timed as
/// the "load" stage) and describes + classifies it; sets objects_per_second/1.
/// Returns -1 to go on, or the exit code.
int
timeObjects (const BenchOptions& o, const BenchInput& in, std::vector<ObjectTiming>& timings, LoadedObjects& objects,
             nlohmann::json& out)
{
  const std::size_t n = in.pick.size ();
  timings.assign (n, ObjectTiming ());
  objects.clouds.assign (n, nullptr);
  objects.labels.assign (n, nullptr);
  std::string err;
  ProgressBar bar ("classifying (1 thread)");
  double wall = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto& obj = in.dataset.objects[in.pick[i]];
    const auto t0 = Clock::now ();
    auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    auto lab = std::make_shared<std::vector<std::uint32_t>> ();
    if (!pcl::shape_motif::loadObjectCloud (obj.path, *cloud, *lab, &err))
      return fail (kApp, err, kExitBadInput);
    const double load_ms = msSince (t0);
    objects.clouds[i] = cloud;
    if (!lab->empty () && o.segments_from_label)
      objects.labels[i] = lab;
    timings[i] = classifyTimed (in.model, objects.clouds[i], objects.labels[i]);
    timings[i].stages["load"] = load_ms;
    wall += timings[i].total_ms;
    bar.update (i + 1, n);
  }
  bar.finish ();
  out["objects_per_second"]["1"] = wall > 0.0 ? 1000.0 * static_cast<double> (n) / wall : 0.0;
  return -1;
}

/// Batch throughput with \a threads threads (describe + classify, clouds in
/// memory); sets objects_per_second/N.
std::vector<ObjectTiming>
timeBatch (const Classifier& model, const LoadedObjects& objects, unsigned threads, nlohmann::json& out)
{
  const std::size_t n = objects.clouds.size ();
  std::vector<ObjectTiming> batch (n);
  const auto t0 = Clock::now ();
  const int nt = static_cast<int> (threads);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (long i = 0; i < static_cast<long> (n); ++i)
    batch[static_cast<std::size_t> (i)] = classifyTimed (model, objects.clouds[static_cast<std::size_t> (i)],
                                                         objects.labels[static_cast<std::size_t> (i)]);
  const double wall = msSince (t0);
  out["objects_per_second"]["N"] = wall > 0.0 ? 1000.0 * static_cast<double> (n) / wall : 0.0;
  return batch;
}

/// Outcome of the one-thread run, and whether the N-thread run gave the same results.
struct Agreement
{
  bool same = true; ///< same labels and bit-identical confidences with N threads
  std::size_t correct = 0, known = 0, failed = 0;
};

Agreement
compareRuns (const BenchInput& in, const std::vector<ObjectTiming>& timings, const std::vector<ObjectTiming>& batch)
{
  Agreement a;
  for (std::size_t i = 0; i < timings.size (); ++i)
  {
    a.same = a.same && batch[i].ok == timings[i].ok && batch[i].label == timings[i].label &&
             std::memcmp (&batch[i].confidence, &timings[i].confidence, sizeof (double)) == 0;
    a.failed += timings[i].ok ? 0 : 1;
    const int truth = in.model_label[in.dataset.objects[in.pick[i]].category];
    if (truth >= 0)
    {
      ++a.known;
      a.correct += timings[i].label == truth ? 1 : 0;
    }
  }
  return a;
}

/// Per-object totals of the classified objects (ms): wall, CPU, FPFH pass and total / FPFH.
struct TotalTimes
{
  std::vector<double> totals, fpfh, ratio, cpu;
};

/// Medians and p90 of every stage and of the totals into \a out.
TotalTimes
summariseStages (const std::vector<ObjectTiming>& timings, nlohmann::json& out)
{
  TotalTimes tt;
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
      tt.totals.push_back (t.total_ms);
      tt.cpu.push_back (t.cpu_ms);
      tt.fpfh.push_back (t.fpfh_ms);
      if (t.fpfh_ms > 0.0)
        tt.ratio.push_back (t.total_ms / t.fpfh_ms);
    }
  out["stages_ms"]["total"] = {{"median", median (tt.totals)}, {"p90", quantile (tt.totals, 0.9)}};
  out["classify_ms_median"] = median (tt.totals);
  out["fpfh_ms_median"] = median (tt.fpfh);
  return tt;
}

/// Indices of at most \a count of the \a n objects, spread over them: the
/// objects of the scaling and segment runs.
std::vector<std::size_t>
spreadIndices (std::size_t n, std::size_t count)
{
  std::vector<std::size_t> sub;
  for (std::size_t i = 0; i < std::min<std::size_t> (count, n); ++i)
    sub.push_back (i * n / std::min<std::size_t> (count, n));
  return sub;
}

/// Scaling with the training set size: classify CPU time of the \a sub
/// objects with every scaling model, and the model's size and training run.
/// Returns -1 to go on, or the exit code.
int
timeScaling (const BenchOptions& o, const TrainingRuns& runs, const LoadedObjects& objects,
             const std::vector<std::size_t>& sub, nlohmann::json& out)
{
  out["scaling_ms_median"] = nlohmann::json::object ();
  out["scaling"] = nlohmann::json::object ();
  std::string err;
  for (const auto& [k, path] : runs.scaling_models)
  {
    Classifier m;
    if (!m.load (path, &err))
      return fail (kApp, err, kExitFailure);
    m.setNumberOfThreads (1);
    std::vector<double> v;
    ProgressBar bar ("scaling " + std::to_string (k) + "x");
    for (std::size_t j = 0; j < sub.size (); ++j)
    {
      const auto t = classifyTimed (m, objects.clouds[sub[j]], objects.labels[sub[j]]);
      if (t.ok)
        v.push_back (t.cpu_ms); // CPU: the runs are minutes apart on a shared machine
      bar.update (j + 1, sub.size ());
    }
    bar.finish ();
    out["scaling_ms_median"][std::to_string (k) + "x"] = median (v);
    const auto& tr = runs.scaling_training.at (k);
    std::size_t prototypes = 0, descriptions = 0;
    const auto& ens = m.getEnsemble ();
    for (std::size_t h = 0; h < ens.getNumberOfHierarchies (); ++h)
      for (std::size_t l = 1; l <= ens.getHierarchy (h).getNumberOfLevels (); ++l)
      {
        prototypes += ens.getHierarchy (h).getLevelSize (l).prototypes;
        descriptions += ens.getHierarchy (h).getLevelSize (l).descriptions;
      }
    out["scaling"][std::to_string (k) + "x"] = {
        {"scans", o.scaling_base * k * m.getCategoryNames ().size ()},
        {"classify_ms_median", median (v)},
        {"model_mib", static_cast<double> (fs::file_size (path)) / (1024.0 * 1024.0)},
        {"train_seconds", tr.seconds},
        {"train_cpu_seconds", tr.cpu_seconds},
        {"train_peak_mib", tr.peak_mib},
        {"prototypes", prototypes},
        {"distinct_prototypes", ens.getNumberOfDistinctPrototypes ()},
        {"descriptions", descriptions},
        {"kernel_error_bound", ens.getKernelErrorBound ()}};
  }
  return -1;
}

/// One object cut into k patches, timed by timePatches.
struct PatchTiming
{
  double cpu_ms = 0.0;   ///< graph + descriptions + classify (CPU)
  double motif_ms = 0.0; ///< words + motifs (wall)
  double propagation_ms = 0.0;
  double stimulus_ms = 0.0;
  double segments = 0.0; ///< segments after the graph
};

/// PCL's own normals of \a cloud (pcl::NormalEstimation, a KdTree search of
/// \a radius, the viewpoint at the origin): the reference the package's
/// shared-search normals are compared with.
void
pclNormals (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, float radius, pcl::PointCloud<pcl::Normal>& normals)
{
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (cloud);
  ne.setSearchMethod (pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ());
  ne.setRadiusSearch (radius);
  ne.compute (normals);
}

/// Cuts the downsampled \a cloud into \a k spatial k-means patches (no
/// refinement), then builds the graph, describes and classifies it. False if
/// the object is too small for \a max_k patches or a step fails.
bool
timePatches (const Classifier& model, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, unsigned k, unsigned max_k,
             PatchTiming& t)
{
  const auto& params = model.getParameters ();
  pcl::shape_motif::ObjectDescription base;
  if (!model.describe (cloud, base, nullptr, nullptr) || !base.cloud || base.cloud->size () < 10u * max_k)
    return false;
  pcl::PointCloud<pcl::Normal> normals;
  pcl::Indices all (base.cloud->size ());
  std::iota (all.begin (), all.end (), 0);
  pclNormals (base.cloud, params.segmentation.normal_radius, normals);
  pcl::Indices valid;
  for (const auto i : all)
    if (std::isfinite (normals[i].normal_x))
      valid.push_back (i);
  const auto patches = kmeansPatches (*base.cloud, valid, k);
  const double cs = threadCpuMs ();
  auto graph = std::make_shared<pcl::shape_motif::SegmentGraph> ();
  if (!pcl::shape_motif::buildSegmentGraph (*base.cloud, patches, params.segmentation.contact_radius, *graph))
    return false;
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
    return false;
  if (!model.ShapeMotifModel::classify (od, result))
    return false;
  t.cpu_ms = threadCpuMs () - cs;
  t.motif_ms = od.timings.words_ms + od.timings.motif_ms;
  t.propagation_ms = od.timings.propagation_ms;
  t.stimulus_ms = od.timings.stimulus_ms;
  t.segments = static_cast<double> (od.graph.size ());
  return true;
}

/// Medians of the segment run per segment count k.
struct SegmentRuns
{
  std::map<unsigned, double> actual;                   ///< segments after the graph
  std::map<unsigned, double> motif;                    ///< words + motifs (wall)
  std::map<unsigned, std::pair<double, double>> split; ///< propagation, stimulus (wall)
};

/// Objects of k segments, for every k of \a counts, on the \a sub objects.
SegmentRuns
timeSegments (const Classifier& model, const std::vector<unsigned>& counts, const LoadedObjects& objects,
              const std::vector<std::size_t>& sub, nlohmann::json& out)
{
  out["segments_ms_median"] = nlohmann::json::object ();
  SegmentRuns runs;
  const unsigned max_k = counts.empty () ? 0u : *std::max_element (counts.begin (), counts.end ());
  for (const unsigned k : counts)
  {
    std::vector<double> v, got, motif, prop, stim;
    ProgressBar bar ("segments " + std::to_string (k));
    for (std::size_t j = 0; j < sub.size (); ++j)
    {
      PatchTiming t;
      if (!timePatches (model, objects.clouds[sub[j]], k, max_k, t))
        continue;
      v.push_back (t.cpu_ms);
      motif.push_back (t.motif_ms);
      prop.push_back (t.propagation_ms);
      stim.push_back (t.stimulus_ms);
      got.push_back (t.segments);
      bar.update (j + 1, sub.size ());
    }
    bar.finish ();
    out["segments_ms_median"][std::to_string (k)] = v.empty () ? nlohmann::json (nullptr) : nlohmann::json (median (v));
    runs.actual[k] = median (got);
    runs.motif[k] = median (motif);
    runs.split[k] = {median (prop), median (stim)};
  }
  return runs;
}

/// The FPFH A/B check: times of both passes per object and whether their results are identical.
struct FpfhCheck
{
  std::vector<double> pcl_ms, own_ms;
  bool fpfh_identical = true, normals_identical = true;
  std::vector<double> points, normal_visits, pair_features, floor_ms; ///< the work and its floor per object
};

/// A/B of one object: PCL's normals and FPFH pass against the package's path
/// (one radius search at the FPFH radius, shared: normals from its 1.5 cm
/// part, FPFH from all of it), as describe() runs it.
void
checkFpfhOn (const Classifier& model, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, FpfhCheck& check)
{
  pcl::shape_motif::ObjectDescription base;
  if (!model.describe (cloud, base, nullptr, nullptr) || !base.cloud)
    return;
  const auto& p = model.getParameters ();
  pcl::PointCloud<pcl::Normal> normals, shared_normals;
  pcl::Indices all (base.cloud->size ()), valid;
  std::iota (all.begin (), all.end (), 0);
  pclNormals (base.cloud, p.segmentation.normal_radius, normals);
  for (const auto i : all)
    if (std::isfinite (normals[i].normal_x))
      valid.push_back (i);
  auto surface = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  auto surface_normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  pcl::copyPointCloud (*base.cloud, valid, *surface);
  pcl::copyPointCloud (normals, valid, *surface_normals);
  pcl::PointCloud<pcl::FPFHSignature33> a, b;
  auto t0 = Clock::now ();
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> ref (1);
  ref.setInputCloud (surface);
  ref.setInputNormals (surface_normals);
  ref.setSearchMethod (pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ());
  ref.setRadiusSearch (p.fpfh_radius);
  ref.compute (a);
  check.pcl_ms.push_back (msSince (t0));
  // The package: the shared search (part of its FPFH pass), then the FPFH
  // from the lists; the normals from the same lists are compared apart.
  t0 = Clock::now ();
  pcl::shape_motif::PointNeighbourhoods nbh;
  const double search_radius = std::max ({p.fpfh_radius, static_cast<double> (p.segmentation.normal_radius),
                                          static_cast<double> (p.segmentation.contact_radius)});
  pcl::shape_motif::computePointNeighbourhoods (base.cloud, search_radius, nbh);
  const double search_ms = msSince (t0);
  pcl::shape_motif::computeNormalsFromNeighbourhoods (*base.cloud, nbh, p.segmentation.normal_radius, shared_normals);
  check.normals_identical = check.normals_identical && shared_normals.size () == normals.size ();
  for (std::size_t k = 0; check.normals_identical && k < normals.size (); ++k)
  {
    const float x[4] = {normals[k].normal_x, normals[k].normal_y, normals[k].normal_z, normals[k].curvature};
    const float y[4] = {shared_normals[k].normal_x, shared_normals[k].normal_y, shared_normals[k].normal_z,
                        shared_normals[k].curvature};
    check.normals_identical = std::memcmp (x, y, sizeof (x)) == 0; // NaN patterns included
  }
  t0 = Clock::now ();
  pcl::shape_motif::computeFPFHFromNeighbourhoods (*base.cloud, normals, nbh, valid, p.fpfh_radius, 1, b);
  check.own_ms.push_back (search_ms + msSince (t0));
  const WorkFloor floor = measureWorkFloor (*base.cloud, nbh, p.segmentation.normal_radius, p.fpfh_radius, 3);
  check.points.push_back (static_cast<double> (floor.points));
  check.normal_visits.push_back (static_cast<double> (floor.normal_visits));
  check.pair_features.push_back (static_cast<double> (floor.pair_features));
  check.floor_ms.push_back (floor.floor_ms);
  check.fpfh_identical = check.fpfh_identical && a.size () == b.size () &&
                         (a.empty () || std::memcmp (&a[0], &b[0], a.size () * sizeof (pcl::FPFHSignature33)) == 0);
}

/// The text report on stdout (the JSON \a out holds the same numbers).
void
printReport (const BenchOptions& o, const nlohmann::json& out, const BenchInput& in, const Agreement& a,
             const TotalTimes& tt, double peak_mib, const TrainingRuns& runs, const SegmentRuns& seg,
             const FpfhCheck& ab)
{
  const double ops1 = out.at ("objects_per_second").at ("1").get<double> ();
  const double opsn = out.at ("objects_per_second").at ("N").get<double> ();
  std::cout << "objects " << in.pick.size () << " (" << a.failed << " failed), accuracy " << a.correct << "/" << a.known
            << ", results identical with " << o.threads << " threads: " << (a.same ? "yes" : "NO") << "\n";
  std::cout << "| stage | median ms | p90 ms |\n|---|---|---|\n";
  for (const auto& s : kStages)
    std::cout << "| " << s << " | " << fmt (out.at ("stages_ms").at (s).at ("median").get<double> (), 2) << " | "
              << fmt (out.at ("stages_ms").at (s).at ("p90").get<double> (), 2) << " |\n";
  std::cout << "| **total (describe + classify)** | " << fmt (median (tt.totals), 2) << " | "
            << fmt (quantile (tt.totals, 0.9), 2) << " |\n\n";
  std::cout << "total CPU time per object (this thread): median " << fmt (median (tt.cpu), 2) << " ms, p90 "
            << fmt (quantile (tt.cpu, 0.9), 2) << " ms (wall/CPU median "
            << fmt (median (tt.totals) / std::max (1e-9, median (tt.cpu)), 2) << ")\n";
  std::cout << "total / FPFH pass per object: median " << fmt (median (tt.ratio), 2) << ", p90 "
            << fmt (quantile (tt.ratio, 0.9), 2) << "\n";
  std::cout << "objects/s: 1 thread " << fmt (ops1, 2) << ", " << o.threads << " threads " << fmt (opsn, 2)
            << " (speedup " << fmt (out.at ("threads_speedup").get<double> (), 2) << ")\n";
  std::cout << "model: " << fmt (in.model_mib, 2) << " MiB, load " << fmt (in.load_ms, 1)
            << " ms; peak RSS (this process) " << fmt (peak_mib, 1) << " MiB\n";
  if (!o.no_train)
    std::cout << "training: " << fmt (runs.train.seconds, 1) << " s wall with " << o.threads << " threads (CPU "
              << fmt (runs.train.cpu_seconds, 1) << " s: load + describe + train + save), peak RSS "
              << fmt (runs.train.peak_mib, 1) << " MiB\n";
  for (const auto& entry : runs.scaling_models) // numeric order (the JSON object's is alphabetical)
  {
    const std::string k = std::to_string (entry.first) + "x";
    const auto& v = out.at ("scaling").at (k);
    std::cout << "scaling " << k << " (" << v.at ("scans") << " scans): classify median "
              << fmt (v.at ("classify_ms_median").get<double> (), 1) << " ms CPU; model "
              << fmt (v.at ("model_mib").get<double> (), 2) << " MiB (" << v.at ("prototypes") << " prototypes for "
              << v.at ("descriptions") << " descriptions); training " << fmt (v.at ("train_seconds").get<double> (), 1)
              << " s, peak " << fmt (v.at ("train_peak_mib").get<double> (), 1) << " MiB\n";
  }
  for (const auto& [k, v] : out.at ("segments_ms_median").items ()) // alphabetical order of the JSON keys
  {
    const auto count = static_cast<unsigned> (std::stoul (k));
    std::cout << "segments " << k << " (median " << fmt (seg.actual.at (count), 0)
              << " after graph): graph + descriptions + classify median "
              << (v.is_null () ? std::string ("n/a") : fmt (v.get<double> (), 1)) << " ms CPU; words + motifs "
              << fmt (seg.motif.at (count), 2) << " ms wall (propagation " << fmt (seg.split.at (count).first, 2)
              << ", stimuli " << fmt (seg.split.at (count).second, 2) << ")\n";
  }
  if (out.contains ("work_floor"))
  {
    const auto& w = out.at ("work_floor");
    std::cout << "work per object (median of " << w.at ("objects")
              << "): " << fmt (w.at ("points_median").get<double> (), 0) << " points, "
              << fmt (w.at ("normal_visits_median").get<double> (), 0) << " normal neighbour visits, "
              << fmt (w.at ("pair_features_median").get<double> (), 0)
              << " pair features; the arithmetic alone (the floor) " << fmt (w.at ("floor_ms_median").get<double> (), 2)
              << " ms; FPFH pass " << fmt (w.at ("fpfh_pass_over_floor").get<double> (), 1) << " x, PCL's "
              << fmt (w.at ("pcl_fpfh_over_floor").get<double> (), 1) << " x, classify "
              << fmt (w.at ("classify_over_floor").get<double> (), 1) << " x the floor\n";
  }
  if (!ab.pcl_ms.empty ())
    std::cout << "FPFH pass on " << ab.pcl_ms.size () << " objects: pcl::FPFHEstimationOMP (1 thread) median "
              << fmt (median (ab.pcl_ms), 1) << " ms, shared-search pass (search + FPFH) "
              << fmt (median (ab.own_ms), 1) << " ms, identical histograms: " << (ab.fpfh_identical ? "yes" : "NO")
              << "; normals from the shared search identical to pcl::NormalEstimation: "
              << (ab.normals_identical ? "yes" : "NO") << "\n";
}
} // namespace

int
main (int argc, char** argv)
{
  BenchOptions o;
  if (const int code = parseOptions (argc, argv, o); code >= 0)
    return code;
  pcl::console::setVerbosityLevel (o.verbose ? pcl::console::L_WARN : pcl::console::L_ERROR);
  std::error_code ec;
  fs::create_directories (o.work_dir, ec);
  if (ec)
    return fail (kApp, "cannot create --work-dir '" + o.work_dir + "': " + ec.message (), kExitBadInput);

  // Training jobs first, each in a child process: libgomp is not fork-safe,
  // so this must come before any OpenMP use here.
  TrainingRuns training;
  if (const int code = runTrainingJobs (o, training); code >= 0)
    return code;

  BenchInput in;
  if (const int code = loadInputs (o, in); code >= 0)
    return code;
  nlohmann::json out;
  std::vector<ObjectTiming> timings;
  LoadedObjects objects;
  if (const int code = timeObjects (o, in, timings, objects, out); code >= 0)
    return code;
  const auto batch = timeBatch (in.model, objects, o.threads, out);
  const Agreement agreement = compareRuns (in, timings, batch);

  const std::size_t n = in.pick.size ();
  out["objects"] = n;
  const TotalTimes totals = summariseStages (timings, out);
  const double ops1 = out["objects_per_second"]["1"].get<double> ();
  const double opsn = out["objects_per_second"]["N"].get<double> ();
  out["threads_speedup"] = ops1 > 0.0 ? opsn / ops1 : 0.0;
  out["train_seconds"] = o.no_train ? nlohmann::json (nullptr) : nlohmann::json (training.train.seconds);
  out["train_peak_mib"] = o.no_train ? nlohmann::json (nullptr) : nlohmann::json (training.train.peak_mib);
  out["model_mib"] = in.model_mib;

  const auto sub = spreadIndices (n, o.scaling_objects);
  if (const int code = timeScaling (o, training, objects, sub, out); code >= 0)
    return code;
  const SegmentRuns segments = timeSegments (in.model, o.segment_counts, objects, sub, out);
  FpfhCheck fpfh;
  for (std::size_t j = 0; j < std::min<std::size_t> (o.fpfh_check, n); ++j)
    checkFpfhOn (in.model, objects.clouds[j], fpfh);
  const double peak_mib = selfPeakMiB ();
  if (!fpfh.floor_ms.empty ())
  {
    const double floor = median (fpfh.floor_ms);
    out["work_floor"] = {
        {"objects", fpfh.floor_ms.size ()},
        {"points_median", median (fpfh.points)},
        {"normal_visits_median", median (fpfh.normal_visits)},
        {"pair_features_median", median (fpfh.pair_features)},
        {"floor_ms_median", floor},
        {"fpfh_pass_over_floor", floor > 0.0 ? median (fpfh.own_ms) / floor : 0.0},
        {"pcl_fpfh_over_floor", floor > 0.0 ? median (fpfh.pcl_ms) / floor : 0.0},
        {"classify_over_floor", floor > 0.0 ? out.at ("classify_ms_median").get<double> () / floor : 0.0}};
  }

  printReport (o, out, in, agreement, totals, peak_mib, training, segments, fpfh);
  if (!o.json_path.empty ())
  {
    std::string err;
    if (!pcl::shape_motif::writeFileAtomic (o.json_path, out.dump (2) + "\n", &err))
      return fail (kApp, err, kExitFailure);
  }
  if (agreement.failed == n)
    return fail (kApp, "no object could be classified", kExitFailure);
  return kExitOk;
}
