// Level-1 words of a dictionary trained on real (mOSD learn) and synthetic
// segment descriptions separate planar from curved segments better than
// chance. Prints the purities and the level-1..3 distributions.

#include <gtest/gtest.h>

#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/segment_description.h>

#include "common/test_shapes.h"
#include "description/mosd_objects.h"
#include "test_utils.h"

#include <pcl/console/print.h>

#include <algorithm>
#include <cstdio>

using namespace pcl::shape_motif;

namespace
{
using Distribution = std::vector<std::vector<std::size_t>>; // [word][class]

/// Sum over words of the majority count / total.
double
purity (const Distribution& level)
{
  std::size_t total = 0, major = 0;
  for (const auto& w : level)
  {
    total += w[0] + w[1];
    major += std::max (w[0], w[1]);
  }
  return total ? static_cast<double> (major) / static_cast<double> (total) : 0.0;
}

/// Mean per-class recall when each word votes for the class with the larger
/// share of that class's members (chance: 0.5 for two words).
double
balancedAccuracy (const Distribution& level)
{
  double total[2] = {0.0, 0.0}, hit[2] = {0.0, 0.0};
  for (const auto& w : level)
    for (int c = 0; c < 2; ++c)
      total[c] += static_cast<double> (w[c]);
  if (total[0] == 0.0 || total[1] == 0.0)
    return 0.0;
  for (const auto& w : level)
  {
    const int best = w[1] / total[1] > w[0] / total[0] ? 1 : 0;
    hit[best] += static_cast<double> (w[best]);
  }
  return 0.5 * (hit[0] / total[0] + hit[1] / total[1]);
}

double
majority (const Distribution& level)
{
  std::size_t c[2] = {0, 0};
  for (const auto& w : level)
  {
    c[0] += w[0];
    c[1] += w[1];
  }
  return c[0] + c[1] ? static_cast<double> (std::max (c[0], c[1])) / static_cast<double> (c[0] + c[1]) : 0.0;
}

void
print (const char* title, const std::vector<Distribution>& dist, const char* a, const char* b)
{
  std::printf ("[ measure  ] %s\n", title);
  for (std::size_t f = 0; f < dist.size (); ++f)
  {
    std::printf ("[ measure  ]   level %zu:", f + 1);
    for (const auto& w : dist[f])
      std::printf (" [%s %zu, %s %zu]", a, w[0], b, w[1]);
    std::printf ("  purity %.3f (majority %.3f), balanced accuracy %.3f\n", purity (dist[f]), majority (dist[f]),
                 balancedAccuracy (dist[f]));
  }
}

/// Single-segment description of a whole synthetic cloud.
bool
describeCloud (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, const pcl::Indices& seg, Description& d)
{
  auto graph = std::make_shared<SegmentGraph> ();
  graph->addSegment (seg);
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (cloud);
  est.setSegmentGraph (graph);
  ObjectGraph og;
  return est.compute (og) && og.describe ({0}, d);
}

/// Synthetic planes (label 0) and cylinders / spheres (label 1) with Kinect-like noise.
void
syntheticDescriptions (std::vector<Description>& d, std::vector<std::uint32_t>& planar_curved)
{
  std::mt19937 gen (11);
  std::uniform_real_distribution<float> u (-1.0f, 1.0f);
  for (int i = 0; i < 12; ++i)
  {
    const float noise = 0.001f + 0.0005f * static_cast<float> (i % 4);
    {
      auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
      pcl::Indices seg;
      // A plane facing the camera, tilted by up to ~45 degrees.
      const Eigen::Vector3f a = Eigen::Vector3f (1.0f, 0.4f * u (gen), 0.4f * u (gen)).normalized ();
      const Eigen::Vector3f b = Eigen::Vector3f (0.4f * u (gen), 1.0f, 0.4f * u (gen)).normalized ();
      test::addPlane (*c, seg, {-0.06f, -0.06f, 0.9f}, a, b, 0.1f + 0.01f * static_cast<float> (i % 5), noise, gen);
      Description x;
      if (describeCloud (c, seg, x))
      {
        d.push_back (x);
        planar_curved.push_back (0);
      }
    }
    {
      auto c = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
      pcl::Indices seg;
      if (i % 2)
        test::addCylinder (*c, seg, {0.0f, -0.05f, 0.9f}, 0.03f + 0.005f * static_cast<float> (i % 5), 0.1f, noise,
                           gen);
      else
        test::addSphere (*c, seg, {0.0f, 0.0f, 0.9f}, 0.04f + 0.01f * static_cast<float> (i % 4), noise, gen);
      Description x;
      if (describeCloud (c, seg, x))
      {
        d.push_back (x);
        planar_curved.push_back (1);
      }
    }
  }
}

std::vector<Distribution>
distribution (const HierarchicalDictionary& dict, const std::vector<Description>& d,
              const std::vector<std::uint32_t>& labels)
{
  return dict.categoryDistribution (d, labels, 2, 3);
}
} // namespace

TEST (HierarchicalDictionaryReal, SyntheticPlanarVersusCurved)
{
  std::vector<Description> d;
  std::vector<std::uint32_t> pc;
  syntheticDescriptions (d, pc);
  ASSERT_EQ (d.size (), 24u);
  HierarchicalDictionary dict;
  ASSERT_TRUE (dict.train (d));
  const auto dist = distribution (dict, d, pc);
  print ("synthetic planes vs cylinders/spheres", dist, "planar", "curved");
  // Better than chance at level 1 (k-means splits along the largest spread,
  // which on this set puts the spheres apart from planes and cylinders).
  EXPECT_GT (purity (dist[0]), majority (dist[0]));
  EXPECT_GT (balancedAccuracy (dist[0]), 0.6);
}

TEST (HierarchicalDictionaryReal, MosdAndSyntheticLevelOneBetterThanChance)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  const auto old = pcl::console::getVerbosityLevel ();
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  // Every third box scene and every second can scene keep the test short.
  std::vector<int> scenes;
  for (int s = 0; s <= 24; s += 3)
    scenes.push_back (s);
  for (int s = 33; s <= 44; s += 2)
    scenes.push_back (s);
  const auto objects = test::loadMosdObjects (test::mosdDir (), scenes);
  ASSERT_GE (objects.size (), 20u);

  std::vector<Description> d;
  std::vector<std::uint32_t> category, planar_curved;
  // Box faces vs can sides: box segments, and can segments that are not planar (tops excluded).
  std::vector<Description> faces_sides;
  std::vector<std::uint32_t> faces_sides_label;
  for (const auto& obj : objects)
  {
    SegmentDescriptionEstimation<pcl::PointXYZ> est;
    est.setInputCloud (obj.cloud);
    est.setSegmentGraph (obj.graph);
    ObjectGraph og;
    ASSERT_TRUE (est.compute (og)) << obj.name;
    for (std::uint32_t s = 0; s < og.size (); ++s)
    {
      Description x;
      if (!og.describe ({s}, x))
        continue;
      const bool planar = test::isPlanarSegment (*obj.cloud, obj.graph->segment (s));
      d.push_back (x);
      category.push_back (obj.category);
      planar_curved.push_back (planar ? 0 : 1);
      if (obj.category == test::kBox || !planar)
      {
        faces_sides.push_back (x);
        faces_sides_label.push_back (obj.category == test::kBox ? 0 : 1);
      }
    }
  }
  pcl::console::setVerbosityLevel (old);
  std::printf ("[ measure  ] %zu objects, %zu segment descriptions\n", objects.size (), d.size ());

  // Dictionary on the real segments only.
  for (const unsigned int restarts : {1u, HierarchicalDictionary::kDefaultRestarts})
  {
    std::printf ("[ measure  ] k-means restarts per split: %u\n", restarts);
    HierarchicalDictionary dict;
    dict.setNumberOfRestarts (restarts);
    ASSERT_TRUE (dict.train (d));
    const auto by_category = distribution (dict, d, category);
    const auto by_shape = distribution (dict, d, planar_curved);
    const auto by_face_side = distribution (dict, faces_sides, faces_sides_label);
    print ("mOSD-trained: segments by category (box, can)", by_category, "box", "can");
    print ("mOSD-trained: segments by shape (geometric label)", by_shape, "planar", "curved");
    print ("mOSD-trained: box faces vs can sides", by_face_side, "face", "side");
    if (restarts != HierarchicalDictionary::kDefaultRestarts)
      continue; // printed for comparison only
    // Better than chance at level 1.
    EXPECT_GT (purity (by_category[0]), majority (by_category[0]));
    EXPECT_GT (balancedAccuracy (by_category[0]), 0.6);
    EXPECT_GT (balancedAccuracy (by_shape[0]), 0.6);
    EXPECT_GT (purity (by_face_side[0]), majority (by_face_side[0]));
    EXPECT_GT (balancedAccuracy (by_face_side[0]), 0.6);
  }

  // Real and synthetic segments together.
  const std::size_t real = d.size ();
  syntheticDescriptions (d, planar_curved);
  category.resize (d.size (), 2); // synthetic segments have no category: not counted
  HierarchicalDictionary dict;
  ASSERT_TRUE (dict.train (d));
  std::printf ("[ measure  ] %zu real + %zu synthetic segment descriptions\n", real, d.size () - real);
  const auto by_category = distribution (dict, d, category);
  const auto by_shape = distribution (dict, d, planar_curved);
  const auto by_face_side = distribution (dict, faces_sides, faces_sides_label);
  print ("mOSD+synthetic: mOSD segments by category (box, can)", by_category, "box", "can");
  print ("mOSD+synthetic: all segments by shape (geometric label)", by_shape, "planar", "curved");
  print ("mOSD+synthetic: box faces vs can sides", by_face_side, "face", "side");
  EXPECT_GT (purity (by_category[0]), majority (by_category[0]));
  EXPECT_GT (purity (by_shape[0]), majority (by_shape[0]));
  EXPECT_GT (purity (by_face_side[0]), majority (by_face_side[0]));
}
