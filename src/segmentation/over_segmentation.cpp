#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/impl/over_segmentation.hpp>

#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/region_growing.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <tuple>
#include <limits>
#include <map>

namespace pcl
{
namespace shape_motif
{
void
computeNormals (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& valid, float radius,
                pcl::PointCloud<pcl::Normal>& normals)
{
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  pcl::Normal invalid;
  invalid.normal_x = invalid.normal_y = invalid.normal_z = invalid.curvature = nan;
  normals.clear ();
  normals.assign (cloud->size (), invalid);
  normals.is_dense = false;
  if (valid.empty ())
    return;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (cloud);
  ne.setIndices (pcl::IndicesPtr (new pcl::Indices (valid)));
  ne.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch (radius);
  pcl::PointCloud<pcl::Normal> sub;
  ne.compute (sub);
  if (sub.size () != valid.size ())
    return;
  for (std::size_t k = 0; k < valid.size (); ++k)
    normals[valid[k]] = sub[k];
}

bool
regionGrowingPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                      const OverSegmentationParameters& params, std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  if (valid.empty ())
    return false;
  pcl::RegionGrowing<pcl::PointXYZ, pcl::Normal> rg;
  rg.setInputCloud (cloud);
  rg.setIndices (pcl::IndicesPtr (new pcl::Indices (valid)));
  // RegionGrowing 1.13 takes a non-const pointer but only reads the normals.
  rg.setInputNormals (std::const_pointer_cast<pcl::PointCloud<pcl::Normal>> (normals));
  rg.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
  rg.setNumberOfNeighbours (std::max (1u, params.rg_neighbours));
  rg.setSmoothnessThreshold (params.rg_smoothness_angle);
  rg.setCurvatureThreshold (params.rg_curvature_threshold);
  rg.setMinClusterSize (1);
  rg.setMaxClusterSize (std::numeric_limits<pcl::uindex_t>::max ());
  std::vector<pcl::PointIndices> clusters;
  rg.extract (clusters);
  for (auto& c : clusters)
    patches.push_back (std::move (c.indices));
  return !patches.empty ();
}

bool
supervoxelPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                   const OverSegmentationParameters& params, std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  if (valid.empty ())
    return false;
  // VCCS works on its whole input cloud: hand it the valid points only.
  pcl::PointCloud<pcl::PointXYZ>::Ptr sub (new pcl::PointCloud<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr sub_normals (new pcl::PointCloud<pcl::Normal>);
  sub->reserve (valid.size ());
  sub_normals->reserve (valid.size ());
  for (const auto idx : valid)
  {
    sub->push_back ((*cloud)[idx]);
    sub_normals->push_back ((*normals)[idx]);
  }
  pcl::SupervoxelClustering<pcl::PointXYZ> vccs (params.sv_voxel_resolution, params.sv_seed_resolution);
  vccs.setUseSingleCameraTransform (false);
  vccs.setInputCloud (sub);
  vccs.setNormalCloud (sub_normals);
  vccs.setColorImportance (0.f);
  vccs.setSpatialImportance (params.sv_spatial_importance);
  vccs.setNormalImportance (params.sv_normal_importance);
  std::map<std::uint32_t, pcl::Supervoxel<pcl::PointXYZ>::Ptr> clusters;
  vccs.extract (clusters);
  const auto labeled = vccs.getLabeledCloud ();
  if (!labeled || labeled->size () != sub->size ())
    return false;

  std::vector<std::uint32_t> label (sub->size (), 0);
  pcl::Indices labeled_idx;
  for (std::size_t k = 0; k < sub->size (); ++k)
  {
    label[k] = (*labeled)[k].label;
    if (label[k] != 0)
      labeled_idx.push_back (static_cast<pcl::index_t> (k));
  }
  if (labeled_idx.empty ())
  {
    // Too few points for a single seed: the whole candidate is one patch.
    patches.push_back (valid);
    return true;
  }
  if (labeled_idx.size () < sub->size ())
  {
    // Points VCCS left unlabeled join the patch of their nearest labeled point.
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setInputCloud (sub, pcl::IndicesPtr (new pcl::Indices (labeled_idx)));
    pcl::Indices nn (1);
    std::vector<float> d2 (1);
    std::vector<std::uint32_t> fixed = label;
    for (std::size_t k = 0; k < sub->size (); ++k)
      if (label[k] == 0 && tree.nearestKSearch ((*sub)[k], 1, nn, d2) == 1)
        fixed[k] = label[nn[0]];
    label.swap (fixed);
  }
  std::map<std::uint32_t, pcl::Indices> by_label;
  for (std::size_t k = 0; k < sub->size (); ++k)
    if (label[k] != 0)
      by_label[label[k]].push_back (valid[k]);
  for (auto& kv : by_label)
    patches.push_back (std::move (kv.second));
  return !patches.empty ();
}

namespace
{
/// One seeded flood (step 2 of SeededGrowingOverSegmentation). \a label[i] is
/// the patch of valid point i (position in \a valid) on return.
void
floodFromSeeds (const std::vector<Eigen::Vector3f>& pos, const std::vector<Eigen::Vector3f>& nrm,
                const std::vector<std::vector<std::uint32_t>>& adjacency, std::vector<std::uint32_t> seeds,
                float spatial_weight, float normal_weight, std::vector<std::int64_t>& label)
{
  const std::size_t n = pos.size ();
  label.assign (n, -1);
  std::vector<float> best (n, std::numeric_limits<float>::infinity ());
  struct Item
  {
    float d;
    std::uint32_t point, seed;
    bool
    operator> (const Item& o) const
    {
      return std::tie (d, point, seed) > std::tie (o.d, o.point, o.seed);
    }
  };
  std::vector<Item> heap;
  heap.reserve (4 * n);
  std::vector<Eigen::Vector3f> centre, axis;
  auto distance = [&] (std::uint32_t p, std::uint32_t s) {
    return spatial_weight * (pos[p] - centre[s]).norm () + normal_weight * (1.f - std::abs (nrm[p].dot (axis[s])));
  };
  auto push_seed = [&] (std::uint32_t p) {
    const auto s = static_cast<std::uint32_t> (centre.size ());
    centre.push_back (pos[p]);
    axis.push_back (nrm[p]);
    best[p] = 0.f;
    heap.push_back ({0.f, p, s});
    std::push_heap (heap.begin (), heap.end (), std::greater<Item> ());
  };
  auto drain = [&] () {
    while (!heap.empty ())
    {
      std::pop_heap (heap.begin (), heap.end (), std::greater<Item> ());
      const Item it = heap.back ();
      heap.pop_back ();
      if (label[it.point] >= 0)
        continue;
      label[it.point] = it.seed;
      for (const auto q : adjacency[it.point])
        if (label[q] < 0)
        {
          const float d = distance (q, it.seed);
          if (d < best[q])
          {
            best[q] = d;
            heap.push_back ({d, q, it.seed});
            std::push_heap (heap.begin (), heap.end (), std::greater<Item> ());
          }
        }
    }
  };
  std::sort (seeds.begin (), seeds.end ());
  seeds.erase (std::unique (seeds.begin (), seeds.end ()), seeds.end ());
  centre.reserve (seeds.size ());
  axis.reserve (seeds.size ());
  for (const auto p : seeds)
    push_seed (p);
  drain ();
  // Parts no seed reached (separate pieces of the candidate): a patch each.
  for (std::uint32_t p = 0; p < n; ++p)
    if (label[p] < 0)
    {
      push_seed (p);
      drain ();
    }
}
} // namespace

bool
seededGrowingPatches (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                      const pcl::PointCloud<pcl::Normal>::ConstPtr& normals, const pcl::Indices& valid,
                      const OverSegmentationParameters& params, const PointNeighbourhoods* neighbourhoods,
                      std::vector<pcl::Indices>& patches)
{
  patches.clear ();
  if (valid.empty ())
    return false;
  const double seed_res = params.sv_seed_resolution;
  const double radius = 2.0 * static_cast<double> (params.sv_voxel_resolution);
  if (!(seed_res > 0.0) || !(radius > 0.0) || !std::isfinite (seed_res) || !std::isfinite (radius))
  {
    PCL_ERROR ("[pcl::shape_motif::SeededGrowingOverSegmentation] Seed (%g) and voxel (%g) resolutions must be "
               "finite and > 0.\n",
               seed_res, 0.5 * radius);
    return false;
  }
  const std::size_t n = valid.size ();
  std::vector<std::int64_t> position (cloud->size (), -1);
  std::vector<Eigen::Vector3f> pos (n), nrm (n);
  for (std::size_t k = 0; k < n; ++k)
  {
    position[static_cast<std::size_t> (valid[k])] = static_cast<std::int64_t> (k);
    pos[k] = (*cloud)[valid[k]].getVector3fMap ();
    nrm[k] = (*normals)[valid[k]].getNormalVector3fMap ();
  }
  // Neighbours within the radius, among the valid points.
  PointNeighbourhoods searched;
  if (!neighbourhoods || !neighbourhoods->covers (radius, cloud->size ()))
  {
    if (!computePointNeighbourhoods (cloud, radius, searched))
      return false;
    neighbourhoods = &searched;
  }
  const float bound = PointNeighbourhoods::sqrBound (radius);
  std::vector<std::vector<std::uint32_t>> adjacency (n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const auto& idx = neighbourhoods->indices[static_cast<std::size_t> (valid[k])];
    const auto& d2 = neighbourhoods->sqr_distances[static_cast<std::size_t> (valid[k])];
    for (std::size_t j = 0; j < idx.size () && d2[j] < bound; ++j)
    {
      const auto q = position[static_cast<std::size_t> (idx[j])];
      if (q >= 0 && static_cast<std::size_t> (q) != k)
        adjacency[k].push_back (static_cast<std::uint32_t> (q));
    }
  }
  // 1. Seeds on the grid of the seed resolution.
  struct Cell
  {
    std::int64_t x, y, z;
    std::uint32_t point;
  };
  std::vector<Cell> cells (n);
  const double inv = 1.0 / seed_res;
  for (std::size_t k = 0; k < n; ++k)
    cells[k] = {static_cast<std::int64_t> (std::floor (pos[k].x () * inv)),
                static_cast<std::int64_t> (std::floor (pos[k].y () * inv)),
                static_cast<std::int64_t> (std::floor (pos[k].z () * inv)), static_cast<std::uint32_t> (k)};
  std::sort (cells.begin (), cells.end (), [] (const Cell& a, const Cell& b) {
    return std::tie (a.x, a.y, a.z, a.point) < std::tie (b.x, b.y, b.z, b.point);
  });
  // VCCS's seeds: for each occupied cell, the point nearest to the cell's
  // centre (searched in the 3 x 3 x 3 cells around it, which holds every point
  // closer than the cell's half diagonal, so the nearest overall); cells
  // whose nearest point is the same share one seed.
  std::map<std::tuple<std::int64_t, std::int64_t, std::int64_t>, std::pair<std::size_t, std::size_t>> ranges;
  for (std::size_t b = 0; b < n;)
  {
    std::size_t e = b;
    while (e < n && cells[e].x == cells[b].x && cells[e].y == cells[b].y && cells[e].z == cells[b].z)
      ++e;
    ranges.emplace (std::make_tuple (cells[b].x, cells[b].y, cells[b].z), std::make_pair (b, e));
    b = e;
  }
  std::vector<std::uint32_t> seeds;
  seeds.reserve (ranges.size ());
  for (const auto& [key, range] : ranges)
  {
    const auto [cx, cy, cz] = key;
    const Eigen::Vector3f centre (static_cast<float> ((static_cast<double> (cx) + 0.5) * seed_res),
                                  static_cast<float> ((static_cast<double> (cy) + 0.5) * seed_res),
                                  static_cast<float> ((static_cast<double> (cz) + 0.5) * seed_res));
    std::uint32_t best = cells[range.first].point;
    float best_d = std::numeric_limits<float>::infinity ();
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz)
        {
          const auto it = ranges.find (std::make_tuple (cx + dx, cy + dy, cz + dz));
          if (it == ranges.end ())
            continue;
          for (std::size_t c = it->second.first; c < it->second.second; ++c)
          {
            const std::uint32_t p = cells[c].point;
            const float d = (pos[p] - centre).squaredNorm ();
            if (d < best_d || (d == best_d && p < best))
            {
              best_d = d;
              best = p;
            }
          }
        }
    seeds.push_back (best);
  }
  const float ws = params.sv_spatial_importance / static_cast<float> (seed_res);
  const float wn = params.sv_normal_importance;
  std::vector<std::int64_t> label;
  floodFromSeeds (pos, nrm, adjacency, seeds, ws, wn, label);
  std::int64_t count = 0;
  for (const auto l : label)
    count = std::max (count, l + 1);
  patches.assign (static_cast<std::size_t> (count), pcl::Indices ());
  for (std::uint32_t p = 0; p < n; ++p)
    patches[static_cast<std::size_t> (label[p])].push_back (valid[p]);
  return true;
}

void
canonicalizePatches (std::vector<pcl::Indices>& patches)
{
  patches.erase (std::remove_if (patches.begin (), patches.end (), [] (const pcl::Indices& p) { return p.empty (); }),
                 patches.end ());
  for (auto& p : patches)
    std::sort (p.begin (), p.end ());
  std::sort (patches.begin (), patches.end (),
             [] (const pcl::Indices& a, const pcl::Indices& b) { return a.front () < b.front (); });
}
} // namespace shape_motif
} // namespace pcl

#ifndef PCL_NO_PRECOMPILE
#include <pcl_shape_motif/point_types.h>

#include <pcl/impl/instantiate.hpp>
PCL_INSTANTIATE_PRODUCT (OverSegmentation, (PCL_SHAPE_MOTIF_POINT_TYPES)(PCL_SHAPE_MOTIF_NORMAL_TYPES))
#endif
