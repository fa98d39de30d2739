#include <pcl_shape_motif/segment_graph.h>

#include <algorithm>

namespace pcl
{
namespace shape_motif
{
std::uint32_t
SegmentGraph::addSegment (pcl::Indices indices)
{
  std::sort (indices.begin (), indices.end ());
  const VertexID v = boost::add_vertex (graph_);
  graph_[v].indices = std::move (indices);
  return static_cast<std::uint32_t> (v);
}

bool
SegmentGraph::addEdge (std::uint32_t u, std::uint32_t v, pcl::Indices border_u, pcl::Indices border_v)
{
  if (u == v || u >= size () || v >= size ())
    return false;
  if (u > v)
  {
    std::swap (u, v);
    std::swap (border_u, border_v);
  }
  auto res = boost::edge (u, v, graph_);
  if (!res.second)
    res = boost::add_edge (u, v, graph_);
  graph_[res.first].border_u = std::move (border_u);
  graph_[res.first].border_v = std::move (border_v);
  return true;
}

std::vector<std::uint32_t>
SegmentGraph::neighbors (std::uint32_t i) const
{
  std::vector<std::uint32_t> out;
  if (i >= size ())
    return out;
  for (auto [it, end] = boost::adjacent_vertices (i, graph_); it != end; ++it)
    out.push_back (static_cast<std::uint32_t> (*it));
  std::sort (out.begin (), out.end ());
  return out;
}

bool
SegmentGraph::adjacent (std::uint32_t u, std::uint32_t v) const
{
  if (u >= size () || v >= size ())
    return false;
  return boost::edge (u, v, graph_).second;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>>
SegmentGraph::edges () const
{
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  out.reserve (numEdges ());
  for (auto [it, end] = boost::edges (graph_); it != end; ++it)
  {
    auto a = static_cast<std::uint32_t> (boost::source (*it, graph_));
    auto b = static_cast<std::uint32_t> (boost::target (*it, graph_));
    out.emplace_back (std::min (a, b), std::max (a, b));
  }
  std::sort (out.begin (), out.end ());
  return out;
}

const SegmentEdge*
SegmentGraph::edge (std::uint32_t u, std::uint32_t v) const
{
  if (u >= size () || v >= size ())
    return nullptr;
  auto res = boost::edge (u, v, graph_);
  return res.second ? &graph_[res.first] : nullptr;
}

std::vector<int>
SegmentGraph::labels (std::size_t cloud_size) const
{
  std::vector<int> out (cloud_size, -1);
  for (std::uint32_t s = 0; s < size (); ++s)
    for (const auto idx : segment (s))
      if (idx >= 0 && static_cast<std::size_t> (idx) < cloud_size)
        out[static_cast<std::size_t> (idx)] = static_cast<int> (s);
  return out;
}

std::vector<std::vector<std::uint32_t>>
SegmentGraph::adjacencyLists () const
{
  std::vector<std::vector<std::uint32_t>> out (size ());
  for (std::uint32_t s = 0; s < size (); ++s)
    out[s] = neighbors (s);
  return out;
}

SegmentGraph
SegmentGraph::subgraph (const std::vector<std::uint32_t>& keep) const
{
  std::vector<std::int64_t> remap (size (), -1);
  SegmentGraph out;
  for (const auto s : keep)
  {
    if (s >= size () || remap[s] >= 0)
      continue;
    pcl::Indices indices = segment (s);
    remap[s] = out.addSegment (std::move (indices));
  }
  for (const auto& [u, v] : edges ())
    if (remap[u] >= 0 && remap[v] >= 0)
    {
      const SegmentEdge* e = edge (u, v);
      out.addEdge (static_cast<std::uint32_t> (remap[u]), static_cast<std::uint32_t> (remap[v]), e->border_u,
                   e->border_v);
    }
  return out;
}

std::size_t
SegmentGraph::numPoints () const
{
  std::size_t n = 0;
  for (std::uint32_t s = 0; s < size (); ++s)
    n += segment (s).size ();
  return n;
}

} // namespace shape_motif
} // namespace pcl
