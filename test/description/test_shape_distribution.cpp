// The shape distribution (seeded ESF): reproducible, sensitive to its seed
// and sample count, bounded on degenerate clouds, and the same bins as the
// esf_nn baseline at PCL's sample count.
#include <gtest/gtest.h>

#include "common/test_shapes.h"
#include "description/shape_distribution.h"

#include <pcl_shape_motif/evaluation/baselines.h>

#include <cmath>
#include <numeric>
#include <random>
#include <thread>

using namespace pcl::shape_motif;

TEST (ShapeDistribution, ReproducibleAndNormalized)
{
  std::mt19937 rng (3);
  const auto box = test::makeBox (rng);
  std::vector<float> a, b, c;
  ASSERT_TRUE (internal::computeShapeDistribution (box, 5000, 42, a));
  ASSERT_EQ (a.size (), internal::kShapeDistributionBins);
  EXPECT_NEAR (std::accumulate (a.begin (), a.end (), 0.0), 1.0, 1e-5);
  // Another thread (its own estimator) gives the same bins.
  std::thread t ([&] { internal::computeShapeDistribution (box, 5000, 42, b); });
  t.join ();
  EXPECT_EQ (a, b);
  // The seed and the number of samples are used.
  ASSERT_TRUE (internal::computeShapeDistribution (box, 5000, 43, c));
  EXPECT_NE (a, c);
  ASSERT_TRUE (internal::computeShapeDistribution (box, 2000, 42, c));
  EXPECT_NE (a, c);
}

TEST (ShapeDistribution, SeparatesABoxFromABall)
{
  std::mt19937 rng (5);
  std::vector<float> box1, box2, ball;
  ASSERT_TRUE (internal::computeShapeDistribution (test::makeBox (rng), 5000, 42, box1));
  ASSERT_TRUE (internal::computeShapeDistribution (test::makeBox (rng), 5000, 42, box2));
  ASSERT_TRUE (internal::computeShapeDistribution (test::makeBall (rng), 5000, 42, ball));
  auto l1 = [] (const std::vector<float>& x, const std::vector<float>& y) {
    double d = 0.0;
    for (std::size_t k = 0; k < x.size (); ++k)
      d += std::abs (x[k] - y[k]);
    return d;
  };
  EXPECT_LT (l1 (box1, box2), l1 (box1, ball));
}

TEST (ShapeDistribution, DegenerateCloudsFailWithoutHanging)
{
  std::vector<float> s;
  EXPECT_FALSE (internal::computeShapeDistribution (nullptr, 5000, 42, s));
  auto same = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (int i = 0; i < 100; ++i)
    same->push_back (pcl::PointXYZ (0.1f, 0.2f, 0.3f));
  EXPECT_FALSE (internal::computeShapeDistribution (same, 5000, 42, s)); // one point 100 times
  EXPECT_TRUE (s.empty ());
  auto flat = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (int i = 0; i < 100; ++i)
    flat->push_back (pcl::PointXYZ (i % 2 ? 0.f : 1e-7f, 0.f, 0.f)); // two distinct points: no triangle
  EXPECT_FALSE (internal::computeShapeDistribution (flat, 5000, 42, s));
  EXPECT_TRUE (s.empty ());
  auto two = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  two->push_back (pcl::PointXYZ (0.f, 0.f, 0.f));
  two->push_back (pcl::PointXYZ (1.f, 0.f, 0.f));
  EXPECT_FALSE (internal::computeShapeDistribution (two, 5000, 42, s));
  std::mt19937 rng (1);
  EXPECT_FALSE (internal::computeShapeDistribution (test::makeBox (rng), 0, 42, s));
}

TEST (ShapeDistribution, IsTheEsfBaselinesSignatureAtPclsSampleCount)
{
  std::mt19937 rng (7);
  const auto can = test::makeCan (rng);
  std::vector<float> ours;
  Eigen::VectorXf baseline;
  ASSERT_TRUE (internal::computeShapeDistribution (can, internal::kEsfSamples, 42, ours));
  ASSERT_TRUE (evaluation::computeEsfSignature (*can, baseline, 42));
  ASSERT_EQ (static_cast<std::size_t> (baseline.size ()), ours.size ());
  for (std::size_t k = 0; k < ours.size (); ++k)
    ASSERT_EQ (baseline[static_cast<Eigen::Index> (k)], ours[k]) << "bin " << k;
}
