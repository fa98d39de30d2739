#pragma once
// Small generated object candidates shared by the classifier and reliability
// tests: camera at the origin looking along +z, the object about 0.8 m away,
// only surface points facing the camera (a 2.5D view), 1 mm noise. Tiny
// models train on them in a second or two. ShapeGrid sets the sampling step
// and the size ranges; each test keeps its own, so its data stays the same.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

namespace pcl
{
namespace shape_motif
{
namespace test
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

struct ShapeGrid
{
  float step = 0.003f;                     ///< surface sampling [m]
  float box_min = 0.08f, box_max = 0.2f;   ///< box edge lengths [m]
  float ball_min = 0.05f, ball_max = 0.1f; ///< ball radius [m]
  float can_r_min = 0.03f, can_r_max = 0.06f, can_h_min = 0.08f, can_h_max = 0.2f;
};

inline void
keepVisible (Cloud& out, const Eigen::Vector3f& p, const Eigen::Vector3f& n, std::mt19937& rng)
{
  if (n.dot (-p.normalized ()) < 0.15f)
    return;
  std::normal_distribution<float> noise (0.f, 0.001f);
  out.push_back (pcl::PointXYZ (p.x () + noise (rng), p.y () + noise (rng), p.z () + noise (rng)));
}

/// Tilt about x, then a larger turn about y (two draws, in this order).
inline Eigen::Matrix3f
randomRotation (std::mt19937& rng)
{
  std::uniform_real_distribution<float> a (-0.6f, 0.6f);
  const float tilt = a (rng);
  const float turn = 3.f * a (rng);
  return (Eigen::AngleAxisf (tilt, Eigen::Vector3f::UnitX ()) * Eigen::AngleAxisf (turn, Eigen::Vector3f::UnitY ()))
      .toRotationMatrix ();
}

inline Cloud::Ptr
makeBox (std::mt19937& rng, const ShapeGrid& g = ShapeGrid ())
{
  std::uniform_real_distribution<float> size (g.box_min, g.box_max);
  const float sx = size (rng), sy = size (rng), sz = size (rng);
  const Eigen::Vector3f half (sx / 2, sy / 2, sz / 2);
  const Eigen::Matrix3f R = randomRotation (rng);
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2)
    {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float a = -half[u]; a <= half[u]; a += g.step)
        for (float b = -half[v]; b <= half[v]; b += g.step)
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
makeBall (std::mt19937& rng, const ShapeGrid& g = ShapeGrid ())
{
  std::uniform_real_distribution<float> radius (g.ball_min, g.ball_max);
  const float r = radius (rng);
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  const int rings = static_cast<int> (M_PI * r / g.step);
  for (int i = 0; i <= rings; ++i)
  {
    const float theta = static_cast<float> (M_PI) * i / rings;
    const int around = std::max (1, static_cast<int> (2 * M_PI * r * std::sin (theta) / g.step));
    for (int j = 0; j < around; ++j)
    {
      const float phi = 2.f * static_cast<float> (M_PI) * j / around;
      const Eigen::Vector3f n (std::sin (theta) * std::cos (phi), std::sin (theta) * std::sin (phi), std::cos (theta));
      keepVisible (*cloud, c + r * n, n, rng);
    }
  }
  return cloud;
}

inline Cloud::Ptr
makeCan (std::mt19937& rng, const ShapeGrid& g = ShapeGrid ())
{
  std::uniform_real_distribution<float> radius (g.can_r_min, g.can_r_max), height (g.can_h_min, g.can_h_max);
  const float r = radius (rng);
  const float h = height (rng);
  const Eigen::Matrix3f R =
      randomRotation (rng) * Eigen::AngleAxisf (-1.2f, Eigen::Vector3f::UnitX ()).toRotationMatrix ();
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  const int around = static_cast<int> (2 * M_PI * r / g.step);
  for (int j = 0; j < around; ++j)
  {
    const float phi = 2.f * static_cast<float> (M_PI) * j / around;
    const Eigen::Vector3f n (std::cos (phi), std::sin (phi), 0.f);
    for (float z = -h / 2; z <= h / 2; z += g.step)
      keepVisible (*cloud, c + R * (r * n + Eigen::Vector3f (0, 0, z)), R * n, rng);
  }
  for (float x = -r; x <= r; x += g.step)
    for (float y = -r; y <= r; y += g.step)
      if (x * x + y * y <= r * r)
        keepVisible (*cloud, c + R * Eigen::Vector3f (x, y, h / 2), R * Eigen::Vector3f::UnitZ (), rng);
  return cloud;
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
