#pragma once

#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/point_neighbourhoods.h>

#include <pcl/common/io.h> // copyPointCloud
#include <pcl/common/point_tests.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace pcl
{
namespace shape_motif
{
template <typename PointT, typename PointNT>
struct SegmentDescriptionEstimation<PointT, PointNT>::LiteralUnionData
{
  typename pcl::PointCloud<PointT>::ConstPtr cloud; // points with finite position and normal
  typename pcl::PointCloud<PointNT>::ConstPtr normals;
  std::vector<pcl::Indices> segment_points; // per segment: indices into cloud
  double fpfh_radius = 0.0;
  unsigned int threads = 1;

  bool
  describe (const std::vector<std::uint32_t>& segments, Description& out) const
  {
    out.setZero ();
    pcl::Indices idx;
    for (const auto s : segments)
    {
      if (s >= segment_points.size ())
        return false;
      idx.insert (idx.end (), segment_points[s].begin (), segment_points[s].end ());
    }
    if (idx.empty ())
      return false;
    std::sort (idx.begin (), idx.end ());
    idx.erase (std::unique (idx.begin (), idx.end ()), idx.end ());
    auto merged = pcl::make_shared<pcl::PointCloud<PointT>> ();
    auto merged_normals = pcl::make_shared<pcl::PointCloud<PointNT>> ();
    pcl::copyPointCloud (*cloud, idx, *merged);
    pcl::copyPointCloud (*normals, idx, *merged_normals);
    pcl::FPFHEstimationOMP<PointT, PointNT, pcl::FPFHSignature33> fpfh (threads);
    fpfh.setInputCloud (merged);
    fpfh.setInputNormals (merged_normals);
    fpfh.setSearchMethod (pcl::make_shared<pcl::search::KdTree<PointT>> ());
    fpfh.setRadiusSearch (fpfh_radius);
    pcl::PointCloud<pcl::FPFHSignature33> hist;
    fpfh.compute (hist);
    std::size_t n = 0;
    Description h;
    for (const auto& p : hist)
      if (normalizeHistogram (p.histogram, h))
      {
        out += h;
        ++n;
      }
    if (n == 0)
      return false;
    out /= static_cast<double> (n);
    return true;
  }
};

template <typename PointT, typename PointNT>
void
SegmentDescriptionEstimation<PointT, PointNT>::computeFPFHFromNeighbourLists (
    const PointCloud& surface, const NormalCloud& normals, const std::vector<pcl::Indices>& nn,
    const std::vector<std::vector<float>>& nd, unsigned int threads, pcl::PointCloud<pcl::FPFHSignature33>& out)
{
  const auto n = static_cast<std::ptrdiff_t> (surface.size ());
  pcl::FPFHEstimation<PointT, PointNT, pcl::FPFHSignature33> fpfh; // for its public SPFH/weighting steps
  Eigen::MatrixXf f1 = Eigen::MatrixXf::Zero (n, 11), f2 = Eigen::MatrixXf::Zero (n, 11),
                  f3 = Eigen::MatrixXf::Zero (n, 11);
  const int nt = static_cast<int> (std::max (1u, threads));
  std::vector<char> found (static_cast<std::size_t> (n), 0);
  for (std::size_t k = 0; k < found.size (); ++k)
    found[k] = nn[k].empty () ? 0 : 1;
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt) firstprivate(fpfh) if (nt > 1)
  for (std::ptrdiff_t i = 0; i < n; ++i)
  {
    const auto k = static_cast<std::size_t> (i);
    if (found[k])
      fpfh.computePointSPFHSignature (surface, normals, static_cast<int> (i), static_cast<int> (i), nn[k], f1, f2, f3);
  }
  // SPFH rows made contiguous (33 floats per point): the weighting reads one
  // row per neighbour, and the column-major Eigen matrices put its 11 bins
  // n floats apart (a cache miss per bin; measured 9 % of the whole pipeline).
  std::vector<float> spfh (static_cast<std::size_t> (n) * 33);
  for (std::ptrdiff_t i = 0; i < n; ++i)
    for (int b = 0; b < 11; ++b)
    {
      spfh[static_cast<std::size_t> (i) * 33 + b] = f1 (i, b);
      spfh[static_cast<std::size_t> (i) * 33 + 11 + b] = f2 (i, b);
      spfh[static_cast<std::size_t> (i) * 33 + 22 + b] = f3 (i, b);
    }
  out.resize (static_cast<std::size_t> (n));
  out.width = static_cast<std::uint32_t> (n);
  out.height = 1;
  out.is_dense = true;
  const float nan = std::numeric_limits<float>::quiet_NaN ();
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t i = 0; i < n; ++i)
  {
    const auto k = static_cast<std::size_t> (i);
    auto& h = out[k].histogram;
    if (!found[k])
    {
      std::fill (h, h + 33, nan);
      continue;
    }
    // FPFHEstimation::weightPointSPFHSignature, operation for operation (float
    // products and bins, double sums), so the histograms are bit-identical.
    // Surface row == point index here, so no remapping is needed.
    std::fill (h, h + 33, 0.f);
    double sum[3] = {0.0, 0.0, 0.0};
    const auto& idx = nn[k];
    const auto& dist = nd[k];
    for (std::size_t j = 0; j < idx.size (); ++j)
    {
      if (dist[j] == 0)
        continue;
      const float weight = 1.0f / dist[j];
      const float* row = &spfh[static_cast<std::size_t> (idx[j]) * 33];
      for (int part = 0; part < 3; ++part)
        for (int b = part * 11; b < part * 11 + 11; ++b)
        {
          const float v = row[b] * weight;
          sum[part] += v;
          h[b] += v;
        }
    }
    for (int part = 0; part < 3; ++part)
    {
      const double factor = sum[part] != 0 ? 100.0 / sum[part] : 0.0;
      for (int b = part * 11; b < part * 11 + 11; ++b)
        h[b] = static_cast<float> (h[b] * factor);
    }
  }
  for (std::size_t k = 0; k < out.size (); ++k)
    if (!found[k])
      out.is_dense = false;
}

// Same neighbour order as PCL's search, but each neighbourhood is searched
// once and kept, where PCL searches twice (SPFH pass and weighting pass).
// Measured: the radius search is about half of the FPFH cost.
template <typename PointT, typename PointNT>
void
SegmentDescriptionEstimation<PointT, PointNT>::computeFPFHOnce (const PointCloudConstPtr& surface,
                                                                const NormalCloud& normals, double radius,
                                                                unsigned int threads,
                                                                pcl::PointCloud<pcl::FPFHSignature33>& out)
{
  const auto n = static_cast<std::ptrdiff_t> (surface->size ());
  pcl::search::KdTree<PointT> tree;
  tree.setInputCloud (surface);
  std::vector<pcl::Indices> nn (static_cast<std::size_t> (n));
  std::vector<std::vector<float>> nd (static_cast<std::size_t> (n));
  const int nt = static_cast<int> (std::max (1u, threads));
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt) if (nt > 1)
  for (std::ptrdiff_t i = 0; i < n; ++i)
  {
    const auto k = static_cast<std::size_t> (i);
    if (!pcl::isFinite ((*surface)[k]) || tree.radiusSearch ((*surface)[k], radius, nn[k], nd[k], 0) == 0)
    {
      nn[k].clear ();
      nd[k].clear ();
    }
  }
  computeFPFHFromNeighbourLists (*surface, normals, nn, nd, threads, out);
}

template <typename PointT, typename PointNT>
void
SegmentDescriptionEstimation<PointT, PointNT>::clearResults (ObjectGraph& output)
{
  output.adjacency.clear ();
  output.description_sums.clear ();
  output.point_counts.clear ();
  output.normal_scatter_sums.clear ();
  output.scatter_weight = 0.0;
  output.words.clear ();
  output.describe_union = nullptr;
  undescribed_.clear ();
  described_indices_.clear ();
  point_histograms_.clear ();
  skipped_points_ = 0;
  fpfh_ms_ = 0.0;
}

template <typename PointT, typename PointNT>
bool
SegmentDescriptionEstimation<PointT, PointNT>::compute (ObjectGraph& output)
{
  clearResults (output);
  const std::string name = "[pcl::shape_motif::" + getClassName () + "::compute] ";
  if (!input_ || input_->empty ())
  {
    PCL_ERROR ("%sNo input cloud or empty input cloud.\n", name.c_str ());
    return false;
  }
  if (!graph_)
  {
    PCL_ERROR ("%sNo segment graph given.\n", name.c_str ());
    return false;
  }
  if (!(normal_radius_ > 0.0) || !(fpfh_radius_ > 0.0) || !std::isfinite (normal_radius_) ||
      !std::isfinite (fpfh_radius_))
  {
    PCL_ERROR ("%sRadii must be positive (normal %g, FPFH %g).\n", name.c_str (), normal_radius_, fpfh_radius_);
    return false;
  }
  if (!(scatter_weight_ >= 0.0 && scatter_weight_ < 1.0))
  {
    PCL_ERROR ("%sThe scatter weight %g is not in [0, 1).\n", name.c_str (), scatter_weight_);
    return false;
  }
  if (normals_ && normals_->size () != input_->size ())
  {
    PCL_ERROR ("%sThe number of normals (%zu) differs from the number of points (%zu).\n", name.c_str (),
               static_cast<std::size_t> (normals_->size ()), static_cast<std::size_t> (input_->size ()));
    return false;
  }
  if (!this->initCompute ())
  {
    PCL_ERROR ("%sInvalid indices.\n", name.c_str ());
    return false;
  }
  const std::size_t cloud_size = input_->size ();
  const std::size_t num_segments = graph_->size ();
  for (std::uint32_t s = 0; s < num_segments; ++s)
    for (const auto i : graph_->segment (s))
      if (i < 0 || static_cast<std::size_t> (i) >= cloud_size)
      {
        PCL_ERROR ("%sSegment %u holds index %d outside the cloud of %zu points.\n", name.c_str (), s,
                   static_cast<int> (i), cloud_size);
        this->deinitCompute ();
        return false;
      }

  if (indices_->empty ())
  {
    PCL_ERROR ("%sEmpty indices: the object has no point.\n", name.c_str ());
    this->deinitCompute ();
    return false;
  }
  // Object points with a finite position, ascending and unique.
  pcl::Indices object (indices_->begin (), indices_->end ());
  std::sort (object.begin (), object.end ());
  object.erase (std::unique (object.begin (), object.end ()), object.end ());
  const std::size_t num_requested = object.size ();
  object.erase (std::remove_if (object.begin (), object.end (),
                                [&] (pcl::index_t i) {
                                  return i < 0 || static_cast<std::size_t> (i) >= cloud_size ||
                                         !pcl::isXYZFinite ((*input_)[i]);
                                }),
                object.end ());
  this->deinitCompute ();

  auto xyz = pcl::make_shared<PointCloud> ();
  pcl::copyPointCloud (*input_, object, *xyz);
  auto normals = pcl::make_shared<NormalCloud> ();
  if (normals_)
    pcl::copyPointCloud (*normals_, object, *normals);
  else if (!xyz->empty ())
  {
    pcl::NormalEstimationOMP<PointT, PointNT> ne (threads_);
    ne.setInputCloud (xyz);
    ne.setSearchMethod (pcl::make_shared<pcl::search::KdTree<PointT>> ());
    ne.setRadiusSearch (normal_radius_);
    ne.compute (*normals);
  }

  // Keep points with finite normals; they are the FPFH input and search surface.
  pcl::Indices valid; // positions in xyz
  valid.reserve (xyz->size ());
  for (std::size_t k = 0; k < xyz->size (); ++k)
    if (pcl::isNormalFinite ((*normals)[k]))
      valid.push_back (static_cast<pcl::index_t> (k));
  auto surface = pcl::make_shared<PointCloud> ();
  auto surface_normals = pcl::make_shared<NormalCloud> ();
  pcl::copyPointCloud (*xyz, valid, *surface);
  pcl::copyPointCloud (*normals, valid, *surface_normals);

  pcl::PointCloud<pcl::FPFHSignature33> fpfh_out;
  const auto fpfh_start = std::chrono::steady_clock::now ();
  if (!surface->empty ())
  {
    if (neighbourhoods_ && neighbourhoods_->covers (fpfh_radius_, cloud_size))
    {
      // The shared lists over the input cloud, restricted to the surface.
      pcl::Indices members (valid.size ());
      for (std::size_t k = 0; k < valid.size (); ++k)
        members[k] = object[static_cast<std::size_t> (valid[k])];
      if (members.size () == cloud_size && neighbourhoods_->radius == fpfh_radius_)
        // Every cloud point is on the surface (members[k] == k) and the lists
        // have the FPFH radius: they are the search's answer as they are.
        computeFPFHFromNeighbourLists (*surface, *surface_normals, neighbourhoods_->indices,
                                       neighbourhoods_->sqr_distances, threads_, fpfh_out);
      else
      {
        std::vector<pcl::Indices> nn;
        std::vector<std::vector<float>> nd;
        restrictNeighbourhoods (*neighbourhoods_, members, fpfh_radius_, nn, nd);
        computeFPFHFromNeighbourLists (*surface, *surface_normals, nn, nd, threads_, fpfh_out);
      }
    }
    else
      computeFPFHOnce (surface, *surface_normals, fpfh_radius_, threads_, fpfh_out);
  }
  fpfh_ms_ = std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - fpfh_start).count ();

  // cloud index -> row in point_histograms_ (-1: not described).
  std::vector<int> row_of (cloud_size, -1);
  std::vector<int> surface_pos (cloud_size, -1); // cloud index -> position in surface
  described_indices_.reserve (fpfh_out.size ());
  point_histograms_.reserve (fpfh_out.size ());
  Description h;
  for (std::size_t k = 0; k < fpfh_out.size (); ++k)
  {
    const pcl::index_t cloud_idx = object[static_cast<std::size_t> (valid[k])];
    surface_pos[static_cast<std::size_t> (cloud_idx)] = static_cast<int> (k);
    if (!normalizeHistogram (fpfh_out[k].histogram, h))
      continue;
    row_of[static_cast<std::size_t> (cloud_idx)] = static_cast<int> (point_histograms_.size ());
    described_indices_.push_back (cloud_idx);
    point_histograms_.push_back (h);
  }
  skipped_points_ = num_requested - described_indices_.size ();

  output.adjacency = graph_->adjacencyLists ();
  output.description_sums.assign (num_segments, Description::Zero ());
  output.point_counts.assign (num_segments, 0u);
  output.scatter_weight = scatter_weight_;
  output.normal_scatter_sums.assign (num_segments, Eigen::Matrix3d::Zero ());
  std::vector<pcl::Indices> literal_points (literal_unions_ ? num_segments : 0);
  for (std::uint32_t s = 0; s < num_segments; ++s)
  {
    for (const auto i : graph_->segment (s))
    {
      const int r = row_of[static_cast<std::size_t> (i)];
      if (r >= 0)
      {
        output.description_sums[s] += point_histograms_[static_cast<std::size_t> (r)];
        ++output.point_counts[s];
        const auto k = static_cast<std::size_t> (surface_pos[static_cast<std::size_t> (i)]);
        const Eigen::Vector3d n = (*surface_normals)[k].getNormalVector3fMap ().template cast<double> ();
        output.normal_scatter_sums[s] += n * n.transpose ();
      }
      if (literal_unions_ && surface_pos[static_cast<std::size_t> (i)] >= 0)
        literal_points[s].push_back (surface_pos[static_cast<std::size_t> (i)]);
    }
    if (output.point_counts[s] == 0)
      undescribed_.push_back (s);
  }
  if (!undescribed_.empty ())
  {
    std::string list;
    for (const auto s : undescribed_)
      list += " " + std::to_string (s);
    PCL_WARN ("%s%zu of %zu segments have no described point (too few finite neighbours within the "
              "radii); their count is 0:%s\n",
              name.c_str (), undescribed_.size (), num_segments, list.c_str ());
  }

  if (literal_unions_)
  {
    auto data = std::make_shared<LiteralUnionData> ();
    data->cloud = surface;
    data->normals = surface_normals;
    data->segment_points = std::move (literal_points);
    data->fpfh_radius = fpfh_radius_;
    data->threads = threads_;
    output.describe_union = [data] (const std::vector<std::uint32_t>& segments, Description& out) {
      return data->describe (segments, out);
    };
  }
  return true;
}

} // namespace shape_motif
} // namespace pcl

#define PCL_INSTANTIATE_SegmentDescriptionEstimation(T)                                                                \
  template class PCL_SHAPE_MOTIF_EXPORT pcl::shape_motif::SegmentDescriptionEstimation<T, pcl::Normal>;
