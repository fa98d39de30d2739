#pragma once
// A deep baseline as the evaluation sees it: cnn_range or pointnet, trained
// from scratch on every split, softmax probabilities as scores, the top
// probability as confidence and familiarity, the rejection threshold learned
// on held-out training objects.

#include <pcl_shape_motif/deep/deep_classifier.h>
#include <pcl_shape_motif/evaluation/baselines.h>
#include <pcl_shape_motif/evaluation/method.h>

#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
/// The evaluation method of a DeepClassifier.
class PCL_SHAPE_MOTIF_EXPORT DeepMethod : public evaluation::Method
{
public:
  /// \param[in] clouds the object pool (object id = index)
  /// \param[in] categories names of the training categories
  /// \param[in] params the classifier's parameters (network included)
  DeepMethod (std::shared_ptr<const evaluation::CloudPool> clouds, std::vector<std::string> categories,
              const DeepParameters& params);
  ~DeepMethod () override;

  /// \return networkName of the parameters' network
  std::string
  getName () const override;
  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;
  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;
  Evidence
  evidence (std::size_t object) override;

  /// \return the parameters every split trains with
  const DeepParameters&
  getParameters () const
  {
    return params_;
  }

  /// \return the epochs of every training so far, one vector per train() call
  const std::vector<std::vector<EpochRecord>>&
  getTrainingLogs () const
  {
    return logs_;
  }

private:
  std::shared_ptr<const evaluation::CloudPool> clouds_;
  std::vector<std::string> categories_;
  DeepParameters params_;
  DeepClassifier classifier_;
  std::vector<std::vector<EpochRecord>> logs_;
  double last_top_ = 0.0;
};
} // namespace deep
} // namespace shape_motif
} // namespace pcl
