// CandidateExtraction: touching objects become candidates of their own with
// the convexity method (and stay one with Euclidean clusters alone); bad and
// degenerate input gives an error or no candidate, never a crash.
#include <gtest/gtest.h>

#include "common/test_shapes.h"

#include <pcl_shape_motif/candidate_extraction.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace pcl::shape_motif;

namespace
{
/// Two cans of radius 4 cm, 12 and 8 cm high, side by side and touching (1 mm
/// noise, 3 mm sampling); part[i] is 0 for the left can, 1 for the right one.
/// (Cans of one height would have coplanar lids that touch: one convex
/// surface, as far as convexity can tell.)
pcl::PointCloud<pcl::PointXYZ>::Ptr
touchingCans (std::vector<int>& part)
{
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (int k = 0; k < 2; ++k)
  {
    const std::size_t before = cloud->size ();
    test::makeNoisyCan (*cloud, Eigen::Vector3f (k == 0 ? -0.04f : 0.04f, 0.f, 0.8f), 0.04f, k == 0 ? 0.12f : 0.08f,
                        0.003f, 0.001f, static_cast<std::uint32_t> (7 + k));
    part.resize (cloud->size (), k);
    EXPECT_GT (cloud->size () - before, 1000u);
  }
  return cloud;
}

/// A pot seen from above its rim by a sensor at the origin: radius 10 cm,
/// 10 cm high, axis along -y (up in a Kinect frame), 3 mm sampling, 1 mm
/// noise. The outside of its front half and the inside of its back half
/// (seen through the opening) are kept where the view is not grazing, as a
/// Kinect keeps them, so the two are about 3.5 cm apart at the rim's ends.
/// part[i] is 0 for the outside, 1 for the inside.
pcl::PointCloud<pcl::PointXYZ>::Ptr
potSeenOverItsRim (std::vector<int>& part)
{
  const Eigen::Vector3f bottom (0.f, 0.45f, 0.6f), up (0.f, -1.f, 0.f);
  const float radius = 0.1f, height = 0.1f, step = 0.003f;
  std::mt19937 rng (11);
  std::normal_distribution<float> noise (0.f, 0.001f);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  const int around = static_cast<int> (2.f * static_cast<float> (M_PI) * radius / step);
  for (int a = 0; a < around; ++a)
    for (float h = 0.f; h <= height; h += step)
    {
      const float t = 2.f * static_cast<float> (M_PI) * static_cast<float> (a) / static_cast<float> (around);
      const Eigen::Vector3f out (std::cos (t), 0.f, std::sin (t)), p = bottom + radius * out + h * up;
      const Eigen::Vector3f view = -p.normalized (); // toward the sensor
      const float facing = out.dot (view);
      int side = -1;
      if (facing > 0.15f)
        side = 0; // the outside, facing the sensor
      else if (facing < -0.15f)
      {
        // The inside, when the line of sight enters through the opening.
        const Eigen::Vector3f top = bottom + height * up;
        const float s = (top - p).dot (up) / view.dot (up); // along the view to the rim's plane
        const Eigen::Vector3f q = p + s * view - top;
        if (s >= 0.f && (q - q.dot (up) * up).norm () < radius)
          side = 1;
      }
      if (side < 0)
        continue;
      cloud->push_back (pcl::PointXYZ (p.x () + noise (rng), p.y () + noise (rng), p.z () + noise (rng)));
      part.push_back (side);
    }
  return cloud;
}

/// An axis-aligned box [low, high] (y down, as in a Kinect frame) seen from a
/// sensor at the origin: the points of its faces that face the sensor and
/// that no box of \a occluders hides (3 mm sampling, 1 mm noise).
void
addBoxSeenFromOrigin (pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector3f& low, const Eigen::Vector3f& high,
                      const std::vector<Eigen::AlignedBox3f>& occluders, std::uint32_t seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<float> noise (0.f, 0.001f);
  const float step = 0.003f;
  auto hidden = [&] (const Eigen::Vector3f& p) {
    for (const auto& box : occluders) // slab test along the ray from the origin
    {
      float near = 0.f, far = 0.999f;
      for (int k = 0; k < 3; ++k)
      {
        if (std::abs (p[k]) < 1e-9f)
        {
          if (0.f < box.min ()[k] || 0.f > box.max ()[k])
            near = far + 1.f;
          continue;
        }
        float t0 = box.min ()[k] / p[k], t1 = box.max ()[k] / p[k];
        if (t0 > t1)
          std::swap (t0, t1);
        near = std::max (near, t0);
        far = std::min (far, t1);
      }
      if (near <= far)
        return true;
    }
    return false;
  };
  for (int axis = 0; axis < 3; ++axis)
    for (const float side : {low[axis], high[axis]})
    {
      Eigen::Vector3f normal = Eigen::Vector3f::Zero ();
      normal[axis] = side == low[axis] ? -1.f : 1.f;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (float a = low[u]; a <= high[u]; a += step)
        for (float b = low[v]; b <= high[v]; b += step)
        {
          Eigen::Vector3f p;
          p[axis] = side;
          p[u] = a;
          p[v] = b;
          if (normal.dot (-p) <= 0.f || hidden (p))
            continue;
          cloud.push_back (pcl::PointXYZ (p.x () + noise (rng), p.y () + noise (rng), p.z () + noise (rng)));
        }
    }
}

std::vector<pcl::PointIndices>
extract (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, CandidateMethod method, bool merge_interiors = true,
         bool merge_occluded = true)
{
  CandidateExtraction<pcl::PointXYZ> ce;
  CandidateExtractionParameters p;
  p.method = method;
  p.merge_interiors = merge_interiors;
  p.merge_occluded = merge_occluded;
  ce.setParameters (p);
  ce.setInputCloud (cloud);
  std::vector<pcl::PointIndices> out;
  EXPECT_TRUE (ce.extract (out));
  return out;
}
} // namespace

TEST (CandidateExtraction, TouchingCansBecomeTwoCandidates)
{
  std::vector<int> part;
  const auto cloud = touchingCans (part);
  ASSERT_EQ (extract (cloud, CandidateMethod::EUCLIDEAN).size (), 1u) << "the cans touch: one Euclidean cluster";
  const auto candidates = extract (cloud, CandidateMethod::CONVEXITY);
  ASSERT_EQ (candidates.size (), 2u);
  std::set<int> cans;
  for (const auto& c : candidates)
  {
    std::size_t left = 0;
    for (const auto i : c.indices)
      left += part[static_cast<std::size_t> (i)] == 0;
    const double purity = std::max (left, c.indices.size () - left) / static_cast<double> (c.indices.size ());
    EXPECT_GT (purity, 0.9);
    cans.insert (2 * left > c.indices.size () ? 0 : 1);
  }
  EXPECT_EQ (cans.size (), 2u) << "one candidate per can";
  // The same candidates again, indices sorted, largest first.
  const auto again = extract (cloud, CandidateMethod::CONVEXITY);
  ASSERT_EQ (again.size (), candidates.size ());
  for (std::size_t k = 0; k < again.size (); ++k)
  {
    EXPECT_EQ (again[k].indices, candidates[k].indices);
    EXPECT_TRUE (std::is_sorted (again[k].indices.begin (), again[k].indices.end ()));
  }
  EXPECT_GE (candidates[0].indices.size (), candidates[1].indices.size ());
}

TEST (CandidateExtraction, ABoxOnABoxBecomesTwoCandidates)
{
  // A 12 x 8 x 10 cm box standing on a visible face of a 24 x 16 x 20 cm one.
  const Eigen::Matrix3f rot =
      (Eigen::AngleAxisf (0.6f, Eigen::Vector3f::UnitX ()) * Eigen::AngleAxisf (0.75f, Eigen::Vector3f::UnitY ()))
          .toRotationMatrix (); // makeNoisyBox's pose
  const Eigen::Vector3f centre (0.f, 0.f, 0.9f), big (0.24f, 0.16f, 0.2f), small (0.12f, 0.08f, 0.1f);
  const Eigen::Vector3f on_top = centre + rot * Eigen::Vector3f (0.5f * (big.x () + small.x ()), 0.f, 0.f);
  ASSERT_GT ((rot * Eigen::Vector3f::UnitX ()).dot (-on_top), 0.f) << "the face it stands on must be visible";
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  test::makeNoisyBox (*cloud, centre, big, 0.003f, 0.001f, 3);
  const std::size_t first = cloud->size ();
  test::makeNoisyBox (*cloud, on_top, small, 0.003f, 0.001f, 4);
  ASSERT_EQ (extract (cloud, CandidateMethod::EUCLIDEAN).size (), 1u);
  const auto candidates = extract (cloud, CandidateMethod::CONVEXITY);
  ASSERT_EQ (candidates.size (), 2u);
  for (const auto& c : candidates)
  {
    std::size_t big_points = 0;
    for (const auto i : c.indices)
      big_points += static_cast<std::size_t> (i) < first;
    const double purity =
        std::max (big_points, c.indices.size () - big_points) / static_cast<double> (c.indices.size ());
    EXPECT_GT (purity, 0.95);
  }
}

TEST (CandidateExtraction, APotsInsideJoinsItsOutside)
{
  std::vector<int> part;
  const auto pot = potSeenOverItsRim (part);
  ASSERT_GT (std::count (part.begin (), part.end (), 1), 1000) << "the inside must be seen";
  ASSERT_EQ (extract (pot, CandidateMethod::EUCLIDEAN, false).size (), 2u) << "inside and outside are apart";
  ASSERT_EQ (extract (pot, CandidateMethod::CONVEXITY, false).size (), 2u);
  for (const auto method : {CandidateMethod::CONVEXITY, CandidateMethod::EUCLIDEAN})
  {
    const auto candidates = extract (pot, method);
    ASSERT_EQ (candidates.size (), 1u) << "the inside is hollow toward the sensor and joins the outside";
    EXPECT_GT (candidates[0].indices.size (), pot->size () * 9 / 10);
  }
  // Two cans as far apart are convex: they stay apart.
  auto cans = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  test::makeNoisyCan (*cans, Eigen::Vector3f (-0.06f, 0.f, 0.8f), 0.04f, 0.1f, 0.003f, 0.001f, 5);
  test::makeNoisyCan (*cans, Eigen::Vector3f (0.06f, 0.f, 0.85f), 0.04f, 0.1f, 0.003f, 0.001f, 6);
  EXPECT_EQ (extract (cans, CandidateMethod::CONVEXITY).size (), 2u);
}

TEST (CandidateExtraction, ABoxSeenOnBothSidesOfABoxInFrontIsOneCandidate)
{
  // A 30 x 10 x 10 cm box, and a taller 8 cm wide box 7 cm in front of its
  // middle that hides a stretch of its front and top faces.
  const Eigen::AlignedBox3f front (Eigen::Vector3f (-0.04f, 0.15f, 0.75f), Eigen::Vector3f (0.04f, 0.3f, 0.83f));
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  addBoxSeenFromOrigin (*cloud, Eigen::Vector3f (-0.15f, 0.2f, 0.9f), Eigen::Vector3f (0.15f, 0.3f, 1.0f), {front}, 1);
  const std::size_t behind = cloud->size ();
  addBoxSeenFromOrigin (*cloud, front.min (), front.max (), {}, 2);
  ASSERT_EQ (extract (cloud, CandidateMethod::CONVEXITY, true, false).size (), 3u)
      << "the box behind is seen in two pieces";
  const auto candidates = extract (cloud, CandidateMethod::CONVEXITY);
  ASSERT_EQ (candidates.size (), 2u) << "the pieces share their faces' planes, hidden in between";
  for (const auto& c : candidates)
  {
    const auto back = std::count_if (c.indices.begin (), c.indices.end (),
                                     [behind] (pcl::index_t i) { return static_cast<std::size_t> (i) < behind; });
    const double purity = std::max<double> (back, c.indices.size () - back) / static_cast<double> (c.indices.size ());
    EXPECT_GT (purity, 0.98);
  }
  // Two boxes of one height with the gap between them in sight stay apart.
  auto apart = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  addBoxSeenFromOrigin (*apart, Eigen::Vector3f (-0.15f, 0.2f, 0.9f), Eigen::Vector3f (-0.03f, 0.3f, 1.0f), {}, 3);
  addBoxSeenFromOrigin (*apart, Eigen::Vector3f (0.03f, 0.2f, 0.9f), Eigen::Vector3f (0.15f, 0.3f, 1.0f), {}, 4);
  EXPECT_EQ (extract (apart, CandidateMethod::CONVEXITY).size (), 2u);
}

TEST (CandidateExtraction, AHeapOfNoiseGivesDisjointCandidates)
{
  // 150 000 points of uniform noise in a 40 cm cube: one Euclidean cluster
  // that supervoxels and LCCP cut into hundreds of parts, which the joins
  // must handle (each candidate's points distinct, none in two).
  std::mt19937 rng (5);
  std::uniform_real_distribution<float> u (-0.2f, 0.2f);
  auto heap = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (int i = 0; i < 150000; ++i)
    heap->push_back (pcl::PointXYZ (u (rng), u (rng), 1.0f + u (rng)));
  const auto candidates = extract (heap, CandidateMethod::CONVEXITY);
  std::vector<bool> used (heap->size (), false);
  for (const auto& c : candidates)
  {
    EXPECT_GE (c.indices.size (), CandidateExtractionParameters ().min_points);
    for (const auto i : c.indices)
    {
      ASSERT_FALSE (used[static_cast<std::size_t> (i)]) << "point " << i << " in two candidates";
      used[static_cast<std::size_t> (i)] = true;
    }
  }
}

TEST (CandidateExtraction, IndicesSelectThePointsAndKeepTheirNumbers)
{
  std::vector<int> part;
  const auto cloud = touchingCans (part);
  auto left = std::make_shared<pcl::Indices> ();
  for (std::size_t i = 0; i < cloud->size (); ++i)
    if (part[i] == 1)
      left->push_back (static_cast<pcl::index_t> (i));
  CandidateExtraction<pcl::PointXYZ> ce;
  ce.setInputCloud (cloud);
  ce.setIndices (left);
  std::vector<pcl::PointIndices> out;
  ASSERT_TRUE (ce.extract (out));
  ASSERT_EQ (out.size (), 1u);
  for (const auto i : out[0].indices)
    EXPECT_EQ (part[static_cast<std::size_t> (i)], 1);
}

TEST (CandidateExtraction, EmptyNaNSmallAndBadInput)
{
  CandidateExtraction<pcl::PointXYZ> ce;
  std::vector<pcl::PointIndices> out (3);
  EXPECT_FALSE (ce.extract (out)) << "no input cloud";
  EXPECT_TRUE (out.empty ());

  auto empty = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  ce.setInputCloud (empty);
  EXPECT_TRUE (ce.extract (out));
  EXPECT_TRUE (out.empty ());

  auto nan = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> (5000, 1, pcl::PointXYZ (NAN, NAN, NAN));
  nan->is_dense = false;
  ce.setInputCloud (nan);
  EXPECT_TRUE (ce.extract (out));
  EXPECT_TRUE (out.empty ()) << "only non-finite points: no candidate";

  auto few = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (int i = 0; i < 100; ++i)
    few->push_back (pcl::PointXYZ (0.001f * static_cast<float> (i), 0.f, 1.f));
  ce.setInputCloud (few);
  EXPECT_TRUE (ce.extract (out));
  EXPECT_TRUE (out.empty ()) << "fewer points than the smallest candidate";

  // A cluster over the point budget (a wall, a heap) is dropped, not split.
  std::vector<int> part;
  const auto cans = touchingCans (part);
  CandidateExtraction<pcl::PointXYZ> budget;
  CandidateExtractionParameters small_budget;
  small_budget.max_points = cans->size () / 4;
  budget.setParameters (small_budget);
  budget.setInputCloud (cans);
  EXPECT_TRUE (budget.extract (out));
  EXPECT_TRUE (out.empty ()) << "a cluster of " << cans->size () << " points over a budget of "
                             << small_budget.max_points;

  auto out_of_range = std::make_shared<pcl::Indices> (pcl::Indices{0, 1, 100});
  ce.setIndices (out_of_range);
  EXPECT_FALSE (ce.extract (out));

  CandidateExtractionParameters bad;
  bad.seed_resolution = bad.voxel_resolution / 2;
  std::string why;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  EXPECT_NE (why.find ("seed_resolution"), std::string::npos) << why;
  ce.setParameters (bad);
  ce.setIndices (std::make_shared<pcl::Indices> (pcl::Indices{0, 1}));
  EXPECT_FALSE (ce.extract (out));
  bad = CandidateExtractionParameters ();
  bad.min_points = 0;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  bad = CandidateExtractionParameters ();
  bad.concavity_tolerance = 100.f;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  bad = CandidateExtractionParameters ();
  bad.interior_min_hollowness = 0.f;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  EXPECT_NE (why.find ("interior_min_hollowness"), std::string::npos) << why;
  bad = CandidateExtractionParameters ();
  bad.interior_max_gap = -0.01f;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  bad = CandidateExtractionParameters ();
  bad.occlusion_max_gap = NAN;
  EXPECT_FALSE (validateCandidateParameters (bad, &why));
  EXPECT_NE (why.find ("occlusion_max_gap"), std::string::npos) << why;
}
