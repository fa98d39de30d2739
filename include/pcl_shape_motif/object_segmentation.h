#pragma once
/// \file object_segmentation.h
/// One call from an object candidate to its refined segment graph g^os:
/// normals (PCL, if absent) -> over-segmentation into patches -> adjacency
/// graph with border regions -> SegmentRefinement (paper Alg. 1).
/// This is the entry point the later stages (description, classifier) use.
///
/// Working point the defaults were measured at: the candidate downsampled with
/// a 5 mm voxel grid (pcl::VoxelGrid), normals r = 1.5 cm, contact r = 1 cm.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_graph.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl
{
namespace shape_motif
{
/// Parameters of segmentObjectCandidate.
struct ObjectSegmentationParameters
{
  /// Over-segmentation back-end producing the patches.
  OverSegmentationMethod method = OverSegmentationMethod::SUPERVOXELS;
  /// Parameters of the over-segmentation back-end.
  OverSegmentationParameters over_segmentation;
  /// Parameters of the refinement (Alg. 1).
  RefinementParameters refinement;
  /// Radius of the normals computed when none are given [m].
  float normal_radius = defaults::kNormalRadius;
  /// Two segments touch when points of both lie within this radius [m].
  float contact_radius = defaults::kContactRadius;
};

/// Everything segmentObjectCandidate produces.
struct ObjectSegmentation
{
  /// Patches of the over-segmentation with their adjacency (before Alg. 1).
  SegmentGraph patches;
  /// Refined segments g^os (after Alg. 1): dense ids, sorted indices, borders.
  SegmentGraph segments;
  /// Normals used (given or computed), one per cloud point, NaN where invalid.
  pcl::PointCloud<pcl::Normal> normals;
  /// Number of merges the refinement performed.
  std::size_t merges = 0;
  double over_segmentation_ms = 0.0; ///< normals + patches + graph
  double refinement_ms = 0.0;        ///< Alg. 1 only
};

/// \brief Segments the candidate \a cloud (restricted to \a indices when not null;
/// \a normals optional, one per point).
/// All indices in \a result refer to
/// \a cloud. Returns false (PCL_ERROR, result cleared) on bad input.
/// \param[in] cloud the object candidate
/// \param[in] indices optional subset of \a cloud to segment (null: all points)
/// \param[in] normals optional normals, one per point of \a cloud (null: computed)
/// \param[in] params the segmentation parameters
/// \param[out] result patches, refined segments, normals and timings
/// \return true on success, false if the over-segmentation or the refinement fails
template <typename PointT>
PCL_SHAPE_MOTIF_EXPORT bool
segmentObjectCandidate (const typename pcl::PointCloud<PointT>::ConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                        const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                        const ObjectSegmentationParameters& params, ObjectSegmentation& result);

/// Same, with neighbourhoods of \a cloud's points shared with the later
/// stages (computePointNeighbourhoods on \a cloud; null: searched here). Used
/// for the normals when \a normals is null, for the patch graph and by the
/// over-segmentation back-ends that need neighbours; the results are the same.
/// \param[in] cloud the object candidate
/// \param[in] indices optional subset of \a cloud to segment (null: all points)
/// \param[in] normals optional normals, one per point of \a cloud (null: computed)
/// \param[in] neighbourhoods optional neighbourhoods of \a cloud's points (null: searched here)
/// \param[in] params the segmentation parameters
/// \param[out] result patches, refined segments, normals and timings
/// \return true on success, false if the over-segmentation or the refinement fails
template <typename PointT>
PCL_SHAPE_MOTIF_EXPORT bool
segmentObjectCandidate (const typename pcl::PointCloud<PointT>::ConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                        const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                        const PointNeighbourhoods::ConstPtr& neighbourhoods, const ObjectSegmentationParameters& params,
                        ObjectSegmentation& result);

/// \brief Convenience overload without indices and normals.
/// \param[in] cloud the object candidate
/// \param[in] params the segmentation parameters
/// \param[out] result patches, refined segments, normals and timings
/// \return true on success, false if the over-segmentation or the refinement fails
template <typename PointT>
bool
segmentObjectCandidate (const typename pcl::PointCloud<PointT>::ConstPtr& cloud,
                        const ObjectSegmentationParameters& params, ObjectSegmentation& result)
{
  return segmentObjectCandidate<PointT> (cloud, nullptr, nullptr, params, result);
}

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/object_segmentation.hpp>
#endif
