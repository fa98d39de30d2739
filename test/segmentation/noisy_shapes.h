#pragma once
// Test helper: small noisy 2.5D views of a box and a can for the segmentation
// tests. Camera at the origin looking along +z;
// only surface points facing the camera are kept, depth noise is Gaussian.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Box of edge lengths \a size centred at \a centre, rotated so that three faces
/// face the camera; faces sampled on a \a step grid; \a noise = depth sigma [m].
inline void
makeNoisyBox (pcl::PointCloud<pcl::PointXYZ>& out, const Eigen::Vector3f& centre, const Eigen::Vector3f& size,
              float step, float noise, std::uint32_t seed, std::vector<int>* part = nullptr)
{
  std::mt19937 rng (seed);
  std::normal_distribution<float> gauss (0.f, noise);
  int face = 0;
  const Eigen::Matrix3f rot =
      (Eigen::AngleAxisf (0.6f, Eigen::Vector3f::UnitX ()) * Eigen::AngleAxisf (0.75f, Eigen::Vector3f::UnitY ()))
          .toRotationMatrix ();
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2)
    {
      Eigen::Vector3f n_local = Eigen::Vector3f::Zero ();
      n_local[axis] = static_cast<float> (sign);
      const Eigen::Vector3f n = rot * n_local;
      const Eigen::Vector3f face_centre = centre + rot * (n_local.cwiseProduct (size) * 0.5f);
      if (n.dot (-face_centre) <= 0.f) // faces away from the camera
        continue;
      ++face;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const int nu = static_cast<int> (size[u] / step), nv = static_cast<int> (size[v] / step);
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j)
        {
          Eigen::Vector3f p_local = n_local.cwiseProduct (size) * 0.5f;
          p_local[u] = -0.5f * size[u] + static_cast<float> (i) * size[u] / static_cast<float> (nu);
          p_local[v] = -0.5f * size[v] + static_cast<float> (j) * size[v] / static_cast<float> (nv);
          Eigen::Vector3f p = centre + rot * p_local;
          p *= 1.f + gauss (rng) / p.norm (); // noise along the viewing ray
          out.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
          if (part)
            part->push_back (face);
        }
    }
  out.width = static_cast<std::uint32_t> (out.size ());
  out.height = 1;
}

/// Can (cylinder with its top lid) of \a radius and \a height centred at
/// \a centre, axis tilted towards the camera so lid and side are visible.
inline void
makeNoisyCan (pcl::PointCloud<pcl::PointXYZ>& out, const Eigen::Vector3f& centre, float radius, float height,
              float step, float noise, std::uint32_t seed, std::vector<int>* part = nullptr)
{
  std::mt19937 rng (seed);
  std::normal_distribution<float> gauss (0.f, noise);
  int current = 0; // 1 side, 2 lid
  // Local axis z' = cylinder axis, tilted 50 deg from -y (up) towards the camera.
  const Eigen::Matrix3f rot =
      Eigen::AngleAxisf (0.87f, Eigen::Vector3f::UnitX ()).toRotationMatrix () *
      Eigen::AngleAxisf (static_cast<float> (M_PI / 2), Eigen::Vector3f::UnitX ()).toRotationMatrix ();
  auto emit = [&] (const Eigen::Vector3f& p_local, const Eigen::Vector3f& n_local) {
    Eigen::Vector3f p = centre + rot * p_local;
    if ((rot * n_local).dot (-p) <= 0.f)
      return;
    p *= 1.f + gauss (rng) / p.norm ();
    out.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
    if (part)
      part->push_back (current);
  };
  const int na = static_cast<int> (2.f * static_cast<float> (M_PI) * radius / step);
  const int nh = static_cast<int> (height / step);
  current = 1;
  for (int i = 0; i < na; ++i)
  {
    const float a = 2.f * static_cast<float> (M_PI) * static_cast<float> (i) / static_cast<float> (na);
    const Eigen::Vector3f n (std::cos (a), std::sin (a), 0.f);
    for (int j = 0; j <= nh; ++j)
      emit (Eigen::Vector3f (radius * n.x (), radius * n.y (), -0.5f * height + static_cast<float> (j) * step), n);
  }
  current = 2;
  for (float x = -radius; x <= radius; x += step)
    for (float y = -radius; y <= radius; y += step)
      if (x * x + y * y <= radius * radius)
        emit (Eigen::Vector3f (x, y, 0.5f * height), Eigen::Vector3f::UnitZ ());
  out.width = static_cast<std::uint32_t> (out.size ());
  out.height = 1;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
