#pragma once
/// \file segment_graph_builder.h
/// Segment adjacency graph g^os from point patches: two patches are adjacent
/// when some of their points lie within a contact radius; each edge stores the
/// border region of both sides (points of one patch within that radius of the
/// other).

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_graph.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// \brief Builds \a graph from \a patches (point indices into \a cloud).
///
/// Inputs:  cloud (N points, may hold NaN points), patches (P index lists,
///          disjoint, every index < N and finite), contact_radius > 0 [m].
/// Output:  graph with P segments (segment i = patches[i], sorted), one edge
///          per touching pair with both border regions (sorted).
/// Uses one pcl::search::KdTree radius search per patch point.
/// Returns false (PCL_ERROR, graph cleared) on an empty patch list, an empty
/// patch, an index out of range or of a non-finite point, a point in two
/// patches, or a non-positive radius.
/// \param[in] cloud the object cloud (may hold NaN points)
/// \param[in] patches disjoint point index lists, one per segment
/// \param[in] contact_radius contact radius [m], > 0
/// \param[out] graph the segment graph (cleared first)
/// \return true on success, false on invalid input
PCL_SHAPE_MOTIF_EXPORT bool
buildSegmentGraph (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<pcl::Indices>& patches,
                   float contact_radius, SegmentGraph& graph);

/// \brief Same graph, with the contact neighbours read from \a neighbourhoods (made on
/// \a cloud with a radius >= \a contact_radius) instead of a kd-tree search.
/// Falls back to the search when \a neighbourhoods is null or does not cover
/// the radius and the cloud. The result is identical (same neighbour sets).
/// \param[in] cloud the object cloud (may hold NaN points)
/// \param[in] patches disjoint point index lists, one per segment
/// \param[in] contact_radius contact radius [m], > 0
/// \param[in] neighbourhoods optional precomputed neighbourhoods of \a cloud (may be null)
/// \param[out] graph the segment graph (cleared first)
/// \return true on success, false on invalid input
PCL_SHAPE_MOTIF_EXPORT bool
buildSegmentGraph (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<pcl::Indices>& patches,
                   float contact_radius, const PointNeighbourhoods* neighbourhoods, SegmentGraph& graph);

/// \brief Same for any point type with x, y, z (copied to PointXYZ, index for index).
/// \param[in] cloud the object cloud (may hold NaN points)
/// \param[in] patches disjoint point index lists, one per segment
/// \param[in] contact_radius contact radius [m], > 0
/// \param[out] graph the segment graph (cleared first)
/// \return true on success, false on invalid input
template <typename PointT>
bool
buildSegmentGraph (const pcl::PointCloud<PointT>& cloud, const std::vector<pcl::Indices>& patches, float contact_radius,
                   SegmentGraph& graph)
{
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.resize (cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
    xyz[i].getVector3fMap () = cloud[i].getVector3fMap ();
  xyz.is_dense = false;
  return buildSegmentGraph (xyz, patches, contact_radius, graph);
}

} // namespace shape_motif
} // namespace pcl
