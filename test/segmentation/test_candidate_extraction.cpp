// CandidateExtraction: touching objects become candidates of their own with
// the convexity method (and stay one with Euclidean clusters alone); bad and
// degenerate input gives an error or no candidate, never a crash.
#include <gtest/gtest.h>

#include "common/test_shapes.h"

#include <pcl_shape_motif/candidate_extraction.h>

#include <cmath>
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

std::vector<pcl::PointIndices>
extract (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, CandidateMethod method)
{
  CandidateExtraction<pcl::PointXYZ> ce;
  CandidateExtractionParameters p;
  p.method = method;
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
}
