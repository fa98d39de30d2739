// The deep baselines' networks, training and files: the only translation unit
// that includes torch (each costs tens of seconds to compile on 2 cores).
#include <pcl_shape_motif/deep/deep_classifier.h>

#include "common/atomic_file.h"

#include <torch/torch.h>

#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
namespace
{
/// A network: logits of a batch.
struct Net : torch::nn::Module
{
  virtual torch::Tensor
  forward (torch::Tensor x) = 0;
};

/// AlexNet (five convolutions, max pooling after the 1st, 2nd and 5th, three
/// fully connected layers with dropout) scaled to a 64 x 64 one-channel range
/// image: AlexNet's 11 x 11 stride-4 first convolution, made for 227 pixels,
/// becomes 5 x 5 stride 1; its widths 96-256-384-384-256 are divided by 3
/// (32-64-96-96-64) and its 4096-wide layers become 512 (the input is 13 x
/// smaller and there are 7, not 1000, categories).
struct CnnRange : Net
{
  torch::nn::Conv2d c1{nullptr}, c2{nullptr}, c3{nullptr}, c4{nullptr}, c5{nullptr};
  torch::nn::Linear f1{nullptr}, f2{nullptr}, f3{nullptr};
  torch::nn::Dropout drop{nullptr};

  CnnRange (int size, int categories)
  {
    using O = torch::nn::Conv2dOptions;
    c1 = register_module ("c1", torch::nn::Conv2d (O (1, 32, 5).padding (2)));
    c2 = register_module ("c2", torch::nn::Conv2d (O (32, 64, 3).padding (1)));
    c3 = register_module ("c3", torch::nn::Conv2d (O (64, 96, 3).padding (1)));
    c4 = register_module ("c4", torch::nn::Conv2d (O (96, 96, 3).padding (1)));
    c5 = register_module ("c5", torch::nn::Conv2d (O (96, 64, 3).padding (1)));
    const int side = size / 8;
    f1 = register_module ("f1", torch::nn::Linear (64 * side * side, 512));
    f2 = register_module ("f2", torch::nn::Linear (512, 512));
    f3 = register_module ("f3", torch::nn::Linear (512, categories));
    drop = register_module ("drop", torch::nn::Dropout (0.5));
  }

  torch::Tensor
  forward (torch::Tensor x) override
  {
    x = torch::max_pool2d (torch::relu (c1 (x)), 2);
    x = torch::max_pool2d (torch::relu (c2 (x)), 2);
    x = torch::relu (c3 (x));
    x = torch::relu (c4 (x));
    x = torch::max_pool2d (torch::relu (c5 (x)), 2);
    x = x.flatten (1);
    x = drop (torch::relu (f1 (x)));
    x = drop (torch::relu (f2 (x)));
    return f3 (x);
  }
};

/// PointNet's classification network without the input and feature
/// transforms: shared MLPs 64-64-64-128-1024 (1 x 1 convolutions) with batch
/// normalization, max pooling over the points, FC 512-256 with batch
/// normalization and dropout 0.3.
struct PointNet : Net
{
  torch::nn::Conv1d c1{nullptr}, c2{nullptr}, c3{nullptr}, c4{nullptr}, c5{nullptr};
  torch::nn::BatchNorm1d b1{nullptr}, b2{nullptr}, b3{nullptr}, b4{nullptr}, b5{nullptr}, b6{nullptr}, b7{nullptr};
  torch::nn::Linear f1{nullptr}, f2{nullptr}, f3{nullptr};
  torch::nn::Dropout drop{nullptr};

  explicit PointNet (int categories)
  {
    using O = torch::nn::Conv1dOptions;
    c1 = register_module ("c1", torch::nn::Conv1d (O (3, 64, 1)));
    c2 = register_module ("c2", torch::nn::Conv1d (O (64, 64, 1)));
    c3 = register_module ("c3", torch::nn::Conv1d (O (64, 64, 1)));
    c4 = register_module ("c4", torch::nn::Conv1d (O (64, 128, 1)));
    c5 = register_module ("c5", torch::nn::Conv1d (O (128, 1024, 1)));
    b1 = register_module ("b1", torch::nn::BatchNorm1d (64));
    b2 = register_module ("b2", torch::nn::BatchNorm1d (64));
    b3 = register_module ("b3", torch::nn::BatchNorm1d (64));
    b4 = register_module ("b4", torch::nn::BatchNorm1d (128));
    b5 = register_module ("b5", torch::nn::BatchNorm1d (1024));
    f1 = register_module ("f1", torch::nn::Linear (1024, 512));
    f2 = register_module ("f2", torch::nn::Linear (512, 256));
    f3 = register_module ("f3", torch::nn::Linear (256, categories));
    b6 = register_module ("b6", torch::nn::BatchNorm1d (512));
    b7 = register_module ("b7", torch::nn::BatchNorm1d (256));
    drop = register_module ("drop", torch::nn::Dropout (0.3));
  }

  torch::Tensor
  forward (torch::Tensor x) override // batch x 3 x points
  {
    x = torch::relu (b1 (c1 (x)));
    x = torch::relu (b2 (c2 (x)));
    x = torch::relu (b3 (c3 (x)));
    x = torch::relu (b4 (c4 (x)));
    x = torch::relu (b5 (c5 (x)));
    x = std::get<0> (x.max (2));
    x = torch::relu (b6 (f1 (x)));
    x = drop (torch::relu (b7 (f2 (x))));
    return f3 (x);
  }
};

std::shared_ptr<Net>
makeNet (const DeepParameters& p, int categories)
{
  if (p.network == DeepNetwork::CNN_RANGE)
    return std::make_shared<CnnRange> (p.image.size, categories);
  return std::make_shared<PointNet> (categories);
}

/// OpenBLAS's own thread count, when torch's BLAS is OpenBLAS (null otherwise).
using BlasThreadsGet = int (*) ();
using BlasThreadsSet = void (*) (int);

/// Sets torch's intra-op threads for a scope and puts the old count back.
/// OpenBLAS runs single-threaded meanwhile: torch already splits the work
/// over its own threads, and OpenBLAS threads on top of them oversubscribe
/// the cores (measured: the range-image network trains 30 % faster so).
class ThreadScope
{
public:
  explicit ThreadScope (int threads) : old_ (torch::get_num_threads ())
  {
    torch::set_num_threads (std::max (threads, 1));
    blas_get_ = reinterpret_cast<BlasThreadsGet> (dlsym (RTLD_DEFAULT, "openblas_get_num_threads"));
    blas_set_ = reinterpret_cast<BlasThreadsSet> (dlsym (RTLD_DEFAULT, "openblas_set_num_threads"));
    if (blas_get_ && blas_set_)
    {
      old_blas_ = blas_get_ ();
      blas_set_ (1);
    }
  }
  ~ThreadScope ()
  {
    torch::set_num_threads (old_);
    if (blas_get_ && blas_set_)
      blas_set_ (old_blas_);
  }
  ThreadScope (const ThreadScope&) = delete;
  ThreadScope&
  operator= (const ThreadScope&) = delete;

private:
  int old_;
  int old_blas_ = 1;
  BlasThreadsGet blas_get_ = nullptr;
  BlasThreadsSet blas_set_ = nullptr;
};

constexpr float kAugmentRotation = 0.1745f; ///< +- 10 degrees about the view axis
constexpr float kPointJitter = 0.002f;      ///< metres

/// One network input of \a points: augmented with \a rng when \a augment.
std::vector<float>
inputOf (const std::vector<Eigen::Vector3f>& points, const DeepParameters& p, bool augment, std::mt19937_64& rng)
{
  std::uniform_real_distribution<float> unit (-1.0f, 1.0f);
  if (p.network == DeepNetwork::CNN_RANGE)
  {
    RangeImageParameters image = p.image;
    if (augment)
    {
      image.flip = unit (rng) > 0.0f;
      image.rotation = kAugmentRotation * unit (rng);
      image.depth_scale = 1.0f + 0.05f * unit (rng);
    }
    return renderRangeImage (points, image);
  }
  const float rotation = augment ? kAugmentRotation * unit (rng) : 0.0f;
  std::vector<float> xyz =
      samplePoints (points, p.points, p.normalization, p.metric_scale, rng, augment ? kPointJitter : 0.0f, rotation);
  // points x 3 -> 3 x points (channels first, as Conv1d wants them)
  std::vector<float> channels (xyz.size ());
  const std::size_t n = xyz.size () / 3;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      channels[c * n + i] = xyz[3 * i + c];
  return channels;
}

torch::Tensor
batchOf (const std::vector<std::vector<float>>& inputs, const DeepParameters& p)
{
  const auto b = static_cast<std::int64_t> (inputs.size ());
  torch::Tensor t = p.network == DeepNetwork::CNN_RANGE
                        ? torch::empty ({b, 1, p.image.size, p.image.size}, torch::kFloat32)
                        : torch::empty ({b, 3, p.points}, torch::kFloat32);
  float* data = t.data_ptr<float> ();
  const std::size_t each = inputs.empty () ? 0 : inputs.front ().size ();
  for (std::size_t i = 0; i < inputs.size (); ++i)
    std::copy (inputs[i].begin (), inputs[i].end (), data + i * each);
  return t;
}

/// The inference input of one candidate: no augmentation; pointnet's points
/// drawn with a generator of the parameters' seed, so the same every call.
std::vector<float>
inferenceInput (const std::vector<Eigen::Vector3f>& points, const DeepParameters& p)
{
  std::mt19937_64 rng (p.seed);
  return inputOf (points, p, false, rng);
}

const char kMagic[] = "pcl_shape_motif deep 1\n";
} // namespace

std::string
networkName (DeepNetwork network)
{
  return network == DeepNetwork::CNN_RANGE ? "cnn_range" : "pointnet";
}

int
defaultEpochs (DeepNetwork network)
{
  return network == DeepNetwork::CNN_RANGE ? 20 : 10;
}

bool
validateDeepParameters (const DeepParameters& p, std::string* why)
{
  std::ostringstream problem;
  if (p.epochs < 0 || p.epochs > 10000)
    problem << "epochs must be in [0, 10000] (0: the default; got " << p.epochs << ")";
  else if (p.batch_size < 2 || p.batch_size > 4096)
    problem << "batch_size must be in [2, 4096] (got " << p.batch_size << ")";
  else if (!(p.learning_rate > 0.0 && p.learning_rate < 1.0))
    problem << "learning_rate must be in (0, 1) (got " << p.learning_rate << ")";
  else if (p.threads < 1 || p.threads > 256)
    problem << "threads must be in [1, 256] (got " << p.threads << ")";
  else if (p.image.size < 16 || p.image.size > 256 || p.image.size % 8 != 0)
    problem << "image size must be a multiple of 8 in [16, 256] (got " << p.image.size << ")";
  else if (!(p.image.window > 0.0f && std::isfinite (p.image.window)))
    problem << "image window must be > 0 m (got " << p.image.window << ")";
  else if (p.points < 16 || p.points > 8192)
    problem << "points must be in [16, 8192] (got " << p.points << ")";
  else if (!(p.metric_scale > 0.0f && std::isfinite (p.metric_scale)))
    problem << "metric_scale must be > 0 (got " << p.metric_scale << ")";
  else if (!(p.validation_fraction >= 0.0 && p.validation_fraction <= 0.5))
    problem << "validation_fraction must be in [0, 0.5] (got " << p.validation_fraction << ")";
  else if (!(p.rejection_quantile >= 0.0 && p.rejection_quantile <= 1.0))
    problem << "rejection_quantile must be in [0, 1] (got " << p.rejection_quantile << ")";
  if (why)
    *why = problem.str ();
  return problem.str ().empty ();
}

std::string
blasLibrary ()
{
  void* symbol = dlsym (RTLD_DEFAULT, "sgemm_");
  Dl_info info;
  if (!symbol || dladdr (symbol, &info) == 0 || !info.dli_fname)
    return "unknown";
  // Debian's libblas.so.3 is an alternatives link: name the library behind it.
  char* real = realpath (info.dli_fname, nullptr);
  std::string name = real ? real : info.dli_fname;
  std::free (real);
  return name;
}

struct DeepClassifier::Impl
{
  DeepParameters params;
  std::vector<std::string> categories;
  double threshold = std::numeric_limits<double>::quiet_NaN ();
  std::vector<EpochRecord> log;
  std::shared_ptr<Net> net;

  /// Softmax rows of \a inputs (eval mode, no gradients).
  torch::Tensor
  probabilities (const std::vector<std::vector<float>>& inputs) const
  {
    torch::NoGradGuard no_grad;
    net->eval ();
    std::vector<torch::Tensor> rows;
    const std::size_t batch = static_cast<std::size_t> (params.batch_size);
    for (std::size_t from = 0; from < inputs.size (); from += batch)
    {
      const std::vector<std::vector<float>> part (
          inputs.begin () + static_cast<std::ptrdiff_t> (from),
          inputs.begin () + static_cast<std::ptrdiff_t> (std::min (inputs.size (), from + batch)));
      rows.push_back (torch::softmax (net->forward (batchOf (part, params)), 1));
    }
    return torch::cat (rows, 0);
  }
};

DeepClassifier::DeepClassifier () : impl_ (std::make_unique<Impl> ()) {}
DeepClassifier::~DeepClassifier () = default;
DeepClassifier::DeepClassifier (DeepClassifier&&) noexcept = default;
DeepClassifier&
DeepClassifier::operator= (DeepClassifier&&) noexcept = default;

bool
DeepClassifier::train (const std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr>& clouds,
                       const std::vector<std::size_t>& labels, const std::vector<std::string>& categories,
                       const DeepParameters& params, std::string* error)
{
  auto fail = [error] (const std::string& why) {
    if (error)
      *error = why;
    return false;
  };
  std::string why;
  if (!validateDeepParameters (params, &why))
    return fail (why);
  if (clouds.empty () || clouds.size () != labels.size ())
    return fail ("need one label per training cloud and at least one cloud (got " + std::to_string (clouds.size ()) +
                 " clouds, " + std::to_string (labels.size ()) + " labels)");
  if (categories.size () < 2)
    return fail ("need at least two categories (got " + std::to_string (categories.size ()) + ")");
  std::vector<std::vector<Eigen::Vector3f>> views (clouds.size ());
  for (std::size_t i = 0; i < clouds.size (); ++i)
  {
    if (labels[i] >= categories.size ())
      return fail ("label " + std::to_string (labels[i]) + " of training cloud " + std::to_string (i) +
                   " is not below the " + std::to_string (categories.size ()) + " categories");
    if (!clouds[i] || !viewFramePoints (*clouds[i], views[i], &why))
      return fail ("training cloud " + std::to_string (i) + ": " + (clouds[i] ? why : "null cloud"));
  }
  ThreadScope threads (params.threads);
  torch::manual_seed (params.seed);
  std::mt19937_64 rng (params.seed);
  // Held out per category: the validation loss and the rejection threshold.
  std::vector<std::size_t> fit, held;
  for (std::size_t c = 0; c < categories.size (); ++c)
  {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < labels.size (); ++i)
      if (labels[i] == c)
        members.push_back (i);
    std::shuffle (members.begin (), members.end (), rng);
    const auto hold =
        static_cast<std::size_t> (std::floor (params.validation_fraction * static_cast<double> (members.size ())));
    held.insert (held.end (), members.begin (), members.begin () + static_cast<std::ptrdiff_t> (hold));
    fit.insert (fit.end (), members.begin () + static_cast<std::ptrdiff_t> (hold), members.end ());
  }
  std::sort (fit.begin (), fit.end ());
  std::sort (held.begin (), held.end ());
  auto impl = std::make_unique<Impl> ();
  impl->params = params;
  impl->categories = categories;
  impl->net = makeNet (params, static_cast<int> (categories.size ()));
  torch::optim::Adam adam (impl->net->parameters (), torch::optim::AdamOptions (params.learning_rate));
  const int epochs = params.epochs > 0 ? params.epochs : defaultEpochs (params.network);
  std::vector<std::vector<float>> held_inputs;
  for (const auto i : held)
    held_inputs.push_back (inferenceInput (views[i], params));
  torch::Tensor held_targets = torch::empty ({static_cast<std::int64_t> (held.size ())}, torch::kLong);
  for (std::size_t k = 0; k < held.size (); ++k)
    held_targets[static_cast<std::int64_t> (k)] = static_cast<std::int64_t> (labels[held[k]]);
  const std::size_t batch = static_cast<std::size_t> (params.batch_size);
  for (int epoch = 1; epoch <= epochs; ++epoch)
  {
    const auto start = std::chrono::steady_clock::now ();
    double rate = params.learning_rate;
    if (2 * (epoch - 1) >= epochs)
      rate *= 0.5;
    if (4 * (epoch - 1) >= 3 * epochs)
      rate *= 0.5;
    for (auto& group : adam.param_groups ())
      static_cast<torch::optim::AdamOptions&> (group.options ()).lr (rate);
    impl->net->train ();
    std::vector<std::size_t> order = fit;
    std::shuffle (order.begin (), order.end (), rng);
    double loss_sum = 0.0;
    int steps = 0;
    for (std::size_t from = 0; from < order.size (); from += batch)
    {
      const std::size_t to = std::min (order.size (), from + batch);
      if (to - from < 2) // batch normalization needs two
        break;
      std::vector<std::vector<float>> inputs;
      torch::Tensor targets = torch::empty ({static_cast<std::int64_t> (to - from)}, torch::kLong);
      for (std::size_t k = from; k < to; ++k)
      {
        inputs.push_back (inputOf (views[order[k]], params, true, rng));
        targets[static_cast<std::int64_t> (k - from)] = static_cast<std::int64_t> (labels[order[k]]);
      }
      adam.zero_grad ();
      torch::Tensor loss =
          torch::nn::functional::cross_entropy (impl->net->forward (batchOf (inputs, params)), targets);
      loss.backward ();
      adam.step ();
      loss_sum += loss.item<double> ();
      ++steps;
    }
    EpochRecord record;
    record.epoch = epoch;
    record.train_loss = steps > 0 ? loss_sum / steps : std::numeric_limits<double>::quiet_NaN ();
    record.validation_loss = record.validation_error = std::numeric_limits<double>::quiet_NaN ();
    if (!held.empty ())
    {
      const torch::Tensor p = impl->probabilities (held_inputs);
      record.validation_loss =
          torch::nn::functional::nll_loss (torch::log (p.clamp_min (1e-12)), held_targets).item<double> ();
      record.validation_error = 1.0 - p.argmax (1).eq (held_targets).to (torch::kFloat64).mean ().item<double> ();
    }
    record.seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
    impl->log.push_back (record);
  }
  // The rejection threshold: a quantile of the top softmax of held-out
  // objects (of the training objects themselves when none is held out).
  std::vector<std::vector<float>> reference = held_inputs;
  if (reference.empty ())
    for (const auto i : fit)
      reference.push_back (inferenceInput (views[i], params));
  const torch::Tensor top = std::get<0> (impl->probabilities (reference).max (1)).to (torch::kFloat64);
  std::vector<double> tops (static_cast<std::size_t> (top.size (0)));
  for (std::size_t k = 0; k < tops.size (); ++k)
    tops[k] = top[static_cast<std::int64_t> (k)].item<double> ();
  std::sort (tops.begin (), tops.end ());
  const auto at =
      static_cast<std::size_t> (std::floor (params.rejection_quantile * static_cast<double> (tops.size ())));
  impl->threshold = params.rejection_quantile <= 0.0 ? 0.0 : tops[std::min (at, tops.size () - 1)];
  impl_ = std::move (impl);
  return true;
}

bool
DeepClassifier::classify (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXd& probabilities,
                          std::string* error) const
{
  if (!impl_->net)
  {
    if (error)
      *error = "the classifier is not trained (train or load it first)";
    return false;
  }
  std::vector<Eigen::Vector3f> view;
  if (!viewFramePoints (cloud, view, error))
    return false;
  ThreadScope threads (impl_->params.threads);
  const torch::Tensor p = impl_->probabilities ({inferenceInput (view, impl_->params)}).to (torch::kFloat64);
  probabilities.resize (p.size (1));
  for (Eigen::Index c = 0; c < probabilities.size (); ++c)
    probabilities[c] = p[0][c].item<double> ();
  return true;
}

bool
DeepClassifier::save (const std::string& path, std::string* error) const
{
  if (!impl_->net)
  {
    if (error)
      *error = "the classifier is not trained: nothing to save";
    return false;
  }
  const DeepParameters& p = impl_->params;
  std::ostringstream out;
  out.precision (17);
  out << kMagic << networkName (p.network) << "\n"
      << p.epochs << " " << p.batch_size << " " << p.learning_rate << " " << p.seed << " " << p.threads << "\n"
      << p.image.size << " " << p.image.window << " " << p.points << " " << static_cast<int> (p.normalization) << " "
      << p.metric_scale << " " << p.validation_fraction << " " << p.rejection_quantile << "\n"
      << impl_->threshold << "\n"
      << impl_->categories.size () << "\n";
  for (const auto& c : impl_->categories)
    out << c << "\n";
  std::ostringstream weights;
  torch::serialize::OutputArchive archive;
  impl_->net->save (archive);
  archive.save_to (weights);
  const std::string w = weights.str ();
  out << w.size () << "\n" << w;
  return writeFileAtomic (path, out.str (), error);
}

bool
DeepClassifier::load (const std::string& path, std::string* error)
{
  auto fail = [&] (const std::string& why) {
    if (error)
      *error = "'" + path + "': " + why;
    return false;
  };
  std::string bytes, why;
  if (!readFile (path, bytes, &why))
    return fail (why);
  if (bytes.compare (0, sizeof (kMagic) - 1, kMagic) != 0)
    return fail ("not a deep baseline file (no '" + std::string (kMagic, sizeof (kMagic) - 2) + "' line)");
  std::istringstream in (bytes.substr (sizeof (kMagic) - 1));
  auto impl = std::make_unique<Impl> ();
  DeepParameters& p = impl->params;
  std::string network;
  int normalization = 0;
  std::size_t categories = 0, weight_bytes = 0;
  in >> network >> p.epochs >> p.batch_size >> p.learning_rate >> p.seed >> p.threads >> p.image.size >>
      p.image.window >> p.points >> normalization >> p.metric_scale >> p.validation_fraction >> p.rejection_quantile >>
      impl->threshold >> categories;
  if (!in || (network != "cnn_range" && network != "pointnet") || (normalization != 0 && normalization != 1) ||
      categories < 2 || categories > 100000)
    return fail ("corrupt header");
  p.network = network == "cnn_range" ? DeepNetwork::CNN_RANGE : DeepNetwork::POINTNET;
  p.normalization = static_cast<PointNormalization> (normalization);
  if (!validateDeepParameters (p, &why))
    return fail ("corrupt header: " + why);
  in.ignore (1);
  for (std::size_t c = 0; c < categories; ++c)
  {
    std::string name;
    if (!std::getline (in, name) || name.empty ())
      return fail ("corrupt category list");
    impl->categories.push_back (name);
  }
  in >> weight_bytes;
  in.ignore (1);
  if (!in || weight_bytes == 0 || weight_bytes > bytes.size ())
    return fail ("corrupt weights size");
  std::string weights (weight_bytes, '\0');
  in.read (&weights[0], static_cast<std::streamsize> (weight_bytes));
  if (static_cast<std::size_t> (in.gcount ()) != weight_bytes)
    return fail ("truncated weights");
  impl->net = makeNet (p, static_cast<int> (categories));
  try
  {
    std::istringstream w (weights);
    torch::serialize::InputArchive archive;
    archive.load_from (w);
    impl->net->load (archive);
  }
  catch (const std::exception& e)
  {
    std::string what = e.what ();
    return fail ("corrupt weights (" + what.substr (0, what.find ('\n')) + ")");
  }
  impl_ = std::move (impl);
  return true;
}

void
DeepClassifier::setThreads (int threads)
{
  impl_->params.threads = std::max (1, std::min (threads, 256));
}

bool
DeepClassifier::isTrained () const
{
  return static_cast<bool> (impl_->net);
}

const std::vector<std::string>&
DeepClassifier::getCategories () const
{
  return impl_->categories;
}

const DeepParameters&
DeepClassifier::getParameters () const
{
  return impl_->params;
}

double
DeepClassifier::getRejectionThreshold () const
{
  return impl_->threshold;
}

const std::vector<EpochRecord>&
DeepClassifier::getTrainingLog () const
{
  return impl_->log;
}
} // namespace deep
} // namespace shape_motif
} // namespace pcl
