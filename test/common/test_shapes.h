#pragma once
// The generated point clouds of the tests, each generator once. Unless said
// otherwise: camera at the origin looking along +z, the object about 0.8 m
// away, only surface points facing the camera (a 2.5D view), 1 mm noise.
//  - makeBox, makeBall, makeCan (classifier, reliability, evaluation tests):
//    tiny models train on them in a second or two. ShapeGrid sets the sampling
//    step and the size ranges; each test keeps its own, so its data stays the
//    same (reliabilityGrid: the reliability tests' coarser scale).
//  - makeCylinderSide: a can's side without its lid (evaluation baselines).
//  - makeWall: a flat labelled wall (reliability).
//  - makeSampledObject: randomly sampled ball or box (evaluation).
//  - makeNoisyBox, makeNoisyCan and their 5 mm voxelized views with part
//    labels, voxelizedNoisyBox / voxelizedNoisyCan (segmentation).
//  - addPlane, addCylinder, addSphere: segments of given size appended to a
//    cloud (description, dictionary).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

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

/// The side of a cylinder (no caps) seen from the origin, axis tilted.
inline Cloud::Ptr
makeCylinderSide (std::mt19937& rng)
{
  std::uniform_real_distribution<float> radius (0.03f, 0.06f), height (0.1f, 0.2f), tilt (-0.5f, 0.5f);
  const float r = radius (rng), h = height (rng);
  const Eigen::Matrix3f R = (Eigen::AngleAxisf (tilt (rng), Eigen::Vector3f::UnitZ ()) *
                             Eigen::AngleAxisf (-1.57f + tilt (rng), Eigen::Vector3f::UnitX ()))
                                .toRotationMatrix ();
  const Eigen::Vector3f c (0.f, 0.f, 0.8f);
  auto cloud = std::make_shared<Cloud> ();
  std::normal_distribution<float> noise (0.f, 0.001f);
  const float step = 0.003f;
  const int around = static_cast<int> (2 * M_PI * r / step);
  for (int j = 0; j < around; ++j)
  {
    const float phi = 2.f * static_cast<float> (M_PI) * j / around;
    const Eigen::Vector3f n (std::cos (phi), std::sin (phi), 0.f);
    for (float z = -h / 2; z <= h / 2; z += step)
    {
      const Eigen::Vector3f p = c + R * (r * n + Eigen::Vector3f (0, 0, z));
      if ((R * n).dot (-p.normalized ()) > 0.15f)
        cloud->push_back (pcl::PointXYZ (p.x () + noise (rng), p.y () + noise (rng), p.z () + noise (rng)));
    }
  }
  return cloud;
}

/// The reliability tests' scale: 4 mm sampling, smaller boxes and balls
/// than test/classifier's (fewer points, faster models).
inline ShapeGrid
reliabilityGrid ()
{
  ShapeGrid g;
  g.step = 0.004f;
  g.box_max = 0.16f;
  g.ball_max = 0.09f;
  return g;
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
    clouds.push_back (makeBox (rng, reliabilityGrid ()));
    labels.push_back (0);
    clouds.push_back (makeBall (rng, reliabilityGrid ()));
    labels.push_back (1);
  }
}

/// The camera-facing part of a sphere (shape 0) or a randomly rotated box
/// (shape 1) at about 1 m in front of a camera at the origin, 1 mm noise.
inline Cloud::Ptr
makeSampledObject (int shape, std::mt19937& rng, int samples = 1500)
{
  std::uniform_real_distribution<double> u (0.0, 1.0);
  std::normal_distribution<double> noise (0.0, 0.001);
  const Eigen::Vector3d centre (0.2 * (u (rng) - 0.5), 0.2 * (u (rng) - 0.5), 1.0 + 0.2 * u (rng));
  const double size = 0.05 + 0.07 * u (rng);
  const Eigen::Matrix3d rot =
      Eigen::Quaterniond (Eigen::Vector4d (u (rng) - 0.5, u (rng) - 0.5, u (rng) - 0.5, u (rng) - 0.5).normalized ())
          .toRotationMatrix ();
  const Eigen::Vector3d half (size, size * (0.5 + u (rng)), size * (0.3 + u (rng)));
  Cloud::Ptr c (new Cloud);
  for (int i = 0; i < samples; ++i)
  {
    Eigen::Vector3d p, n;
    if (shape == 0)
    {
      n = Eigen::Vector3d (u (rng) * 2 - 1, u (rng) * 2 - 1, u (rng) * 2 - 1);
      if (n.norm () > 1.0 || n.norm () < 1e-3)
        continue;
      n.normalize ();
      p = centre + size * n;
    }
    else
    {
      const int axis = static_cast<int> (u (rng) * 3) % 3;
      const double sign = u (rng) < 0.5 ? -1.0 : 1.0;
      Eigen::Vector3d local (half.x () * (2 * u (rng) - 1), half.y () * (2 * u (rng) - 1),
                             half.z () * (2 * u (rng) - 1));
      local[axis] = sign * half[axis];
      Eigen::Vector3d ln = Eigen::Vector3d::Zero ();
      ln[axis] = sign;
      p = centre + rot * local;
      n = rot * ln;
    }
    if (n.dot (p) >= 0.0)
      continue; // faces away from the camera
    c->push_back (pcl::PointXYZ (static_cast<float> (p.x () + noise (rng)), static_cast<float> (p.y () + noise (rng)),
                                 static_cast<float> (p.z () + noise (rng))));
  }
  c->width = static_cast<std::uint32_t> (c->size ());
  c->height = 1;
  return c;
}

// ---- segmentation: noisy box and can with part labels ----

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

/// A cloud with the generator's part label of each point (face of a box;
/// 1 side, 2 lid of a can).
struct PartLabeledCloud
{
  Cloud::Ptr cloud{new Cloud};
  std::vector<int> part;
};

/// One generator point per 5 mm voxel of \a raw (first one wins), so that the
/// part labels stay known.
inline PartLabeledCloud
voxelizeKeepingParts (const Cloud& raw, const std::vector<int>& part)
{
  std::map<std::tuple<int, int, int>, std::size_t> cell;
  PartLabeledCloud s;
  for (std::size_t i = 0; i < raw.size (); ++i)
  {
    const auto key = std::make_tuple (static_cast<int> (std::floor (raw[i].x / 0.005f)),
                                      static_cast<int> (std::floor (raw[i].y / 0.005f)),
                                      static_cast<int> (std::floor (raw[i].z / 0.005f)));
    if (cell.emplace (key, i).second)
    {
      s.cloud->push_back (raw[i]);
      s.part.push_back (part[i]);
    }
  }
  return s;
}

/// The segmentation tests' box: 0.2 x 0.15 x 0.12 m at 0.8 m, 2.5 mm grid,
/// 1.5 mm noise (makeNoisyBox), voxelized to 5 mm.
inline PartLabeledCloud
voxelizedNoisyBox (std::uint32_t seed = 1)
{
  Cloud raw;
  std::vector<int> part;
  makeNoisyBox (raw, Eigen::Vector3f (0.f, 0.f, 0.8f), Eigen::Vector3f (0.2f, 0.15f, 0.12f), 0.0025f, 0.0015f, seed,
                &part);
  return voxelizeKeepingParts (raw, part);
}

/// The segmentation tests' can: radius 4.5 cm, height 12 cm at 0.8 m, 2.5 mm
/// grid, 1.5 mm noise (makeNoisyCan), voxelized to 5 mm.
inline PartLabeledCloud
voxelizedNoisyCan (std::uint32_t seed = 2)
{
  Cloud raw;
  std::vector<int> part;
  makeNoisyCan (raw, Eigen::Vector3f (0.f, 0.f, 0.8f), 0.045f, 0.12f, 0.0025f, 0.0015f, seed, &part);
  return voxelizeKeepingParts (raw, part);
}

// ---- synthetic segments (metres, 5 mm spacing, Gaussian noise) ----

/// Noisy square patch of side \a side in a plane through \a origin spanned by u, v.
inline void
addPlane (pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::Indices& seg, const Eigen::Vector3f& origin,
          const Eigen::Vector3f& u, const Eigen::Vector3f& v, float side, float noise, std::mt19937& gen)
{
  std::normal_distribution<float> n (0.0f, noise);
  const Eigen::Vector3f normal = u.cross (v).normalized ();
  for (float a = 0.0f; a <= side; a += 0.005f)
    for (float b = 0.0f; b <= side; b += 0.005f)
    {
      const Eigen::Vector3f p = origin + a * u.normalized () + b * v.normalized () + n (gen) * normal;
      seg.push_back (static_cast<pcl::index_t> (cloud.size ()));
      cloud.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
    }
}

/// Noisy half cylinder side (facing -z, as a camera sees it) of radius r, height h.
inline void
addCylinder (pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::Indices& seg, const Eigen::Vector3f& centre, float r, float h,
             float noise, std::mt19937& gen)
{
  std::normal_distribution<float> n (0.0f, noise);
  const float step = 0.005f / r;
  for (float t = static_cast<float> (M_PI); t <= 2.0f * static_cast<float> (M_PI); t += step)
    for (float y = 0.0f; y <= h; y += 0.005f)
    {
      const float rr = r + n (gen);
      seg.push_back (static_cast<pcl::index_t> (cloud.size ()));
      cloud.push_back (
          pcl::PointXYZ (centre.x () + rr * std::cos (t), centre.y () + y, centre.z () + rr * std::sin (t)));
    }
}

/// Noisy front hemisphere (facing -z) of radius r.
inline void
addSphere (pcl::PointCloud<pcl::PointXYZ>& cloud, pcl::Indices& seg, const Eigen::Vector3f& centre, float r,
           float noise, std::mt19937& gen)
{
  std::normal_distribution<float> n (0.0f, noise);
  for (float x = -r; x <= r; x += 0.005f)
    for (float y = -r; y <= r; y += 0.005f)
    {
      const float q = r * r - x * x - y * y;
      if (q < 0.0f)
        continue;
      const float rr = r + n (gen);
      const Eigen::Vector3f d = Eigen::Vector3f (x, y, -std::sqrt (q)).normalized ();
      seg.push_back (static_cast<pcl::index_t> (cloud.size ()));
      cloud.push_back (pcl::PointXYZ (centre.x () + rr * d.x (), centre.y () + rr * d.y (), centre.z () + rr * d.z ()));
    }
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
