#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/impl/over_segmentation.hpp>

#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <limits>
#include <map>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
void
computeNormals (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                const pcl::Indices& valid,
                float radius,
                pcl::PointCloud<pcl::Normal>& normals)
{
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  pcl::Normal invalid;
  invalid.normal_x = invalid.normal_y = invalid.normal_z = invalid.curvature = nan;
  normals.clear ();
  normals.assign (cloud->size (), invalid);
  normals.is_dense = false;
  if (valid.empty ())
    return;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (cloud);
  ne.setIndices (pcl::IndicesPtr (new pcl::Indices (valid)));
  ne.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch (radius);
  pcl::PointCloud<pcl::Normal> sub;
  ne.compute (sub);
  if (sub.size () != valid.size ())
    return;
  for (std::size_t k = 0; k < valid.size (); ++k)
    normals[valid[k]] = sub[k];
}

bool
regionGrowingPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                      const pcl::Indices& valid,
                      const OverSegmentationParameters& params,
                      std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  if (valid.empty ())
    return false;
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud (cloud);
  rg.setIndices (pcl::IndicesPtr (new pcl::Indices (valid)));
  // RegionGrowing 1.13 takes a non-const pointer but only reads the normals.
  rg.setInputNormals (std::const_pointer_cast<pcl::PointCloud<pcl::Normal>> (normals));
  rg.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
  rg.setNumberOfNeighbours (std::max (1u, params.rg_neighbours));
  rg.setSmoothnessThreshold (params.rg_smoothness_angle);
  rg.setCurvatureThreshold (params.rg_curvature_threshold);
  rg.setMinClusterSize (1);
  rg.setMaxClusterSize (std::numeric_limits<pcl::uindex_t>::max ());
  std::vector<pcl::PointIndices> clusters;
  rg.extract (clusters);
  for (auto& c : clusters)
    patches.push_back (std::move (c.indices));
  return !patches.empty ();
}

bool
supervoxelPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                   const pcl::Indices& valid,
                   const OverSegmentationParameters& params,
                   std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  if (valid.empty ())
    return false;
  // VCCS works on its whole input cloud: hand it the valid points only.
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr sub_normals (new pcl::PointCloud<pcl::Normal>);
  sub->reserve (valid.size ());
  sub_normals->reserve (valid.size ());
  for (const auto idx : valid)
  {
    sub->push_back ((*cloud)[idx]);
    sub_normals->push_back ((*normals)[idx]);
  }
  pcl::SupervoxelClustering<pcl::PointXYZ> vccs (params.sv_voxel_resolution, params.sv_seed_resolution);
  vccs.setUseSingleCameraTransform (false);
  vccs.setInputCloud (sub);
  vccs.setNormalCloud (sub_normals);
  vccs.setColorImportance (0.f);
  vccs.setSpatialImportance (params.sv_spatial_importance);
  vccs.setNormalImportance (params.sv_normal_importance);
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> clusters;
  vccs.extract (clusters);
  const auto labeled = vccs.getLabeledCloud ();
  if (!labeled || labeled->size () != sub->size ())
    return false;

  std::vector<std::uint32_t> label (sub->size (), 0);
  pcl::Indices labeled_idx;
  for (std::size_t k = 0; k < sub->size (); ++k)
  {
    label[k] = (*labeled)[k].label;
    if (label[k] != 0)
      labeled_idx.push_back (static_cast<pcl::index_t> (k));
  }
  if (labeled_idx.empty ())
  {
    // Too few points for a single seed: the whole candidate is one patch.
    patches.push_back (valid);
    return true;
  }
  if (labeled_idx.size () < sub->size ())
  {
    // Points VCCS left unlabeled join the patch of their nearest labeled point.
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setInputCloud (sub, pcl::IndicesPtr (new pcl::Indices (labeled_idx)));
    pcl::Indices nn (1);
    std::vector<float> d2 (1);
    std::vector<std::uint32_t> fixed = label;
    for (std::size_t k = 0; k < sub->size (); ++k)
      if (label[k] == 0 && tree.nearestKSearch ((*sub)[k], 1, nn, d2) == 1)
        fixed[k] = label[nn[0]];
    label.swap (fixed);
  }
  std::map<std::uint32_t, pcl::Indices> by_label;
  for (std::size_t k = 0; k < sub->size (); ++k)
    if (label[k] != 0)
      by_label[label[k]].push_back (valid[k]);
  for (auto& kv : by_label)
    patches.push_back (std::move (kv.second));
  return !patches.empty ();
}

void
canonicalizePatches (std::vector<pcl::Indices>& patches)
{
  patches.erase (std::remove_if (patches.begin (), patches.end (), [] (const pcl::Indices& p) { return p.empty (); }),
                 patches.end ());
  for (auto& p : patches)
    std::sort (p.begin (), p.end ());
  std::sort (patches.begin (), patches.end (),
             [] (const pcl::Indices& a, const pcl::Indices& b) { return a.front () < b.front (); });
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl

#ifndef PCL_NO_PRECOMPILE
#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE_PRODUCT (OverSegmentation,
                         ((pcl::PointXYZ)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)(pcl::PointXYZRGBL)(pcl::PointNormal))
                         ((pcl::Normal)(pcl::PointNormal)))
#endif
