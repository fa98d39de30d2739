#pragma once
/// \file confidence_calibration.h
/// ConfidenceCalibration: the temperature of a ShapeMotifModel's confidence.
/// Internal (not installed): users see it through ShapeMotifModel's
/// accessors.

#include <pcl_shape_motif/export.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Calibration of the confidence: p_y = s_y^(1/T) / sum_y' s_y'^(1/T) over the
/// normalized Eq. 4 scores s (T = 1: the paper's confidence). T is fitted at
/// training time to the training objects' leave-one-out scores (least
/// negative log-likelihood of the true category, scores floored at 1e-6).
struct PCL_SHAPE_MOTIF_EXPORT ConfidenceCalibration
{
  double temperature = 1.0; ///< Temperature T (> 0); 1 gives the paper's confidence.
  /// Training objects T was fitted on (0: not fitted).
  std::uint64_t objects = 0;

  /// \brief Calibrated probability of \a label given the scores.
  /// \param[in] scores normalized Eq. 4 score per label (non-positive ones count 0)
  /// \param[in] label index into \a scores
  /// \return p_label in [0, 1]; 0 if \a label is out of range or its score is
  /// not positive
  double
  probability (const std::vector<double>& scores, std::size_t label) const;
  /// \brief Fits T to leave-one-out \a scores and true \a labels (a grid of 241
  /// log-spaced values in [0.05, 5]); objects without a positive score are left out.
  /// Without any usable object T = 1 and objects = 0.
  /// \param[in] scores per training object, the normalized Eq. 4 score per label
  /// \param[in] labels per training object, its true label (index into its scores)
  void
  fit (const std::vector<std::vector<double>>& scores, const std::vector<int>& labels);
  /// \brief Combines the calibration of another shard (object-weighted mean of log T).
  /// \param[in] other the calibration of the other shard (ignored if not fitted)
  void
  merge (const ConfidenceCalibration& other);
};

} // namespace shape_motif
} // namespace pcl
