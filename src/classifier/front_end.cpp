#include "classifier/front_end.h"

#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/voxel_grid.h>

#include <pcl/common/common.h> // pcl::getMinMax3D
#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
const char* const kClass = "[pcl::shape_motif::ShapeMotifModel::describe]";

/// Keeps the segments with a described point (the others would get no
/// word), re-indexed densely in order. The segment graph g^os is the one
/// adjacency: the object graph's is read from it again.
void
dropUndescribed (ObjectGraph& graph, SegmentGraph& segments)
{
  std::vector<std::uint32_t> kept;
  for (std::uint32_t s = 0; s < graph.size (); ++s)
    if (graph.point_counts[s] > 0)
      kept.push_back (s);
  if (kept.size () == graph.size ())
    return;
  segments = segments.subgraph (kept);
  ObjectGraph g;
  g.adjacency = segments.adjacencyLists ();
  g.scatter_weight = graph.scatter_weight;
  for (const auto s : kept)
  {
    g.description_sums.push_back (graph.description_sums[s]);
    g.point_counts.push_back (graph.point_counts[s]);
    if (s < graph.normal_scatter_sums.size ())
      g.normal_scatter_sums.push_back (graph.normal_scatter_sums[s]);
  }
  if (graph.describe_union)
    // Literal unions index the segments as they were described.
    g.describe_union = [old = std::move (graph.describe_union), kept] (const std::vector<std::uint32_t>& segs,
                                                                       Description& out) {
      std::vector<std::uint32_t> ids;
      ids.reserve (segs.size ());
      for (const auto s : segs)
      {
        if (s >= kept.size ())
          return false;
        ids.push_back (kept[s]);
      }
      return old (ids, out);
    };
  graph = std::move (g);
}

bool
hasFiniteNormal (const pcl::PointCloud<pcl::Normal>& normals)
{
  return std::any_of (normals.begin (), normals.end (), [] (const pcl::Normal& n) {
    return std::isfinite (n.normal_x) && std::isfinite (n.normal_y) && std::isfinite (n.normal_z);
  });
}

std::string
noFiniteNormal (std::size_t points, bool given, float normal_radius)
{
  if (given)
    return formatMessage ("None of the object candidate's given normals is finite (%zu points after the voxel grid).",
                          points);
  return formatMessage ("No point of the object candidate has a finite normal (%zu points after the voxel grid, "
                        "normal radius %.4f m).",
                        points, static_cast<double> (normal_radius));
}
} // namespace

std::string
formatMessage (const char* format, ...)
{
  va_list args;
  va_start (args, format);
  va_list copy;
  va_copy (copy, args);
  const int n = std::vsnprintf (nullptr, 0, format, copy);
  va_end (copy);
  std::string text (n > 0 ? static_cast<std::size_t> (n) : 0u, '\0');
  if (n > 0)
    std::vsnprintf (&text[0], text.size () + 1, format, args);
  va_end (args);
  return text;
}

bool
reportFailure (const char* prefix, const std::string& why, std::string* error)
{
  if (error)
    *error = why;
  PCL_ERROR ("%s %s\n", prefix, why.c_str ());
  return false;
}

bool
sampleCandidate (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::PointCloud<pcl::Normal>* normals,
                 const std::vector<std::uint32_t>* labels, float leaf, unsigned point_budget, SampledCandidate& out,
                 std::string* error)
{
  out = SampledCandidate ();
  pcl::PointCloud<pcl::PointXYZ> finite;
  pcl::PointCloud<pcl::Normal> finite_normals;
  std::vector<std::uint32_t> finite_labels;
  finite.reserve (cloud.size ());
  // Everything is described in the sensor's frame, where the training scans
  // are: the normals face the sensor and the grids (this voxel grid, the
  // over-segmentation's seeds) follow its axes, whatever the caller's frame.
  if (!cloud.sensor_origin_.head<3> ().allFinite () || !cloud.sensor_orientation_.coeffs ().allFinite () ||
      cloud.sensor_orientation_.norm () < 1e-6f)
    return reportFailure (kClass,
                          "The object candidate's sensor pose (sensor_origin_, sensor_orientation_) is not finite or "
                          "its rotation is zero.",
                          error);
  out.sensor_pose = Eigen::Translation3f (cloud.sensor_origin_.head<3> ()) * cloud.sensor_orientation_.normalized ();
  const bool moved = !out.sensor_pose.matrix ().isIdentity (0.f);
  const Eigen::Affine3f to_sensor = out.sensor_pose.inverse (Eigen::Isometry);
  for (std::size_t i = 0; i < cloud.size (); ++i)
  {
    const auto& p = cloud[i];
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      continue;
    finite.push_back (p);
    if (moved)
      finite.back ().getVector3fMap () = to_sensor * p.getVector3fMap ();
    if (normals)
    {
      finite_normals.push_back ((*normals)[i]);
      if (moved)
        finite_normals.back ().getNormalVector3fMap () = to_sensor.linear () * (*normals)[i].getNormalVector3fMap ();
    }
    if (labels)
      finite_labels.push_back ((*labels)[i]);
  }
  if (finite.empty ())
    return reportFailure (
        kClass,
        formatMessage ("The object candidate has no point with a finite position (%zu points, all NaN or infinite).",
                       cloud.size ()),
        error);
  if (finite.size () < 3)
    return reportFailure (kClass,
                          formatMessage ("The object candidate has only %zu point%s with a finite position (of %zu "
                                         "points); at least 3 are needed.",
                                         finite.size (), finite.size () == 1 ? "" : "s", cloud.size ()),
                          error);
  const std::size_t finite_points = finite.size ();
  out.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  out.normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  float used_leaf = leaf;
  if (leaf > 0.f)
  {
    // A surface's point count falls with the square of the leaf. Beyond the
    // candidate's extent every segment label is one voxel: the budget
    // cannot be met (more labels than points allowed), the grid stays. The
    // extent is only needed, and computed, once the first grid is over.
    float extent = -1.f;
    for (;;)
    {
      voxelGrid (finite, normals ? &finite_normals : nullptr, labels ? &finite_labels : nullptr, used_leaf, *out.cloud,
                 normals ? out.normals.get () : nullptr, labels ? &out.labels : nullptr);
      if (point_budget == 0 || out.cloud->size () <= point_budget)
        break;
      if (extent < 0.f)
      {
        Eigen::Vector4f lo, hi;
        pcl::getMinMax3D (finite, lo, hi);
        extent = (hi - lo).head<3> ().norm ();
      }
      if (used_leaf > extent)
        break;
      const auto over = static_cast<float> (out.cloud->size ()) / static_cast<float> (point_budget);
      used_leaf *= std::max (1.1f, std::sqrt (over));
    }
    if (used_leaf > leaf)
      PCL_DEBUG ("%s %zu finite points over the budget of %u: gridded with a %.4f m leaf instead of %.4f m.\n", kClass,
                 finite.size (), point_budget, used_leaf, leaf);
  }
  else
  {
    *out.cloud = std::move (finite);
    *out.normals = std::move (finite_normals);
    out.labels = std::move (finite_labels);
  }
  if (out.cloud->size () < 3)
    return reportFailure (kClass,
                          formatMessage ("Only %zu point%s of the object candidate remain%s after the %.4f m voxel "
                                         "grid (of %zu points with a finite position); at least 3 are needed.",
                                         out.cloud->size (), out.cloud->size () == 1 ? "" : "s",
                                         out.cloud->size () == 1 ? "s" : "", static_cast<double> (used_leaf),
                                         finite_points),
                          error);
  return true;
}

bool
segmentCandidate (SampledCandidate& sampled, const PointNeighbourhoods::ConstPtr& neighbourhoods,
                  const ObjectSegmentationParameters& params, ObjectDescription& out,
                  pcl::PointCloud<pcl::Normal>::Ptr& used_normals, std::string* error)
{
  // Normals once, here (timed apart); the over-segmentation, Alg. 1 and the
  // descriptions all use them. The same numbers as pcl::NormalEstimation on
  // the (dense) downsampled cloud.
  pcl::PointCloud<pcl::Normal>::Ptr normals = sampled.normals;
  const bool given = !normals->empty ();
  if (!given)
  {
    ScopedTimer timer (out.timings.normals_ms);
    if (!computeNormalsFromNeighbourhoods (*sampled.cloud, *neighbourhoods, params.normal_radius, *normals))
      return reportFailure (kClass, "The normals of the object candidate could not be computed.", error);
  }
  // The over-segmentation needs a point with a finite normal; said here, with
  // the numbers, rather than by the over-segmentation.
  if (!hasFiniteNormal (*normals))
    return reportFailure (kClass, noFiniteNormal (sampled.cloud->size (), given, params.normal_radius), error);
  ObjectSegmentation seg;
  if (!segmentObjectCandidate<pcl::PointXYZ> (sampled.cloud, nullptr, normals, neighbourhoods, params, seg))
    return reportFailure (
        kClass,
        formatMessage ("The over-segmentation or the refinement of the object candidate (%zu points after the voxel "
                       "grid) failed.",
                       sampled.cloud->size ()),
        error);
  out.patches = seg.patches.size ();
  out.segments = std::move (seg.segments);
  out.timings.over_segmentation_ms = seg.over_segmentation_ms;
  out.timings.segmentation_ms = out.timings.normals_ms + seg.over_segmentation_ms;
  out.timings.refinement_ms = seg.refinement_ms;
  used_normals = std::make_shared<pcl::PointCloud<pcl::Normal>> (std::move (seg.normals));
  return true;
}

bool
segmentFromLabels (SampledCandidate& sampled, const PointNeighbourhoods::ConstPtr& neighbourhoods,
                   const ObjectSegmentationParameters& params, bool refine, ObjectDescription& out,
                   pcl::PointCloud<pcl::Normal>::Ptr& used_normals, std::string* error)
{
  SegmentGraph patch_graph;
  {
    ScopedTimer timer (out.timings.segmentation_ms);
    {
      ScopedTimer normals_timer (out.timings.normals_ms);
      used_normals = sampled.normals;
      if (used_normals->empty () &&
          !computeNormalsFromNeighbourhoods (*sampled.cloud, *neighbourhoods, params.normal_radius, *used_normals))
        return reportFailure (kClass, "The normals of the object candidate could not be computed.", error);
    }
    ScopedTimer graph_timer (out.timings.over_segmentation_ms);
    std::map<std::uint32_t, pcl::Indices> by_label;
    for (std::size_t i = 0; i < sampled.labels.size (); ++i)
      by_label[sampled.labels[i]].push_back (static_cast<pcl::index_t> (i));
    std::vector<pcl::Indices> patches;
    for (auto& kv : by_label)
      patches.push_back (std::move (kv.second));
    if (!buildSegmentGraph (*sampled.cloud, patches, params.contact_radius, neighbourhoods.get (), patch_graph))
      return reportFailure (kClass,
                            formatMessage ("The segment graph of the object candidate's %zu given segments could not "
                                           "be built.",
                                           patches.size ()),
                            error);
    out.patches = patch_graph.size ();
  }
  ScopedTimer timer (out.timings.refinement_ms);
  if (!refine)
  {
    out.segments = std::move (patch_graph);
    return true;
  }
  SegmentRefinement<pcl::PointXYZ, pcl::Normal> refinement;
  refinement.setInputCloud (sampled.cloud);
  refinement.setInputNormals (used_normals);
  refinement.setParameters (params.refinement);
  refinement.setContactRadius (params.contact_radius);
  if (!refinement.refine (patch_graph, out.segments))
    return reportFailure (
        kClass,
        formatMessage ("The refinement of the object candidate's %zu given segments failed.", patch_graph.size ()),
        error);
  return true;
}

bool
describeSegments (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                  const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                  const PointNeighbourhoods::ConstPtr& neighbourhoods, const ShapeMotifParameters& params,
                  ObjectDescription& out, std::string* error)
{
  ScopedTimer timer (out.timings.description_ms);
  SegmentDescriptionEstimation<pcl::PointXYZ, pcl::Normal> est;
  est.setInputCloud (cloud);
  est.setInputNormals (normals);
  est.setSegmentGraph (std::make_shared<const SegmentGraph> (out.segments));
  est.setNormalRadius (params.segmentation.normal_radius);
  est.setFPFHRadius (params.fpfh_radius);
  est.setNumberOfThreads (1);
  est.setLiteralUnions (params.literal_unions);
  est.setScatterWeight (params.scatter_weight);
  est.setInputNeighbourhoods (neighbourhoods);
  const std::size_t segments = out.segments.size ();
  if (!est.compute (out.graph))
    return reportFailure (
        kClass,
        formatMessage ("The descriptions of the object candidate's %zu segments could not be computed.", segments),
        error);
  out.timings.fpfh_ms += est.getFPFHTime ();
  dropUndescribed (out.graph, out.segments);
  if (out.graph.size () == 0)
    return reportFailure (kClass,
                          formatMessage ("None of the object candidate's %zu segments could be described (no point "
                                         "with a finite normal and FPFH).",
                                         segments),
                          error);
  return true;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
