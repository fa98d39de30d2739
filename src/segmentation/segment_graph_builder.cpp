#include <pcl_shape_motif/segment_graph_builder.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <map>

namespace pcl
{
namespace shape_motif
{
bool
buildSegmentGraph (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<pcl::Indices>& patches,
                   float contact_radius, SegmentGraph& graph)
{
  return buildSegmentGraph (cloud, patches, contact_radius, nullptr, graph);
}

bool
buildSegmentGraph (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<pcl::Indices>& patches,
                   float contact_radius, const PointNeighbourhoods* neighbourhoods, SegmentGraph& graph)
{
  graph.clear ();
  if (patches.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] No patches given.\n");
    return false;
  }
  if (!(contact_radius > 0.f))
  {
    PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] Contact radius must be > 0 (got %g).\n", contact_radius);
    return false;
  }
  std::vector<int> label (cloud.size (), -1);
  pcl::IndicesPtr all (new pcl::Indices);
  for (std::size_t s = 0; s < patches.size (); ++s)
  {
    if (patches[s].empty ())
    {
      PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] Patch %zu is empty.\n", s);
      return false;
    }
    for (const auto idx : patches[s])
    {
      if (idx < 0 || static_cast<std::size_t> (idx) >= cloud.size () || !pcl::isFinite (cloud[idx]))
      {
        PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] Patch %zu: index %d out of range or not finite.\n", s,
                   static_cast<int> (idx));
        return false;
      }
      if (label[idx] != -1)
      {
        PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] Point %d is in patches %d and %zu.\n", static_cast<int> (idx),
                   label[idx], s);
        return false;
      }
      label[idx] = static_cast<int> (s);
      all->push_back (idx);
    }
  }
  for (const auto& p : patches)
    graph.addSegment (p);
  if (patches.size () == 1)
    return true;

  std::map<std::pair<int, int>, pcl::Indices> border; // (own, other) -> own points near other
  std::vector<int> seen;
  // Records, for patch point idx, every other patch among its contact neighbours nn.
  auto visit = [&] (pcl::index_t idx, const pcl::Indices& nn, std::size_t count) {
    const int a = label[idx];
    seen.clear ();
    for (std::size_t j = 0; j < count; ++j)
    {
      const int b = label[nn[j]];
      if (b != a && b >= 0 && std::find (seen.begin (), seen.end (), b) == seen.end ())
      {
        seen.push_back (b);
        border[{a, b}].push_back (idx);
      }
    }
  };
  if (neighbourhoods && neighbourhoods->covers (contact_radius, cloud.size ()))
  {
    // The leading part of each sorted list is the kd-tree's answer for the
    // contact radius; points outside the patches carry label -1 and are skipped.
    const float bound = PointNeighbourhoods::sqrBound (contact_radius);
    for (const auto idx : *all)
    {
      const auto& d2 = neighbourhoods->sqr_distances[static_cast<std::size_t> (idx)];
      std::size_t m = 0;
      while (m < d2.size () && d2[m] < bound)
        ++m;
      visit (idx, neighbourhoods->indices[static_cast<std::size_t> (idx)], m);
    }
  }
  else
  {
    // The cloud is borrowed, not copied: the kd-tree only needs it during this call.
    pcl::PointCloud<pcl::PointXYZ>::ConstPtr borrowed (&cloud, [] (const pcl::PointCloud<pcl::PointXYZ>*) {});
    pcl::search::KdTree<pcl::PointXYZ> tree (false);
    tree.setInputCloud (borrowed, all);
    pcl::Indices nn;
    std::vector<float> d2;
    for (const auto idx : *all)
    {
      tree.radiusSearch (cloud[idx], contact_radius, nn, d2);
      visit (idx, nn, nn.size ());
    }
  }
  for (auto& kv : border)
  {
    const int a = kv.first.first, b = kv.first.second;
    if (a > b)
      continue;
    auto other = border.find ({b, a});
    if (other == border.end ())
      continue; // cannot happen with a symmetric radius, kept for safety
    std::sort (kv.second.begin (), kv.second.end ());
    std::sort (other->second.begin (), other->second.end ());
    graph.addEdge (static_cast<std::uint32_t> (a), static_cast<std::uint32_t> (b), kv.second, other->second);
  }
  return true;
}

} // namespace shape_motif
} // namespace pcl
