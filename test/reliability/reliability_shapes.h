#pragma once
// Small generated object candidates for the reliability tests (same camera
// model as test/classifier: camera at the origin, object ~0.8 m along +z,
// 2.5D view, 1 mm noise), so that tiny models train in a second or two.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace test
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

inline void
keepVisible (Cloud& out, const Eigen::Vector3f& p, const Eigen::Vector3f& n, std::mt19937& rng)
{
  if (n.dot (-p.normalized ()) < 0.15f)
    return;
  std::normal_distribution<float> noise (0.f, 0.001f);
  out.push_back (pcl::PointXYZ (p.x () + noise (rng), p.y () + noise (rng), p.z () + noise (rng)));
}

inline Cloud::Ptr
makeBox (std::mt19937& rng)
{
  std::uniform_real_distribution<float> size (0.08f, 0.16f), angle (-0.6f, 0.6f);
  const Eigen::Vector3f half (size (rng) / 2, size (rng) / 2, size (rng) / 2);
  const Eigen::Matrix3f R = (Eigen::AngleAxisf (angle (rng), Eigen::Vector3f::UnitX ()) *
                             Eigen::AngleAxisf (3.f * angle (rng), Eigen::Vector3f::UnitY ()))
                                .toRotationMatrix ();
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  const float step = 0.004f;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2)
    {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float a = -half[u]; a <= half[u]; a += step)
        for (float b = -half[v]; b <= half[v]; b += step)
        {
          Eigen::Vector3f q;
          q[axis] = sign * half[axis];
          q[u] = a;
          q[v] = b;
          Eigen::Vector3f n = Eigen::Vector3f::Zero ();
          n[axis] = static_cast<float> (sign);
          keepVisible (*cloud, c + R * q, R * n, rng);
        }
    }
  return cloud;
}

inline Cloud::Ptr
makeBall (std::mt19937& rng)
{
  std::uniform_real_distribution<float> radius (0.05f, 0.09f);
  const float r = radius (rng);
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  const int rings = static_cast<int> (M_PI * r / 0.004f);
  for (int i = 0; i <= rings; ++i)
  {
    const float theta = static_cast<float> (M_PI) * i / rings;
    const int around = std::max (1, static_cast<int> (2 * M_PI * r * std::sin (theta) / 0.004f));
    for (int j = 0; j < around; ++j)
    {
      const float phi = 2.f * static_cast<float> (M_PI) * j / around;
      const Eigen::Vector3f n (std::sin (theta) * std::cos (phi), std::sin (theta) * std::sin (phi), std::cos (theta));
      keepVisible (*cloud, c + r * n, n, rng);
    }
  }
  return cloud;
}

/// A flat wall (\a side x \a side metres facing the camera, 3 mm grid) with
/// one label per cell of a \a cells x \a cells grid: cells^2 given segments.
inline Cloud::Ptr
makeWall (unsigned cells, std::vector<std::uint32_t>& labels, std::mt19937& rng, float side = 0.6f)
{
  auto cloud = std::make_shared<Cloud> ();
  labels.clear ();
  std::normal_distribution<float> noise (0.f, 0.0005f);
  const float step = 0.003f;
  for (float x = -side / 2; x < side / 2; x += step)
    for (float y = -side / 2; y < side / 2; y += step)
    {
      cloud->push_back (pcl::PointXYZ (x, y, 1.0f + noise (rng)));
      const auto cx = static_cast<std::uint32_t> ((x + side / 2) / side * cells);
      const auto cy = static_cast<std::uint32_t> ((y + side / 2) / side * cells);
      labels.push_back (std::min (cx, cells - 1) * cells + std::min (cy, cells - 1) + 1);
    }
  return cloud;
}

/// Boxes (label 0) and balls (label 1), alternating.
inline void
makeBoxesAndBalls (unsigned per_category, unsigned seed, std::vector<Cloud::ConstPtr>& clouds, std::vector<int>& labels)
{
  std::mt19937 rng (seed);
  for (unsigned i = 0; i < per_category; ++i)
  {
    clouds.push_back (makeBox (rng));
    labels.push_back (0);
    clouds.push_back (makeBall (rng));
    labels.push_back (1);
  }
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
