#pragma once

#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_graph_builder.h>

#include <pcl/common/point_tests.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>

#include <algorithm>
#include <limits>

#include <cmath>

namespace pcl
{
namespace shape_motif
{

template <typename PointT, typename PointNT>
pcl::PointCloud<pcl::PointXYZ>::Ptr
OverSegmentation<PointT, PointNT>::copyXYZ (const pcl::PointCloud<PointT>& in)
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

template <typename PointT, typename PointNT>
bool
OverSegmentation<PointT, PointNT>::segment (std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  used_normals_.clear ();
  if (!input_ || input_->empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::segment] Input cloud is missing or empty.\n", getClassName ().c_str ());
    return false;
  }
  if (!(normal_radius_ > 0.f) || !(contact_radius_ > 0.f))
  {
    PCL_ERROR ("[pcl::shape_motif::%s::segment] Normal and contact radius must be > 0.\n", getClassName ().c_str ());
    return false;
  }
  if (normals_ && normals_->size () != input_->size ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::segment] %zu normals given for %zu points.\n", getClassName ().c_str (),
               normals_->size (), input_->size ());
    return false;
  }
  if (!this->initCompute ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::segment] initCompute failed.\n", getClassName ().c_str ());
    return false;
  }
  for (const auto idx : *indices_)
    if (idx < 0 || static_cast<std::size_t> (idx) >= input_->size ())
    {
      PCL_ERROR ("[pcl::shape_motif::%s::segment] Index %d out of range [0, %zu).\n", getClassName ().c_str (),
                 static_cast<int> (idx), input_->size ());
      this->deinitCompute ();
      return false;
    }

  xyz_ = copyXYZ (*input_);
  pcl::Indices finite;
  finite.reserve (indices_->size ());
  for (const auto idx : *indices_)
    if (pcl::isFinite ((*xyz_)[idx]))
      finite.push_back (idx);
  std::sort (finite.begin (), finite.end ());
  finite.erase (std::unique (finite.begin (), finite.end ()), finite.end ());

  if (normals_)
  {
    pcl::copyPointCloud (*normals_, used_normals_); // normal_x/y/z and curvature, index for index
    used_normals_.is_dense = false;
  }
  else if (!finite.empty ())
  {
    // The shared lists give pcl::NormalEstimation's normals when they cover
    // the whole (finite) cloud; for a subset of indices PCL's search surface
    // is still the whole cloud, so the lists apply too, and only the points
    // outside \a finite are reset to NaN.
    if (neighbourhoods_ && neighbourhoods_->covers (normal_radius_, xyz_->size ()) &&
        computeNormalsFromNeighbourhoods (*xyz_, *neighbourhoods_, normal_radius_, used_normals_))
    {
      std::vector<char> keep (xyz_->size (), 0);
      for (const auto idx : finite)
        keep[idx] = 1;
      const float nan = std::numeric_limits<float>::quiet_NaN ();
      for (std::size_t k = 0; k < used_normals_.size (); ++k)
        if (!keep[k])
          used_normals_[k].normal_x = used_normals_[k].normal_y = used_normals_[k].normal_z =
              used_normals_[k].curvature = nan;
      used_normals_.is_dense = false;
    }
    else
      computeNormals (xyz_, finite, normal_radius_, used_normals_);
  }

  pcl::Indices valid;
  valid.reserve (finite.size ());
  for (const auto idx : finite)
    if (pcl::isNormalFinite (used_normals_[idx]))
      valid.push_back (idx);
  if (valid.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::segment] No point with a finite position and normal.\n",
               getClassName ().c_str ());
    this->deinitCompute ();
    return false;
  }

  pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal> (used_normals_));
  const bool ok = applySegmentation (xyz_, normals, valid, patches);
  this->deinitCompute ();
  if (!ok)
  {
    patches.clear ();
    PCL_ERROR ("[pcl::shape_motif::%s::segment] Back-end produced no patches.\n", getClassName ().c_str ());
    return false;
  }
  canonicalizePatches (patches);
  return !patches.empty ();
}

template <typename PointT, typename PointNT>
bool
OverSegmentation<PointT, PointNT>::segment (SegmentGraph& graph)
{
  graph.clear ();
  std::vector<pcl::Indices> patches;
  if (!segment (patches))
    return false;
  return buildSegmentGraph (*xyz_, patches, contact_radius_, neighbourhoods_.get (), graph);
}

} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_OverSegmentation(T, NT)                                                                        \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::OverSegmentation<T, NT>;                                     \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::RegionGrowingOverSegmentation<T, NT>;                        \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::SupervoxelOverSegmentation<T, NT>;                           \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::SeededGrowingOverSegmentation<T, NT>;
