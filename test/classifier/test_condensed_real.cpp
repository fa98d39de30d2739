// Condensed prototypes on real segment descriptions: the mOSD objects
// committed under test/data (Kinect boxes and cylinders), described by the
// package's own pipeline, x y z only.
#include <gtest/gtest.h>

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <pcl/console/print.h>

#include <cmath>

using namespace pcl::shape_motif;

TEST (CondensedRealDescriptions, AlphaStaysWithinTheStatedBound)
{
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  Dataset data;
  std::string error;
  ASSERT_TRUE (loadDataset (std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/mosd_objects", data, {}, &error)) << error;
  ShapeMotifHierarchy<pcl::PointXYZ> exact;
  exact.setNumberOfThreads (2);
  ShapeMotifParameters exact_params = exact.getParameters ();
  exact_params.condense_radius = 0.0;
  ASSERT_TRUE (exact.setParameters (exact_params));
  // Every other object trains, the rest give the queries.
  std::vector<ObjectDescription> train, test;
  std::vector<int> labels;
  for (std::size_t i = 0; i < data.objects.size (); ++i)
  {
    ObjectDescription d;
    ASSERT_TRUE (exact.describe (data.objects[i].cloud, d)) << data.objects[i].path;
    if (i % 2 == 0)
    {
      train.push_back (std::move (d));
      labels.push_back (static_cast<int> (data.objects[i].category));
    }
    else
      test.push_back (std::move (d));
  }
  auto condensed_train = train;
  ASSERT_TRUE (exact.train (train, labels, data.categories));
  std::vector<Description> queries;
  Description d;
  for (const auto& o : test)
    for (std::uint32_t s = 0; s < o.graph.size (); ++s)
      if (o.graph.point_counts[s] > 0 && o.graph.describe ({s}, d))
        queries.push_back (d);
  for (const double radius : {0.02, 0.06})
  {
    ShapeMotifHierarchy<pcl::PointXYZ> condensed;
    condensed.setNumberOfThreads (2);
    ShapeMotifParameters p = condensed.getParameters ();
    p.condense_radius = radius;
    ASSERT_TRUE (condensed.setParameters (p));
    auto objects = condensed_train;
    ASSERT_TRUE (condensed.train (objects, labels, data.categories));
    const auto& E = exact.getEnsemble ();
    const auto& C = condensed.getEnsemble ();
    ASSERT_EQ (C.getNumberOfHierarchies (), E.getNumberOfHierarchies ());
    const double bound = C.getKernelErrorBound ();
    std::size_t stored = 0, exact_stored = 0, nonzero = 0;
    double max_diff = 0.0;
    for (std::size_t h = 0; h < E.getNumberOfHierarchies (); ++h)
    {
      const auto& he = E.getHierarchy (h);
      const auto& hc = C.getHierarchy (h);
      ASSERT_EQ (hc.getNumberOfLevels (), he.getNumberOfLevels ());
      for (std::size_t l = 1; l <= he.getNumberOfLevels (); ++l)
      {
        ASSERT_EQ (hc.getLevelSize (l).vertices, he.getLevelSize (l).vertices);
        EXPECT_EQ (hc.getLevelSize (l).descriptions, he.getLevelSize (l).prototypes);
        stored += hc.getLevelSize (l).prototypes;
        exact_stored += he.getLevelSize (l).prototypes;
        for (std::size_t v = 0; v < he.getLevelSize (l).vertices; ++v)
          for (int y = 0; y < static_cast<int> (data.categories.size ()); ++y)
            for (std::size_t q = 0; q < queries.size (); q += 3)
            {
              const double a = hc.stimulus (l, v, y, queries[q]), b = he.stimulus (l, v, y, queries[q]);
              max_diff = std::max (max_diff, std::abs (a - b));
              nonzero += b > 1e-3;
              ASSERT_LE (std::abs (a - b), hc.getKernelErrorBound () + 1e-9) << "R " << radius;
            }
      }
    }
    std::printf ("[ measured ] real descriptions, R %.2f: %zu of %zu prototypes kept, max |alpha - exact| %.3g, "
                 "stated bound %.3g, %zu alphas > 1e-3\n",
                 radius, stored, exact_stored, max_diff, bound, nonzero);
    // The model file keeps the condensation and reads back identically
    // (format 15: the distinct prototypes stored once, shape distributions, the score floor, the crease
    // guard of three flat points, the face guard, noise-relative flatness, the shape distribution bound and
    // the single-segment weight).
    const std::string bytes = condensed.toBytes ();
    ShapeMotifHierarchy<pcl::PointXYZ> loaded;
    ASSERT_TRUE (loaded.fromBytes (bytes, &error)) << error;
    EXPECT_EQ (loaded.toBytes (), bytes);
    EXPECT_EQ (loaded.getParameters ().condense_radius, radius);
    EXPECT_EQ (loaded.getEnsemble ().getKernelErrorBound (), bound);
    EXPECT_EQ (static_cast<unsigned char> (bytes[8]), 15u); // the format version after the 8-byte magic
    EXPECT_EQ (static_cast<unsigned char> (exact.toBytes ()[8]), 15u);
    EXPECT_GT (nonzero, 50u);
    EXPECT_LT (stored, exact_stored);
    EXPECT_LE (bound, 1.0);
  }
}
