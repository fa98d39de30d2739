#pragma once
/// \file front_end.h
/// The classifier's front end, one function per stage; ShapeMotifModel::describe
/// runs them in turn:
///   sampleCandidate      finite points, voxel grid
///   (neighbourhoods)     computePointNeighbourhoods, shared by all stages
///   segmentCandidate     normals, over-segmentation, Alg. 1
///   segmentFromLabels    or: the given labels as patches (+ Alg. 1)
///   describeSegments     per-point FPFH once, per-segment sums, graph g^o
/// Each stage reports its problem with PCL_ERROR (and, when asked, as one
/// sentence into an error string) and returns false, and adds its time to
/// ObjectDescription::timings. Internal (not installed).

#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/object_description.h>
#include <pcl_shape_motif/shape_motif_parameters.h>

#include <pcl/common/time.h> // pcl::StopWatch

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Adds the wall-clock milliseconds of its scope to \a total.
class ScopedTimer
{
public:
  explicit ScopedTimer (double& total) : total_ (total) {}
  ScopedTimer (const ScopedTimer&) = delete;
  ScopedTimer&
  operator= (const ScopedTimer&) = delete;
  ~ScopedTimer () { total_ += watch_.getTime (); }

private:
  double& total_;
  pcl::StopWatch watch_;
};

/// printf-style formatting into a string.
std::string
formatMessage (const char* format, ...)
#if defined(__GNUC__)
    __attribute__ ((format (printf, 1, 2)))
#endif
    ;

/// Reports a failure: PCL_ERROR ("<prefix> <why>\n") and \a why into
/// *\a error when given. \a why is one sentence, ending with a full stop.
/// Returns false.
bool
reportFailure (const char* prefix, const std::string& why, std::string* error);

/// A candidate after the first stage: its finite points on the voxel grid,
/// with the given normals and segment labels carried along.
struct SampledCandidate
{
  /// The points in the sensor's frame (the camera frame: sensor at the
  /// origin, looking along z), as the training scans are.
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Sensor frame -> the caller's frame (the input's sensor pose).
  Eigen::Affine3f sensor_pose = Eigen::Affine3f::Identity ();
  /// The given normals on the grid; empty when none were given.
  pcl::PointCloud<pcl::Normal>::Ptr normals;
  /// The given segment labels on the grid; empty when none were given.
  std::vector<std::uint32_t> labels;
};

/// Finite points of \a cloud (NaN points of organized clouds, sensor
/// dropouts removed), moved into the sensor's frame (\a cloud's
/// sensor_origin_ and sensor_orientation_, with the given normals), then
/// the voxel grid of \a leaf (0: none). When the
/// grid leaves more than \a point_budget (0: no budget), the leaf grows by
/// sqrt(points / point_budget), at least by 10 %, until they fit. \a normals
/// and \a labels are optional, one per point of \a cloud. On failure the
/// reason goes to PCL_ERROR and into *\a error when given.
bool
sampleCandidate (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::PointCloud<pcl::Normal>* normals,
                 const std::vector<std::uint32_t>* labels, float leaf, unsigned point_budget, SampledCandidate& out,
                 std::string* error = nullptr);

/// Normals (unless given), over-segmentation and Alg. 1 on the sampled
/// candidate: fills out.patches, out.segments and the segmentation timings;
/// \a used_normals are the normals the segments were grown on. Normals are
/// computed into sampled.normals when none were given.
bool
segmentCandidate (SampledCandidate& sampled, const PointNeighbourhoods::ConstPtr& neighbourhoods,
                  const ObjectSegmentationParameters& params, ObjectDescription& out,
                  pcl::PointCloud<pcl::Normal>::Ptr& used_normals, std::string* error = nullptr);

/// The given labels as over-segmentation patches, refined by Alg. 1 when
/// \a refine: fills out.patches, out.segments and the segmentation timings.
/// Normals are computed into sampled.normals when none were given.
bool
segmentFromLabels (SampledCandidate& sampled, const PointNeighbourhoods::ConstPtr& neighbourhoods,
                   const ObjectSegmentationParameters& params, bool refine, ObjectDescription& out,
                   pcl::PointCloud<pcl::Normal>::Ptr& used_normals, std::string* error = nullptr);

/// Per-point FPFH once and per-segment sums into out.graph; segments without
/// a described point are dropped from out.segments and out.graph alike.
bool
describeSegments (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                  const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                  const PointNeighbourhoods::ConstPtr& neighbourhoods, const ShapeMotifParameters& params,
                  ObjectDescription& out, std::string* error = nullptr);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
