#pragma once
/// \file object_description.h
/// ObjectDescription, an object candidate as the classifier's front end
/// (ShapeMotifModel::describe) describes it.

#include <pcl_shape_motif/object_graph.h>
#include <pcl_shape_motif/segment_graph.h>
#include <pcl_shape_motif/shape_motif_timings.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// One object candidate as the front end describes it.
struct ObjectDescription
{
  /// The downsampled cloud the segments index, in the candidate's frame
  /// (described in its sensor's frame: sensor_origin_ and
  /// sensor_orientation_ of the input, where the normals face the sensor).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Number of over-segmentation patches before Alg. 1.
  std::size_t patches = 0;
  /// Refined segments g^os.
  SegmentGraph segments;
  /// The symbolic graph g^o: adjacency, FPFH sums; words once assigned.
  ObjectGraph graph;
  /// Fingerprint of the dictionary whose words graph.words holds (0: none).
  /// A model classifying an object described by another model (another
  /// dictionary) re-assigns the words instead of trusting foreign ones.
  std::uint64_t words_dictionary = 0;
  /// PCA extents of \a cloud [m], largest first (the size the familiarity
  /// check compares with the training objects').
  Eigen::Vector3f extents = Eigen::Vector3f::Zero ();
  /// 5-95 % spans of \a cloud along its principal axes [m], largest first:
  /// the size, robust to stray points, the per-category size familiarity
  /// compares with the training objects of a category.
  Eigen::Vector3f central_extents = Eigen::Vector3f::Zero ();
  /// Whole-object shape distribution of \a cloud (ESF, 640 bins summing to
  /// 1), computed in the sensor's frame when the model's
  /// shape_distribution_weight is > 0; empty otherwise or for a degenerate
  /// cloud (the object is then classified by the ensemble alone).
  std::vector<float> shape_distribution;
  /// Stage timings [ms] of the front end; ShapeMotifModel::classify
  /// (ObjectDescription&, ShapeMotifResult&) adds the classification stages.
  ShapeMotifTimings timings;
};

} // namespace shape_motif
} // namespace pcl
