#pragma once
// The deep baselines of the evaluation, as classifiers a user can train,
// save, load and run: cnn_range (an AlexNet-style network on range images,
// the paper's CNN baseline) and pointnet (Qi et al., CVPR 2017). Torch stays
// behind a pimpl: this header needs neither torch nor its headers.

#include <pcl_shape_motif/deep/deep_inputs.h>
#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
/// The two networks.
enum class DeepNetwork : std::uint8_t
{
  CNN_RANGE, ///< AlexNet-style: five convolutions, three fully connected layers, on a range image
  POINTNET   ///< shared MLPs 64-64-64-128-1024, max pooling, FC 512-256 (no input transform)
};

/// \brief The network's name in reports and files.
/// \param[in] network the network
/// \return "cnn_range" or "pointnet"
PCL_SHAPE_MOTIF_EXPORT std::string
networkName (DeepNetwork network);

/// Parameters of a DeepClassifier (defaults: doc/deep_baselines.md says why).
struct DeepParameters
{
  DeepNetwork network = DeepNetwork::POINTNET; ///< which network
  int epochs = 0;                              ///< 0: the network's default (defaultEpochs)
  int batch_size = 32;                         ///< objects per step
  double learning_rate = 1e-3;                 ///< Adam's, halved at 50 % and 75 % of the epochs
  std::uint64_t seed = 42;                     ///< weights, shuffling, augmentation, point sampling
  int threads = 1;                             ///< torch's intra-op threads while training and classifying
  RangeImageParameters image;                  ///< cnn_range's input (size, window; augmentation is drawn per epoch)
  int points = 256;                            ///< pointnet's points per candidate
  PointNormalization normalization = PointNormalization::METRIC; ///< pointnet's
  float metric_scale = 0.25f;                                    ///< pointnet, METRIC: metres per unit
  /// Share of the training objects held out (per category) to measure the
  /// validation loss and to learn the rejection threshold.
  double validation_fraction = 0.1;
  /// Share of the held-out objects whose top softmax the rejection threshold
  /// lies under (objects below it are rejected as unknown).
  double rejection_quantile = 0.05;
};

/// \brief The default number of epochs of \a network (chosen by the
/// synthetic validation loss within the main job's time, doc/deep_baselines.md).
/// \param[in] network the network
/// \return 20 for cnn_range, 10 for pointnet
PCL_SHAPE_MOTIF_EXPORT int
defaultEpochs (DeepNetwork network);

/// \brief Checks \a params (positive epochs or 0, batch size, learning rate,
/// threads >= 1, image size 16-256 and window > 0, points 16-8192, scale > 0,
/// validation fraction in [0, 0.5], quantile in [0, 1]).
/// \param[in] params the parameters to check
/// \param[out] why the problem in one sentence (may be null)
/// \return true when they can be used
PCL_SHAPE_MOTIF_EXPORT bool
validateDeepParameters (const DeepParameters& params, std::string* why = nullptr);

/// One epoch of training.
struct EpochRecord
{
  int epoch = 0;                 ///< from 1
  double train_loss = 0.0;       ///< mean cross-entropy over the epoch's steps
  double validation_loss = 0.0;  ///< on the held-out objects (NaN without any)
  double validation_error = 0.0; ///< share of held-out objects misclassified (NaN without any)
  double seconds = 0.0;          ///< wall time of the epoch
};

/// \brief The BLAS library torch's fully connected layers run on (the file
/// that provides sgemm_, e.g. Debian's openblas-pthread libblas.so.3), or
/// "unknown".
/// \return the library's path
PCL_SHAPE_MOTIF_EXPORT std::string
blasLibrary ();

/** \brief A network trained on labelled candidates; softmax probabilities
 * over its categories out. Deterministic: the same inputs, parameters and
 * thread count give the same weights and outputs.
 */
class PCL_SHAPE_MOTIF_EXPORT DeepClassifier
{
public:
  /// An untrained classifier (train or load it).
  DeepClassifier ();
  ~DeepClassifier ();
  /// Moves the network; \a other is left untrained.
  /// \param[in,out] other the classifier to move from
  DeepClassifier (DeepClassifier&& other) noexcept;
  /// Moves the network; \a other is left untrained.
  /// \param[in,out] other the classifier to move from
  /// \return this classifier
  DeepClassifier&
  operator= (DeepClassifier&& other) noexcept;

  /// \brief Trains a new network from scratch (the old one is dropped).
  /// \param[in] clouds the training candidates (sensor pose in each header)
  /// \param[in] labels category index of each, < categories.size ()
  /// \param[in] categories the category names
  /// \param[in] params checked with validateDeepParameters
  /// \param[out] error the problem when it fails (may be null)
  /// \return false on bad input (no clouds, sizes that differ, a label out of
  /// range, a candidate without finite points) or invalid parameters
  bool
  train (const std::vector<pcl::PointCloud<pcl::PointXYZ>::ConstPtr>& clouds, const std::vector<std::size_t>& labels,
         const std::vector<std::string>& categories, const DeepParameters& params, std::string* error = nullptr);

  /// \brief Softmax probabilities of \a cloud over getCategories ().
  /// \param[in] cloud the candidate (sensor pose in its header)
  /// \param[out] probabilities one per category, summing to 1
  /// \param[out] error the problem when it fails (may be null)
  /// \return false (with \a error) before training or for a candidate
  /// without finite points
  bool
  classify (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::VectorXd& probabilities,
            std::string* error = nullptr) const;

  /// \brief Writes the network, its parameters, categories and threshold
  /// (atomically: a failed write leaves any old file as it was).
  /// \param[in] path the file to write
  /// \param[out] error the problem when it fails (may be null)
  /// \return false when untrained or when the file cannot be written
  bool
  save (const std::string& path, std::string* error = nullptr) const;

  /// \brief Reads a file written by save; on failure this classifier is unchanged.
  /// \param[in] path the file to read
  /// \param[out] error the problem, naming the file, when it fails (may be null)
  /// \return false for a missing, foreign, truncated or corrupt file
  bool
  load (const std::string& path, std::string* error = nullptr);

  /// \brief Torch threads of classify (training takes the parameters').
  /// \param[in] threads values below 1 count as 1, above 256 as 256
  void
  setThreads (int threads);

  /// \return whether a network was trained or loaded
  bool
  isTrained () const;
  /// \return the category names, in the order of the probabilities
  const std::vector<std::string>&
  getCategories () const;
  /// \return the parameters it was trained with
  const DeepParameters&
  getParameters () const;
  /// \return the top softmax below which a candidate is rejected as unknown
  /// (NaN before training)
  double
  getRejectionThreshold () const;
  /// \return the epochs of the last training (empty after load)
  const std::vector<EpochRecord>&
  getTrainingLog () const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
} // namespace deep
} // namespace shape_motif
} // namespace pcl
