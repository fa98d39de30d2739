#pragma once

#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <limits>
#include <vector>

namespace pcl
{
namespace shape_motif
{
template <typename PointT, typename PointNT>
bool
SegmentRefinement<PointT, PointNT>::refine (const SegmentGraph& input, SegmentGraph& output)
{
  output.clear ();
  merges_ = 0;
  used_normals_.clear ();
  const std::string name = getClassName ();
  if (!input_ || input_->empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] Input cloud is missing or empty.\n", name.c_str ());
    return false;
  }
  if (input.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] Segment graph is empty.\n", name.c_str ());
    return false;
  }
  std::string why;
  if (!validateRefinementParameters (params_, &why))
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] Invalid parameters: %s.\n", name.c_str (), why.c_str ());
    return false;
  }
  if (normals_ && normals_->size () != input_->size ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] %zu normals given for %zu points.\n", name.c_str (), normals_->size (),
               input_->size ());
    return false;
  }
  if (!normals_ && !(normal_radius_ > 0.f))
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] Normal radius must be > 0.\n", name.c_str ());
    return false;
  }
  if (!this->initCompute ())
  {
    PCL_ERROR ("[pcl::shape_motif::%s::refine] initCompute failed.\n", name.c_str ());
    return false;
  }
  const std::size_t n = input_->size ();
  for (const auto idx : *indices_)
    if (idx < 0 || static_cast<std::size_t> (idx) >= n)
    {
      PCL_ERROR ("[pcl::shape_motif::%s::refine] Index %d out of range [0, %zu).\n", name.c_str (),
                 static_cast<int> (idx), n);
      this->deinitCompute ();
      return false;
    }
  bool have_borders = true;
  for (std::uint32_t s = 0; s < input.size (); ++s)
    for (const auto idx : input.segment (s))
      if (idx < 0 || static_cast<std::size_t> (idx) >= n)
      {
        PCL_ERROR ("[pcl::shape_motif::%s::refine] Segment %u holds index %d out of range [0, %zu).\n", name.c_str (),
                   s, static_cast<int> (idx), n);
        this->deinitCompute ();
        return false;
      }
  for (auto [it, end] = boost::edges (input.graph ()); it != end; ++it)
    if (input.graph ()[*it].border_u.empty () || input.graph ()[*it].border_v.empty ())
      have_borders = false;

  // Normals: given, or PCL's NormalEstimation over the indices with the search method.
  if (normals_)
  {
    pcl::copyPointCloud (*normals_, used_normals_); // normal_x/y/z and curvature, index for index
    used_normals_.is_dense = false;
  }
  else
  {
    pcl::NormalEstimation<PointT, pcl::Normal> ne;
    ne.setInputCloud (input_);
    ne.setIndices (indices_);
    ne.setSearchMethod (tree_ ? tree_ : KdTreePtr (new pcl::search::KdTree<PointT>));
    ne.setRadiusSearch (normal_radius_);
    pcl::PointCloud<pcl::Normal> sub;
    ne.compute (sub);
    const float nan = std::numeric_limits<float>::quiet_NaN ();
    pcl::Normal invalid;
    invalid.normal_x = invalid.normal_y = invalid.normal_z = invalid.curvature = nan;
    used_normals_.assign (n, invalid);
    if (sub.size () == indices_->size ())
      for (std::size_t k = 0; k < indices_->size (); ++k)
        used_normals_[(*indices_)[k]] = sub[k];
  }

  // Restrict to the indices (or re-derive borders) by rebuilding the graph.
  const SegmentGraph* graph = &input;
  SegmentGraph rebuilt;
  if (this->use_indices_ || !have_borders)
  {
    std::vector<char> keep (n, this->use_indices_ ? 0 : 1);
    for (const auto idx : *indices_)
      keep[idx] = 1;
    std::vector<pcl::Indices> segments;
    for (std::uint32_t s = 0; s < input.size (); ++s)
    {
      pcl::Indices seg;
      for (const auto idx : input.segment (s))
        if (keep[idx] && pcl::isFinite ((*input_)[idx]))
          seg.push_back (idx);
      if (!seg.empty ())
        segments.push_back (std::move (seg));
    }
    if (segments.empty () || !buildSegmentGraph (*input_, segments, contact_radius_, rebuilt))
    {
      PCL_ERROR ("[pcl::shape_motif::%s::refine] No valid segment point inside the indices.\n", name.c_str ());
      this->deinitCompute ();
      return false;
    }
    graph = &rebuilt;
  }

  const bool ok = refineSegmentGraph (used_normals_, *graph, params_, output, &merges_);
  this->deinitCompute ();
  if (!ok)
    PCL_ERROR ("[pcl::shape_motif::%s::refine] Refinement failed (see above).\n", name.c_str ());
  return ok;
}

} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_SegmentRefinement(T, NT)                                                                       \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::SegmentRefinement<T, NT>;
