#pragma once
// Internal helpers shared by the templates: copies of any PCL point / normal
// type into PointXYZ / pcl::Normal, index for index.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Copies x, y, z and normal_x/y/z/curvature of any PCL normal type.
template <typename PointNT>
void
copyNormals (const pcl::PointCloud<PointNT>& in, pcl::PointCloud<pcl::Normal>& out)
{
  out.resize (in.size ());
  for (std::size_t i = 0; i < in.size (); ++i)
  {
    out[i].normal_x = in[i].normal_x;
    out[i].normal_y = in[i].normal_y;
    out[i].normal_z = in[i].normal_z;
    out[i].curvature = in[i].curvature;
  }
  out.is_dense = false;
}

template <typename PointT>
pcl::PointCloud<pcl::PointXYZ>::Ptr
copyXYZ (const pcl::PointCloud<PointT>& in)
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr out (new pcl::PointCloud<pcl::PointXYZ>);
  out->resize (in.size ());
  for (std::size_t i = 0; i < in.size (); ++i)
    (*out)[i].getVector3fMap () = in[i].getVector3fMap ();
  out->is_dense = false; // let kd-trees skip NaN points
  out->header = in.header;
  out->sensor_origin_ = in.sensor_origin_; // normals face the sensor
  out->sensor_orientation_ = in.sensor_orientation_;
  return out;
}

inline bool
finiteNormal (const pcl::Normal& n)
{
  return std::isfinite (n.normal_x) && std::isfinite (n.normal_y) && std::isfinite (n.normal_z);
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
