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
  using Ptr = std::shared_ptr<SegmentGraph>;            ///< Shared pointer to a SegmentGraph.
  using ConstPtr = std::shared_ptr<const SegmentGraph>; ///< Shared pointer to a const SegmentGraph.
  /// The Boost graph type: set of out-edges (no parallel edges), vector of vertices, undirected.
  using Graph = boost::adjacency_list<boost::setS, boost::vecS, boost::undirectedS, SegmentVertex, SegmentEdge>;
  using VertexID = Graph::vertex_descriptor; ///< Vertex descriptor (equal to the segment id).
  using EdgeID = Graph::edge_descriptor;     ///< Edge descriptor.

  /// Empty graph.
  SegmentGraph () = default;

  /// \brief Add a segment; returns its id. Indices are sorted by this call.
  /// \param[in] indices point indices of the segment in the object cloud
  /// \return the new segment's id (the previous size())
  std::uint32_t
  addSegment (pcl::Indices indices);

  /// \brief Add (or update) the edge u-v with its border regions; u != v, both < size().
  /// Returns false (and changes nothing) for a loop or an out-of-range id.
  /// \param[in] u first segment id
  /// \param[in] v second segment id
  /// \param[in] border_u points of segment \a u near segment \a v (swapped with \a border_v if u > v)
  /// \param[in] border_v points of segment \a v near segment \a u
  /// \return true if the edge was added or updated
  bool
  addEdge (std::uint32_t u, std::uint32_t v, pcl::Indices border_u = {}, pcl::Indices border_v = {});

  /// \brief Number of segments.
  /// \return the number of vertices
  std::size_t
  size () const
  {
    return boost::num_vertices (graph_);
  }

  /// \brief Whether the graph has no segment.
  /// \return true if size() == 0
  bool
  empty () const
  {
    return size () == 0;
  }

  /// \brief Number of adjacency edges.
  /// \return the number of edges
  std::size_t
  numEdges () const
  {
    return boost::num_edges (graph_);
  }

  /// \brief Point indices of segment i (i < size(); not checked).
  /// \param[in] i segment id
  /// \return the segment's point indices, sorted ascending
  const pcl::Indices&
  segment (std::uint32_t i) const
  {
    return graph_[static_cast<VertexID> (i)].indices;
  }

  /// \brief Sorted neighbour ids of segment i.
  /// \param[in] i segment id
  /// \return the ids adjacent to \a i, ascending (empty if \a i is out of range)
  std::vector<std::uint32_t>
  neighbors (std::uint32_t i) const;

  /// \brief True if segments u and v are adjacent.
  /// \param[in] u first segment id
  /// \param[in] v second segment id
  /// \return true if the edge u-v exists (false for out-of-range ids)
  bool
  adjacent (std::uint32_t u, std::uint32_t v) const;

  /// \brief All edges as (u, v) pairs with u < v, sorted.
  /// \return the edges, sorted lexicographically
  std::vector<std::pair<std::uint32_t, std::uint32_t>>
  edges () const;

  /// \brief Border regions of edge u-v (nullptr if not adjacent).
  /// border_u is the side
  /// of min(u, v), border_v the side of max(u, v).
  /// \param[in] u first segment id
  /// \param[in] v second segment id
  /// \return the edge's properties, or nullptr if not adjacent or out of range
  const SegmentEdge*
  edge (std::uint32_t u, std::uint32_t v) const;

  /// \brief neighbors (s) of every segment s: the adjacency lists the object graph
  /// g^o is built from (ObjectGraph::adjacency).
  /// \return one sorted neighbour list per segment
  std::vector<std::vector<std::uint32_t>>
  adjacencyLists () const;

  /// \brief The segments \a keep, in that order, re-numbered 0..n-1, with the edges
  /// (and borders) among them; ids out of range or repeated are skipped.
  /// \param[in] keep ids of the segments to keep
  /// \return the induced subgraph
  SegmentGraph
  subgraph (const std::vector<std::uint32_t>& keep) const;

  /// \brief Per-point segment label for a cloud of \a cloud_size points; points in no
  /// segment get -1.
  /// \param[in] cloud_size number of points of the object cloud
  /// \return \a cloud_size labels (segment id or -1); indices outside the cloud are ignored
  std::vector<int>
  labels (std::size_t cloud_size) const;

  /// \brief Total number of points in all segments.
  /// \return the sum of the segments' sizes
  std::size_t
  numPoints () const;

  /// \brief Read access to the underlying Boost graph.
  /// \return the graph
  const Graph&
  graph () const
  {
    return graph_;
  }

  /// Remove all segments and edges.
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
