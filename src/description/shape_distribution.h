#pragma once
// The shape distribution of a whole object (internal): PCL's Ensemble of
// Shape Functions (ESF, 640 bins) with seeded sampling. The classifier's
// shape distribution evidence and the esf_nn baseline both use it.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Bins of an ESF signature.
constexpr unsigned kShapeDistributionBins = 640;
/// Point triples PCL's ESFEstimation samples.
constexpr unsigned kEsfSamples = 20000;

/// \brief ESF signature of \a points, sampling \a samples point triples with
/// std::minstd_rand seeded with \a seed: the same points, samples and seed
/// give the same bins on any machine and thread. Thread-safe.
/// \param[in] points finite points (at least 3)
/// \param[in] samples point triples to sample, > 0
/// \param[in] seed seed of the sampling generator
/// \param[out] signature the 640 bins (summing to 1); empty on failure
/// \return false for fewer than 3 points, no samples, a degenerate cloud
/// (no non-degenerate point triples) or non-finite bins
PCL_SHAPE_MOTIF_EXPORT bool
computeShapeDistribution (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& points, unsigned samples, std::uint32_t seed,
                          std::vector<float>& signature);
} // namespace internal
} // namespace shape_motif
} // namespace pcl
