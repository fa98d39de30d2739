#pragma once
// Internal: the flat threshold of the guarded refinement (Alg. 1), shared by
// the refinement, the segmentation demo and the tests.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/segment_graph.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// The curvature at or below which a point counts as flat for \a graph's
/// candidate: params.curvature_threshold, raised to curvature_noise_factor
/// times the curvature_noise_quantile of the finite curvatures (of points
/// with a finite normal) of \a graph's segments when the factor is > 0.
/// \param[in] normals the candidate's normals (the segments index them)
/// \param[in] graph the segments whose points count (indices must be in range)
/// \param[in] params the curvature threshold and the noise-relative rule
/// \return the flat threshold (params.curvature_threshold when no point counts)
PCL_SHAPE_MOTIF_EXPORT float
flatCurvatureThreshold (const pcl::PointCloud<pcl::Normal>& normals, const SegmentGraph& graph,
                        const RefinementParameters& params);
} // namespace internal
} // namespace shape_motif
} // namespace pcl
