// Shared point neighbourhoods: the normals, patch graphs and FPFH
// histograms read from one radius search equal the ones of separate PCL
// searches; the seeded-growing over-segmentation on the synthetic box and can.
#include <gtest/gtest.h>

#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl_shape_motif/impl/segment_description.hpp>

#include "common/test_shapes.h"

#include <pcl/common/centroid.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

#include <pcl/common/io.h>

#include <cstring>
#include <numeric>
#include <limits>
#include <map>
#include <tuple>

using namespace pcl::shape_motif;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;

namespace
{
const float kNaN = std::numeric_limits<float>::quiet_NaN ();

/// The noisy box and can of test/common/test_shapes.h, voxelized to 5 mm.
Cloud::Ptr
box (std::uint32_t seed = 1)
{
  return test::voxelizedNoisyBox (seed).cloud;
}

Cloud::Ptr
can (std::uint32_t seed = 2)
{
  return test::voxelizedNoisyCan (seed).cloud;
}

/// The box with a few NaN points and a few isolated points (no normal of r 1.5 cm).
Cloud::Ptr
boxWithHoles ()
{
  Cloud::Ptr c = box (3);
  for (std::size_t i = 0; i < c->size (); i += 97)
    (*c)[i].x = (*c)[i].y = (*c)[i].z = kNaN;
  c->push_back (pcl::PointXYZ (0.5f, 0.5f, 1.0f));
  c->push_back (pcl::PointXYZ (0.5f, 0.51f, 1.0f)); // 1 cm apart: two points, no plane
  c->is_dense = false;
  return c;
}

Normals
pclNormals (const Cloud::Ptr& cloud, float radius)
{
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (cloud);
  ne.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch (radius);
  Normals out;
  ne.compute (out);
  return out;
}

bool
sameBits (float a, float b)
{
  if (std::isnan (a) || std::isnan (b))
    return std::isnan (a) && std::isnan (b);
  return std::memcmp (&a, &b, sizeof (float)) == 0;
}

void
expectSameGraph (const SegmentGraph& a, const SegmentGraph& b)
{
  ASSERT_EQ (a.size (), b.size ());
  for (std::uint32_t s = 0; s < a.size (); ++s)
    EXPECT_EQ (a.segment (s), b.segment (s));
  ASSERT_EQ (a.edges (), b.edges ());
  for (const auto& [u, v] : a.edges ())
  {
    EXPECT_EQ (a.edge (u, v)->border_u, b.edge (u, v)->border_u);
    EXPECT_EQ (a.edge (u, v)->border_v, b.edge (u, v)->border_v);
  }
}
} // namespace

TEST (PointNeighbourhoods, ListsAreTheKdTreesAnswer)
{
  const Cloud::Ptr cloud = boxWithHoles ();
  PointNeighbourhoods nbh;
  ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, nbh));
  ASSERT_EQ (nbh.size (), cloud->size ());
  EXPECT_TRUE (nbh.covers (0.015, cloud->size ()));
  EXPECT_TRUE (nbh.covers (0.03, cloud->size ()));
  EXPECT_FALSE (nbh.covers (0.031, cloud->size ()));
  EXPECT_FALSE (nbh.covers (0.01, cloud->size () + 1));
  EXPECT_FALSE (nbh.covers (0.0, cloud->size ()));
  // Prefixes of the 3 cm lists == 1 cm searches, same order (sorted tree).
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  pcl::Indices nn;
  std::vector<float> d2;
  const float bound = PointNeighbourhoods::sqrBound (0.01);
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    if (!std::isfinite ((*cloud)[i].x))
    {
      EXPECT_TRUE (nbh.indices[i].empty ());
      continue;
    }
    tree.radiusSearch ((*cloud)[i], 0.01, nn, d2);
    std::size_t m = 0;
    while (m < nbh.sqr_distances[i].size () && nbh.sqr_distances[i][m] < bound)
      ++m;
    ASSERT_EQ (m, nn.size ()) << "point " << i;
    for (std::size_t j = 0; j < m; ++j)
    {
      EXPECT_EQ (nbh.indices[i][j], nn[j]);
      EXPECT_TRUE (sameBits (nbh.sqr_distances[i][j], d2[j]));
    }
  }
}

TEST (PointNeighbourhoods, NormalsFaceTheCloudsSensorOrigin)
{
  // As pcl::NormalEstimation's default: oriented towards sensor_origin_.
  // The same box seen from a sensor moved behind it gets the opposite normals.
  const Cloud::Ptr cloud = box ();
  PointNeighbourhoods nbh;
  ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, nbh));
  Normals at_origin, behind;
  ASSERT_TRUE (computeNormalsFromNeighbourhoods (*cloud, nbh, 0.015f, at_origin));
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid (*cloud, centroid);
  const Cloud::Ptr moved (new Cloud (*cloud));
  moved->sensor_origin_ = Eigen::Vector4f (2.f * centroid.x (), 2.f * centroid.y (), 2.f * centroid.z (), 0.f);
  ASSERT_TRUE (computeNormalsFromNeighbourhoods (*moved, nbh, 0.015f, behind));
  const Normals ref = pclNormals (moved, 0.015f);
  std::size_t flipped = 0, finite = 0;
  for (std::size_t i = 0; i < cloud->size (); ++i)
  {
    EXPECT_TRUE (sameBits (behind[i].normal_x, ref[i].normal_x)) << "point " << i;
    EXPECT_TRUE (sameBits (behind[i].normal_z, ref[i].normal_z)) << "point " << i;
    if (!std::isfinite (at_origin[i].normal_x))
      continue;
    ++finite;
    const Eigen::Vector3f to_origin = -(*cloud)[i].getVector3fMap ();
    EXPECT_GE (at_origin[i].getNormalVector3fMap ().dot (to_origin), 0.f) << "point " << i;
    const Eigen::Vector3f to_sensor = moved->sensor_origin_.head<3> () - (*cloud)[i].getVector3fMap ();
    EXPECT_GE (behind[i].getNormalVector3fMap ().dot (to_sensor), 0.f) << "point " << i;
    flipped += at_origin[i].getNormalVector3fMap ().dot (behind[i].getNormalVector3fMap ()) < 0.f;
  }
  ASSERT_GT (finite, 0u);
  EXPECT_GT (flipped, finite / 2);
}

TEST (PointNeighbourhoods, NormalsEqualPclNormalEstimationBitForBit)
{
  for (const Cloud::Ptr& cloud : {box (), can (), boxWithHoles ()})
  {
    PointNeighbourhoods nbh;
    ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, nbh));
    Normals shared;
    ASSERT_TRUE (computeNormalsFromNeighbourhoods (*cloud, nbh, 0.015f, shared));
    const Normals ref = pclNormals (cloud, 0.015f);
    ASSERT_EQ (shared.size (), ref.size ());
    std::size_t nan = 0;
    for (std::size_t i = 0; i < ref.size (); ++i)
    {
      EXPECT_TRUE (sameBits (shared[i].normal_x, ref[i].normal_x)) << "point " << i;
      EXPECT_TRUE (sameBits (shared[i].normal_y, ref[i].normal_y)) << "point " << i;
      EXPECT_TRUE (sameBits (shared[i].normal_z, ref[i].normal_z)) << "point " << i;
      EXPECT_TRUE (sameBits (shared[i].curvature, ref[i].curvature)) << "point " << i;
      nan += std::isnan (ref[i].normal_x) ? 1 : 0;
    }
    if (!cloud->is_dense)
    {
      EXPECT_GT (nan, 2u); // the NaN points and the two isolated ones
      EXPECT_FALSE (shared.is_dense);
    }
  }
}

TEST (PointNeighbourhoods, GraphAndOverSegmentationUnchanged)
{
  for (const Cloud::Ptr& cloud : {box (), can ()})
  {
    auto nbh = std::make_shared<PointNeighbourhoods> ();
    ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, *nbh));
    SupervoxelOverSegmentation<pcl::PointXYZ> a, b;
    a.setInputCloud (cloud);
    b.setInputCloud (cloud);
    b.setInputNeighbourhoods (nbh);
    SegmentGraph ga, gb;
    ASSERT_TRUE (a.segment (ga));
    ASSERT_TRUE (b.segment (gb));
    expectSameGraph (ga, gb);
    EXPECT_GT (ga.numEdges (), 10u);
    ASSERT_EQ (a.getUsedNormals ().size (), b.getUsedNormals ().size ());
    for (std::size_t i = 0; i < cloud->size (); ++i)
      EXPECT_TRUE (sameBits (a.getUsedNormals ()[i].normal_z, b.getUsedNormals ()[i].normal_z));

    // The graph builder alone, on the same patches, also with a subset of the cloud as patches.
    std::vector<pcl::Indices> patches;
    for (std::uint32_t s = 0; s < ga.size (); s += 2)
      patches.push_back (ga.segment (s));
    SegmentGraph ta, tb;
    ASSERT_TRUE (buildSegmentGraph (*cloud, patches, 0.01f, ta));
    ASSERT_TRUE (buildSegmentGraph (*cloud, patches, 0.01f, nbh.get (), tb));
    expectSameGraph (ta, tb);
    // Lists that do not cover the radius: the builder searches itself.
    PointNeighbourhoods small;
    ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.005, small));
    ASSERT_TRUE (buildSegmentGraph (*cloud, patches, 0.01f, &small, tb));
    expectSameGraph (ta, tb);
    SupervoxelOverSegmentation<pcl::PointXYZ> c;
    c.setInputCloud (cloud);
    c.setInputNeighbourhoods (std::make_shared<const PointNeighbourhoods> (small));
    SegmentGraph gc;
    ASSERT_TRUE (c.segment (gc));
    expectSameGraph (ga, gc);

    // The whole segmentation with and without the lists.
    ObjectSegmentationParameters params;
    ObjectSegmentation ra, rb;
    ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (cloud, nullptr, nullptr, params, ra));
    ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (cloud, nullptr, nullptr, nbh, params, rb));
    expectSameGraph (ra.segments, rb.segments);
  }
}

TEST (PointNeighbourhoods, FpfhHistogramsEqualPclBitForBit)
{
  for (const Cloud::Ptr& cloud : {box (), can (), boxWithHoles ()})
  {
    auto nbh = std::make_shared<PointNeighbourhoods> ();
    ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, *nbh));
    auto normals = std::make_shared<Normals> ();
    ASSERT_TRUE (computeNormalsFromNeighbourhoods (*cloud, *nbh, 0.015f, *normals));
    auto graph = std::make_shared<SegmentGraph> ();
    pcl::Indices all;
    for (std::size_t i = 0; i < cloud->size (); ++i)
      if (std::isfinite ((*cloud)[i].x))
        all.push_back (static_cast<pcl::index_t> (i));
    graph->addSegment (all);

    // PCL's FPFH on the points with a finite normal, as the estimator's surface.
    pcl::Indices valid;
    for (const auto i : all)
      if (std::isfinite ((*normals)[i].normal_x))
        valid.push_back (i);
    Cloud::Ptr surface (new Cloud);
    Normals::Ptr surface_normals (new Normals);
    pcl::copyPointCloud (*cloud, valid, *surface);
    pcl::copyPointCloud (*normals, valid, *surface_normals);
    pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
    fpfh.setInputCloud (surface);
    fpfh.setInputNormals (surface_normals);
    fpfh.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
    fpfh.setRadiusSearch (0.03);
    pcl::PointCloud<pcl::FPFHSignature33> ref;
    fpfh.compute (ref);
    ASSERT_EQ (ref.size (), valid.size ());

    for (const bool shared : {false, true})
      for (const unsigned threads : {1u, 2u})
      {
        SegmentDescriptionEstimation<pcl::PointXYZ> est;
        est.setInputCloud (cloud);
        est.setInputNormals (normals);
        est.setSegmentGraph (graph);
        est.setNumberOfThreads (threads);
        if (shared)
          est.setInputNeighbourhoods (nbh);
        ObjectGraph og;
        ASSERT_TRUE (est.compute (og));
        ASSERT_EQ (est.getDescribedIndices (), valid);
        for (std::size_t k = 0; k < valid.size (); ++k)
        {
          Description h;
          ASSERT_TRUE (normalizeHistogram (ref[k].histogram, h));
          EXPECT_EQ (std::memcmp (h.data (), est.getPointHistograms ()[k].data (), sizeof (double) * 33), 0)
              << "point " << valid[k] << (shared ? " (shared lists)" : " (own search)");
        }
      }
    // The raw histograms of the public FPFH pass, without the normalization.
    for (const unsigned threads : {1u, 2u})
    {
      pcl::PointCloud<pcl::FPFHSignature33> own;
      ASSERT_TRUE (computeFPFHFromNeighbourhoods (*cloud, *normals, *nbh, valid, 0.03, threads, own));
      ASSERT_EQ (own.size (), ref.size ());
      EXPECT_EQ (std::memcmp (&own[0], &ref[0], ref.size () * sizeof (pcl::FPFHSignature33)), 0);
    }
    // Bad input: refused, output cleared.
    pcl::PointCloud<pcl::FPFHSignature33> out;
    out.resize (3);
    EXPECT_FALSE (computeFPFHFromNeighbourhoods (*cloud, *normals, *nbh, valid, 0.05, 1, out)); // lists too short
    EXPECT_TRUE (out.empty ());
    pcl::Indices unsorted = valid;
    std::reverse (unsorted.begin (), unsorted.end ());
    EXPECT_FALSE (computeFPFHFromNeighbourhoods (*cloud, *normals, *nbh, unsorted, 0.03, 1, out));
    EXPECT_FALSE (computeFPFHFromNeighbourhoods (*cloud, *normals, *nbh, {static_cast<pcl::index_t> (cloud->size ())},
                                                 0.03, 1, out));
    EXPECT_FALSE (computeFPFHFromNeighbourhoods (*cloud, Normals (), *nbh, valid, 0.03, 1, out));
  }
}

TEST (PointNeighbourhoods, BadInput)
{
  PointNeighbourhoods nbh;
  nbh.radius = 1.0;
  nbh.indices.resize (3);
  EXPECT_FALSE (computePointNeighbourhoods (nullptr, 0.03, nbh));
  EXPECT_EQ (nbh.size (), 0u);
  EXPECT_EQ (nbh.radius, 0.0);
  EXPECT_FALSE (computePointNeighbourhoods (Cloud::Ptr (new Cloud), 0.03, nbh));
  const Cloud::Ptr cloud = box ();
  EXPECT_FALSE (computePointNeighbourhoods (cloud, 0.0, nbh));
  EXPECT_FALSE (computePointNeighbourhoods (cloud, -0.01, nbh));
  EXPECT_FALSE (computePointNeighbourhoods (cloud, std::numeric_limits<double>::quiet_NaN (), nbh));
  EXPECT_FALSE (computePointNeighbourhoods (cloud, std::numeric_limits<double>::infinity (), nbh));
  EXPECT_EQ (nbh.size (), 0u);

  // Lists too small for the radius, or for another cloud: refused, output cleared.
  ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.01, nbh));
  Normals normals;
  normals.resize (5);
  EXPECT_FALSE (computeNormalsFromNeighbourhoods (*cloud, nbh, 0.015, normals));
  EXPECT_TRUE (normals.empty ());
  const Cloud::Ptr other = can ();
  EXPECT_FALSE (computeNormalsFromNeighbourhoods (*other, nbh, 0.01, normals));
  EXPECT_FALSE (computeNormalsFromNeighbourhoods (*cloud, nbh, 0.0, normals));
  EXPECT_TRUE (computeNormalsFromNeighbourhoods (*cloud, nbh, 0.01, normals));
  EXPECT_EQ (normals.size (), cloud->size ());

  // The estimator ignores lists that do not fit and searches itself (same histograms).
  auto small = std::make_shared<PointNeighbourhoods> (nbh);
  auto n15 = std::make_shared<Normals> (pclNormals (cloud, 0.015f));
  auto graph = std::make_shared<SegmentGraph> ();
  pcl::Indices all (cloud->size ());
  std::iota (all.begin (), all.end (), 0);
  graph->addSegment (all);
  SegmentDescriptionEstimation<pcl::PointXYZ> a, b;
  for (auto* est : {&a, &b})
  {
    est->setInputCloud (cloud);
    est->setInputNormals (n15);
    est->setSegmentGraph (graph);
  }
  b.setInputNeighbourhoods (small);
  ObjectGraph ga, gb;
  ASSERT_TRUE (a.compute (ga));
  ASSERT_TRUE (b.compute (gb));
  ASSERT_EQ (ga.description_sums.size (), 1u);
  EXPECT_EQ (ga.description_sums[0], gb.description_sums[0]);
}

// ---------------------------------------------------------------- seeded growing

TEST (SeededGrowingOverSegmentation, CoversEveryValidPointOnceAndIsDeterministic)
{
  const Cloud::Ptr cloud = boxWithHoles ();
  SeededGrowingOverSegmentation<pcl::PointXYZ> sg;
  sg.setInputCloud (cloud);
  std::vector<pcl::Indices> patches, again;
  ASSERT_TRUE (sg.segment (patches));
  EXPECT_GT (patches.size (), 30u);
  std::vector<int> count (cloud->size (), 0);
  for (std::size_t p = 0; p < patches.size (); ++p)
  {
    ASSERT_FALSE (patches[p].empty ());
    EXPECT_TRUE (std::is_sorted (patches[p].begin (), patches[p].end ()));
    if (p > 0)
    {
      EXPECT_LT (patches[p - 1].front (), patches[p].front ());
    }
    for (const auto i : patches[p])
      ++count[i];
  }
  const auto& normals = sg.getUsedNormals ();
  for (std::size_t i = 0; i < count.size (); ++i)
    EXPECT_EQ (count[i], std::isfinite (normals[i].normal_x) ? 1 : 0) << "point " << i;
  ASSERT_TRUE (sg.segment (again));
  EXPECT_EQ (patches, again);
  // With the shared lists: the same patches.
  auto nbh = std::make_shared<PointNeighbourhoods> ();
  ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, *nbh));
  sg.setInputNeighbourhoods (nbh);
  ASSERT_TRUE (sg.segment (again));
  EXPECT_EQ (patches, again);
}

TEST (SeededGrowingOverSegmentation, PatchesStayOnOneFaceAndRefineToTheParts)
{
  for (const bool is_box : {true, false})
  {
    const test::PartLabeledCloud shape = is_box ? test::voxelizedNoisyBox (11) : test::voxelizedNoisyCan (12);
    const Cloud::Ptr cloud = shape.cloud;
    const std::vector<int>& part = shape.part;
    ObjectSegmentationParameters params;
    params.method = OverSegmentationMethod::SEEDED_GROWING;
    ObjectSegmentation result;
    ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (cloud, params, result));
    // Patches: almost every point's patch is of its own part (face / lid / side).
    std::size_t good = 0, total = 0;
    for (std::uint32_t s = 0; s < result.patches.size (); ++s)
    {
      std::map<int, std::size_t> votes;
      for (const auto i : result.patches.segment (s))
        ++votes[part[i]];
      std::size_t best = 0;
      for (const auto& kv : votes)
        best = std::max (best, kv.second);
      good += best;
      total += result.patches.segment (s).size ();
    }
    std::printf ("%s seeded growing: %zu patches (purity %.3f) -> %zu segments\n", is_box ? "box" : "can",
                 result.patches.size (), static_cast<double> (good) / static_cast<double> (total),
                 result.segments.size ());
    EXPECT_GT (static_cast<double> (good) / static_cast<double> (total), 0.95);
    EXPECT_EQ (result.segments.size (), is_box ? 3u : 2u);
  }
}

TEST (SeededGrowingOverSegmentation, BadInput)
{
  SeededGrowingOverSegmentation<pcl::PointXYZ> sg;
  std::vector<pcl::Indices> patches = {{0}};
  EXPECT_FALSE (sg.segment (patches)); // no input
  EXPECT_TRUE (patches.empty ());
  const Cloud::Ptr cloud = box ();
  sg.setInputCloud (cloud);
  OverSegmentationParameters p;
  p.sv_seed_resolution = 0.f;
  sg.setParameters (p);
  EXPECT_FALSE (sg.segment (patches));
  EXPECT_TRUE (patches.empty ());
  p.sv_seed_resolution = 0.02f;
  p.sv_voxel_resolution = std::numeric_limits<float>::quiet_NaN ();
  sg.setParameters (p);
  EXPECT_FALSE (sg.segment (patches));
  // Two separate pieces: every point with a normal lands in a patch.
  Cloud::Ptr two (new Cloud (*cloud));
  for (const auto& q : *cloud)
    two->push_back (pcl::PointXYZ (q.x + 1.f, q.y, q.z));
  sg.setParameters (OverSegmentationParameters ());
  sg.setInputCloud (two);
  ASSERT_TRUE (sg.segment (patches));
  std::size_t n = 0;
  for (const auto& q : patches)
    n += q.size ();
  std::size_t with_normal = 0;
  for (const auto& nm : sg.getUsedNormals ())
    with_normal += std::isfinite (nm.normal_x) ? 1 : 0;
  EXPECT_EQ (n, with_normal);
}
