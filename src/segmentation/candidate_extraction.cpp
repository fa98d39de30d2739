// Object candidates of a scene: Euclidean clusters, each cut at concave
// joints by LCCP on supervoxels.
#include <pcl_shape_motif/candidate_extraction.h>
#include <pcl_shape_motif/impl/candidate_extraction.hpp>

#include "segmentation/part_joining.h"

#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <map>
#include <sstream>

namespace pcl
{
namespace shape_motif
{
bool
validateCandidateParameters (const CandidateExtractionParameters& p, std::string* why)
{
  std::ostringstream problem;
  if (!(p.cluster_tolerance > 0.0f))
    problem << "cluster_tolerance must be > 0 (got " << p.cluster_tolerance << ")";
  else if (p.min_points < 1 || p.max_points < p.min_points)
    problem << "need 1 <= min_points <= max_points (got " << p.min_points << " and " << p.max_points << ")";
  else if (p.method == CandidateMethod::CONVEXITY &&
           !(p.voxel_resolution > 0.0f && p.seed_resolution > p.voxel_resolution))
    problem << "need 0 < voxel_resolution < seed_resolution (got " << p.voxel_resolution << " and " << p.seed_resolution
            << ")";
  else if (!(p.concavity_tolerance >= 0.0f && p.concavity_tolerance <= 90.0f))
    problem << "concavity_tolerance must be in [0, 90] degrees (got " << p.concavity_tolerance << ")";
  else if (!(p.interior_min_hollowness > 0.0f && p.interior_min_hollowness <= 1.0f))
    problem << "interior_min_hollowness must be in (0, 1] (got " << p.interior_min_hollowness << ")";
  else if (!(p.interior_max_gap >= 0.0f && std::isfinite (p.interior_max_gap)))
    problem << "interior_max_gap must be >= 0 (got " << p.interior_max_gap << ")";
  else if (!(p.occlusion_max_gap >= 0.0f && std::isfinite (p.occlusion_max_gap)))
    problem << "occlusion_max_gap must be >= 0 (got " << p.occlusion_max_gap << ")";
  if (why)
    *why = problem.str ();
  return problem.str ().empty ();
}

namespace
{
/// The Euclidean clusters of \a indices, each sorted.
std::vector<pcl::Indices>
euclideanClusters (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& indices,
                   const CandidateExtractionParameters& p)
{
  std::vector<pcl::Indices> clusters;
  if (indices.size () < p.min_points)
    return clusters;
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ();
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance (p.cluster_tolerance);
  ec.setMinClusterSize (static_cast<pcl::uindex_t> (std::min<std::size_t> (p.min_points, 0xffffffffu)));
  ec.setMaxClusterSize (static_cast<pcl::uindex_t> (std::min<std::size_t> (p.max_points, 0xffffffffu)));
  ec.setSearchMethod (tree);
  ec.setInputCloud (cloud);
  ec.setIndices (std::make_shared<pcl::Indices> (indices));
  std::vector<pcl::PointIndices> found;
  ec.extract (found);
  for (auto& c : found)
  {
    std::sort (c.indices.begin (), c.indices.end ());
    clusters.push_back (std::move (c.indices));
  }
  return clusters;
}

/// \a cluster cut where its supervoxels meet concavely (LCCP), parts of any
/// size. Points in no supervoxel are left out.
std::vector<pcl::Indices>
convexParts (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& cluster,
             const CandidateExtractionParameters& p)
{
  auto part = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  part->reserve (cluster.size ());
  for (const auto i : cluster)
    part->push_back ((*cloud)[i]);
  pcl::SupervoxelClustering<pcl::PointXYZ> supervoxels (p.voxel_resolution, p.seed_resolution);
  supervoxels.setUseSingleCameraTransform (false);
  supervoxels.setInputCloud (part);
  supervoxels.setColorImportance (0.0f);
  supervoxels.setSpatialImportance (1.0f);
  supervoxels.setNormalImportance (4.0f);
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> clusters;
  supervoxels.extract (clusters);
  std::vector<pcl::Indices> parts;
  if (clusters.size () < 2)
  {
    parts.push_back (cluster);
    return parts;
  }
  std::multimap<std::uint32_t, std::uint32_t> adjacency;
  supervoxels.getSupervoxelAdjacency (adjacency);
  pcl::LCCPSegmentation<pcl::PointXYZ> lccp;
  lccp.setConcavityToleranceThreshold (p.concavity_tolerance);
  lccp.setSanityCheck (false);
  lccp.setKFactor (p.k_factor);
  lccp.setSmoothnessCheck (false, p.voxel_resolution, p.seed_resolution);
  lccp.setMinSegmentSize (p.min_segment_supervoxels);
  lccp.setInputSupervoxels (clusters, adjacency);
  lccp.segment ();
  // The labelled points of the supervoxels (one per input point, in input
  // order; label 0: in no supervoxel), relabelled with LCCP's segments.
  pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = supervoxels.getLabeledCloud ();
  lccp.relabelCloud (*labelled);
  std::map<std::uint32_t, pcl::Indices> by_label;
  for (std::size_t k = 0; k < labelled->size () && k < cluster.size (); ++k)
    if ((*labelled)[k].label != 0)
      by_label[(*labelled)[k].label].push_back (cluster[k]);
  for (auto& [label, indices] : by_label)
    parts.push_back (std::move (indices));
  return parts;
}

} // namespace

void
extractCandidates (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& indices,
                   const CandidateExtractionParameters& params, const Eigen::Vector3f& sensor,
                   std::vector<pcl::PointIndices>& candidates)
{
  candidates.clear ();
  std::vector<pcl::Indices> clusters = euclideanClusters (cloud, indices, params);
  std::vector<pcl::Indices> parts;
  for (auto& cluster : clusters)
  {
    if (params.method == CandidateMethod::EUCLIDEAN)
    {
      parts.push_back (std::move (cluster));
      continue;
    }
    for (auto& part : convexParts (cloud, cluster, params))
      parts.push_back (std::move (part));
  }
  // A fixed order: largest first, then by first index.
  auto order = [&parts] {
    std::sort (parts.begin (), parts.end (), [] (const pcl::Indices& a, const pcl::Indices& b) {
      return a.size () != b.size () ? a.size () > b.size () : a.front () < b.front ();
    });
  };
  order ();
  if ((params.merge_interiors || params.merge_occluded) && parts.size () > 1)
  {
    parts = internal::joinObjectParts (cloud, std::move (parts), params, sensor);
    order ();
  }
  for (auto& part : parts)
  {
    if (part.size () < params.min_points)
      continue;
    pcl::PointIndices c;
    c.indices = std::move (part);
    candidates.push_back (std::move (c));
  }
}
} // namespace shape_motif
} // namespace pcl

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE (CandidateExtraction, PCL_SHAPE_MOTIF_POINT_TYPES)
#endif
