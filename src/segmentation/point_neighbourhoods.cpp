#include <pcl_shape_motif/point_neighbourhoods.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
bool
computePointNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double radius,
                            PointNeighbourhoods& out)
{
  out.clear ();
  if (!cloud || cloud->empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::computePointNeighbourhoods] The cloud is missing or empty.\n");
    return false;
  }
  if (!(std::isfinite (radius) && radius > 0.0))
  {
    PCL_ERROR ("[pcl::shape_motif::computePointNeighbourhoods] The radius must be finite and > 0 (got %g).\n", radius);
    return false;
  }
  pcl::search::KdTree<pcl::PointXYZ> tree; // sorted, like the trees of the PCL features
  tree.setInputCloud (cloud);
  const std::size_t n = cloud->size ();
  out.indices.resize (n);
  out.sqr_distances.resize (n);
  for (std::size_t i = 0; i < n; ++i)
    if (pcl::isFinite ((*cloud)[i]))
      tree.radiusSearch ((*cloud)[i], radius, out.indices[i], out.sqr_distances[i], 0);
  out.radius = radius;
  return true;
}

bool
computeNormalsFromNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                  const PointNeighbourhoods& neighbourhoods, double radius,
                                  pcl::PointCloud<pcl::Normal>& normals)
{
  normals.clear ();
  if (!neighbourhoods.covers (radius, cloud.size ()))
  {
    PCL_ERROR ("[pcl::shape_motif::computeNormalsFromNeighbourhoods] Neighbourhoods of radius %g for %zu points "
               "cannot give normals of radius %g for %zu points.\n",
               neighbourhoods.radius, neighbourhoods.size (), radius, cloud.size ());
    return false;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  const float bound = PointNeighbourhoods::sqrBound (radius);
  normals.resize (cloud.size ());
  normals.width = static_cast<std::uint32_t> (cloud.size ());
  normals.height = 1;
  normals.is_dense = true;
  // pcl::NormalEstimation's own per-point step (covariance, eigen33), on the
  // leading part of each sorted list: the neighbours a radius search returns.
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  // Oriented towards the sensor, as pcl::NormalEstimation does by default.
  const Eigen::Vector4f vp = cloud.sensor_origin_;
  pcl::Indices nn;
  for (std::size_t i = 0; i < cloud.size (); ++i)
  {
    auto& out = normals[i];
    const auto& idx = neighbourhoods.indices[i];
    const auto& d2 = neighbourhoods.sqr_distances[i];
    std::size_t m = 0;
    while (m < d2.size () && d2[m] < bound)
      ++m;
    nn.assign (idx.begin (), idx.begin () + static_cast<std::ptrdiff_t> (m));
    if (!pcl::isFinite (cloud[i]) || nn.empty () ||
        !ne.computePointNormal (cloud, nn, out.normal_x, out.normal_y, out.normal_z, out.curvature))
    {
      out.normal_x = out.normal_y = out.normal_z = out.curvature = nan;
      normals.is_dense = false;
      continue;
    }
    pcl::flipNormalTowardsViewpoint (cloud[i], vp.x (), vp.y (), vp.z (), out.normal_x, out.normal_y, out.normal_z);
  }
  return true;
}

void
restrictNeighbourhoods (const PointNeighbourhoods& cache, const pcl::Indices& members, double radius,
                        std::vector<pcl::Indices>& nn, std::vector<std::vector<float>>& nd)
{
  std::vector<int> position (cache.size (), -1);
  for (std::size_t k = 0; k < members.size (); ++k)
    position[static_cast<std::size_t> (members[k])] = static_cast<int> (k);
  const float bound = PointNeighbourhoods::sqrBound (radius);
  nn.assign (members.size (), pcl::Indices ());
  nd.assign (members.size (), std::vector<float> ());
  for (std::size_t k = 0; k < members.size (); ++k)
  {
    const auto& idx = cache.indices[static_cast<std::size_t> (members[k])];
    const auto& d2 = cache.sqr_distances[static_cast<std::size_t> (members[k])];
    nn[k].reserve (idx.size ());
    nd[k].reserve (idx.size ());
    for (std::size_t j = 0; j < idx.size () && d2[j] < bound; ++j)
    {
      const int p = position[static_cast<std::size_t> (idx[j])];
      if (p >= 0)
      {
        nn[k].push_back (p);
        nd[k].push_back (d2[j]);
      }
    }
  }
}
} // namespace shape_motif
} // namespace pcl
