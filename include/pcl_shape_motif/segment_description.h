#pragma once
/// \file segment_description.h
/// Segment descriptions kappa (paper Sec. "Hierarchical Description of Object
/// Segments"): the mean normalized FPFH histogram of a segment's points.
/// Per-point FPFH is computed once per object; the ObjectGraph keeps the
/// per-segment sums and counts, from which the description of any union of
/// segments costs O(33) (ObjectGraph::describe).

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/object_graph.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_graph.h>

#include <pcl/pcl_base.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/** \brief Fills an ObjectGraph (adjacency, per-segment FPFH sums and counts)
 * from an object cloud and its SegmentGraph.
 *
 * Pipeline of compute():
 *  1. the object's points are the input cloud restricted to the indices
 *     (setIndices; default all points); non-finite points are dropped;
 *  2. normals: the ones given with setInputNormals (same size as the cloud),
 *     else pcl::NormalEstimationOMP with radius getNormalRadius();
 *  3. points whose normal is non-finite are dropped (they are "undescribed");
 *  4. one pass of pcl::FPFHEstimationOMP (radius getFPFHRadius(),
 *     pcl::search::KdTree) over the remaining points, which are also the
 *     search surface (so no neighbour with a NaN normal enters a histogram);
 *  5. each point's 33-bin histogram is divided by its own sum (PCL's three
 *     sub-histograms each sum to 100, so this is /300 up to rounding); points
 *     whose histogram is non-finite or all zero are skipped;
 *  6. per segment: sum of the normalized histograms of its described points
 *     and their count. Points of a segment outside the indices are ignored;
 *  7. per segment the sum of n n^T over the same points' normals, from
 *     which ObjectGraph::describe adds the normal scatter eigenvalues to
 *     every description when the scatter weight w (setScatterWeight) is > 0
 *     (addNormalScatter).
 *
 * The input cloud is used as is: downsample it (e.g. 5 mm voxel grid) before
 * segmenting, because the segment indices refer to it.
 *
 * A segment with no described point gets a zero sum and count 0, is listed
 * in getUndescribedSegments(), and a PCL_WARN names it; ObjectGraph::describe
 * returns false for it. compute() still returns true (the other segments are
 * valid); check hasUndescribedSegments().
 *
 * Literal mode (setLiteralUnions(true)): ObjectGraph::describe_union is set
 * to a closure that recomputes FPFH on the merged cloud of the union alone
 * (the union's described points as both input and search surface, with the
 * normals of step 2), as the paper does. The closure holds shared copies of
 * what it needs, so it stays valid after this estimator and the input cloud
 * are destroyed, and it may be called from several threads at once. It is
 * much slower (about 50 ms per union on mOSD objects against microseconds);
 * it exists to measure what the sums cost in accuracy.
 *
 * Deterministic: the result does not depend on the number of threads.
 */
template <typename PointT, typename PointNT = pcl::Normal>
class SegmentDescriptionEstimation : public pcl::PCLBase<PointT>
{
public:
  using Ptr = std::shared_ptr<SegmentDescriptionEstimation<PointT, PointNT>>;            ///< Shared pointer.
  using ConstPtr = std::shared_ptr<const SegmentDescriptionEstimation<PointT, PointNT>>; ///< Shared pointer to const.
  using PointCloud = pcl::PointCloud<PointT>;                                            ///< Input cloud type.
  using PointCloudConstPtr = typename PointCloud::ConstPtr;   ///< Shared pointer to a const input cloud.
  using NormalCloud = pcl::PointCloud<PointNT>;               ///< Normal cloud type.
  using NormalCloudConstPtr = typename NormalCloud::ConstPtr; ///< Shared pointer to const normals.

  using pcl::PCLBase<PointT>::input_;
  using pcl::PCLBase<PointT>::indices_;

  /// Default radii (metres), chosen on mOSD learn objects at a 5 mm voxel
  /// grid.
  static constexpr double kDefaultNormalRadius = defaults::kNormalRadius;
  /// Default FPFH radius [m] (the paper's 3 cm).
  static constexpr double kDefaultFPFHRadius = defaults::kFpfhRadius;

  /// Empty constructor.
  SegmentDescriptionEstimation () = default;

  /// \brief Normals of the input cloud (one per point). If not set (or reset with
  /// nullptr), compute() estimates them.
  /// \param[in] normals one normal per point of the input cloud, or null
  void
  setInputNormals (const NormalCloudConstPtr& normals)
  {
    normals_ = normals;
  }

  /// \brief Get the normals given with setInputNormals.
  /// \return the given normals, or null if none were given
  NormalCloudConstPtr
  getInputNormals () const
  {
    return normals_;
  }

  /// \brief Segments (point indices into the input cloud) and their adjacency.
  /// \param[in] graph the segment graph g^os of the object
  void
  setSegmentGraph (const SegmentGraph::ConstPtr& graph)
  {
    graph_ = graph;
  }

  /// \brief Get the segment graph given with setSegmentGraph.
  /// \return the segment graph, or null if none was given
  SegmentGraph::ConstPtr
  getSegmentGraph () const
  {
    return graph_;
  }

  /// \brief Neighbourhoods of the input cloud's points (PointNeighbourhoods, made on
  /// this input cloud) to use instead of the FPFH pass's own radius search,
  /// when they cover the FPFH radius and have one list per input point;
  /// otherwise (or nullptr, the default) the pass searches itself. The
  /// histograms are the same either way (bit for bit).
  /// \param[in] neighbourhoods the shared neighbourhoods, or null to search
  void
  setInputNeighbourhoods (const PointNeighbourhoods::ConstPtr& neighbourhoods)
  {
    neighbourhoods_ = neighbourhoods;
  }

  /// \brief Get the neighbourhoods given with setInputNeighbourhoods.
  /// \return the shared neighbourhoods, or null if none were given
  PointNeighbourhoods::ConstPtr
  getInputNeighbourhoods () const
  {
    return neighbourhoods_;
  }

  /// \brief Radius (m) of the normal estimation used when no normals are given.
  /// \param[in] r normal estimation radius [m], > 0 (compute() fails otherwise)
  void
  setNormalRadius (double r)
  {
    normal_radius_ = r;
  }

  /// \brief Get the normal estimation radius.
  /// \return the radius [m]
  double
  getNormalRadius () const
  {
    return normal_radius_;
  }

  /// \brief Radius (m) of the FPFH neighbourhoods.
  /// \param[in] r FPFH radius [m], > 0 (compute() fails otherwise)
  void
  setFPFHRadius (double r)
  {
    fpfh_radius_ = r;
  }

  /// \brief Get the FPFH radius.
  /// \return the radius [m]
  double
  getFPFHRadius () const
  {
    return fpfh_radius_;
  }

  /// \brief Threads for normals and FPFH (0 = as many as processors). Default 1.
  /// \param[in] n number of threads
  void
  setNumberOfThreads (unsigned int n)
  {
    threads_ = n;
  }

  /// \brief Get the number of threads.
  /// \return the number of threads (0 = as many as processors)
  unsigned int
  getNumberOfThreads () const
  {
    return threads_;
  }

  /// \brief Share w in [0, 1) of every description given to the normal scatter
  /// eigenvalues (step 7). Default 0: the paper's mean FPFH alone.
  /// \param[in] w the scatter weight, in [0, 1) (compute() fails otherwise)
  void
  setScatterWeight (double w)
  {
    scatter_weight_ = w;
  }

  /// \brief Get the scatter weight.
  /// \return the share w of the normal scatter eigenvalues
  double
  getScatterWeight () const
  {
    return scatter_weight_;
  }

  /// \brief Literal mode for unions (see class comment). Default false.
  /// \param[in] on true to describe unions from their merged cloud
  void
  setLiteralUnions (bool on)
  {
    literal_unions_ = on;
  }

  /// \brief Whether literal mode for unions is on.
  /// \return true in literal mode
  bool
  getLiteralUnions () const
  {
    return literal_unions_;
  }

  /** \brief Fill \a output (adjacency, description_sums, point_counts; words
   * cleared; describe_union set in literal mode, else cleared).
   * \param[out] output the object graph g^o of the input object (also its
   * normal_scatter_sums and scatter_weight)
   * \return false (with PCL_ERROR, \a output cleared) for: no input cloud,
   * empty cloud or indices, no segment graph, normals of the wrong size,
   * non-positive radius, a scatter weight outside [0, 1), or a segment index
   * outside the cloud.
   */
  bool
  compute (ObjectGraph& output);

  /// \brief Segments that got no described point in the last compute().
  /// \return their ids, ascending
  const std::vector<std::uint32_t>&
  getUndescribedSegments () const
  {
    return undescribed_;
  }

  /// \brief Whether the last compute() left some segment undescribed.
  /// \return true if getUndescribedSegments() is not empty
  bool
  hasUndescribedSegments () const
  {
    return !undescribed_.empty ();
  }

  /// \brief Cloud index of every described point of the last compute(), ascending.
  /// \return the described point indices
  const pcl::Indices&
  getDescribedIndices () const
  {
    return described_indices_;
  }

  /// \brief Normalized (sum 1) FPFH histogram of getDescribedIndices()[i].
  /// \return one histogram per described point (bins 0..32; the scatter bins are 0)
  const std::vector<Description>&
  getPointHistograms () const
  {
    return point_histograms_;
  }

  /// \brief Number of (distinct) object points not described in the last compute():
  /// non-finite position, normal or histogram, or indices outside the cloud.
  /// \return the number of skipped points
  std::size_t
  getNumberOfSkippedPoints () const
  {
    return skipped_points_;
  }

  /// \brief Wall time [ms] of the per-point FPFH pass (normals, if estimated here,
  /// not included) of the last compute().
  /// \return the time [ms]
  double
  getFPFHTime () const
  {
    return fpfh_ms_;
  }

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return the class name
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

  /// \brief FPFH of every point of \a surface from given neighbour lists:
  /// PCL's own SPFH and weighting code, so the histograms equal
  /// pcl::FPFHEstimation(OMP)'s bit for bit when the lists are what a
  /// pcl::search::KdTree over \a surface returns for the FPFH radius (sorted;
  /// no entry beyond the radius, see restrictNeighbourhoods).
  /// \param[in] surface the points to describe, also the search surface
  /// \param[in] normals one normal per point of \a surface
  /// \param[in] nn nn[i]: the neighbours of point i, indices into \a surface
  /// \param[in] nd nd[i]: their squared distances
  /// \param[in] threads OpenMP threads (0 or 1: one)
  /// \param[out] out one histogram per point of \a surface (NaN for a point with an empty list)
  static void
  computeFPFHFromNeighbourLists (const PointCloud& surface, const NormalCloud& normals,
                                 const std::vector<pcl::Indices>& nn, const std::vector<std::vector<float>>& nd,
                                 unsigned int threads, pcl::PointCloud<pcl::FPFHSignature33>& out);

private:
  /// What the literal-mode closure needs, shared so that it outlives the estimator.
  struct LiteralUnionData;

  /// FPFH of every point of \a surface against \a surface: the numbers of
  /// pcl::FPFHEstimation(OMP) with a KdTree and radius \a radius, each
  /// neighbourhood searched once (PCL searches twice).
  static void
  computeFPFHOnce (const PointCloudConstPtr& surface, const NormalCloud& normals, double radius, unsigned int threads,
                   pcl::PointCloud<pcl::FPFHSignature33>& out);

  std::string class_name_ = "SegmentDescriptionEstimation";
  void
  clearResults (ObjectGraph& output);

  NormalCloudConstPtr normals_;
  SegmentGraph::ConstPtr graph_;
  PointNeighbourhoods::ConstPtr neighbourhoods_;
  double normal_radius_ = kDefaultNormalRadius;
  double fpfh_radius_ = kDefaultFPFHRadius;
  unsigned int threads_ = 1;
  bool literal_unions_ = false;
  double scatter_weight_ = 0.0;

  std::vector<std::uint32_t> undescribed_;
  pcl::Indices described_indices_;
  std::vector<Description> point_histograms_;
  std::size_t skipped_points_ = 0;
  double fpfh_ms_ = 0.0;
};

/// \brief Normalizes a 33-bin FPFH histogram to sum 1 (the per-point
/// histograms of SegmentDescriptionEstimation).
/// \param[in] histogram the 33 bins (pcl::FPFHSignature33::histogram)
/// \param[out] out the normalized bins 0..32, the other bins 0 (unspecified on failure)
/// \return false if a bin is negative or not finite, or the sum is not positive
PCL_SHAPE_MOTIF_EXPORT bool
normalizeHistogram (const float* histogram, Description& out);

/// \brief The package's FPFH pass over shared neighbourhoods: the FPFH of the
/// points \a members of \a cloud, bit for bit what pcl::FPFHEstimation (with
/// a pcl::search::KdTree and setRadiusSearch (radius)) gives over
/// cloud[members] with normals[members], from neighbour lists searched once
/// over \a cloud (computePointNeighbourhoods) instead of a search of its own.
/// \param[in] cloud the cloud \a neighbourhoods was made on
/// \param[in] normals one normal per point of \a cloud
/// \param[in] neighbourhoods neighbour lists of \a cloud of a radius >= \a radius
/// \param[in] members the points to describe, ascending and unique
/// \param[in] radius FPFH radius [m], > 0
/// \param[in] threads OpenMP threads (0 or 1: one)
/// \param[out] fpfh one histogram per member, in the order of \a members (NaN
/// for a member without neighbours)
/// \return false (PCL_ERROR, \a fpfh cleared) if the lists do not cover
/// \a radius and \a cloud, the normals are not one per point or a member is
/// out of range
PCL_SHAPE_MOTIF_EXPORT bool
computeFPFHFromNeighbourhoods (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::PointCloud<pcl::Normal>& normals,
                               const PointNeighbourhoods& neighbourhoods, const pcl::Indices& members, double radius,
                               unsigned int threads, pcl::PointCloud<pcl::FPFHSignature33>& fpfh);

} // namespace shape_motif
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/impl/segment_description.hpp>
#endif
