#pragma once
/// \file object_graph.h
/// The symbolic object instance graph g^o that motif hierarchies propagate
/// (paper Table "Nomenclature -- Shape Motif Hierarchy"). It is PCL-free:
/// adjacency between segments, per-segment sums of per-point FPFH histograms
/// and of their normals' n n^T (so that the description kappa of any union of
/// segments costs O(36)), and the word of every segment at every description
/// level.

#include <pcl_shape_motif/common.h>

#include <Eigen/Eigenvalues>

#include <cstdint>
#include <functional>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// \brief Completes a description whose FPFH bins hold the mean FPFH.
/// With \a weight w > 0, the FPFH bins are scaled by 1 - w and the scatter bins
/// get w times the square roots of the eigenvalues of \a mean_scatter (the
/// mean n n^T of the unit normals described: the RMS spread of the normals
/// along each principal axis), largest first, normalized to sum 1. A plane
/// gives (1, 0, 0), a cylinder's side (a, b, 0), a sphere cap a spread over
/// all three: the curvature of the whole segment, which the FPFH radius sees
/// only locally. The square roots weigh the small spreads (doubly against
/// singly curved) more than the eigenvalues would (measured). With w = 0 the
/// description is left as it is (the paper's).
/// \param[in] mean_scatter mean n n^T of the unit normals described
/// \param[in] weight share w of the description given to the scatter bins, in [0, 1]
/// \param[in,out] d the description: mean FPFH in, completed description out
inline void
addNormalScatter (const Eigen::Matrix3d& mean_scatter, double weight, Description& d)
{
  if (!(weight > 0.0))
    return;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect (mean_scatter, Eigen::EigenvaluesOnly);
  Eigen::Vector3d l = eig.eigenvalues ().cwiseMax (0.0).cwiseSqrt (); // ascending
  const double sum = l.sum ();
  if (sum > 0.0)
    l /= sum;
  d.head<kFpfhBins> () *= 1.0 - weight;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index> (kScatterBins); ++k)
    d[static_cast<Eigen::Index> (kFpfhBins) + k] = weight * l[2 - k];
}

/// The symbolic object instance graph g^o of one object: segment adjacency,
/// per-segment description sums and the words of every segment per level.
struct ObjectGraph
{
  /// adjacency[s]: sorted ids of the segments adjacent to segment s (symmetric).
  /// The front end reads it from the segment graph g^os
  /// (SegmentGraph::adjacencyLists), the one adjacency it keeps.
  std::vector<std::vector<std::uint32_t>> adjacency;

  /// description_sums[s]: sum over the described points of segment s of their
  /// normalized (sum 1) FPFH histograms.
  std::vector<Description> description_sums;

  /// point_counts[s]: number of points summed in description_sums[s] (points
  /// with non-finite normals or histograms are not counted).
  std::vector<std::uint32_t> point_counts;

  /// normal_scatter_sums[s]: sum of n n^T over the same points' unit normals
  /// (empty, or one per segment). Kept whatever the weight, so that a model
  /// of any scatter weight can use the graph (ShapeMotifModel sets its own).
  std::vector<Eigen::Matrix3d> normal_scatter_sums;

  /// Share of a description given to the normal scatter eigenvalues
  /// (addNormalScatter); 0: the paper's mean FPFH alone.
  double scatter_weight = 0.0;

  /// words[f - 1][s]: word of segment s at description level f (filled by
  /// HierarchicalDictionary::assign). Empty until words are assigned.
  std::vector<std::vector<std::uint32_t>> words;

  /// Optional: the literal mode of the paper, a description recomputed from
  /// the merged cloud of the given (sorted) segment set. When empty, unions
  /// are described from the sums. Returns false if no description exists.
  std::function<bool (const std::vector<std::uint32_t>& segments, Description& out)> describe_union;

  /// \brief Number of segments.
  /// \return adjacency.size ()
  std::size_t
  size () const
  {
    return adjacency.size ();
  }

  /// Description kappa of the union of \a segments: the mean FPFH from the
  /// sums (or from describe_union when set), then, with a scatter weight,
  /// the normal scatter from the sums. Returns false when the union has no
  /// described point, or a scatter weight is set without one scatter sum per
  /// segment.
  /// \param[in] segments ids of the segments of the union (sorted, < size())
  /// \param[out] out the description kappa of the union
  /// \return true on success, false if no description exists
  bool
  describe (const std::vector<std::uint32_t>& segments, Description& out) const
  {
    const bool scatter = scatter_weight > 0.0;
    if (scatter && normal_scatter_sums.size () != point_counts.size ())
      return false;
    out.setZero ();
    std::uint64_t n = 0;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero ();
    for (const auto s : segments)
    {
      if (s >= point_counts.size () || (!describe_union && s >= description_sums.size ()))
        return false;
      n += point_counts[s];
      if (!describe_union)
        out += description_sums[s];
      if (scatter)
        sum += normal_scatter_sums[s];
    }
    if (describe_union ? !describe_union (segments, out) : n == 0)
      return false;
    if (!describe_union)
      out /= static_cast<double> (n);
    if (scatter)
    {
      if (n == 0)
        return false;
      addNormalScatter (sum / static_cast<double> (n), scatter_weight, out);
    }
    return true;
  }
};

} // namespace shape_motif
} // namespace pcl
