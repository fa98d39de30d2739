#pragma once
/// \file learned_state.h
/// ShapeMotifModel::LearnedState, what a model learned about its training
/// objects besides its ensemble, and read access to its parts for the
/// library's tools and tests. Internal (not installed).

#include <pcl_shape_motif/shape_motif_model.h>

#include "classifier/confidence_calibration.h"
#include "classifier/familiarity_model.h"
#include "classifier/shape_distribution_model.h"

namespace pcl
{
namespace shape_motif
{
struct ShapeMotifModel::LearnedState
{
  FamiliarityModel familiarity;              ///< training objects' familiarity and extents
  ConfidenceCalibration calibration;         ///< temperature of the confidence
  ShapeDistributionModel shape_distribution; ///< training objects' shape distributions
};

/// The familiarity record of \a model.
inline const FamiliarityModel&
getFamiliarityModel (const ShapeMotifModel& model)
{
  return model.getLearnedState ().familiarity;
}

/// The confidence calibration of \a model.
inline const ConfidenceCalibration&
getConfidenceCalibration (const ShapeMotifModel& model)
{
  return model.getLearnedState ().calibration;
}

/// The training objects' shape distributions of \a model.
inline const ShapeDistributionModel&
getShapeDistributionModel (const ShapeMotifModel& model)
{
  return model.getLearnedState ().shape_distribution;
}

} // namespace shape_motif
} // namespace pcl
