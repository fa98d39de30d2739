#pragma once
/// \file point_neighbourhoods.h
/// Radius neighbourhoods of every point of an object cloud, searched once and
/// shared by the front end (issue 7): the FPFH pass needs one radius search
/// per point at r_fpfh = 3 cm; the normals (r = 1.5 cm), the adjacency graph
/// of the patches (contact r = 1 cm) and the neighbourhood over-segmentation
/// read the sub-radius part of the same lists instead of searching again.
///
/// Why the results are the same as separate searches: pcl::search::KdTree
/// (FLANN, exact, sorted) returns the points with squared distance
/// d2 < float(r * r), ordered by (d2, index), and computes d2 the same way for
/// any tree over the same points. The points of a list with
/// d2 < float(r' * r') for r' <= r are therefore exactly, and in the same
/// order, what a search of radius r' returns; restricted to a subset S of the
/// cloud (renumbered monotonically) they are what a search over S returns.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <memory>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Per point of a cloud: the neighbours within radius, as pcl::search::KdTree
/// returns them (sorted by squared distance, then index).
struct PointNeighbourhoods
{
  using Ptr = std::shared_ptr<PointNeighbourhoods>;
  using ConstPtr = std::shared_ptr<const PointNeighbourhoods>;

  /// Search radius [m] the lists were made with.
  double radius = 0.0;
  /// indices[i]: neighbours of point i (empty for a non-finite point).
  std::vector<pcl::Indices> indices;
  /// sqr_distances[i][j]: squared distance of indices[i][j] to point i.
  std::vector<std::vector<float>> sqr_distances;

  std::size_t
  size () const
  {
    return indices.size ();
  }

  void
  clear ()
  {
    radius = 0.0;
    indices.clear ();
    sqr_distances.clear ();
  }

  /// True when these lists can stand in for a search of radius \a r on a
  /// cloud of \a cloud_size points (same size, r <= radius, r > 0).
  bool
  covers (double r, std::size_t cloud_size) const
  {
    return r > 0.0 && r <= radius && indices.size () == cloud_size && sqr_distances.size () == cloud_size;
  }

  /// The squared-distance bound of a pcl::search::KdTree search of radius r:
  /// a neighbour is inside when d2 < sqrBound (r).
  static float
  sqrBound (double r)
  {
    return static_cast<float> (r * r);
  }
};

/// Searches the neighbourhood of every point of \a cloud within \a radius with
/// one pcl::search::KdTree (sorted). Non-finite points get empty lists and are
/// nobody's neighbour. Returns false (PCL_ERROR, \a out cleared) on a missing
/// or empty cloud or a radius that is not finite and > 0.
PCL_SHAPE_MOTIF_EXPORT bool
computePointNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double radius,
                            PointNeighbourhoods& out);

/// Normals of radius \a radius of every point of \a cloud from \a neighbourhoods
/// (made on \a cloud with a radius >= \a radius): the same numbers as
/// pcl::NormalEstimation with a pcl::search::KdTree over the whole cloud,
/// setRadiusSearch (radius) and the viewpoint at the origin (same neighbours in
/// the same order, PCL's own covariance, eigen and flip code). A point with
/// fewer than 3 neighbours, or not finite, gets a NaN normal and curvature.
/// Returns false (PCL_ERROR, \a normals cleared) when the lists do not cover
/// the radius or the cloud.
PCL_SHAPE_MOTIF_EXPORT bool
computeNormalsFromNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                  const PointNeighbourhoods& neighbourhoods, double radius,
                                  pcl::PointCloud<pcl::Normal>& normals);

} // namespace shape_motif
} // namespace pcl
