#pragma once
/// \file common.h
/// Types shared by every stage of the pipeline, kept free of heavy PCL headers.

#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>

namespace pcl
{
namespace shape_motif
{
/// Number of bins of a PCL FPFH signature (3 sub-histograms of 11 bins).
constexpr std::size_t kDescriptionSize = 33;

/// A segment description kappa (paper Sec. "Hierarchical Description"): the mean
/// FPFH histogram of a segment's points, normalized to sum 1 so that the
/// Jensen-Shannon divergence is defined. Also used for the per-segment sums
/// of per-point histograms from which descriptions of segment unions are derived.
using Description = Eigen::Matrix<double, static_cast<int> (kDescriptionSize), 1>;

/// Version of the library as "major.minor.patch".
PCL_SHAPE_MOTIF_EXPORT std::string
getVersionString ();

} // namespace shape_motif
} // namespace pcl
