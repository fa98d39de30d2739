#pragma once
/// \file model_format.h
/// What ShapeMotifModel needs of the model file format besides its
/// persistence (model_format.cpp): the parameter list's checks and
/// comparisons. Internal (not installed).

#include <pcl_shape_motif/shape_motif_parameters.h>

#include <string>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Checks every parameter against the values it may take (the parameter
/// list, Alg. 1's parameters, the radii and the description levels).
/// \a why names the first problem. True when all are valid.
bool
checkModelParameters (const ShapeMotifParameters& p, std::string& why);

/// The parameters as a model file stores them: equal bytes, equal pipelines.
std::string
modelParameterBytes (const ShapeMotifParameters& p);

/// The first parameter in which \a a and \a b differ, as "name A and B"
/// (empty when they agree).
std::string
modelParameterDifference (const ShapeMotifParameters& a, const ShapeMotifParameters& b);

/// Whether single-segment objects get a shape distribution weight of their own.
bool
usesSingleSegmentWeight (const ShapeMotifParameters& p);

/// The familiarity support unit of the ensemble for the model's descriptions.
double
modelSupportUnit (const ShapeMotifParameters& p);
} // namespace internal
} // namespace shape_motif
} // namespace pcl
