#pragma once

#include <pcl_shape_motif/object_segmentation.h>
// Only the declarations: the class templates come precompiled from the
// library (or from their own impl headers under PCL_NO_PRECOMPILE).
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl/console/print.h>

#include <chrono>
#include <memory>

namespace pcl
{
namespace shape_motif
{
template <typename PointT>
bool
segmentObjectCandidate (const typename pcl::PointCloud<PointT>::ConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                        const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                        const ObjectSegmentationParameters& params, ObjectSegmentation& result)
{
  return segmentObjectCandidate<PointT> (cloud, indices, normals, nullptr, params, result);
}

template <typename PointT>
bool
segmentObjectCandidate (const typename pcl::PointCloud<PointT>::ConstPtr& cloud, const pcl::IndicesConstPtr& indices,
                        const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                        const PointNeighbourhoods::ConstPtr& neighbourhoods, const ObjectSegmentationParameters& params,
                        ObjectSegmentation& result)
{
  using Clock = std::chrono::steady_clock;
  result = ObjectSegmentation ();
  std::unique_ptr<OverSegmentation<PointT, pcl::Normal>> over;
  if (params.method == OverSegmentationMethod::REGION_GROWING)
    over.reset (new RegionGrowingOverSegmentation<PointT, pcl::Normal>);
  else if (params.method == OverSegmentationMethod::SEEDED_GROWING)
    over.reset (new SeededGrowingOverSegmentation<PointT, pcl::Normal>);
  else
    over.reset (new SupervoxelOverSegmentation<PointT, pcl::Normal>);
  over->setInputCloud (cloud);
  if (indices)
    over->setIndices (indices);
  if (normals)
    over->setInputNormals (normals);
  if (neighbourhoods)
    over->setInputNeighbourhoods (neighbourhoods);
  over->setNormalRadius (params.normal_radius);
  over->setContactRadius (params.contact_radius);
  over->setParameters (params.over_segmentation);
  const auto t0 = Clock::now ();
  if (!over->segment (result.patches))
  {
    PCL_ERROR ("[pcl::shape_motif::segmentObjectCandidate] Over-segmentation failed.\n");
    result = ObjectSegmentation ();
    return false;
  }
  result.normals = over->getUsedNormals ();
  const auto t1 = Clock::now ();

  SegmentRefinement<PointT, pcl::Normal> refinement;
  refinement.setInputCloud (cloud);
  refinement.setInputNormals (
      pcl::PointCloud<pcl::Normal>::ConstPtr (&result.normals, [] (const pcl::PointCloud<pcl::Normal>*) {}));
  refinement.setParameters (params.refinement);
  refinement.setContactRadius (params.contact_radius);
  const bool ok = refinement.refine (result.patches, result.segments);
  const auto t2 = Clock::now ();
  if (!ok)
  {
    PCL_ERROR ("[pcl::shape_motif::segmentObjectCandidate] Refinement failed.\n");
    result = ObjectSegmentation ();
    return false;
  }
  result.merges = refinement.getNumberOfMerges ();
  result.over_segmentation_ms = std::chrono::duration<double, std::milli> (t1 - t0).count ();
  result.refinement_ms = std::chrono::duration<double, std::milli> (t2 - t1).count ();
  return true;
}
} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_segmentObjectCandidate(T)                                                                      \
  template PCL_SHAPE_MOTIF_EXPORT bool pcl::shape_motif::segmentObjectCandidate<T> (                                   \
      const pcl::PointCloud<T>::ConstPtr&, const pcl::IndicesConstPtr&, const pcl::PointCloud<pcl::Normal>::ConstPtr&, \
      const pcl::shape_motif::ObjectSegmentationParameters&, pcl::shape_motif::ObjectSegmentation&);                   \
  template PCL_SHAPE_MOTIF_EXPORT bool pcl::shape_motif::segmentObjectCandidate<T> (                                   \
      const pcl::PointCloud<T>::ConstPtr&, const pcl::IndicesConstPtr&, const pcl::PointCloud<pcl::Normal>::ConstPtr&, \
      const pcl::shape_motif::PointNeighbourhoods::ConstPtr&, const pcl::shape_motif::ObjectSegmentationParameters&,   \
      pcl::shape_motif::ObjectSegmentation&);
