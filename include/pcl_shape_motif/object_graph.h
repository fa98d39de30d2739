#pragma once
/// \file object_graph.h
/// The symbolic object instance graph g^o that motif hierarchies propagate
/// (paper Table "Nomenclature -- Shape Motif Hierarchy"). It is PCL-free:
/// adjacency between segments, per-segment sums of per-point FPFH histograms
/// (so that the description kappa of any union of segments costs O(33)), and
/// the word of every segment at every description level.

#include <pcl_shape_motif/common.h>

#include <cstdint>
#include <functional>
#include <vector>

namespace pcl
{
namespace shape_motif
{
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

  /// words[f - 1][s]: word of segment s at description level f (filled by
  /// HierarchicalDictionary::assign). Empty until words are assigned.
  std::vector<std::vector<std::uint32_t>> words;

  /// Optional: the literal mode of the paper, a description recomputed from
  /// the merged cloud of the given (sorted) segment set. When empty, unions
  /// are described from the sums. Returns false if no description exists.
  std::function<bool (const std::vector<std::uint32_t>& segments, Description& out)> describe_union;

  std::size_t
  size () const
  {
    return adjacency.size ();
  }

  /// Description kappa of the union of \a segments from the sums (or from
  /// describe_union when set). Returns false when the union has no described point.
  bool
  describe (const std::vector<std::uint32_t>& segments, Description& out) const
  {
    if (describe_union)
      return describe_union (segments, out);
    out.setZero ();
    std::uint64_t n = 0;
    for (const auto s : segments)
    {
      if (s >= description_sums.size () || s >= point_counts.size ())
        return false;
      out += description_sums[s];
      n += point_counts[s];
    }
    if (n == 0)
      return false;
    out /= static_cast<double> (n);
    return true;
  }
};

} // namespace shape_motif
} // namespace pcl
