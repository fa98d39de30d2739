#pragma once
/// \file point_neighbourhoods.h
/// Radius neighbourhoods of every point of an object cloud, searched once and
/// shared by the front end: the FPFH pass needs one radius search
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
  using Ptr = std::shared_ptr<PointNeighbourhoods>;            ///< Shared pointer to PointNeighbourhoods.
  using ConstPtr = std::shared_ptr<const PointNeighbourhoods>; ///< Shared pointer to const PointNeighbourhoods.

  /// Search radius [m] the lists were made with.
  double radius = 0.0;
  /// indices[i]: neighbours of point i (empty for a non-finite point).
  std::vector<pcl::Indices> indices;
  /// sqr_distances[i][j]: squared distance of indices[i][j] to point i.
  std::vector<std::vector<float>> sqr_distances;

  /// \brief Number of points the lists were made for.
  /// \return indices.size ()
  std::size_t
  size () const
  {
    return indices.size ();
  }

  /// Empty the lists and reset the radius to 0.
  void
  clear ()
  {
    radius = 0.0;
    indices.clear ();
    sqr_distances.clear ();
  }

  /// \brief True when these lists can stand in for a search of radius \a r on a
  /// cloud of \a cloud_size points (same size, r <= radius, r > 0).
  /// \param[in] r the search radius wanted [m]
  /// \param[in] cloud_size number of points of the cloud to be searched
  /// \return true if the lists cover \a r and \a cloud_size
  bool
  covers (double r, std::size_t cloud_size) const
  {
    return r > 0.0 && r <= radius && indices.size () == cloud_size && sqr_distances.size () == cloud_size;
  }

  /// \brief The squared-distance bound of a pcl::search::KdTree search of radius r:
  /// a neighbour is inside when d2 < sqrBound (r).
  /// \param[in] r search radius [m]
  /// \return float (r * r)
  static float
  sqrBound (double r)
  {
    return static_cast<float> (r * r);
  }
};

/// \brief Searches the neighbourhood of every point of \a cloud within \a radius with
/// one pcl::search::KdTree (sorted).
/// Non-finite points get empty lists and are
/// nobody's neighbour. Returns false (PCL_ERROR, \a out cleared) on a missing
/// or empty cloud or a radius that is not finite and > 0.
/// \param[in] cloud the cloud (may hold non-finite points)
/// \param[in] radius search radius [m], finite and > 0
/// \param[out] out one neighbour list per point of \a cloud
/// \return true on success, false on invalid input
PCL_SHAPE_MOTIF_EXPORT bool
computePointNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double radius,
                            PointNeighbourhoods& out);

/// \brief Normals of radius \a radius of every point of \a cloud from \a neighbourhoods
/// (made on \a cloud with a radius >= \a radius).
/// They are the same numbers as
/// pcl::NormalEstimation with a pcl::search::KdTree over the whole cloud,
/// setRadiusSearch (radius) and its default viewpoint, the cloud's
/// sensor_origin_ (same neighbours in
/// the same order, PCL's own covariance, eigen and flip code). A point with
/// fewer than 3 neighbours, or not finite, gets a NaN normal and curvature.
/// Returns false (PCL_ERROR, \a normals cleared) when the lists do not cover
/// the radius or the cloud.
/// \param[in] cloud the cloud \a neighbourhoods was made on
/// \param[in] neighbourhoods neighbour lists of \a cloud of a radius >= \a radius
/// \param[in] radius normal estimation radius [m], > 0
/// \param[out] normals one normal (and curvature) per point of \a cloud
/// \return true on success, false if \a neighbourhoods does not cover \a radius and \a cloud
PCL_SHAPE_MOTIF_EXPORT bool
computeNormalsFromNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                  const PointNeighbourhoods& neighbourhoods, double radius,
                                  pcl::PointCloud<pcl::Normal>& normals);

/// \brief The lists of \a neighbourhoods (over a cloud C) restricted to the
/// points \a members of C and to the radius \a radius, renumbered to
/// positions in \a members: what a pcl::search::KdTree over C[members]
/// returns for a search of that radius around each member, in the same order.
/// \param[in] neighbourhoods neighbour lists of C of a radius >= \a radius
/// \param[in] members points of C, ascending and unique
/// \param[in] radius the search radius [m]
/// \param[out] nn one list per member: the neighbours' positions in \a members
/// \param[out] nd one list per member: the neighbours' squared distances
PCL_SHAPE_MOTIF_EXPORT void
restrictNeighbourhoods (const PointNeighbourhoods& neighbourhoods, const pcl::Indices& members, double radius,
                        std::vector<pcl::Indices>& nn, std::vector<std::vector<float>>& nd);

} // namespace shape_motif
} // namespace pcl
