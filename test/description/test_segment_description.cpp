#include <gtest/gtest.h>

#include <pcl_shape_motif/segment_description.h>

#include "common/test_shapes.h"
#include "description/mosd_objects.h"
#include "test_utils.h"

#include <pcl/common/io.h>
#include <pcl/features/normal_3d_omp.h>

#include <cstdio>
#include <limits>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::addCylinder;
using pcl::shape_motif::test::addPlane;
using pcl::shape_motif::test::addSphere;

namespace
{
/// A synthetic object: a plane (segment 0) meeting a half cylinder
/// (segment 1) and a hemisphere (segment 2) standing on it; contact adjacency.
struct Synthetic
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  SegmentGraph::Ptr graph = std::make_shared<SegmentGraph> ();
};

Synthetic
makeSynthetic ()
{
  Synthetic s;
  std::mt19937 gen (3);
  pcl::Indices plane, cyl, sph;
  addPlane (*s.cloud, plane, {-0.1f, 0.0f, 0.8f}, {1, 0, 0}, {0, 0, -1}, 0.2f, 0.001f, gen);
  addCylinder (*s.cloud, cyl, {-0.05f, 0.005f, 0.7f}, 0.04f, 0.1f, 0.001f, gen);
  addSphere (*s.cloud, sph, {0.06f, 0.06f, 0.72f}, 0.05f, 0.001f, gen);
  s.graph->addSegment (plane);
  s.graph->addSegment (cyl);
  s.graph->addSegment (sph);
  test::addContactEdges (s.cloud, *s.graph, 0.01);
  return s;
}

Description
meanOfPointHistograms (const SegmentDescriptionEstimation<pcl::PointXYZ>& est, const SegmentGraph& g,
                       const std::vector<std::uint32_t>& segments, std::size_t& n)
{
  std::vector<bool> in (1000000, false);
  for (const auto s : segments)
    for (const auto i : g.segment (s))
      in[static_cast<std::size_t> (i)] = true;
  Description sum = Description::Zero ();
  n = 0;
  for (std::size_t k = 0; k < est.getDescribedIndices ().size (); ++k)
    if (in[static_cast<std::size_t> (est.getDescribedIndices ()[k])])
    {
      sum += est.getPointHistograms ()[k];
      ++n;
    }
  return n ? Description (sum / static_cast<double> (n)) : sum;
}
} // namespace

TEST (SegmentDescriptionEstimation, UnionFromSumsEqualsMeanOfPointHistograms)
{
  const auto s = makeSynthetic ();
  ASSERT_EQ (s.graph->size (), 3u);
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (s.cloud);
  est.setSegmentGraph (s.graph);
  ObjectGraph og;
  ASSERT_TRUE (est.compute (og));
  ASSERT_EQ (og.size (), 3u);
  EXPECT_FALSE (est.hasUndescribedSegments ());
  EXPECT_EQ (og.adjacency[0], (std::vector<std::uint32_t>{1, 2}));
  EXPECT_TRUE (og.words.empty ());
  EXPECT_FALSE (og.describe_union);
  for (const auto& h : est.getPointHistograms ())
    EXPECT_NEAR (h.sum (), 1.0, 1e-9);
  std::size_t total = 0;
  for (std::uint32_t k = 0; k < 3; ++k)
  {
    EXPECT_GT (og.point_counts[k], 0.9 * s.graph->segment (k).size ()) << k; // almost all points described
    total += og.point_counts[k];
  }
  EXPECT_EQ (total, est.getDescribedIndices ().size ());
  for (const std::vector<std::uint32_t>& u : {std::vector<std::uint32_t>{0}, {1}, {0, 2}, {1, 2}, {0, 1, 2}})
  {
    Description d;
    ASSERT_TRUE (og.describe (u, d));
    std::size_t n = 0;
    const Description ref = meanOfPointHistograms (est, *s.graph, u, n);
    ASSERT_GT (n, 0u);
    EXPECT_LT ((d - ref).cwiseAbs ().maxCoeff (), 1e-6);
    EXPECT_NEAR (d.sum (), 1.0, 1e-9);
  }
  // Planar and curved segments are described differently.
  Description plane, cyl;
  og.describe ({0}, plane);
  og.describe ({1}, cyl);
  EXPECT_GT ((plane - cyl).norm (), 0.05);
}

TEST (SegmentDescriptionEstimation, NormalScatterSeesTheCurvatureOfTheWholeSegment)
{
  const auto s = makeSynthetic ();
  constexpr double w = 0.5;
  SegmentDescriptionEstimation<pcl::PointXYZ> plain, est;
  for (auto* e : {&plain, &est})
  {
    e->setInputCloud (s.cloud);
    e->setSegmentGraph (s.graph);
  }
  est.setScatterWeight (w);
  ObjectGraph fpfh_only, og;
  ASSERT_TRUE (plain.compute (fpfh_only));
  ASSERT_TRUE (est.compute (og));
  EXPECT_EQ (fpfh_only.scatter_weight, 0.0);
  EXPECT_EQ (fpfh_only.normal_scatter_sums.size (), 3u); // kept for any weight
  EXPECT_EQ (og.scatter_weight, w);
  ASSERT_EQ (og.normal_scatter_sums.size (), 3u);
  // The same normals as the estimator (NormalEstimation at its radius), for
  // the reference scatter of every union.
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne (1);
  ne.setInputCloud (s.cloud);
  ne.setRadiusSearch (est.getNormalRadius ());
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute (normals);
  std::vector<bool> described (s.cloud->size (), false);
  for (const auto i : est.getDescribedIndices ())
    described[static_cast<std::size_t> (i)] = true;
  std::vector<Eigen::Vector3d> eigenvalues;
  for (const std::vector<std::uint32_t>& u : {std::vector<std::uint32_t>{0}, {1}, {2}, {0, 1}, {0, 1, 2}})
  {
    Description d, f;
    ASSERT_TRUE (og.describe (u, d));
    ASSERT_TRUE (fpfh_only.describe (u, f));
    EXPECT_NEAR (d.sum (), 1.0, 1e-9);
    EXPECT_LT ((d.head<kFpfhBins> () - (1.0 - w) * f.head<kFpfhBins> ()).cwiseAbs ().maxCoeff (), 1e-12);
    EXPECT_EQ (f.tail<kScatterBins> ().cwiseAbs ().maxCoeff (), 0.0); // the paper's description
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero ();
    std::size_t n = 0;
    for (const auto seg : u)
      for (const auto i : s.graph->segment (seg))
        if (described[static_cast<std::size_t> (i)])
        {
          const Eigen::Vector3d nv = normals[static_cast<std::size_t> (i)].getNormalVector3fMap ().cast<double> ();
          scatter += nv * nv.transpose ();
          ++n;
        }
    ASSERT_GT (n, 0u);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (scatter / static_cast<double> (n));
    const Eigen::Vector3d spread = eig.eigenvalues ().cwiseMax (0.0).cwiseSqrt ().reverse ();
    EXPECT_LT ((d.tail<kScatterBins> () - w * spread / spread.sum ()).cwiseAbs ().maxCoeff (), 1e-4);
    EXPECT_GE (d[kFpfhBins], d[kFpfhBins + 1]);
    EXPECT_GE (d[kFpfhBins + 1], d[kFpfhBins + 2]);
    eigenvalues.push_back (d.tail<kScatterBins> () / w);
  }
  std::printf ("[ measured ] normal spreads: plane %.3f %.3f %.3f, cylinder %.3f %.3f %.3f, cap %.3f %.3f %.3f\n",
               eigenvalues[0][0], eigenvalues[0][1], eigenvalues[0][2], eigenvalues[1][0], eigenvalues[1][1],
               eigenvalues[1][2], eigenvalues[2][0], eigenvalues[2][1], eigenvalues[2][2]);
  EXPECT_GT (eigenvalues[0][0], 0.8); // the plane: one normal direction
  EXPECT_GT (eigenvalues[1][1], 0.3); // the cylinder's side: normals around one axis
  EXPECT_LT (eigenvalues[1][2], 0.15);
  EXPECT_GT (eigenvalues[2][2], 0.2); // the cap: normals spread over all three
  EXPECT_GT (eigenvalues[2][2], 2.0 * eigenvalues[1][2]);

  est.setScatterWeight (1.0);
  EXPECT_FALSE (est.compute (og));
  est.setScatterWeight (-0.1);
  EXPECT_FALSE (est.compute (og));
}

TEST (SegmentDescriptionEstimation, ThreadCountDoesNotChangeResults)
{
  const auto s = makeSynthetic ();
  ObjectGraph one, two;
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (s.cloud);
  est.setSegmentGraph (s.graph);
  est.setNumberOfThreads (1);
  ASSERT_TRUE (est.compute (one));
  const auto hist_one = est.getPointHistograms ();
  est.setNumberOfThreads (2);
  ASSERT_TRUE (est.compute (two));
  ASSERT_EQ (hist_one.size (), est.getPointHistograms ().size ());
  for (std::size_t k = 0; k < hist_one.size (); ++k)
    ASSERT_EQ (hist_one[k], est.getPointHistograms ()[k]) << k; // bit-identical
  EXPECT_EQ (one.point_counts, two.point_counts);
  for (std::size_t k = 0; k < one.size (); ++k)
    EXPECT_EQ (one.description_sums[k], two.description_sums[k]);
}

TEST (SegmentDescriptionEstimation, LiteralModeRecomputesAndOutlivesInputs)
{
  ObjectGraph sums, literal;
  {
    const auto s = makeSynthetic ();
    SegmentDescriptionEstimation<pcl::PointXYZ> est;
    est.setInputCloud (s.cloud);
    est.setSegmentGraph (s.graph);
    ASSERT_TRUE (est.compute (sums));
    est.setLiteralUnions (true);
    ASSERT_TRUE (est.compute (literal));
    EXPECT_EQ (literal.point_counts, sums.point_counts); // the sums are filled in both modes
  } // cloud, graph and estimator are gone; the closure must still work
  ASSERT_TRUE (static_cast<bool> (literal.describe_union));
  for (const std::vector<std::uint32_t>& u : {std::vector<std::uint32_t>{0}, {1}, {0, 1}, {0, 1, 2}})
  {
    Description a, b;
    ASSERT_TRUE (sums.describe (u, a));
    ASSERT_TRUE (literal.describe (u, b));
    EXPECT_NEAR (b.sum (), 1.0, 1e-9);
    // Recomputed on the union alone: close to, but not the same as, the mean
    // of histograms computed in the whole object (borders lose neighbours).
    EXPECT_LT ((a - b).norm (), 0.1);
    if (u.size () < 3)
      EXPECT_GT ((a - b).norm (), 0.0);
  }
  Description d;
  EXPECT_FALSE (literal.describe ({7}, d));
  EXPECT_FALSE (literal.describe ({}, d));
}

TEST (SegmentDescriptionEstimation, GivenNormalsAndNonFinitePoints)
{
  auto s = makeSynthetic ();
  // Normals given from the same estimator with the same radius: same result.
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>> ();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne (1);
  ne.setInputCloud (s.cloud);
  ne.setSearchMethod (pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ()); // sorted, as the estimator's
  ne.setRadiusSearch (SegmentDescriptionEstimation<pcl::PointXYZ>::kDefaultNormalRadius);
  ne.compute (*normals);
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (s.cloud);
  est.setSegmentGraph (s.graph);
  ObjectGraph own, given;
  ASSERT_TRUE (est.compute (own));
  est.setInputNormals (normals);
  ASSERT_TRUE (est.compute (given));
  for (std::size_t k = 0; k < own.size (); ++k)
    EXPECT_EQ (own.description_sums[k], given.description_sums[k]);

  // NaN normals and NaN points are skipped, never summed.
  auto bad_normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>> (*normals);
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  for (std::size_t i = 0; i < bad_normals->size (); i += 5)
    (*bad_normals)[i].normal_x = nan;
  auto bad_cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> (*s.cloud);
  for (std::size_t i = 2; i < bad_cloud->size (); i += 7)
    (*bad_cloud)[i].z = nan;
  bad_cloud->is_dense = false;
  est.setInputCloud (bad_cloud);
  est.setInputNormals (bad_normals);
  ObjectGraph g;
  ASSERT_TRUE (est.compute (g));
  EXPECT_GT (est.getNumberOfSkippedPoints (), s.cloud->size () / 5);
  for (const auto i : est.getDescribedIndices ())
  {
    EXPECT_NE (i % 5, 0);
    EXPECT_NE (i % 7, 2);
  }
  for (std::size_t k = 0; k < g.size (); ++k)
  {
    EXPECT_TRUE (g.description_sums[k].allFinite ());
    EXPECT_NEAR (g.description_sums[k].sum (), g.point_counts[k], 1e-6 * g.point_counts[k]);
  }
  // Without given normals, NaN points are dropped before normal estimation.
  est.setInputNormals (nullptr);
  ASSERT_TRUE (est.compute (g));
  EXPECT_FALSE (est.hasUndescribedSegments ());
}

TEST (SegmentDescriptionEstimation, UndescribedSegmentIsReported)
{
  auto s = makeSynthetic ();
  // Two isolated points far away: no neighbours within the normal radius.
  pcl::Indices lonely{static_cast<pcl::index_t> (s.cloud->size ()), static_cast<pcl::index_t> (s.cloud->size () + 1)};
  s.cloud->push_back (pcl::PointXYZ (5.0f, 5.0f, 5.0f));
  s.cloud->push_back (pcl::PointXYZ (-5.0f, 5.0f, 5.0f));
  s.graph->addSegment (lonely);
  s.graph->addSegment ({}); // an empty segment, too
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (s.cloud);
  est.setSegmentGraph (s.graph);
  ObjectGraph og;
  ASSERT_TRUE (est.compute (og));
  EXPECT_TRUE (est.hasUndescribedSegments ());
  EXPECT_EQ (est.getUndescribedSegments (), (std::vector<std::uint32_t>{3, 4}));
  EXPECT_EQ (og.point_counts[3], 0u);
  EXPECT_TRUE (og.description_sums[3].isZero ());
  Description d;
  EXPECT_FALSE (og.describe ({3}, d));
  EXPECT_TRUE (og.describe ({0, 3}, d)); // a union with a described segment is fine
}

TEST (SegmentDescriptionEstimation, IndicesRestrictTheObject)
{
  const auto s = makeSynthetic ();
  // Only the plane and the cylinder belong to the object.
  auto idx = pcl::make_shared<pcl::Indices> (s.graph->segment (0));
  idx->insert (idx->end (), s.graph->segment (1).begin (), s.graph->segment (1).end ());
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  est.setInputCloud (s.cloud);
  est.setIndices (idx);
  est.setSegmentGraph (s.graph);
  ObjectGraph og;
  ASSERT_TRUE (est.compute (og));
  EXPECT_EQ (est.getUndescribedSegments (), (std::vector<std::uint32_t>{2}));
  EXPECT_GT (og.point_counts[0], 0u);
  EXPECT_GT (og.point_counts[1], 0u);
}

TEST (SegmentDescriptionEstimation, BadInputFailsCleanly)
{
  const auto s = makeSynthetic ();
  ObjectGraph og;
  auto fill = [&] {
    og.adjacency = {{}};
    og.description_sums = {Description::Ones ()};
    og.point_counts = {9};
    og.words = {{1}};
  };
  auto cleared = [&] {
    return og.adjacency.empty () && og.description_sums.empty () && og.point_counts.empty () && og.words.empty () &&
           !og.describe_union;
  };
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  fill ();
  EXPECT_FALSE (est.compute (og)); // no input
  EXPECT_TRUE (cleared ());
  est.setInputCloud (pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ());
  fill ();
  EXPECT_FALSE (est.compute (og)); // empty input
  EXPECT_TRUE (cleared ());
  est.setInputCloud (s.cloud);
  fill ();
  EXPECT_FALSE (est.compute (og)); // no graph
  EXPECT_TRUE (cleared ());
  est.setSegmentGraph (s.graph);
  est.setIndices (pcl::make_shared<pcl::Indices> ());
  fill ();
  EXPECT_FALSE (est.compute (og)); // empty indices
  EXPECT_TRUE (cleared ());
  est.setIndices (pcl::IndicesPtr ()); // back to all points
  est.setSegmentGraph (nullptr);
  EXPECT_TRUE (cleared ());
  est.setSegmentGraph (s.graph);
  auto few = pcl::make_shared<pcl::PointCloud<pcl::Normal>> ();
  few->resize (3);
  est.setInputNormals (few);
  fill ();
  EXPECT_FALSE (est.compute (og)); // normals size mismatch
  EXPECT_TRUE (cleared ());
  est.setInputNormals (nullptr);
  est.setFPFHRadius (-1.0);
  fill ();
  EXPECT_FALSE (est.compute (og));
  EXPECT_TRUE (cleared ());
  est.setFPFHRadius (0.03);
  est.setNormalRadius (std::numeric_limits<double>::quiet_NaN ());
  EXPECT_FALSE (est.compute (og));
  est.setNormalRadius (0.015);
  auto bad_graph = std::make_shared<SegmentGraph> (*s.graph);
  bad_graph->addSegment ({static_cast<pcl::index_t> (s.cloud->size ())});
  est.setSegmentGraph (bad_graph);
  fill ();
  EXPECT_FALSE (est.compute (og)); // index outside the cloud
  EXPECT_TRUE (cleared ());
  // An empty segment graph is valid: an empty object graph.
  est.setSegmentGraph (std::make_shared<SegmentGraph> ());
  fill ();
  EXPECT_TRUE (est.compute (og));
  EXPECT_TRUE (cleared ());
}

// ---- every instantiated point type gives the same result ----
template <typename PointT>
class SegmentDescriptionTyped : public ::testing::Test
{};
using PointTypes =
    ::testing::Types<pcl::PointXYZ, pcl::PointXYZRGB, pcl::PointXYZRGBA, pcl::PointXYZRGBL, pcl::PointNormal>;
TYPED_TEST_SUITE (SegmentDescriptionTyped, PointTypes);

TYPED_TEST (SegmentDescriptionTyped, SameAsPointXYZ)
{
  const auto s = makeSynthetic ();
  auto cloud = pcl::make_shared<pcl::PointCloud<TypeParam>> ();
  pcl::copyPointCloud (*s.cloud, *cloud);
  SegmentDescriptionEstimation<TypeParam> est;
  est.setInputCloud (cloud);
  est.setSegmentGraph (s.graph);
  ObjectGraph og, ref;
  ASSERT_TRUE (est.compute (og));
  SegmentDescriptionEstimation<pcl::PointXYZ> est_ref;
  est_ref.setInputCloud (s.cloud);
  est_ref.setSegmentGraph (s.graph);
  ASSERT_TRUE (est_ref.compute (ref));
  EXPECT_EQ (og.point_counts, ref.point_counts);
  for (std::size_t k = 0; k < og.size (); ++k)
    EXPECT_EQ (og.description_sums[k], ref.description_sums[k]);
}

// ---- real data ----
TEST (SegmentDescriptionEstimation, MosdObjectsDescribedAndThreadIndependent)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  const auto objects = test::loadMosdObjects (test::mosdDir (), {0, 20, 35});
  ASSERT_GE (objects.size (), 3u);
  std::size_t segments = 0, undescribed = 0;
  for (const auto& obj : objects)
  {
    SegmentDescriptionEstimation<pcl::PointXYZ> est;
    est.setInputCloud (obj.cloud);
    est.setSegmentGraph (obj.graph);
    ObjectGraph one, two;
    ASSERT_TRUE (est.compute (one)) << obj.name;
    segments += one.size ();
    undescribed += est.getUndescribedSegments ().size ();
    est.setNumberOfThreads (2);
    ASSERT_TRUE (est.compute (two)) << obj.name;
    EXPECT_EQ (one.point_counts, two.point_counts) << obj.name;
    for (std::size_t k = 0; k < one.size (); ++k)
      EXPECT_EQ (one.description_sums[k], two.description_sums[k]) << obj.name << " segment " << k;
    // Adjacency is copied from the segment graph.
    for (std::uint32_t k = 0; k < one.size (); ++k)
      EXPECT_EQ (one.adjacency[k], obj.graph->neighbors (k));
  }
  std::printf ("[ measure  ] %zu mOSD objects, %zu segments, %zu undescribed\n", objects.size (), segments,
               undescribed);
  EXPECT_EQ (undescribed, 0u);
}
