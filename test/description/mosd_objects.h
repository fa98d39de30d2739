#pragma once
// Test/measurement helper: mOSD learn objects with ground-truth segments
// (each distinct part label = one segment), while the segmentation stage is
// developed separately. (The synthetic planar / curved segments are in
// test/common/test_shapes.h.)

#include <pcl_shape_motif/labeled_scene.h>
#include <pcl_shape_motif/segment_graph.h>

#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace test
{
enum Category : std::uint32_t
{
  kBox = 0,
  kCan = 1
};

struct SegmentedObject
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  SegmentGraph::Ptr graph;
  std::uint32_t category = 0;
  std::string name;
};

/// Positions (into \a indices) of one point per voxel of size \a leaf: the
/// lowest-index point of each occupied voxel, in ascending order.
template <typename PointT>
inline std::vector<std::size_t>
voxelPick (const pcl::PointCloud<PointT>& cloud, const pcl::Indices& indices, double leaf)
{
  std::map<std::tuple<long, long, long>, std::size_t> first;
  for (std::size_t k = 0; k < indices.size (); ++k)
  {
    const auto& p = cloud[indices[k]];
    const auto key =
        std::make_tuple (static_cast<long> (std::floor (p.x / leaf)), static_cast<long> (std::floor (p.y / leaf)),
                         static_cast<long> (std::floor (p.z / leaf)));
    first.emplace (key, k);
  }
  std::vector<std::size_t> out;
  out.reserve (first.size ());
  for (const auto& kv : first)
    out.push_back (kv.second);
  std::sort (out.begin (), out.end ());
  return out;
}

/// Adjacency by contact: segments u, v are adjacent if a point of u has a
/// point of v within \a contact_radius.
inline void
addContactEdges (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, SegmentGraph& graph, double contact_radius)
{
  const auto labels = graph.labels (cloud->size ());
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  pcl::Indices nn;
  std::vector<float> d2;
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    if (labels[i] < 0)
      continue;
    tree.radiusSearch ((*cloud)[i], contact_radius, nn, d2);
    for (const auto j : nn)
      if (labels[j] >= 0 && labels[j] != labels[i] && !graph.adjacent (labels[i], labels[j]))
        graph.addEdge (static_cast<std::uint32_t> (labels[i]), static_cast<std::uint32_t> (labels[j]));
  }
}

/// Ground-truth segmented object: voxel-downsampled object points, one
/// segment per part label (segments with fewer than \a min_segment_points
/// points after downsampling are dropped), contact adjacency.
inline SegmentedObject
groundTruthObject (const pcl::PointCloud<pcl::PointXYZRGBL>& scene, const LabeledObject& object, double leaf,
                   double contact_radius, std::size_t min_segment_points)
{
  SegmentedObject out;
  out.cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  out.graph = std::make_shared<SegmentGraph> ();
  std::map<std::uint32_t, pcl::Indices> parts;
  for (const auto k : voxelPick (scene, object.indices, leaf))
  {
    const auto& p = scene[object.indices[k]];
    parts[object.part_labels[k]].push_back (static_cast<pcl::index_t> (out.cloud->size ()));
    out.cloud->push_back (pcl::PointXYZ (p.x, p.y, p.z));
  }
  for (auto& kv : parts)
    if (kv.second.size () >= min_segment_points)
      out.graph->addSegment (std::move (kv.second));
  addContactEdges (out.cloud, *out.graph, contact_radius);
  return out;
}

/// Object segmented by pcl::RegionGrowing (the mOSD part labels give one part
/// for most objects, so they cannot stand in for the segmentation stage):
/// voxel-downsampled object points, normals with radius \a normal_radius,
/// smoothness threshold \a smoothness_deg, regions of at least
/// \a min_segment_points points, contact adjacency. The normals are returned
/// in \a normals (one per cloud point) so that they can be reused.
inline SegmentedObject
regionGrowingObject (const pcl::PointCloud<pcl::PointXYZRGBL>& scene, const LabeledObject& object, double leaf,
                     double contact_radius, std::size_t min_segment_points, double normal_radius, double smoothness_deg,
                     pcl::PointCloud<pcl::Normal>::Ptr normals = nullptr)
{
  SegmentedObject out;
  out.cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  out.graph = std::make_shared<SegmentGraph> ();
  for (const auto k : voxelPick (scene, object.indices, leaf))
  {
    const auto& p = scene[object.indices[k]];
    out.cloud->push_back (pcl::PointXYZ (p.x, p.y, p.z));
  }
  if (!normals)
    normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>> ();
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne (1);
  ne.setInputCloud (out.cloud);
  ne.setSearchMethod (tree);
  ne.setRadiusSearch (normal_radius);
  ne.compute (*normals);
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud (out.cloud);
  rg.setInputNormals (normals);
  rg.setSearchMethod (tree);
  rg.setNumberOfNeighbours (20);
  rg.setMinClusterSize (static_cast<pcl::uindex_t> (min_segment_points));
  rg.setSmoothnessThreshold (static_cast<float> (smoothness_deg * M_PI / 180.0));
  rg.setCurvatureThreshold (0.05f);
  std::vector<pcl::PointIndices> clusters;
  rg.extract (clusters);
  for (auto& c : clusters)
    out.graph->addSegment (std::move (c.indices));
  addContactEdges (out.cloud, *out.graph, contact_radius);
  return out;
}

/// Category of a learn scene (box 0-24, can 33-44); -1 for the mixed scenes.
inline int
sceneCategory (int scene)
{
  if (scene >= 0 && scene <= 24)
    return kBox;
  if (scene >= 33 && scene <= 44)
    return kCan;
  return -1;
}

/// Objects of the given learn scenes (5 mm voxels, 1 cm contact), segmented by
/// region growing (normals r = 1.5 cm, 6 degrees, >= 30 points), or by the
/// ground-truth part labels when \a ground_truth_parts.
inline std::vector<SegmentedObject>
loadMosdObjects (const std::string& dir, const std::vector<int>& scenes, bool ground_truth_parts = false,
                 double leaf = 0.005, double contact_radius = 0.01, std::size_t min_segment_points = 30)
{
  std::vector<SegmentedObject> out;
  for (const int s : scenes)
  {
    const int category = sceneCategory (s);
    if (category < 0)
      continue;
    pcl::PointCloud<pcl::PointXYZRGBL> scene;
    const std::string path = dir + "/learn" + std::to_string (s) + ".pcd";
    if (!loadLabeledScene (path, scene))
      continue;
    for (const auto& obj : extractLabeledObjects (scene))
    {
      auto so = ground_truth_parts
                    ? groundTruthObject (scene, obj, leaf, contact_radius, min_segment_points)
                    : regionGrowingObject (scene, obj, leaf, contact_radius, min_segment_points, 0.015, 6.0);
      so.category = static_cast<std::uint32_t> (category);
      so.name = "learn" + std::to_string (s) + "/" + std::to_string (obj.id);
      if (!so.graph->empty ())
        out.push_back (std::move (so));
    }
  }
  return out;
}

/// Geometric label of a segment: planar if the RMS distance of its points to
/// their least-squares plane is below \a rms (m). Independent of the category
/// (a can's top is planar).
inline bool
isPlanarSegment (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& idx, double rms = 0.002)
{
  Eigen::Matrix3f cov;
  Eigen::Vector4f centroid;
  if (pcl::computeMeanAndCovarianceMatrix (cloud, idx, cov, centroid) < 3)
    return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> es (cov);
  return std::sqrt (std::max (0.0f, es.eigenvalues ()[0])) < rms;
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
