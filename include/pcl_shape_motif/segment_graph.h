#pragma once
/// \file segment_graph.h
/// The segment adjacency graph g^os of one object candidate (paper Table
/// "object instance representation"): vertices are segments (point indices
/// into the object cloud), edges join segments that touch.

#include <pcl_shape_motif/export.h>

#include <pcl/types.h> // pcl::Indices, pcl::index_t

#include <boost/graph/adjacency_list.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Properties of a segment vertex.
struct SegmentVertex
{
  /// Indices of the segment's points in the object cloud, sorted ascending.
  pcl::Indices indices;
};

/// Properties of an adjacency edge between segments u < v.
struct SegmentEdge
{
  /// Points of the lower-numbered segment within the contact radius of the other one.
  pcl::Indices border_u;
  /// Points of the higher-numbered segment within the contact radius of the other one.
  pcl::Indices border_v;
};

/// Segment adjacency graph, stored as a Boost.Graph adjacency list like PCL's
/// LCCP and supervoxel classes. Vertex ids are dense 0..size()-1, so they can
/// index per-segment arrays (descriptions, words). No parallel edges, no loops.
class PCL_SHAPE_MOTIF_EXPORT SegmentGraph
{
public:
  using Ptr = std::shared_ptr<SegmentGraph>;
  using ConstPtr = std::shared_ptr<const SegmentGraph>;
  using Graph = boost::adjacency_list<boost::setS, boost::vecS, boost::undirectedS, SegmentVertex, SegmentEdge>;
  using VertexID = Graph::vertex_descriptor;
  using EdgeID = Graph::edge_descriptor;

  SegmentGraph () = default;

  /// Add a segment; returns its id. Indices are sorted by this call.
  std::uint32_t
  addSegment (pcl::Indices indices);

  /// Add (or update) the edge u-v with its border regions; u != v, both < size().
  /// Returns false (and changes nothing) for a loop or an out-of-range id.
  bool
  addEdge (std::uint32_t u, std::uint32_t v, pcl::Indices border_u = {}, pcl::Indices border_v = {});

  /// Number of segments.
  std::size_t
  size () const
  {
    return boost::num_vertices (graph_);
  }

  bool
  empty () const
  {
    return size () == 0;
  }

  /// Number of adjacency edges.
  std::size_t
  numEdges () const
  {
    return boost::num_edges (graph_);
  }

  /// Point indices of segment i (i < size()).
  const pcl::Indices&
  segment (std::uint32_t i) const
  {
    return graph_[static_cast<VertexID> (i)].indices;
  }

  /// Sorted neighbour ids of segment i.
  std::vector<std::uint32_t>
  neighbors (std::uint32_t i) const;

  /// True if segments u and v are adjacent.
  bool
  adjacent (std::uint32_t u, std::uint32_t v) const;

  /// All edges as (u, v) pairs with u < v, sorted.
  std::vector<std::pair<std::uint32_t, std::uint32_t>>
  edges () const;

  /// Border regions of edge u-v (nullptr if not adjacent); border_u is the side
  /// of min(u, v), border_v the side of max(u, v).
  const SegmentEdge*
  edge (std::uint32_t u, std::uint32_t v) const;

  /// neighbors (s) of every segment s: the adjacency lists the object graph
  /// g^o is built from (ObjectGraph::adjacency).
  std::vector<std::vector<std::uint32_t>>
  adjacencyLists () const;

  /// The segments \a keep, in that order, re-numbered 0..n-1, with the edges
  /// (and borders) among them; ids out of range or repeated are skipped.
  SegmentGraph
  subgraph (const std::vector<std::uint32_t>& keep) const;

  /// Per-point segment label for a cloud of \a cloud_size points; points in no
  /// segment get -1.
  std::vector<int>
  labels (std::size_t cloud_size) const;

  /// Total number of points in all segments.
  std::size_t
  numPoints () const;

  /// Read access to the underlying Boost graph.
  const Graph&
  graph () const
  {
    return graph_;
  }

  void
  clear ()
  {
    graph_.clear ();
  }

private:
  Graph graph_;
};

} // namespace shape_motif
} // namespace pcl
