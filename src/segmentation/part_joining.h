#pragma once
// Joins the parts of candidate extraction that belong to one object: the
// inside of a container to its outside, and the pieces of a surface that a
// nearer object hides in between.

#include <pcl_shape_motif/candidate_extraction.h>

#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// \brief \a parts (largest first; the order fixes the result), joined as
/// params.merge_interiors and params.merge_occluded ask, seen from \a sensor.
/// \return the joined parts, each sorted, in no particular order
std::vector<pcl::Indices>
joinObjectParts (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, std::vector<pcl::Indices> parts,
                 const CandidateExtractionParameters& params, const Eigen::Vector3f& sensor);
} // namespace internal
} // namespace shape_motif
} // namespace pcl
