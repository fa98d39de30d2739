// The shape distribution of an object: PCL's ESF (Wohlkinger and Vincze,
// Ensemble of Shape Functions) with its random sampling made reproducible
// and its number of samples a parameter.
//
// Why: ESFEstimation::computeESF calls srand(time(nullptr)) and then draws
// point triples with rand(), so the signature changes from one second to
// the next and concurrent computations share glibc's global rand state.
// Fixing the seed "before compute" cannot work: the srand call is inside.
// Instead, DeterministicEsf derives from pcl::ESFEstimation and replaces
// computeFeature and the sampling loop of computeESF. The loop body below is
// PCL's computeESF, and mark() and traceLine() are PCL's voxelize9/cleanup9
// and lci (features/impl/esf.hpp, BSD licence, Copyright (c) 2010-2012 Willow
// Garage, Inc., 2012- Open Perception, Inc.), with five changes: rand() is
// replaced by a std::minstd_rand seeded per call (its sequence is fixed by
// the standard); rejected triples are bounded (PCL loops forever on a cloud
// without non-degenerate triangles); the number of sampled triples is a
// parameter (PCL's is 20 000); the 64^3 occupancy grid is one bit array
// (32 KiB, in L1 cache) instead of PCL's vector of vectors of vectors of
// bytes, walked by flat index without branches (the same voxels in the same
// order); and a triple with a NaN angle is rejected
// before PCL's undefined cast of it to int (what x86 gives in effect). The
// bins are PCL's for the same triples.

#include "description/shape_distribution.h"

#include <pcl/common/centroid.h>
#include <pcl/common/distances.h>
#include <pcl/common/transforms.h>
#include <pcl/features/esf.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
class DeterministicEsf : public pcl::ESFEstimation<pcl::PointXYZ, pcl::ESFSignature640>
{
public:
  /// Seed and number of sampled point triples of the next compute().
  void
  configure (std::uint32_t seed, unsigned samples)
  {
    seed_ = seed;
    samples_ = samples;
  }

  bool
  ok () const
  {
    return ok_;
  }

  /// ESFEstimation::compute without Feature::initCompute, which builds a k-d
  /// tree of the points that ESF never searches (compute calls it by its
  /// qualified name, so an override would not be reached).
  /// \return false when PCLBase refuses the input (then \a output is empty)
  bool
  computeSignature (PointCloudOut& output)
  {
    output.clear ();
    if (!pcl::PCLBase<pcl::PointXYZ>::initCompute ())
      return false;
    if (!surface_)
    {
      fake_surface_ = true;
      surface_ = input_;
    }
    output.header = input_->header;
    computeFeature (output);
    deinitCompute ();
    return true;
  }

protected:
  void
  computeFeature (PointCloudOut& output) override
  {
    // As ESFEstimation::computeFeature, with our own scaled copy (PCL's
    // local_cloud_ is private): centre, scale to radius GRIDSIZE_H.
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid (*surface_, centroid);
    pcl::demeanPointCloud (*surface_, centroid, local_);
    float max_distance = 0.0f;
    const pcl::PointXYZ cog (0, 0, 0);
    for (const auto& p : local_)
      max_distance = std::max (max_distance, pcl::euclideanDistance (cog, p));
    ok_ = max_distance > 0.0f && std::isfinite (max_distance);
    std::vector<float> hist;
    if (ok_)
    {
      Eigen::Affine3f m = Eigen::Affine3f::Identity ();
      m.scale (1.0f / max_distance * static_cast<float> (GRIDSIZE_H));
      pcl::transformPointCloud (local_, local_, m);
      mark (local_, true);
      ok_ = computeSeededEsf (local_, hist);
      mark (local_, false);
    }
    output.resize (1);
    output.width = 1;
    output.height = 1;
    for (std::size_t d = 0; d < 640; ++d)
      output[0].histogram[d] = ok_ && d < hist.size () ? hist[d] : 0.0f;
  }

private:
  // PCL's voxelize9 (set) and cleanup9 (clear) on a bit grid: every point
  // sets the 3 x 3 x 3 voxels around its own. A 64-bit word is one z row of
  // the grid (x, y), so the three z voxels are one mask.
  void
  mark (const PointCloudIn& cloud, bool set)
  {
    if (rows_.empty ())
      rows_.assign (GRIDSIZE * GRIDSIZE, 0);
    for (const auto& point : cloud)
    {
      const int xx = cell (point.x), yy = cell (point.y), zz = cell (point.z);
      std::uint64_t mask = 0;
      for (int z = std::max (zz - 1, 0); z <= std::min (zz + 1, GRIDSIZE - 1); ++z)
        mask |= std::uint64_t{1} << z;
      for (int x = std::max (xx - 1, 0); x <= std::min (xx + 1, GRIDSIZE - 1); ++x)
        for (int y = std::max (yy - 1, 0); y <= std::min (yy + 1, GRIDSIZE - 1); ++y)
        {
          std::uint64_t& row = rows_[static_cast<std::size_t> (x) * GRIDSIZE + static_cast<std::size_t> (y)];
          row = set ? (row | mask) : (row & ~mask);
        }
    }
  }

  // PCL's grid cell of a coordinate of the scaled cloud (radius GRIDSIZE_H).
  // Clamped to the grid: the farthest point of the scaled cloud may round to
  // just beyond the radius (PCL then indexes one past its grid).
  static int
  cell (float v)
  {
    const int c =
        v < 0.0 ? static_cast<int> (std::floor (v) + GRIDSIZE_H) : static_cast<int> (std::ceil (v) + GRIDSIZE_H - 1);
    return std::min (std::max (c, 0), GRIDSIZE - 1);
  }

  static std::size_t
  voxel (int x, int y, int z)
  {
    return (static_cast<std::size_t> (x) * GRIDSIZE + static_cast<std::size_t> (y)) * GRIDSIZE +
           static_cast<std::size_t> (z);
  }

  // PCL's lci (3-D Bresenham from voxel 1 to voxel 2, counting the occupied
  // voxels on the way) on the flat grid: 0 the line runs inside the
  // surface, 1 outside, 2 mixed (ratio = share inside).
  int
  traceLine (const int x1, const int y1, const int z1, const int x2, const int y2, const int z2, float& ratio,
             int& incnt, int& pointcount) const
  {
    // The voxels are visited by their flat index: each axis step adds its stride.
    constexpr std::ptrdiff_t stride[3] = {GRIDSIZE * GRIDSIZE, GRIDSIZE, 1};
    const std::ptrdiff_t step[3] = {x2 - x1 < 0 ? -stride[0] : stride[0], y2 - y1 < 0 ? -stride[1] : stride[1],
                                    z2 - z1 < 0 ? -stride[2] : stride[2]};
    const int l = std::abs (x2 - x1), m = std::abs (y2 - y1), n = std::abs (z2 - z1);
    // The axis of the longest extent steps every voxel; the other two when their error says so.
    int major = 0, a = 1, b = 2;
    int len = l, da = m, db = n;
    if (!((l >= m) & (l >= n)))
    {
      if ((m >= l) & (m >= n))
      {
        major = 1, a = 0, b = 2;
        len = m, da = l, db = n;
      }
      else
      {
        major = 2, a = 1, b = 0;
        len = n, da = m, db = l;
      }
    }
    const std::ptrdiff_t step_major = step[major], step_a = step[a], step_b = step[b];
    const std::uint64_t* rows = rows_.data ();
    const auto occupied = [rows] (std::ptrdiff_t v) { return static_cast<int> ((rows[v >> 6] >> (v & 63)) & 1u); };
    std::ptrdiff_t at = static_cast<std::ptrdiff_t> (voxel (x1, y1, z1));
    int voxel_in = 0;
    int err_1 = 2 * da - len;
    int err_2 = 2 * db - len;
    // Branch-free: whether a minor axis steps is as random as the line.
    for (int i = 1; i < len; ++i)
    {
      voxel_in += occupied (at);
      const int s1 = -static_cast<int> (err_1 > 0), s2 = -static_cast<int> (err_2 > 0);
      at += step_major + (step_a & s1) + (step_b & s2);
      err_1 += 2 * da - (2 * len & s1);
      err_2 += 2 * db - (2 * len & s2);
    }
    voxel_in += occupied (at);
    const int voxelcount = std::max (len, 1);
    incnt = voxel_in;
    pointcount = voxelcount;
    if (voxel_in >= voxelcount - 1)
      return 0;
    if (voxel_in <= 7)
      return 1;
    ratio = static_cast<float> (voxel_in) / static_cast<float> (voxelcount);
    return 2;
  }

  bool
  computeSeededEsf (PointCloudIn& pc, std::vector<float>& hist)
  {
    std::minstd_rand rng (seed_ == 0 ? 1u : seed_);
    const std::size_t max_attempts = std::size_t{samples_} * 500u;
    std::size_t attempts = 0;
    if (pc.size () < 3)
      return false;
    const int binsize = 64;
    const unsigned int sample_size = samples_;
    const auto maxindex = pc.size ();

    std::vector<float> d2v, d1v, d3v, wt_d3;
    std::vector<int> wt_d2;
    d1v.reserve (sample_size);
    d2v.reserve (sample_size * 3);
    d3v.reserve (sample_size);
    wt_d2.reserve (sample_size * 3);
    wt_d3.reserve (sample_size);

    float h_in[binsize] = {0};
    float h_out[binsize] = {0};
    float h_mix[binsize] = {0};
    float h_mix_ratio[binsize] = {0};

    float h_a3_in[binsize] = {0};
    float h_a3_out[binsize] = {0};
    float h_a3_mix[binsize] = {0};

    float h_d3_in[binsize] = {0};
    float h_d3_out[binsize] = {0};
    float h_d3_mix[binsize] = {0};

    float ratio = 0.0;
    float pih = static_cast<float> (M_PI) / 2.0f;
    float a, b, c, s;
    int th1, th2, th3;
    int vxlcnt = 0;
    int pcnt1, pcnt2, pcnt3;
    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      // Degenerate clouds (collinear, < 3 distinct points) reject every triple:
      // bound the attempts instead of looping forever as PCL 1.13 does.
      if (++attempts > max_attempts)
        return false;
      // get a new random point
      int index1 = static_cast<int> (rng () % maxindex);
      int index2 = static_cast<int> (rng () % maxindex);
      int index3 = static_cast<int> (rng () % maxindex);

      if (index1 == index2 || index1 == index3 || index2 == index3)
      {
        nn_idx--;
        continue;
      }

      Eigen::Vector4f p1 = pc[index1].getVector4fMap ();
      Eigen::Vector4f p2 = pc[index2].getVector4fMap ();
      Eigen::Vector4f p3 = pc[index3].getVector4fMap ();

      // A3
      Eigen::Vector4f v21 (p2 - p1);
      Eigen::Vector4f v31 (p3 - p1);
      Eigen::Vector4f v23 (p2 - p3);
      a = v21.norm ();
      b = v31.norm ();
      c = v23.norm ();
      s = (a + b + c) * 0.5f;
      if (s * (s - a) * (s - b) * (s - c) <= 0.001f)
      {
        nn_idx--;
        continue;
      }

      v21.normalize ();
      v31.normalize ();
      v23.normalize ();

      // A |dot| rounded above 1 gives acos NaN: PCL casts it to int (undefined;
      // INT_MIN on x86, which its range test then rejects). The triple is
      // rejected here before the cast, as PCL does on x86.
      const float t1 = pcl_round (std::acos (std::abs (v21.dot (v31))) / pih * (binsize - 1));
      const float t2 = pcl_round (std::acos (std::abs (v23.dot (v31))) / pih * (binsize - 1));
      const float t3 = pcl_round (std::acos (std::abs (v23.dot (v21))) / pih * (binsize - 1));
      const auto in_range = [&] (float t) { return t >= 0.f && t < static_cast<float> (binsize); };
      if (!in_range (t1) || !in_range (t2) || !in_range (t3))
      {
        nn_idx--;
        continue;
      }
      th1 = static_cast<int> (t1);
      th2 = static_cast<int> (t2);
      th3 = static_cast<int> (t3);

      // D2
      d2v.push_back (pcl::euclideanDistance (pc[index1], pc[index2]));
      d2v.push_back (pcl::euclideanDistance (pc[index1], pc[index3]));
      d2v.push_back (pcl::euclideanDistance (pc[index2], pc[index3]));

      int vxlcnt_sum = 0;
      int p_cnt = 0;
      // IN, OUT, MIXED, Ratio line tracing, index1->index2, index1->index3, index2->index3
      const int c1[3] = {cell (p1[0]), cell (p1[1]), cell (p1[2])};
      const int c2[3] = {cell (p2[0]), cell (p2[1]), cell (p2[2])};
      const int c3[3] = {cell (p3[0]), cell (p3[1]), cell (p3[2])};
      auto trace = [&] (const int* from, const int* to, int& pcnt) {
        wt_d2.push_back (traceLine (from[0], from[1], from[2], to[0], to[1], to[2], ratio, vxlcnt, pcnt));
        if (wt_d2.back () == 2)
          h_mix_ratio[static_cast<int> (pcl_round (ratio * (binsize - 1)))]++;
        vxlcnt_sum += vxlcnt;
        p_cnt += pcnt;
      };
      trace (c1, c2, pcnt1);
      trace (c1, c3, pcnt2);
      trace (c2, c3, pcnt3);

      // D3 ( herons formula )
      d3v.push_back (std::sqrt (std::sqrt (s * (s - a) * (s - b) * (s - c))));
      if (vxlcnt_sum <= 21)
      {
        wt_d3.push_back (0);
        h_a3_out[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_out[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_out[th3] += static_cast<float> (pcnt2) / 32.0f;
      }
      else if (p_cnt - vxlcnt_sum < 4)
      {
        h_a3_in[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_in[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_in[th3] += static_cast<float> (pcnt2) / 32.0f;
        wt_d3.push_back (1);
      }
      else
      {
        h_a3_mix[th1] += static_cast<float> (pcnt3) / 32.0f;
        h_a3_mix[th2] += static_cast<float> (pcnt1) / 32.0f;
        h_a3_mix[th3] += static_cast<float> (pcnt2) / 32.0f;
        wt_d3.push_back (static_cast<float> (vxlcnt_sum) / static_cast<float> (p_cnt));
      }
    }
    // Normalizing, get max
    float maxd2 = 0;
    float maxd3 = 0;

    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      // get max of Dx
      if (d2v[nn_idx] > maxd2)
        maxd2 = d2v[nn_idx];
      if (d2v[sample_size + nn_idx] > maxd2)
        maxd2 = d2v[sample_size + nn_idx];
      if (d2v[sample_size * 2 + nn_idx] > maxd2)
        maxd2 = d2v[sample_size * 2 + nn_idx];
      if (d3v[nn_idx] > maxd3)
        maxd3 = d3v[nn_idx];
    }

    // Normalize and create histogram
    int index;
    for (std::size_t nn_idx = 0; nn_idx < sample_size; ++nn_idx)
    {
      if (wt_d3[nn_idx] >= 0.999) // IN
      {
        index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
        if (index >= 0 && index < binsize)
          h_d3_in[index]++;
      }
      else
      {
        if (wt_d3[nn_idx] <= 0.001) // OUT
        {
          index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
          if (index >= 0 && index < binsize)
            h_d3_out[index]++;
        }
        else
        {
          index = static_cast<int> (pcl_round (d3v[nn_idx] / maxd3 * (binsize - 1)));
          if (index >= 0 && index < binsize)
            h_d3_mix[index]++;
        }
      }
    }
    // normalize and create histogram
    for (std::size_t nn_idx = 0; nn_idx < d2v.size (); ++nn_idx)
    {
      if (wt_d2[nn_idx] == 0)
        h_in[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
      if (wt_d2[nn_idx] == 1)
        h_out[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
      if (wt_d2[nn_idx] == 2)
        h_mix[static_cast<int> (pcl_round (d2v[nn_idx] / maxd2 * (binsize - 1)))]++;
    }

    // float weights[10] = {1,  1,  1,  1,  1,  1,  1,  1 , 1 ,  1};
    float weights[10] = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 1.0f, 1.0f, 2.0f, 2.0f, 2.0f};

    hist.reserve (binsize * 10);
    for (const float& i : h_a3_in)
      hist.push_back (i * weights[0]);
    for (const float& i : h_a3_out)
      hist.push_back (i * weights[1]);
    for (const float& i : h_a3_mix)
      hist.push_back (i * weights[2]);

    for (const float& i : h_d3_in)
      hist.push_back (i * weights[3]);
    for (const float& i : h_d3_out)
      hist.push_back (i * weights[4]);
    for (const float& i : h_d3_mix)
      hist.push_back (i * weights[5]);

    for (const float& i : h_in)
      hist.push_back (i * 0.5f * weights[6]);
    for (const float& i : h_out)
      hist.push_back (i * weights[7]);
    for (const float& i : h_mix)
      hist.push_back (i * weights[8]);
    for (const float& i : h_mix_ratio)
      hist.push_back (i * 0.5f * weights[9]);

    float sm = 0;
    for (const float& i : hist)
      sm += i;

    for (float& i : hist)
      i /= sm;
    return std::isfinite (sm) && sm > 0.0f;
  }

  std::vector<std::uint64_t> rows_; ///< 64^3 occupancy bits, a word per z row; all 0 between calls
  std::uint32_t seed_ = 42;
  unsigned samples_ = kEsfSamples;
  bool ok_ = false;
  PointCloudIn local_;
};

} // namespace

bool
computeShapeDistribution (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& points, unsigned samples, std::uint32_t seed,
                          std::vector<float>& signature)
{
  signature.clear ();
  if (!points || points->size () < 3 || samples == 0)
    return false;
  // One estimator per thread: its constructor allocates PCL's 64^3 grid as
  // 4 096 vectors, a cost comparable to a small signature's sampling.
  thread_local DeterministicEsf esf;
  esf.configure (seed, samples);
  esf.setInputCloud (points);
  pcl::PointCloud<pcl::ESFSignature640> out;
  if (!esf.computeSignature (out) || out.size () != 1 || !esf.ok ())
    return false;
  signature.assign (out[0].histogram, out[0].histogram + kShapeDistributionBins);
  for (const float v : signature)
    if (!std::isfinite (v))
    {
      signature.clear ();
      return false;
    }
  return true;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
