#include <pcl_shape_motif/segment_description.h>

#include <cmath>

namespace pcl
{
namespace shape_motif
{
namespace internal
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
} // namespace internal
} // namespace shape_motif
} // namespace pcl

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/segment_description.hpp>
#include <pcl/impl/instantiate.hpp>

PCL_INSTANTIATE (SegmentDescriptionEstimation,
                 (pcl::PointXYZ) (pcl::PointXYZRGB) (pcl::PointXYZRGBA) (pcl::PointXYZRGBL) (pcl::PointNormal))
#endif
