// The floor of the FPFH pass: its arithmetic alone, on flat arrays.
#include "common/work_floor.h"

#include <pcl/common/eigen.h>
#include <pcl/features/pfh_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace shape_motif_apps
{
namespace
{
/// Neighbour lists as one flat array (compressed rows).
struct Rows
{
  std::vector<std::size_t> start{0};
  std::vector<int> index;
  std::vector<float> inverse_distance; ///< FPFH rows only
};

Rows
rowsWithin (const pcl::shape_motif::PointNeighbourhoods& nbh, double radius, bool self, bool weights)
{
  Rows r;
  const float bound = pcl::shape_motif::PointNeighbourhoods::sqrBound (radius);
  for (std::size_t i = 0; i < nbh.size (); ++i)
  {
    for (std::size_t k = 0; k < nbh.indices[i].size (); ++k)
    {
      const int j = nbh.indices[i][k];
      const float d2 = nbh.sqr_distances[i][k];
      if (d2 >= bound || (!self && j == static_cast<int> (i)))
        continue;
      r.index.push_back (j);
      if (weights)
        r.inverse_distance.push_back (d2 > 0.0f ? 1.0f / std::sqrt (d2) : 0.0f);
    }
    r.start.push_back (r.index.size ());
  }
  return r;
}

/// One pass: normals from covariances, SPFH per point, FPFH by weighted sums.
/// Returns a checksum so that the compiler keeps the work.
double
onePass (const std::vector<Eigen::Vector4f>& p, const Rows& normal_rows, const Rows& fpfh_rows,
         std::vector<Eigen::Vector4f>& n, std::vector<float>& spfh, std::vector<float>& fpfh)
{
  const std::size_t count = p.size ();
  constexpr int kBins = 11;
  for (std::size_t i = 0; i < count; ++i)
  {
    Eigen::Matrix3f cov = Eigen::Matrix3f::Zero ();
    Eigen::Vector3f mean = Eigen::Vector3f::Zero ();
    const std::size_t a = normal_rows.start[i], b = normal_rows.start[i + 1];
    for (std::size_t k = a; k < b; ++k)
    {
      const Eigen::Vector3f q = p[static_cast<std::size_t> (normal_rows.index[k])].head<3> ();
      mean += q;
      cov.noalias () += q * q.transpose ();
    }
    n[i] = Eigen::Vector4f::Zero ();
    if (b - a < 3)
      continue;
    const float inv = 1.0f / static_cast<float> (b - a);
    mean *= inv;
    cov = cov * inv - mean * mean.transpose ();
    float value = 0.0f;
    Eigen::Vector3f vector;
    pcl::eigen33 (cov, value, vector);
    if (vector.dot (p[i].head<3> ()) > 0.0f) // toward the sensor at the origin
      vector = -vector;
    n[i].head<3> () = vector;
  }
  std::fill (spfh.begin (), spfh.end (), 0.0f);
  for (std::size_t i = 0; i < count; ++i)
  {
    const std::size_t a = fpfh_rows.start[i], b = fpfh_rows.start[i + 1];
    if (b == a)
      continue;
    const float step = 100.0f / static_cast<float> (b - a);
    float* h = &spfh[3 * kBins * i];
    for (std::size_t k = a; k < b; ++k)
    {
      const auto j = static_cast<std::size_t> (fpfh_rows.index[k]);
      float f1, f2, f3, f4;
      if (!pcl::computePairFeatures (p[i], n[i], p[j], n[j], f1, f2, f3, f4))
        continue;
      auto bin = [] (float v, float lo, float hi) {
        const int x = static_cast<int> (std::floor (kBins * ((v - lo) / (hi - lo))));
        return std::min (kBins - 1, std::max (0, x));
      };
      h[bin (f1, -static_cast<float> (M_PI), static_cast<float> (M_PI))] += step;
      h[kBins + bin (f2, -1.0f, 1.0f)] += step;
      h[2 * kBins + bin (f3, -1.0f, 1.0f)] += step;
    }
  }
  double checksum = 0.0;
  for (std::size_t i = 0; i < count; ++i)
  {
    float* out = &fpfh[3 * kBins * i];
    std::copy (&spfh[3 * kBins * i], &spfh[3 * kBins * (i + 1)], out);
    for (std::size_t k = fpfh_rows.start[i]; k < fpfh_rows.start[i + 1]; ++k)
    {
      const float w = fpfh_rows.inverse_distance[k];
      const float* s = &spfh[3 * kBins * static_cast<std::size_t> (fpfh_rows.index[k])];
      for (int c = 0; c < 3 * kBins; ++c)
        out[c] += w * s[c];
    }
    checksum += out[0];
  }
  return checksum;
}
} // namespace

WorkFloor
measureWorkFloor (const pcl::PointCloud<pcl::PointXYZ>& cloud,
                  const pcl::shape_motif::PointNeighbourhoods& neighbourhoods, double normal_radius, double fpfh_radius,
                  int repeats)
{
  WorkFloor w;
  const Rows normal_rows = rowsWithin (neighbourhoods, normal_radius, true, false);
  const Rows fpfh_rows = rowsWithin (neighbourhoods, fpfh_radius, false, true);
  w.points = cloud.size ();
  w.normal_visits = normal_rows.index.size ();
  w.pair_features = fpfh_rows.index.size ();
  std::vector<Eigen::Vector4f> p (cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
    p[i] = Eigen::Vector4f (cloud[i].x, cloud[i].y, cloud[i].z, 0.0f);
  std::vector<Eigen::Vector4f> n (cloud.size ());
  std::vector<float> spfh (33 * cloud.size ()), fpfh (33 * cloud.size ());
  double best = std::numeric_limits<double>::max ();
  volatile double sink = 0.0;
  for (int r = 0; r < std::max (repeats, 1); ++r)
  {
    const auto t0 = std::chrono::steady_clock::now ();
    sink = sink + onePass (p, normal_rows, fpfh_rows, n, spfh, fpfh);
    best = std::min (best, std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - t0).count ());
  }
  w.floor_ms = best;
  return w;
}
} // namespace shape_motif_apps
