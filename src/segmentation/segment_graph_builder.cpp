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
buildSegmentGraph (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                   const std::vector<pcl::Indices>& patches,
                   float contact_radius,
                   SegmentGraph& graph)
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
        PCL_ERROR ("[pcl::shape_motif::buildSegmentGraph] Point %d is in patches %d and %zu.\n",
                   static_cast<int> (idx), label[idx], s);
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

  // The cloud is borrowed, not copied: the kd-tree only needs it during this call.
  pcl::PointCloud<pcl::PointXYZ>::ConstPtr borrowed (&cloud, [] (const pcl::PointCloud<pcl::PointXYZ>*) {});
  pcl::search::KdTree<pcl::PointXYZ> tree (false);
  tree.setInputCloud (borrowed, all);
  std::map<std::pair<int, int>, pcl::Indices> border; // (own, other) -> own points near other
  pcl::Indices nn;
  std::vector<float> d2;
  std::vector<int> seen;
  for (const auto idx : *all)
  {
    const int a = label[idx];
    tree.radiusSearch (cloud[idx], contact_radius, nn, d2);
    seen.clear ();
    for (const auto q : nn)
    {
      const int b = label[q];
      if (b != a && b >= 0 && std::find (seen.begin (), seen.end (), b) == seen.end ())
      {
        seen.push_back (b);
        border[{a, b}].push_back (idx);
      }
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
