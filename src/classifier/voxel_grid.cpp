#include <pcl_shape_motif/voxel_grid.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>

namespace pcl
{
namespace shape_motif
{
void
voxelGrid (const pcl::PointCloud<pcl::PointXYZ>& in, const pcl::PointCloud<pcl::Normal>* normals,
           const std::vector<std::uint32_t>* labels, float leaf, pcl::PointCloud<pcl::PointXYZ>& out,
           pcl::PointCloud<pcl::Normal>* out_normals, std::vector<std::uint32_t>* out_labels)
{
  struct Entry
  {
    std::uint32_t label;
    std::int64_t x, y, z;
    std::uint32_t index;
  };
  std::vector<Entry> entries;
  entries.reserve (in.size ());
  const double inv = 1.0 / static_cast<double> (leaf);
  for (std::uint32_t i = 0; i < in.size (); ++i)
  {
    const auto& p = in[i];
    entries.push_back ({labels ? (*labels)[i] : 0u, static_cast<std::int64_t> (std::floor (p.x * inv)),
                        static_cast<std::int64_t> (std::floor (p.y * inv)),
                        static_cast<std::int64_t> (std::floor (p.z * inv)), i});
  }
  auto key_less = [] (const Entry& a, const Entry& b) {
    return std::tie (a.label, a.x, a.y, a.z, a.index) < std::tie (b.label, b.x, b.y, b.z, b.index);
  };
  std::sort (entries.begin (), entries.end (), key_less);
  out.clear ();
  if (out_normals)
    out_normals->clear ();
  if (out_labels)
    out_labels->clear ();
  for (std::size_t b = 0; b < entries.size ();)
  {
    std::size_t e = b;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero ();
    Eigen::Vector3d nsum = Eigen::Vector3d::Zero ();
    std::size_t nvalid = 0;
    while (e < entries.size () && entries[e].label == entries[b].label && entries[e].x == entries[b].x &&
           entries[e].y == entries[b].y && entries[e].z == entries[b].z)
    {
      sum += in[entries[e].index].getVector3fMap ().cast<double> ();
      if (normals)
      {
        const auto& n = (*normals)[entries[e].index];
        if (std::isfinite (n.normal_x) && std::isfinite (n.normal_y) && std::isfinite (n.normal_z))
        {
          nsum += Eigen::Vector3d (n.normal_x, n.normal_y, n.normal_z);
          ++nvalid;
        }
      }
      ++e;
    }
    pcl::PointXYZ p;
    p.getVector3fMap () = (sum / static_cast<double> (e - b)).cast<float> ();
    out.push_back (p);
    if (out_normals)
    {
      pcl::Normal n;
      const double len = nsum.norm ();
      if (nvalid > 0 && len > 1e-9)
      {
        n.getNormalVector3fMap () = (nsum / len).cast<float> ();
        n.curvature = 0.f;
      }
      else
      {
        n.normal_x = n.normal_y = n.normal_z = n.curvature = std::numeric_limits<float>::quiet_NaN ();
      }
      out_normals->push_back (n);
    }
    if (out_labels)
      out_labels->push_back (entries[b].label);
    b = e;
  }
  out.width = static_cast<std::uint32_t> (out.size ());
  out.height = 1;
  out.is_dense = true;
}

} // namespace shape_motif
} // namespace pcl
