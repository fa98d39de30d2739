#pragma once

#include <pcl_shape_motif/candidate_extraction.h>

#include <pcl/console/print.h>

#include <cmath>
#include <memory>
#include <string>

namespace pcl
{
namespace shape_motif
{
template <typename PointT>
bool
CandidateExtraction<PointT>::extract (std::vector<pcl::PointIndices>& candidates)
{
  candidates.clear ();
  if (!input_)
  {
    PCL_ERROR ("[pcl::shape_motif::%s::extract] No input cloud.\n", getClassName ());
    return false;
  }
  std::string why;
  if (!validateCandidateParameters (params_, &why))
  {
    PCL_ERROR ("[pcl::shape_motif::%s::extract] %s\n", getClassName (), why.c_str ());
    return false;
  }
  const std::size_t n = input_->size ();
  // The x y z of every point, so that indices stay the caller's.
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  xyz->resize (n);
  for (std::size_t i = 0; i < n; ++i)
    xyz->points[i].getVector3fMap () = (*input_)[i].getVector3fMap ();
  pcl::Indices finite;
  auto keep = [&] (pcl::index_t i) {
    if (std::isfinite ((*xyz)[i].x) && std::isfinite ((*xyz)[i].y) && std::isfinite ((*xyz)[i].z))
      finite.push_back (i);
  };
  if (use_indices_ && indices_)
  {
    for (const auto i : *indices_)
    {
      if (i < 0 || static_cast<std::size_t> (i) >= n)
      {
        PCL_ERROR ("[pcl::shape_motif::%s::extract] Index %d is out of range (%zu points).\n", getClassName (),
                   static_cast<int> (i), n);
        return false;
      }
      keep (i);
    }
  }
  else
    for (std::size_t i = 0; i < n; ++i)
      keep (static_cast<pcl::index_t> (i));
  extractCandidates (xyz, finite, params_, input_->sensor_origin_.template head<3> (), candidates);
  return true;
}
} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_CandidateExtraction(T)                                                                         \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::CandidateExtraction<T>;
