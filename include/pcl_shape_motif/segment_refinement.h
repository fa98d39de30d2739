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
///    each side of the edge. Measured on mOSD boxes: at a crease the
///    normal estimation blends both faces into the border normals, crease
///    fragments chain the faces, and almost every box collapses into one
///    segment.
///  - SEGMENT_NORMALS: mu = mean normal of the whole segment.
///  - GUARDED_BORDER_NORMALS (default): the literal border reading with a
///    crease guard. Only "flat" points (PCA surface variation, the normals'
///    curvature field, <= curvature threshold) contribute to mu: blended
///    crease normals are ignored, so mu at a box crease is the face normal seen
///    just beside the crease. A side whose border has too few flat points
///    (fewer than min_flat_border_points, or than min_flat_border_share of
///    its points) falls back to the mean of the segment's flat points, then
///    to all its points: a mean over one or two flat points at a can's rim is
///    no estimate of either face, and merged lid and side into one segment.
///    Smooth surfaces (a can's side) still merge across borders as in the
///    paper.
///    A face guard stops chains: border means compare only what touches, so
///    small steps through a rounded rim (lid to rim, rim to side) can carry a
///    lid into its side. When one of the two segments is a plane face (at
///    least min_face_points flat points whose normals agree: |sum n| >=
///    face_planarity * n), the merge also needs the face's normal f to lie
///    among the other segment's flat normals: mean (f . n)^2 >=
///    min_face_alignment. A lid is perpendicular to every normal of its side
///    (0); a strip at a can's silhouette lies within the side's fan of
///    normals and still merges. A curved surface (a ball, a can's side) is no
///    face and merges as before.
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
#include <cstdint>
#include <memory>
#include <string>

namespace pcl
{
namespace shape_motif
{
/// How the mean normals mu_i, mu_j of an edge are taken (see file comment).
enum class RefinementMode
{
  BORDER_NORMALS,        ///< mu: mean normal of each side's border region (paper-literal).
  SEGMENT_NORMALS,       ///< mu: mean normal of the whole segment.
  GUARDED_BORDER_NORMALS ///< mu: mean normal of the flat border points (crease guard).
};

/// \brief Human-readable name of a mode ("border", "segment", "guarded").
/// \param[in] mode the refinement mode
/// \return the mode's name, or "unknown" for a value outside the enum
PCL_SHAPE_MOTIF_EXPORT const char*
refinementModeName (RefinementMode mode);

/// Parameters of Alg. 1.
struct RefinementParameters
{
  /// How the mean normals mu of an edge are taken.
  RefinementMode mode = RefinementMode::GUARDED_BORDER_NORMALS;
  /// theta: merge when sigma < theta (paper: 0.3).
  double merge_threshold = 0.3;
  /// Points with a normal curvature (surface variation) above this are not
  /// "flat" and do not enter mu in GUARDED_BORDER_NORMALS mode.
  float curvature_threshold = 0.01f;
  /// GUARDED_BORDER_NORMALS: the fewest flat points a side's border region
  /// needs for its mean to be mu (else the segment's flat mean is used);
  /// 1 with a share of 0 accepts any flat point.
  std::uint32_t min_flat_border_points = defaults::kMinFlatBorderPoints;
  /// GUARDED_BORDER_NORMALS: the least share of a side's border points
  /// (with a finite normal) that must be flat for its mean to be mu, in [0, 1].
  double min_flat_border_share = defaults::kMinFlatBorderShare;
  /// GUARDED_BORDER_NORMALS, face guard: a merge where one segment is a
  /// plane face also needs the mean squared cosine between the face's normal
  /// and the other segment's flat normals to be at least this, in [0, 1];
  /// the other segment needs min_flat_border_points flat points, else the
  /// guard does not apply. 0 turns the guard off.
  double min_face_alignment = defaults::kMinFaceAlignment;
  /// Face guard: the fewest flat points a plane face has.
  std::uint32_t min_face_points = defaults::kMinFacePoints;
  /// Face guard: the least mean resultant length |sum n| / n of a plane
  /// face's flat normals, in [0, 1].
  double face_planarity = defaults::kFacePlanarity;
  /// Noise-relative flatness (>= 0): a point is flat when its curvature is
  /// at most max(curvature_threshold, curvature_noise_factor x the
  /// curvature_noise_quantile of the curvatures of the candidate's points).
  /// 0 keeps the absolute threshold alone.
  double curvature_noise_factor = defaults::kCurvatureNoiseFactor;
  /// Noise-relative flatness: the quantile, in [0, 1], of the candidate's
  /// curvatures that curvature_noise_factor multiplies.
  double curvature_noise_quantile = defaults::kCurvatureNoiseQuantile;
};

/// \brief Checks the parameters of Alg. 1 against the values they may take:
/// the one check SegmentRefinement::refine, refineSegmentGraph and the apps
/// make.
/// \param[in] params the parameters to check
/// \param[out] why when given, what is wrong, naming the member, e.g.
/// "merge_threshold 1.5 is outside [0, 1]"
/// \return true when \a params can be used
PCL_SHAPE_MOTIF_EXPORT bool
validateRefinementParameters (const RefinementParameters& params, std::string* why = nullptr);

/// \brief Alg. 1 on a segment graph with its normals: what
/// SegmentRefinement::refine runs once it has the normals and a graph with
/// border regions. Point-type free, for callers that hold the normals already.
/// \param[in] normals one normal (with curvature) per point the segments and border regions index
/// \param[in] input the over-segmentation g^os, every edge with its border regions
/// \param[in] params the parameters of Alg. 1 (see validateRefinementParameters)
/// \param[out] output the refined segment graph (cleared first)
/// \param[out] merges if not null, receives the number of merges
/// \return false (PCL_ERROR, \a output cleared) on an empty graph, invalid
/// parameters, an index outside \a normals, a point in two segments, a border
/// region with points of other segments, or no segment point with a finite normal
PCL_SHAPE_MOTIF_EXPORT bool
refineSegmentGraph (const pcl::PointCloud<pcl::Normal>& normals, const SegmentGraph& input,
                    const RefinementParameters& params, SegmentGraph& output, std::size_t* merges = nullptr);

/// \brief Refines an over-segmented object candidate (paper Alg. 1).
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
  using Ptr = std::shared_ptr<SegmentRefinement<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const SegmentRefinement<PointT, PointNT>>; ///< Shared pointer to const.
  using PointCloudN = pcl::PointCloud<PointNT>;                               ///< Cloud of input normals.
  using PointCloudNConstPtr = typename PointCloudN::ConstPtr;                 ///< Shared pointer to const normals.
  using KdTree = pcl::search::Search<PointT>;                                 ///< Search method type.
  using KdTreePtr = typename KdTree::Ptr;                                     ///< Shared pointer to a search method.
  using Mode = RefinementMode;                                                ///< Shorthand for RefinementMode.

  /// Empty constructor.
  SegmentRefinement () = default;
  /// Destructor.
  ~SegmentRefinement () override = default;

  /// \brief Provide the normals of the input cloud (optional; computed when absent).
  /// \param[in] normals one normal (with curvature) per point of the input cloud
  void
  setInputNormals (const PointCloudNConstPtr& normals)
  {
    normals_ = normals;
  }

  /// \brief Get the normals given with setInputNormals.
  /// \return the given normals, or null if none were given
  PointCloudNConstPtr
  getInputNormals () const
  {
    return normals_;
  }

  /// \brief Search method for the normal estimation (default pcl::search::KdTree).
  /// \param[in] tree the search method (null: a pcl::search::KdTree)
  void
  setSearchMethod (const KdTreePtr& tree)
  {
    tree_ = tree;
  }

  /// \brief Get the search method given with setSearchMethod.
  /// \return the search method, or null if none was given
  KdTreePtr
  getSearchMethod () const
  {
    return tree_;
  }

  /// \brief theta of Alg. 1 (default 0.3); must be in [0, 1].
  /// \param[in] theta the merge threshold: merge when sigma < theta (refine() fails outside [0, 1])
  void
  setMergeThreshold (double theta)
  {
    params_.merge_threshold = theta;
  }

  /// \brief Get theta of Alg. 1.
  /// \return the merge threshold
  double
  getMergeThreshold () const
  {
    return params_.merge_threshold;
  }

  /// \brief Set how the mean normals of an edge are taken (default GUARDED_BORDER_NORMALS).
  /// \param[in] mode the refinement mode
  void
  setMode (Mode mode)
  {
    params_.mode = mode;
  }

  /// \brief Get how the mean normals of an edge are taken.
  /// \return the refinement mode
  Mode
  getMode () const
  {
    return params_.mode;
  }

  /// \brief Crease guard of GUARDED_BORDER_NORMALS (default 0.01).
  /// \param[in] c maximum normal curvature (surface variation) of a "flat" point
  void
  setCurvatureThreshold (float c)
  {
    params_.curvature_threshold = c;
  }

  /// \brief Get the crease guard of GUARDED_BORDER_NORMALS.
  /// \return the curvature threshold
  float
  getCurvatureThreshold () const
  {
    return params_.curvature_threshold;
  }

  /// \brief How many flat points a border region needs before its mean is
  /// trusted as mu (GUARDED_BORDER_NORMALS; defaults 3 points and share 0,
  /// which keep real cans' lids and sides apart more often than 1 point,
  /// any flat point).
  /// \param[in] points the fewest flat border points (0 acts as 1)
  /// \param[in] share the least share of the border's points that are flat, in [0, 1]
  void
  setMinFlatBorder (std::uint32_t points, double share)
  {
    params_.min_flat_border_points = points;
    params_.min_flat_border_share = share;
  }

  /// \brief Get the fewest flat border points of the crease guard.
  /// \return RefinementParameters::min_flat_border_points
  std::uint32_t
  getMinFlatBorderPoints () const
  {
    return params_.min_flat_border_points;
  }

  /// \brief Get the least flat share of a border region of the crease guard.
  /// \return RefinementParameters::min_flat_border_share
  double
  getMinFlatBorderShare () const
  {
    return params_.min_flat_border_share;
  }

  /// \brief The face guard of GUARDED_BORDER_NORMALS (defaults 0.2, 30
  /// points, 0.95): a merge with a plane face also needs the mean squared
  /// cosine between the face's normal and the other segment's flat normals
  /// to be at least \a alignment.
  /// \param[in] alignment least mean squared cosine, in [0, 1]; 0 turns the
  /// guard off
  /// \param[in] min_points the fewest flat points of a plane face
  /// \param[in] planarity the least |sum n| / n of a face's flat normals, in [0, 1]
  void
  setFaceGuard (double alignment, std::uint32_t min_points, double planarity)
  {
    params_.min_face_alignment = alignment;
    params_.min_face_points = min_points;
    params_.face_planarity = planarity;
  }

  /// \brief Get the least alignment of the face guard.
  /// \return RefinementParameters::min_face_alignment
  double
  getMinFaceAlignment () const
  {
    return params_.min_face_alignment;
  }

  /// \brief Flat relative to the candidate's noise (defaults 3 and 0.1): a
  /// point is flat when its curvature is at most the larger of the curvature
  /// threshold and \a factor times the \a quantile of the candidate's
  /// curvatures, so that a noisier sensor's planes still count as flat.
  /// \param[in] factor >= 0; 0 keeps the absolute threshold alone
  /// \param[in] quantile in [0, 1]
  void
  setCurvatureNoise (double factor, double quantile)
  {
    params_.curvature_noise_factor = factor;
    params_.curvature_noise_quantile = quantile;
  }

  /// \brief Get the factor of the noise-relative flatness.
  /// \return RefinementParameters::curvature_noise_factor
  double
  getCurvatureNoiseFactor () const
  {
    return params_.curvature_noise_factor;
  }

  /// \brief Get the quantile of the noise-relative flatness.
  /// \return RefinementParameters::curvature_noise_quantile
  double
  getCurvatureNoiseQuantile () const
  {
    return params_.curvature_noise_quantile;
  }

  /// \brief Set all parameters of Alg. 1 at once.
  /// \param[in] params mode, merge threshold, curvature threshold, flat border rule, face guard and
  /// noise-relative flatness
  void
  setParameters (const RefinementParameters& params)
  {
    params_ = params;
  }

  /// \brief Get the parameters of Alg. 1.
  /// \return mode, merge threshold, curvature threshold, flat border rule, face guard and
  /// noise-relative flatness
  const RefinementParameters&
  getParameters () const
  {
    return params_;
  }

  /// \brief Radius of normals computed when none are given (default 1.5 cm).
  /// \param[in] r normal estimation radius [m], > 0 when no normals are given
  void
  setNormalRadius (float r)
  {
    normal_radius_ = r;
  }

  /// \brief Get the normal estimation radius.
  /// \return the radius [m]
  float
  getNormalRadius () const
  {
    return normal_radius_;
  }

  /// \brief Contact radius for re-derived borders (default 1 cm).
  /// \param[in] r contact radius [m], > 0
  void
  setContactRadius (float r)
  {
    contact_radius_ = r;
  }

  /// \brief Get the contact radius for re-derived borders.
  /// \return the radius [m]
  float
  getContactRadius () const
  {
    return contact_radius_;
  }

  /// \brief Runs Alg. 1.
  /// Returns false (PCL_ERROR, output cleared) on missing/empty
  /// input, an empty graph, normals of the wrong size, indices or segment
  /// indices out of range, or theta outside [0, 1].
  /// \param[in] input the over-segmentation g^os (segments index the input cloud)
  /// \param[out] output the refined segment graph (cleared first)
  /// \return true on success, false on bad input
  bool
  refine (const SegmentGraph& input, SegmentGraph& output);

  /// \brief Number of merges done by the last refine().
  /// \return the number of merges
  std::size_t
  getNumberOfMerges () const
  {
    return merges_;
  }

  /// \brief Normals used by the last refine() (given or computed), N entries.
  /// \return the normals, NaN where not computed or invalid (empty before refine())
  const pcl::PointCloud<pcl::Normal>&
  getUsedNormals () const
  {
    return used_normals_;
  }

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return the class name
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

protected:
  std::string class_name_ = "SegmentRefinement"; ///< Name used in error messages.

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  PointCloudNConstPtr normals_;                     ///< Given normals (may be null).
  KdTreePtr tree_;                                  ///< Search method of the normal estimation (may be null).
  RefinementParameters params_;                     ///< Parameters of Alg. 1.
  float normal_radius_ = defaults::kNormalRadius;   ///< Normal estimation radius [m].
  float contact_radius_ = defaults::kContactRadius; ///< Contact radius of re-derived borders [m].
  std::size_t merges_ = 0;                          ///< Merges of the last refine().
  pcl::PointCloud<pcl::Normal> used_normals_;       ///< Normals of the last refine().
};

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/segment_refinement.hpp>
#endif
