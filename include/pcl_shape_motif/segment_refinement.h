#pragma once
/// \file segment_refinement.h
/// SegmentRefinement: the paper's Alg. 1 ("Segment Refinement", section
/// "Object Instance Representation") on a segment adjacency graph g^os.
///
///   repeat
///     sort the edges ascending by the size of the smaller of their two segments
///     walk them; at the first edge with sigma(mu_i, mu_j) < theta merge the two
///     segments (the larger one's id survives), update g^os, restart
///   until a pass merges nothing
///
/// sigma. The paper calls sigma a "bounded cosine similarity" yet merges when
/// sigma < theta, so sigma is used as a distance:
///     sigma = (1 - mu_i . mu_j / (|mu_i| |mu_j|)) / 2   in [0, 1]
/// (0: parallel mean normals, 0.5: perpendicular, 1: opposite; theta = 0.3
/// merges below ~66 deg). theta = 0 never merges. Normals must be oriented
/// consistently (e.g. towards the viewpoint, as pcl::NormalEstimation does).
///
/// What mu is (RefinementMode):
///  - BORDER_NORMALS: paper-literal, mu = mean normal of the border region of
///    each side of the edge. Measured on mOSD boxes (README): at a crease the
///    normal estimation blends both faces into the border normals, crease
///    fragments chain the faces, and almost every box collapses into one
///    segment.
///  - SEGMENT_NORMALS: mu = mean normal of the whole segment.
///  - GUARDED_BORDER_NORMALS (default): the literal border reading with a
///    crease guard. Only "flat" points (PCA surface variation, the normals'
///    curvature field, <= curvature threshold) contribute to mu: blended
///    crease normals are ignored, so mu at a box crease is the face normal seen
///    just beside the crease. A side with no flat border point falls back to
///    the mean of the segment's flat points, then to all its points. Smooth
///    surfaces (a can's side) still merge across borders as in the paper.
///
/// Cost: border regions and per-side / per-segment normal sums are kept and
/// updated on each merge (no re-derivation of borders); one pass sorts the
/// live edges, sigma is O(1) per edge.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/segment_graph.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/search.h>

#include <cstddef>
#include <memory>
#include <string>

namespace pcl
{
namespace shape_motif
{
/// How the mean normals mu_i, mu_j of an edge are taken (see file comment).
enum class RefinementMode
{
  BORDER_NORMALS,
  SEGMENT_NORMALS,
  GUARDED_BORDER_NORMALS
};

/// Human-readable name of a mode ("border", "segment", "guarded").
PCL_SHAPE_MOTIF_EXPORT const char*
refinementModeName (RefinementMode mode);

/// Parameters of Alg. 1.
struct RefinementParameters
{
  RefinementMode mode = RefinementMode::GUARDED_BORDER_NORMALS;
  /// theta: merge when sigma < theta (paper: 0.3).
  double merge_threshold = 0.3;
  /// Points with a normal curvature (surface variation) above this are not
  /// "flat" and do not enter mu in GUARDED_BORDER_NORMALS mode.
  float curvature_threshold = 0.01f;
};

namespace internal
{
/// Alg. 1 on \a input (segments and border regions index \a normals).
/// Returns false (output cleared) if a segment index is out of range.
PCL_SHAPE_MOTIF_EXPORT bool
refineSegmentGraph (const pcl::PointCloud<pcl::Normal>& normals, const SegmentGraph& input,
                    const RefinementParameters& params, SegmentGraph& output, std::size_t* merges = nullptr);
} // namespace internal

/// Refines an over-segmented object candidate (paper Alg. 1).
///
/// Inputs: setInputCloud (N points), optional setIndices (restricts the
/// segments to these points; others are dropped from the segments), optional
/// setInputNormals (N normals with curvature; computed with
/// pcl::NormalEstimation of radius getNormalRadius() and the search method
/// when absent), the segment graph given to refine().
/// Output: refined SegmentGraph, dense ids 0..n-1 ordered by each segment's
/// first point index, sorted indices, border regions of the merged segments.
/// If the input graph has an edge without border regions, adjacency and
/// borders are re-derived from the segments with the contact radius.
/// NaN policy: points with non-finite normals stay in their segment but do
/// not enter any mean normal.
template <typename PointT, typename PointNT = pcl::Normal>
class PCL_SHAPE_MOTIF_EXPORT SegmentRefinement : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<SegmentRefinement<PointT, PointNT>>;
  using ConstPtr = std::shared_ptr<const SegmentRefinement<PointT, PointNT>>;
  using PointCloudN = pcl::PointCloud<PointNT>;
  using PointCloudNConstPtr = typename PointCloudN::ConstPtr;
  using KdTree = pcl::search::Search<PointT>;
  using KdTreePtr = typename KdTree::Ptr;
  using Mode = RefinementMode;

  SegmentRefinement () = default;
  ~SegmentRefinement () override = default;

  void
  setInputNormals (const PointCloudNConstPtr& normals)
  {
    normals_ = normals;
  }

  PointCloudNConstPtr
  getInputNormals () const
  {
    return normals_;
  }

  /// Search method for the normal estimation (default pcl::search::KdTree).
  void
  setSearchMethod (const KdTreePtr& tree)
  {
    tree_ = tree;
  }

  KdTreePtr
  getSearchMethod () const
  {
    return tree_;
  }

  /// theta of Alg. 1 (default 0.3); must be in [0, 1].
  void
  setMergeThreshold (double theta)
  {
    params_.merge_threshold = theta;
  }

  double
  getMergeThreshold () const
  {
    return params_.merge_threshold;
  }

  void
  setMode (Mode mode)
  {
    params_.mode = mode;
  }

  Mode
  getMode () const
  {
    return params_.mode;
  }

  /// Crease guard of GUARDED_BORDER_NORMALS (default 0.01).
  void
  setCurvatureThreshold (float c)
  {
    params_.curvature_threshold = c;
  }

  float
  getCurvatureThreshold () const
  {
    return params_.curvature_threshold;
  }

  void
  setParameters (const RefinementParameters& params)
  {
    params_ = params;
  }

  const RefinementParameters&
  getParameters () const
  {
    return params_;
  }

  /// Radius of normals computed when none are given (default 1.5 cm).
  void
  setNormalRadius (float r)
  {
    normal_radius_ = r;
  }

  float
  getNormalRadius () const
  {
    return normal_radius_;
  }

  /// Contact radius for re-derived borders (default 1 cm).
  void
  setContactRadius (float r)
  {
    contact_radius_ = r;
  }

  float
  getContactRadius () const
  {
    return contact_radius_;
  }

  /// Runs Alg. 1. Returns false (PCL_ERROR, output cleared) on missing/empty
  /// input, an empty graph, normals of the wrong size, indices or segment
  /// indices out of range, or theta outside [0, 1].
  bool
  refine (const SegmentGraph& input, SegmentGraph& output);

  /// Number of merges done by the last refine().
  std::size_t
  getNumberOfMerges () const
  {
    return merges_;
  }

  /// Normals used by the last refine() (given or computed), N entries.
  const pcl::PointCloud<pcl::Normal>&
  getUsedNormals () const
  {
    return used_normals_;
  }

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

protected:
  std::string class_name_ = "SegmentRefinement";

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  PointCloudNConstPtr normals_;
  KdTreePtr tree_;
  RefinementParameters params_;
  float normal_radius_ = defaults::kNormalRadius;
  float contact_radius_ = defaults::kContactRadius;
  std::size_t merges_ = 0;
  pcl::PointCloud<pcl::Normal> used_normals_;
};

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/segment_refinement.hpp>
#endif
