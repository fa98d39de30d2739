#pragma once
/// \file shape_motif_result.h
/// ShapeMotifResult, the classification of one object candidate.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/shape_motif_timings.h>

#include <cstddef>
#include <string>

namespace pcl
{
namespace shape_motif
{
/// Classification of one object candidate.
/// With shape distribution evidence (ShapeMotifParameters::shape_distribution_weight
/// > 0), scores and responses (inherited) are the ensemble's, floored
/// (shape_distribution_floor), weighed by it and normalized
/// (ShapeDistributionModel::weigh), and label, name and confidence follow
/// them; hierarchies keep
/// the motif hierarchies' own beta and gamma (Eqs. 2-3).
struct PCL_SHAPE_MOTIF_EXPORT ShapeMotifResult : MotifEnsembleResult
{
  /// Number of refined segments of the candidate.
  std::size_t segments = 0;
  /// confidence (inherited) is the calibrated probability of the label
  /// (ConfidenceCalibration); this is the paper's, the normalized Eq. 4 score.
  double uncalibrated_confidence = 0.0;
  /// Size familiarity (FamiliarityModel::sizeFamiliarity of the candidate's extents).
  double size_familiarity = 1.0;
  /// Shape distribution familiarity (ShapeDistributionModel::familiarity of
  /// the distance to the nearest training signature of the label's category,
  /// under ShapeMotifParameters::shape_distribution_bound); 1 without a bound.
  double shape_distribution_familiarity = 1.0;
  /// Familiarity in [0, 1]: description_familiarity x size_familiarity x
  /// shape_distribution_familiarity.
  double familiarity = 0.0;
  /// The candidate's familiarity is below the model's threshold: label -1,
  /// name "unknown", confidence 0; scores and responses are still reported
  /// and \a rejected_name says which category they favour (empty when the
  /// candidate activated nothing at all).
  bool rejected = false;
  std::string rejected_name; ///< category the scores favour when rejected (else empty)
  ShapeMotifTimings timings; ///< description of the candidate plus classification stages [ms]
};

} // namespace shape_motif
} // namespace pcl
