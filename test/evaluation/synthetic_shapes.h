#pragma once
// Generated 2.5D test shapes shared by the evaluation tests.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <random>

namespace shape_motif_test
{
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

/// The camera-facing part of a sphere (shape 0) or a randomly rotated box
/// (shape 1) at about 1 m in front of a camera at the origin, 1 mm noise.
inline Cloud::Ptr
makeObject (int shape, std::mt19937& rng, int samples = 1500)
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
} // namespace shape_motif_test
