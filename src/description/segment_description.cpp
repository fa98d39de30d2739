#include <pcl_shape_motif/segment_description.h>

#include <cmath>

namespace pcl
{
namespace shape_motif
{
bool
normalizeHistogram (const float* histogram, Description& out)
{
  double sum = 0.0;
  out.setZero ();
  for (std::size_t d = 0; d < kFpfhBins; ++d)
  {
    const double v = histogram[d];
    if (!std::isfinite (v) || v < 0.0)
      return false;
    out[static_cast<Eigen::Index> (d)] = v;
    sum += v;
  }
  if (!(sum > 0.0))
    return false;
  out /= sum;
  return true;
}
} // namespace shape_motif
} // namespace pcl

#include <pcl_shape_motif/impl/segment_description.hpp>

#include <pcl/common/io.h>

// The explicit instantiations come before any use of the class below, which
// would instantiate it implicitly first, and its members would not be exported.
#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>

PCL_INSTANTIATE (SegmentDescriptionEstimation, PCL_SHAPE_MOTIF_POINT_TYPES)
#endif

namespace pcl
{
namespace shape_motif
{
bool
computeFPFHFromNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::PointCloud<pcl::Normal>& normals,
                               const PointNeighbourhoods& neighbourhoods, const pcl::Indices& members, double radius,
                               unsigned int threads, pcl::PointCloud<pcl::FPFHSignature33>& fpfh)
{
  fpfh.clear ();
  const char* name = "[pcl::shape_motif::computeFPFHFromNeighbourhoods]";
  if (!(radius > 0.0) || !neighbourhoods.covers (radius, cloud.size ()) || normals.size () != cloud.size ())
  {
    PCL_ERROR ("%s Neighbourhoods of radius >= %g and one normal for each of the %zu points are needed.\n", name,
               radius, cloud.size ());
    return false;
  }
  for (std::size_t k = 0; k < members.size (); ++k)
    if (members[k] < 0 || static_cast<std::size_t> (members[k]) >= cloud.size () ||
        (k > 0 && members[k] <= members[k - 1]))
    {
      PCL_ERROR ("%s The members must be ascending, unique indices of the cloud.\n", name);
      return false;
    }
  pcl::PointCloud<pcl::PointXYZ> surface;
  pcl::PointCloud<pcl::Normal> surface_normals;
  pcl::copyPointCloud (cloud, members, surface);
  pcl::copyPointCloud (normals, members, surface_normals);
  std::vector<pcl::Indices> nn;
  std::vector<std::vector<float>> nd;
  restrictNeighbourhoods (neighbourhoods, members, radius, nn, nd);
  SegmentDescriptionEstimation<pcl::PointXYZ, pcl::Normal>::computeFPFHFromNeighbourLists (surface, surface_normals, nn,
                                                                                           nd, threads, fpfh);
  return true;
}
} // namespace shape_motif
} // namespace pcl
