#pragma once
// Small generated object candidates for the reliability tests: the shared
// generators of test/common/test_shapes.h at a coarser scale, plus walls.

#include "common/test_shapes.h"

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

} // namespace test
} // namespace shape_motif
} // namespace pcl
