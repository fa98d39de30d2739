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
/// (shape_distribution_floor), multiplied by exp(-w (d_c - min d) / s)
/// (d_c the distance to the nearest training signature of category c, s the
/// model's distance scale) and normalized, and label, name and confidence
/// follow them; hierarchies keep
/// the motif hierarchies' own beta and gamma (Eqs. 2-3).
struct PCL_SHAPE_MOTIF_EXPORT ShapeMotifResult : MotifEnsembleResult
{
  /// Number of refined segments of the candidate.
  std::size_t segments = 0;
  /// confidence (inherited) is the calibrated probability of the label
  /// (ShapeMotifModel::getConfidenceTemperature); this is the paper's, the
  /// normalized Eq. 4 score.
  double uncalibrated_confidence = 0.0;
  /// Size familiarity of the candidate's extents against the training
  /// objects', in [0, 1]: 1 inside [min / 2, 1.1 max] of all training
  /// objects' PCA extents on every axis, no more elongated than half their
  /// least ratio of the second to the largest extent (and, with
  /// ShapeMotifParameters::category_size_familiarity, within [min / 2, 1.2
  /// max] of the central extents of the label's training objects, when it
  /// had at least 20), falling as exp(-x / 0.1) with x the largest log-ratio
  /// by which they lie outside.
  double size_familiarity = 1.0;
  /// Shape distribution familiarity of the distance d to the nearest
  /// training signature of the label's category under the bound b
  /// (ShapeMotifParameters::shape_distribution_bound): 1 up to b s,
  /// exp(-log (d / (b s)) / 0.1) beyond; 1 without a bound.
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
