// libFuzzer target: object-graph construction from arbitrary small clouds.
// Bytes -> at most 64 points (three int16 per point, +-0.16 m
// around z = 0.8 m; a flags byte adds NaN points, given segment labels and
// normals) -> ShapeMotifHierarchy::describe (voxel grid, segmentation or
// given labels, Alg. 1, FPFH sums). A successful description must be a
// consistent ObjectGraph.
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <pcl/console/print.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

namespace
{
using Classifier = pcl::shape_motif::ShapeMotifHierarchy<pcl::PointXYZ>;

void
check (bool ok)
{
  if (!ok)
    std::abort ();
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  if (size < 1)
    return 0;
  const std::uint8_t flags = data[0];
  const bool with_nan = flags & 1, with_labels = flags & 2, with_normals = flags & 4, coarse = flags & 8;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  auto labels = std::make_shared<std::vector<std::uint32_t>> ();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  // coarse: one byte per coordinate in 1.25 mm steps and no voxel grid, so the
  // segmentation sees exactly these points; else int16 in 0.005 mm steps.
  const float scale = coarse ? 0.16f / 128.f : 0.16f / 32768.f;
  std::size_t i = 1;
  while (i + 6 <= size && cloud->size () < 64)
  {
    auto coord = [&] (std::size_t k) {
      const auto v = static_cast<std::int16_t> (data[i + k] | (data[i + k + 1] << 8));
      return coarse ? static_cast<std::int8_t> (data[i + k]) * scale : v * scale;
    };
    pcl::PointXYZ p (coord (0), coord (2), 0.8f + coord (4));
    if (with_nan && (data[i] & 0x0f) == 0)
      p.x = std::numeric_limits<float>::quiet_NaN ();
    cloud->push_back (p);
    labels->push_back (data[i + 1] % 5);
    pcl::Normal n;
    n.normal_x = static_cast<float> (data[i + 2] % 3) - 1.f;
    n.normal_y = static_cast<float> (data[i + 3] % 3) - 1.f;
    n.normal_z = (data[i + 5] & 1) ? std::numeric_limits<float>::quiet_NaN () : -1.f;
    normals->push_back (n);
    i += 6;
  }
  Classifier m;
  pcl::shape_motif::ShapeMotifParameters p;
  if (coarse)
    p.voxel_leaf = 0.f; // exercise the segmentation on exactly these points
  if (!m.setParameters (p))
    std::abort ();
  pcl::shape_motif::ObjectDescription d;
  if (!m.describe (cloud, d, with_normals ? normals : nullptr, with_labels ? labels : nullptr))
    return 0;
  const auto& g = d.graph;
  check (d.cloud && g.size () >= 1 && g.size () == d.segments.size ());
  check (g.description_sums.size () == g.size () && g.point_counts.size () == g.size ());
  std::vector<std::uint32_t> all;
  for (std::uint32_t s = 0; s < g.size (); ++s)
  {
    all.push_back (s);
    for (const auto t : g.adjacency[s])
    {
      check (t < g.size () && t != s);
      const auto& back = g.adjacency[t];
      check (std::find (back.begin (), back.end (), s) != back.end ());
    }
    for (const auto idx : d.segments.segment (s))
      check (idx >= 0 && static_cast<std::size_t> (idx) < d.cloud->size ());
  }
  pcl::shape_motif::Description u;
  if (g.describe (all, u))
    check (u.allFinite () && std::abs (u.sum () - 1.0) < 1e-6);
  return 0;
}
