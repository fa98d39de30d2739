// Synthetic and bad-input tests of the segmentation stage: over-segmentation,
// segment graph, SegmentRefinement (paper Alg. 1), segmentObjectCandidate.
#include <gtest/gtest.h>

#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_graph_builder.h>
#include <pcl_shape_motif/segment_refinement.h>

#include "common/test_shapes.h"
#include "segmentation/segment_refinement.h"

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>
#include <utility>

using namespace pcl::shape_motif;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;

namespace
{
const float kNaN = std::numeric_limits<float>::quiet_NaN ();

/// Noisy box (three visible faces) or can, voxelized to 5 mm, with the
/// generator's part label (face / lid / side) of each remaining point.
using Shape = test::PartLabeledCloud;
using test::voxelizedNoisyBox;
using test::voxelizedNoisyCan;

/// Over-segmentation into roughly 30 patches (coarse supervoxel seeds).
SegmentGraph
patchesOf (const Shape& s, float seed_resolution, Normals& normals)
{
  SupervoxelOverSegmentation<pcl::PointXYZ> over;
  OverSegmentationParameters p;
  p.sv_seed_resolution = seed_resolution;
  over.setParameters (p);
  over.setInputCloud (s.cloud);
  SegmentGraph g;
  EXPECT_TRUE (over.segment (g));
  normals = over.getUsedNormals ();
  return g;
}

/// Appends the normal (x, y, z), normalized, with \a curvature; returns its index.
pcl::index_t
addNormal (Normals& normals, float x, float y, float z, float curvature)
{
  pcl::Normal n;
  const float len = std::sqrt (x * x + y * y + z * z);
  n.normal_x = x / len;
  n.normal_y = y / len;
  n.normal_z = z / len;
  n.curvature = curvature;
  normals.push_back (n);
  return static_cast<pcl::index_t> (normals.size () - 1);
}

/// Fraction of the points whose segment's majority part equals their own part.
double
purity (const SegmentGraph& g, const std::vector<int>& part)
{
  std::size_t good = 0, total = 0;
  for (std::uint32_t s = 0; s < g.size (); ++s)
  {
    std::map<int, std::size_t> votes;
    for (const auto i : g.segment (s))
      ++votes[part[i]];
    std::size_t best = 0;
    for (const auto& kv : votes)
      best = std::max (best, kv.second);
    good += best;
    total += g.segment (s).size ();
  }
  return total ? static_cast<double> (good) / static_cast<double> (total) : 0.0;
}

SegmentGraph
refined (const Shape& s, const SegmentGraph& patches, const Normals& normals, RefinementMode mode, double theta,
         std::size_t* merges = nullptr)
{
  SegmentRefinement<pcl::PointXYZ> ref;
  ref.setInputCloud (s.cloud);
  ref.setInputNormals (Normals::ConstPtr (new Normals (normals)));
  ref.setMode (mode);
  ref.setMergeThreshold (theta);
  SegmentGraph out;
  EXPECT_TRUE (ref.refine (patches, out));
  if (merges)
    *merges = ref.getNumberOfMerges ();
  return out;
}

/// Structural invariants of a refined graph; its borders must equal the ones
/// the builder derives from its segments (so incremental updates are exact).
void
expectConsistent (const Cloud& cloud, const SegmentGraph& in, const SegmentGraph& out)
{
  EXPECT_EQ (in.numPoints (), out.numPoints ());
  std::set<pcl::index_t> a, b;
  for (std::uint32_t s = 0; s < in.size (); ++s)
    a.insert (in.segment (s).begin (), in.segment (s).end ());
  for (std::uint32_t s = 0; s < out.size (); ++s)
  {
    const auto& seg = out.segment (s);
    ASSERT_FALSE (seg.empty ());
    EXPECT_TRUE (std::is_sorted (seg.begin (), seg.end ()));
    if (s > 0)
    {
      EXPECT_LT (out.segment (s - 1).front (), seg.front ()); // ordered by first index
    }
    b.insert (seg.begin (), seg.end ());
  }
  EXPECT_EQ (a, b);
  std::vector<pcl::Indices> segs;
  for (std::uint32_t s = 0; s < out.size (); ++s)
    segs.push_back (out.segment (s));
  SegmentGraph rebuilt;
  ASSERT_TRUE (buildSegmentGraph (cloud, segs, 0.01f, rebuilt));
  ASSERT_EQ (rebuilt.edges (), out.edges ());
  for (const auto& [u, v] : out.edges ())
  {
    EXPECT_EQ (rebuilt.edge (u, v)->border_u, out.edge (u, v)->border_u) << u << "-" << v;
    EXPECT_EQ (rebuilt.edge (u, v)->border_v, out.edge (u, v)->border_v) << u << "-" << v;
  }
}
} // namespace

// ---------------------------------------------------------------- graph builder

TEST (SegmentGraphBuilder, TwoTouchingPatchesAndOneApart)
{
  Cloud cloud;
  for (int i = 0; i < 10; ++i)
    cloud.push_back (pcl::PointXYZ (0.005f * i, 0.f, 1.f)); // patches 0 (i<5) and 1 (i>=5) touch at i=4,5
  for (int i = 0; i < 5; ++i)
    cloud.push_back (pcl::PointXYZ (1.f + 0.005f * i, 0.f, 1.f)); // patch 2, far away
  std::vector<pcl::Indices> patches = {{4, 3, 2, 1, 0}, {5, 6, 7, 8, 9}, {10, 11, 12, 13, 14}};
  SegmentGraph g;
  ASSERT_TRUE (buildSegmentGraph (cloud, patches, 0.007f, g));
  ASSERT_EQ (g.size (), 3u);
  EXPECT_EQ (g.segment (0), (pcl::Indices{0, 1, 2, 3, 4}));
  ASSERT_EQ (g.numEdges (), 1u);
  ASSERT_TRUE (g.adjacent (0, 1));
  EXPECT_EQ (g.edge (0, 1)->border_u, (pcl::Indices{4}));
  EXPECT_EQ (g.edge (0, 1)->border_v, (pcl::Indices{5}));
  ASSERT_TRUE (buildSegmentGraph (cloud, patches, 0.011f, g));
  EXPECT_EQ (g.edge (0, 1)->border_u, (pcl::Indices{3, 4}));
  EXPECT_EQ (g.edge (0, 1)->border_v, (pcl::Indices{5, 6}));
}

TEST (SegmentGraphBuilder, BadInput)
{
  Cloud cloud;
  cloud.push_back (pcl::PointXYZ (0.f, 0.f, 1.f));
  cloud.push_back (pcl::PointXYZ (kNaN, kNaN, kNaN));
  SegmentGraph g;
  g.addSegment ({0});
  EXPECT_FALSE (buildSegmentGraph (cloud, {}, 0.01f, g));
  EXPECT_TRUE (g.empty ());
  EXPECT_FALSE (buildSegmentGraph (cloud, {{0}}, 0.f, g));
  EXPECT_FALSE (buildSegmentGraph (cloud, {{0}, {}}, 0.01f, g));
  EXPECT_FALSE (buildSegmentGraph (cloud, {{0, 5}}, 0.01f, g));
  EXPECT_FALSE (buildSegmentGraph (cloud, {{-1}}, 0.01f, g));
  EXPECT_FALSE (buildSegmentGraph (cloud, {{1}}, 0.01f, g));      // NaN point
  EXPECT_FALSE (buildSegmentGraph (cloud, {{0}, {0}}, 0.01f, g)); // point in two patches
  EXPECT_TRUE (g.empty ());
  EXPECT_TRUE (buildSegmentGraph (cloud, {{0}}, 0.01f, g));
  EXPECT_EQ (g.size (), 1u);
}

// ---------------------------------------------------------------- over-segmentation

TEST (OverSegmentation, BothBackEndsCoverEveryValidPointOnce)
{
  const Shape s = voxelizedNoisyBox ();
  SupervoxelOverSegmentation<pcl::PointXYZ> sv;
  RegionGrowingOverSegmentation<pcl::PointXYZ> rg;
  for (OverSegmentation<pcl::PointXYZ>* over :
       {static_cast<OverSegmentation<pcl::PointXYZ>*> (&sv), static_cast<OverSegmentation<pcl::PointXYZ>*> (&rg)})
  {
    over->setInputCloud (s.cloud);
    std::vector<pcl::Indices> patches;
    ASSERT_TRUE (over->segment (patches));
    EXPECT_GT (patches.size (), 10u);
    std::vector<int> count (s.cloud->size (), 0);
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
    const auto& normals = over->getUsedNormals ();
    ASSERT_EQ (normals.size (), s.cloud->size ());
    for (std::size_t i = 0; i < count.size (); ++i)
    {
      const bool valid = std::isfinite (normals[i].normal_x);
      EXPECT_EQ (count[i], valid ? 1 : 0) << "point " << i;
    }
  }
}

TEST (OverSegmentation, IndicesRestrictThePatches)
{
  const Shape s = voxelizedNoisyBox ();
  pcl::IndicesPtr half (new pcl::Indices);
  for (std::size_t i = 0; i < s.cloud->size (); i += 2)
    half->push_back (static_cast<pcl::index_t> (i));
  SupervoxelOverSegmentation<pcl::PointXYZ> sv;
  sv.setInputCloud (s.cloud);
  sv.setIndices (half);
  std::vector<pcl::Indices> patches;
  ASSERT_TRUE (sv.segment (patches));
  for (const auto& p : patches)
    for (const auto i : p)
      EXPECT_EQ (i % 2, 0);
}

TEST (OverSegmentation, BadInput)
{
  SupervoxelOverSegmentation<pcl::PointXYZ> sv;
  std::vector<pcl::Indices> patches = {{1, 2}};
  EXPECT_FALSE (sv.segment (patches)); // no input
  EXPECT_TRUE (patches.empty ());
  Cloud::Ptr empty (new Cloud);
  sv.setInputCloud (empty);
  EXPECT_FALSE (sv.segment (patches));

  Cloud::Ptr nan (new Cloud);
  nan->resize (50, pcl::PointXYZ (kNaN, kNaN, kNaN));
  nan->is_dense = false;
  sv.setInputCloud (nan);
  EXPECT_FALSE (sv.segment (patches));

  const Shape s = voxelizedNoisyBox ();
  sv.setInputCloud (s.cloud);
  Normals::Ptr wrong (new Normals);
  wrong->resize (s.cloud->size () - 1);
  sv.setInputNormals (wrong);
  EXPECT_FALSE (sv.segment (patches));

  Normals::Ptr nan_normals (new Normals);
  pcl::Normal n;
  n.normal_x = n.normal_y = n.normal_z = n.curvature = kNaN;
  nan_normals->resize (s.cloud->size (), n);
  sv.setInputNormals (nan_normals);
  EXPECT_FALSE (sv.segment (patches));

  sv.setInputNormals (nullptr);
  sv.setIndices (pcl::IndicesPtr (new pcl::Indices{0, 1, static_cast<pcl::index_t> (s.cloud->size ())}));
  EXPECT_FALSE (sv.segment (patches));
  sv.setIndices (pcl::IndicesPtr (new pcl::Indices{-3}));
  EXPECT_FALSE (sv.segment (patches));

  // A single point has no normal of radius 1.5 cm -> nothing to segment.
  Cloud::Ptr one (new Cloud);
  one->push_back (pcl::PointXYZ (0.f, 0.f, 1.f));
  RegionGrowingOverSegmentation<pcl::PointXYZ> rg;
  rg.setInputCloud (one);
  SegmentGraph g;
  g.addSegment ({0});
  EXPECT_FALSE (rg.segment (g));
  EXPECT_TRUE (g.empty ());
  // With a given normal it is one patch.
  Normals::Ptr one_normal (new Normals);
  pcl::Normal up;
  up.normal_x = 0.f;
  up.normal_y = 0.f;
  up.normal_z = -1.f;
  up.curvature = 0.f;
  one_normal->push_back (up);
  rg.setInputNormals (one_normal);
  ASSERT_TRUE (rg.segment (g));
  EXPECT_EQ (g.size (), 1u);
  EXPECT_EQ (g.numEdges (), 0u);
}

// ---------------------------------------------------------------- refinement (Alg. 1)

TEST (SegmentRefinement, NoisyBoxRefinesToItsThreeFaces)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  std::printf ("box: %zu points, %zu patches, %zu edges\n", s.cloud->size (), patches.size (), patches.numEdges ());
  EXPECT_GE (patches.size (), 20u);
  EXPECT_LE (patches.size (), 45u);
  std::size_t merges = 0;
  const SegmentGraph out = refined (s, patches, normals, RefinementMode::GUARDED_BORDER_NORMALS, 0.3, &merges);
  EXPECT_EQ (out.size (), 3u);
  EXPECT_EQ (merges, patches.size () - out.size ());
  EXPECT_EQ (out.numEdges (), 3u); // three faces meet pairwise
  EXPECT_GT (purity (out, s.part), 0.9);
  expectConsistent (*s.cloud, patches, out);
}

TEST (SegmentRefinement, CanWithLidRefinesToLidAndSide)
{
  const Shape s = voxelizedNoisyCan ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.04f, normals);
  std::printf ("can: %zu points, %zu patches\n", s.cloud->size (), patches.size ());
  EXPECT_GE (patches.size (), 15u);
  const SegmentGraph out = refined (s, patches, normals, RefinementMode::GUARDED_BORDER_NORMALS, 0.3);
  ASSERT_EQ (out.size (), 2u);
  EXPECT_TRUE (out.adjacent (0, 1));
  EXPECT_GT (purity (out, s.part), 0.9);
  expectConsistent (*s.cloud, patches, out);
}

TEST (SegmentRefinement, FewFlatBorderPointsDoNotStandForTheirFace)
{
  // A lid (normals up) and a side (normals sideways) whose border regions
  // hold 10 points each, of which only one is flat, with a normal halfway
  // between the faces (a rim fragment); the other border points are creased.
  Normals normals;
  pcl::Indices lid, side, lid_border, side_border;
  for (int i = 0; i < 40; ++i)
  {
    lid.push_back (addNormal (normals, 0.f, 0.f, -1.f, 0.001f));
    side.push_back (addNormal (normals, -1.f, 0.f, 0.f, 0.001f));
  }
  for (int i = 0; i < 10; ++i)
  {
    const bool flat = i == 0;
    lid_border.push_back (addNormal (normals, -1.f, 0.f, -1.f, flat ? 0.001f : 0.1f));
    side_border.push_back (addNormal (normals, -1.f, 0.f, -1.f, flat ? 0.001f : 0.1f));
  }
  lid.insert (lid.end (), lid_border.begin (), lid_border.end ());
  side.insert (side.end (), side_border.begin (), side_border.end ());
  SegmentGraph g;
  g.addSegment (lid);
  g.addSegment (side);
  g.addEdge (0, 1, lid_border, side_border);

  RefinementParameters crease_only;     // three flat points
  crease_only.min_face_alignment = 0.0; // the crease guard alone (the face guard would keep these faces apart too)
  EXPECT_EQ (crease_only.min_flat_border_points, 3u);
  EXPECT_EQ (crease_only.min_flat_border_share, 0.0);
  RefinementParameters any_flat = crease_only; // the rule of format-10 and older models
  any_flat.min_flat_border_points = 1;
  SegmentGraph out;
  std::size_t merges = 0;
  ASSERT_TRUE (refineSegmentGraph (normals, g, any_flat, out, &merges));
  EXPECT_EQ (out.size (), 1u) << "one flat point stands for the face, so lid and side merge";

  ASSERT_TRUE (refineSegmentGraph (normals, g, crease_only, out, &merges));
  EXPECT_EQ (out.size (), 2u) << "the segments' flat means are perpendicular";
  EXPECT_EQ (merges, 0u);

  // Enough flat border points (3) are trusted again.
  for (int i = 1; i < 3; ++i)
  {
    normals[static_cast<std::size_t> (lid_border[static_cast<std::size_t> (i)])].curvature = 0.001f;
    normals[static_cast<std::size_t> (side_border[static_cast<std::size_t> (i)])].curvature = 0.001f;
  }
  ASSERT_TRUE (refineSegmentGraph (normals, g, crease_only, out, &merges));
  EXPECT_EQ (out.size (), 1u);
  // ... unless a share asks for more (5 of 10).
  RefinementParameters half = crease_only;
  half.min_flat_border_share = 0.5;
  ASSERT_TRUE (refineSegmentGraph (normals, g, half, out, &merges));
  EXPECT_EQ (out.size (), 2u);

  RefinementParameters bad = crease_only;
  bad.min_flat_border_share = 1.5;
  EXPECT_FALSE (refineSegmentGraph (normals, g, bad, out, &merges));
  bad.min_flat_border_share = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_FALSE (refineSegmentGraph (normals, g, bad, out, &merges));
}

TEST (SegmentRefinement, FaceGuardStopsAChainThroughARim)
{
  // A lid (40 flat points, normals up), a rounded rim (20 points: 5 flat at
  // 45 deg on its border with the side, the rest creased) and a curved side
  // in two halves of 60 points (normals sideways, spread over 180 deg: no
  // half is a plane face). Each border step passes theta = 0.3 (45 deg), so
  // Alg. 1 carries the lid through the rim into the side; the face guard stops the last step: the lid (with the
  // rim) is a plane face, perpendicular to every normal of the side.
  Normals normals;
  pcl::Indices lid, rim, side_a, side_b, lid_border, rim_lid_border, rim_side_border, side_a_border, side_b_border;
  for (int i = 0; i < 40; ++i)
    lid.push_back (addNormal (normals, 0.f, 0.f, -1.f, 0.001f));
  lid_border.assign (lid.begin (), lid.begin () + 5);
  for (int i = 0; i < 20; ++i)
    rim.push_back (i < 5 ? addNormal (normals, -1.f, 0.f, -1.f, 0.001f) : addNormal (normals, -1.f, 0.f, -0.5f, 0.1f));
  rim_side_border.assign (rim.begin (), rim.begin () + 5);
  rim_lid_border.assign (rim.begin () + 5, rim.begin () + 10);
  const float pi = static_cast<float> (M_PI);
  for (int i = 0; i < 120; ++i)
  {
    const float a = -pi / 2.f + static_cast<float> (i) * pi / 119.f;
    (i < 60 ? side_a : side_b).push_back (addNormal (normals, -std::cos (a), std::sin (a), 0.f, 0.001f));
  }
  // The rim touches the side where its normals are sideways; the halves touch each other.
  side_a_border.assign (side_a.end () - 5, side_a.end ());
  side_b_border.assign (side_b.begin (), side_b.begin () + 5);
  SegmentGraph g;
  g.addSegment (lid);    // 0
  g.addSegment (rim);    // 1
  g.addSegment (side_a); // 2
  g.addSegment (side_b); // 3
  g.addEdge (0, 1, lid_border, rim_lid_border);
  g.addEdge (1, 2, rim_side_border, side_a_border);
  g.addEdge (2, 3, side_a_border, side_b_border);

  const RefinementParameters defaults;
  EXPECT_EQ (defaults.min_face_alignment, 0.2);
  EXPECT_EQ (defaults.min_face_points, 30u);
  EXPECT_EQ (defaults.face_planarity, 0.95);
  RefinementParameters no_guard = defaults; // the rule of format-11 and older models
  no_guard.min_face_alignment = 0.0;
  SegmentGraph out;
  std::size_t merges = 0;
  ASSERT_TRUE (refineSegmentGraph (normals, g, no_guard, out, &merges));
  EXPECT_EQ (out.size (), 1u) << "every border step passes theta, so the chain joins lid and side";

  ASSERT_TRUE (refineSegmentGraph (normals, g, defaults, out, &merges));
  ASSERT_EQ (out.size (), 2u) << "the lid face keeps apart from the side";
  EXPECT_EQ (merges, 2u); // lid with rim, the side's halves (curved: no face, merged as before)
  const std::set<pcl::index_t> first (out.segment (0).begin (), out.segment (0).end ());
  EXPECT_EQ (first.size (), lid.size () + rim.size ());
  EXPECT_TRUE (first.count (lid.front ()) && first.count (rim.back ()));

  // A face needs min_face_points flat points and agreeing normals.
  RefinementParameters few = defaults;
  few.min_face_points = 50; // the lid with the rim has 45 flat points
  ASSERT_TRUE (refineSegmentGraph (normals, g, few, out, &merges));
  EXPECT_EQ (out.size (), 1u);
  RefinementParameters strict = defaults;
  strict.face_planarity = 0.99; // its flat normals' |sum n| / n is 0.97
  ASSERT_TRUE (refineSegmentGraph (normals, g, strict, out, &merges));
  EXPECT_EQ (out.size (), 1u);
  // The guard belongs to the crease-guarded reading only.
  RefinementParameters literal = defaults;
  literal.mode = RefinementMode::BORDER_NORMALS;
  literal.merge_threshold = 0.3;
  ASSERT_TRUE (refineSegmentGraph (normals, g, literal, out, &merges));
  EXPECT_EQ (out.size (), 1u);

  RefinementParameters bad = defaults;
  bad.min_face_alignment = 1.5;
  EXPECT_FALSE (refineSegmentGraph (normals, g, bad, out, &merges));
  bad = defaults;
  bad.face_planarity = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_FALSE (refineSegmentGraph (normals, g, bad, out, &merges));
}

TEST (SegmentRefinement, FlatRelativeToTheNoiseKeepsANoisyCreaseApart)
{
  // A lid and a side of a noisier sensor, their points' curvature 0.02
  // (above the absolute 0.01), and between them five crease patches whose
  // blended normals turn from one face to the other (15 to 75 deg,
  // curvature 0.2).
  Normals normals;
  constexpr float kDeg = 3.14159265f / 180.f;
  pcl::Indices lid, side;
  for (int i = 0; i < 30; ++i)
  {
    lid.push_back (addNormal (normals, 0.f, 0.f, -1.f, 0.02f));
    side.push_back (addNormal (normals, -1.f, 0.f, 0.f, 0.02f));
  }
  std::vector<pcl::Indices> creases (5);
  for (int c = 0; c < 5; ++c)
    for (int i = 0; i < 10; ++i)
    {
      const float a = static_cast<float> (15 * (c + 1)) * kDeg;
      creases[static_cast<std::size_t> (c)].push_back (addNormal (normals, -std::sin (a), 0.f, -std::cos (a), 0.2f));
    }
  // Points outside every segment do not count towards the quantile (with
  // them, 30 of 140 at 0, it would be 0).
  for (int i = 0; i < 30; ++i)
    addNormal (normals, 0.f, 0.f, -1.f, 0.f);
  SegmentGraph g;
  g.addSegment (lid); // 0, then the creases 1-5, then the side 6
  for (const auto& c : creases)
    g.addSegment (c);
  g.addSegment (side);
  g.addEdge (0, 1, pcl::Indices (lid.begin (), lid.begin () + 10), creases[0]);
  for (std::uint32_t c = 1; c < 5; ++c)
    g.addEdge (c, c + 1, creases[c - 1], creases[c]);
  g.addEdge (5, 6, creases[4], pcl::Indices (side.begin (), side.begin () + 10));

  RefinementParameters absolute; // the crease guard alone, with the absolute threshold
  absolute.min_face_alignment = 0.0;
  absolute.curvature_noise_factor = 0.0;
  RefinementParameters relative = absolute;
  relative.curvature_noise_factor = defaults::kCurvatureNoiseFactor;
  EXPECT_EQ (relative.curvature_noise_quantile, defaults::kCurvatureNoiseQuantile);
  EXPECT_FLOAT_EQ (internal::flatCurvatureThreshold (normals, g, absolute), 0.01f);
  // 60 of the 110 segment points are at 0.02: the 0.1 quantile is 0.02.
  EXPECT_FLOAT_EQ (internal::flatCurvatureThreshold (normals, g, relative), 0.06f);

  SegmentGraph out;
  ASSERT_TRUE (refineSegmentGraph (normals, g, absolute, out));
  EXPECT_EQ (out.size (), 1u) << "no point is flat: the creases join a face, tilt its mean, and the other follows";
  ASSERT_TRUE (refineSegmentGraph (normals, g, relative, out));
  EXPECT_EQ (out.size (), 2u) << "flat relative to the noise, a face's normal stands for it after the creases join";

  // A clean candidate keeps the absolute threshold (the larger one wins).
  for (auto& n : normals)
    n.curvature *= 0.1f;
  EXPECT_FLOAT_EQ (internal::flatCurvatureThreshold (normals, g, relative), 0.01f);
  // Points without a finite normal or curvature do not count; with none left
  // the absolute threshold stays.
  for (const auto i : lid)
    normals[static_cast<std::size_t> (i)].normal_x = std::numeric_limits<float>::quiet_NaN ();
  for (const auto i : side)
    normals[static_cast<std::size_t> (i)].curvature = std::numeric_limits<float>::quiet_NaN ();
  for (const auto& c : creases)
    for (const auto i : c)
      normals[static_cast<std::size_t> (i)].curvature = std::numeric_limits<float>::infinity ();
  EXPECT_FLOAT_EQ (internal::flatCurvatureThreshold (normals, g, relative), 0.01f);
}

TEST (SegmentRefinement, ParameterCheckNamesTheMember)
{
  std::string why;
  RefinementParameters p;
  EXPECT_TRUE (validateRefinementParameters (p, &why));
  EXPECT_TRUE (why.empty ());
  // Each member out of its range is refused, and the message starts with its name.
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  const std::vector<std::pair<const char*, std::function<void (RefinementParameters&)>>> bad = {
      {"merge_threshold", [] (RefinementParameters& r) { r.merge_threshold = 1.5; }},
      {"curvature_threshold", [] (RefinementParameters& r) { r.curvature_threshold = -0.1f; }},
      {"min_flat_border_share", [nan] (RefinementParameters& r) { r.min_flat_border_share = nan; }},
      {"min_face_alignment", [] (RefinementParameters& r) { r.min_face_alignment = -0.5; }},
      {"face_planarity", [] (RefinementParameters& r) { r.face_planarity = 2.0; }},
      {"curvature_noise_factor", [] (RefinementParameters& r) { r.curvature_noise_factor = -1.0; }},
      {"curvature_noise_quantile", [] (RefinementParameters& r) { r.curvature_noise_quantile = 1.5; }}};
  for (const auto& [member, set] : bad)
  {
    p = RefinementParameters ();
    set (p);
    EXPECT_FALSE (validateRefinementParameters (p, &why)) << member;
    EXPECT_EQ (why.rfind (member, 0), 0u) << why;
  }
  p = RefinementParameters ();
  p.mode = static_cast<RefinementMode> (7);
  EXPECT_FALSE (validateRefinementParameters (p));
  // The class refuses what the check refuses, before any work.
  p = RefinementParameters ();
  p.merge_threshold = -0.01;
  SegmentRefinement<pcl::PointXYZ> refinement;
  refinement.setParameters (p);
  const Shape s = voxelizedNoisyBox ();
  refinement.setInputCloud (s.cloud);
  SegmentGraph g, out;
  g.addSegment ({0, 1, 2});
  EXPECT_FALSE (refinement.refine (g, out));
}

TEST (SegmentRefinement, SegmentNormalsModeKeepsBoxFaces)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  const SegmentGraph out = refined (s, patches, normals, RefinementMode::SEGMENT_NORMALS, 0.2);
  EXPECT_EQ (out.size (), 3u);
  expectConsistent (*s.cloud, patches, out);
}

TEST (SegmentRefinement, ThetaZeroMergesNothing)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  for (auto mode :
       {RefinementMode::BORDER_NORMALS, RefinementMode::SEGMENT_NORMALS, RefinementMode::GUARDED_BORDER_NORMALS})
  {
    std::size_t merges = 1;
    const SegmentGraph out = refined (s, patches, normals, mode, 0.0, &merges);
    EXPECT_EQ (merges, 0u);
    ASSERT_EQ (out.size (), patches.size ());
    EXPECT_EQ (out.edges (), patches.edges ()); // patches are already in canonical order
    for (std::uint32_t i = 0; i < out.size (); ++i)
      EXPECT_EQ (out.segment (i), patches.segment (i));
  }
}

TEST (SegmentRefinement, ThetaOneMergesEachConnectedPart)
{
  // Box and can far apart: theta = 1 without the face guard merges all but
  // opposite normals -> one segment each.
  Shape s = voxelizedNoisyBox ();
  const Shape c = voxelizedNoisyCan ();
  const std::size_t offset = s.cloud->size ();
  for (auto p : *c.cloud)
  {
    p.x += 0.5f;
    s.cloud->push_back (p);
  }
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  SegmentRefinement<pcl::PointXYZ> ref;
  ref.setInputCloud (s.cloud);
  ref.setInputNormals (Normals::ConstPtr (new Normals (normals)));
  ref.setMergeThreshold (1.0);
  ref.setFaceGuard (0.0, RefinementParameters ().min_face_points, RefinementParameters ().face_planarity);
  EXPECT_EQ (ref.getMinFaceAlignment (), 0.0);
  SegmentGraph out;
  ASSERT_TRUE (ref.refine (patches, out));
  ASSERT_EQ (out.size (), 2u);
  EXPECT_EQ (out.numEdges (), 0u);
  EXPECT_EQ (out.segment (0).size (), offset);
}

TEST (SegmentRefinement, TerminatesOnRandomNormalsAndIsDeterministic)
{
  // Random unit normals on a random patch graph: every pass merges one pair or
  // stops, so at most n - 1 merges.
  std::mt19937 rng (7);
  std::uniform_real_distribution<float> u (-1.f, 1.f);
  Cloud::Ptr cloud (new Cloud);
  Normals::Ptr normals (new Normals);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
    {
      cloud->push_back (pcl::PointXYZ (0.005f * i, 0.005f * j, 1.f));
      pcl::Normal n;
      Eigen::Vector3f v (u (rng), u (rng), u (rng));
      v.normalize ();
      n.normal_x = v.x ();
      n.normal_y = v.y ();
      n.normal_z = v.z ();
      n.curvature = 0.5f * (u (rng) + 1.f) * 0.02f;
      normals->push_back (n);
    }
  std::vector<pcl::Indices> patches (100);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      patches[(i / 4) * 10 + j / 4].push_back (i * 40 + j);
  SegmentGraph g;
  ASSERT_TRUE (buildSegmentGraph (*cloud, patches, 0.01f, g));
  for (auto mode :
       {RefinementMode::BORDER_NORMALS, RefinementMode::SEGMENT_NORMALS, RefinementMode::GUARDED_BORDER_NORMALS})
    for (double theta : {0.1, 0.3, 0.5, 0.9})
    {
      SegmentRefinement<pcl::PointXYZ> ref;
      ref.setInputCloud (cloud);
      ref.setInputNormals (normals);
      ref.setMode (mode);
      ref.setMergeThreshold (theta);
      SegmentGraph a, b;
      ASSERT_TRUE (ref.refine (g, a));
      EXPECT_LE (ref.getNumberOfMerges (), g.size () - 1);
      EXPECT_EQ (a.size () + ref.getNumberOfMerges (), g.size ());
      ASSERT_TRUE (ref.refine (g, b));
      ASSERT_EQ (a.size (), b.size ());
      for (std::uint32_t i = 0; i < a.size (); ++i)
        EXPECT_EQ (a.segment (i), b.segment (i));
      expectConsistent (*cloud, g, a);
    }
}

TEST (SegmentRefinement, ComputesNormalsWhenAbsentAndRespectsIndices)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  SegmentRefinement<pcl::PointXYZ> ref;
  ref.setInputCloud (s.cloud);
  SegmentGraph out;
  ASSERT_TRUE (ref.refine (patches, out)); // normals computed with PCL (r = 1.5 cm)
  EXPECT_EQ (out.size (), 3u);
  EXPECT_EQ (ref.getUsedNormals ().size (), s.cloud->size ());

  // Only face 1: the other faces' points drop out of the segments.
  pcl::IndicesPtr face (new pcl::Indices);
  for (std::size_t i = 0; i < s.part.size (); ++i)
    if (s.part[i] == 1)
      face->push_back (static_cast<pcl::index_t> (i));
  ref.setIndices (face);
  ASSERT_TRUE (ref.refine (patches, out));
  EXPECT_EQ (out.numPoints (), face->size ());
  EXPECT_LE (out.size (), 2u);
}

TEST (SegmentRefinement, BadInput)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  SegmentGraph out;
  out.addSegment ({0});
  SegmentRefinement<pcl::PointXYZ> ref;
  EXPECT_FALSE (ref.refine (patches, out)); // no input
  EXPECT_TRUE (out.empty ());
  ref.setInputCloud (Cloud::Ptr (new Cloud));
  EXPECT_FALSE (ref.refine (patches, out)); // empty cloud
  ref.setInputCloud (s.cloud);
  EXPECT_FALSE (ref.refine (SegmentGraph (), out)); // empty graph

  Normals::Ptr wrong (new Normals);
  wrong->resize (3);
  ref.setInputNormals (wrong);
  EXPECT_FALSE (ref.refine (patches, out));
  Normals::Ptr nan_normals (new Normals);
  pcl::Normal n;
  n.normal_x = n.normal_y = n.normal_z = n.curvature = kNaN;
  nan_normals->resize (s.cloud->size (), n);
  ref.setInputNormals (nan_normals);
  EXPECT_FALSE (ref.refine (patches, out));
  EXPECT_TRUE (out.empty ());

  ref.setInputNormals (Normals::ConstPtr (new Normals (normals)));
  ref.setMergeThreshold (1.5);
  EXPECT_FALSE (ref.refine (patches, out));
  ref.setMergeThreshold (-0.1);
  EXPECT_FALSE (ref.refine (patches, out));
  ref.setMergeThreshold (0.3);

  SegmentGraph bad;
  bad.addSegment ({0, 1, static_cast<pcl::index_t> (s.cloud->size () + 10)});
  EXPECT_FALSE (ref.refine (bad, out));
  ref.setIndices (pcl::IndicesPtr (new pcl::Indices{0, static_cast<pcl::index_t> (s.cloud->size ())}));
  EXPECT_FALSE (ref.refine (patches, out));
  EXPECT_TRUE (out.empty ());

  // All-NaN cloud: no normal can be computed.
  Cloud::Ptr nan (new Cloud);
  nan->resize (20, pcl::PointXYZ (kNaN, kNaN, kNaN));
  nan->is_dense = false;
  SegmentRefinement<pcl::PointXYZ> ref2;
  ref2.setInputCloud (nan);
  SegmentGraph g;
  g.addSegment ({0, 1, 2});
  EXPECT_FALSE (ref2.refine (g, out));

  // Single point with a normal: one segment, nothing to merge.
  Cloud::Ptr one (new Cloud);
  one->push_back (pcl::PointXYZ (0.f, 0.f, 1.f));
  Normals::Ptr one_normal (new Normals);
  pcl::Normal up;
  up.normal_x = up.normal_y = 0.f;
  up.normal_z = -1.f;
  up.curvature = 0.f;
  one_normal->push_back (up);
  SegmentRefinement<pcl::PointXYZ> ref3;
  ref3.setInputCloud (one);
  ref3.setInputNormals (one_normal);
  SegmentGraph single;
  single.addSegment ({0});
  ASSERT_TRUE (ref3.refine (single, out));
  EXPECT_EQ (out.size (), 1u);
  // ... and without a normal (none can be estimated from one point): false.
  ref3.setInputNormals (nullptr);
  EXPECT_FALSE (ref3.refine (single, out));
}

TEST (SegmentRefinement, RejectsOverlappingSegmentsAndForeignBorders)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  SegmentRefinement<pcl::PointXYZ> ref;
  ref.setInputCloud (s.cloud);
  ref.setInputNormals (Normals::ConstPtr (new Normals (normals)));
  SegmentGraph overlap;
  overlap.addSegment (patches.segment (0));
  overlap.addSegment (patches.segment (0));
  overlap.addEdge (0, 1, {patches.segment (0).front ()}, {patches.segment (0).front ()});
  SegmentGraph out;
  EXPECT_FALSE (ref.refine (overlap, out));
  EXPECT_TRUE (out.empty ());
  SegmentGraph foreign;
  foreign.addSegment (patches.segment (0));
  foreign.addSegment (patches.segment (1));
  foreign.addEdge (0, 1, {patches.segment (1).front ()}, {patches.segment (0).front ()});
  EXPECT_FALSE (ref.refine (foreign, out));
}

TEST (Segmentation, DegenerateCloudsDoNotCrash)
{
  // Identical points, a line, two points: whatever the normals, no crash and a consistent answer.
  std::vector<Cloud::Ptr> clouds;
  clouds.emplace_back (new Cloud);
  clouds.back ()->resize (100, pcl::PointXYZ (0.1f, 0.2f, 1.f));
  clouds.emplace_back (new Cloud);
  for (int i = 0; i < 100; ++i)
    clouds.back ()->push_back (pcl::PointXYZ (0.002f * i, 0.f, 1.f));
  clouds.emplace_back (new Cloud);
  clouds.back ()->push_back (pcl::PointXYZ (0.f, 0.f, 1.f));
  clouds.back ()->push_back (pcl::PointXYZ (0.001f, 0.f, 1.f));
  for (const auto& cloud : clouds)
    for (auto method : {OverSegmentationMethod::SUPERVOXELS, OverSegmentationMethod::REGION_GROWING,
                        OverSegmentationMethod::SEEDED_GROWING})
    {
      ObjectSegmentationParameters params;
      params.method = method;
      ObjectSegmentation result;
      if (segmentObjectCandidate<pcl::PointXYZ> (cloud, params, result))
      {
        EXPECT_GE (result.segments.size (), 1u);
        EXPECT_LE (result.segments.size (), result.patches.size ());
      }
      else
        EXPECT_TRUE (result.segments.empty ());
    }
}

TEST (SegmentRefinement, RederivesBordersWhenTheGraphHasNone)
{
  const Shape s = voxelizedNoisyBox ();
  Normals normals;
  const SegmentGraph patches = patchesOf (s, 0.07f, normals);
  SegmentGraph bare; // segments only, no edges / borders
  for (std::uint32_t i = 0; i < patches.size (); ++i)
    bare.addSegment (patches.segment (i));
  bare.addEdge (0, 1); // an edge without borders triggers re-derivation
  const SegmentGraph a = refined (s, patches, normals, RefinementMode::GUARDED_BORDER_NORMALS, 0.3);
  const SegmentGraph b = refined (s, bare, normals, RefinementMode::GUARDED_BORDER_NORMALS, 0.3);
  ASSERT_EQ (a.size (), b.size ());
  for (std::uint32_t i = 0; i < a.size (); ++i)
    EXPECT_EQ (a.segment (i), b.segment (i));
}

// ---------------------------------------------------------------- point types

template <typename T>
class SegmentationPointTypes : public ::testing::Test
{};
using PointTypes =
    ::testing::Types<std::pair<pcl::PointXYZ, pcl::Normal>, std::pair<pcl::PointXYZRGB, pcl::Normal>,
                     std::pair<pcl::PointXYZRGBA, pcl::Normal>, std::pair<pcl::PointXYZRGBL, pcl::PointNormal>,
                     std::pair<pcl::PointNormal, pcl::PointNormal>>;
TYPED_TEST_SUITE (SegmentationPointTypes, PointTypes);

TYPED_TEST (SegmentationPointTypes, BoxRefinesToThreeFaces)
{
  using PointT = typename TypeParam::first_type;
  using PointNT = typename TypeParam::second_type;
  const Shape s = voxelizedNoisyBox ();
  typename pcl::PointCloud<PointT>::Ptr cloud (new pcl::PointCloud<PointT>);
  for (const auto& p : *s.cloud)
  {
    PointT q;
    q.x = p.x;
    q.y = p.y;
    q.z = p.z;
    cloud->push_back (q);
  }
  SupervoxelOverSegmentation<PointT, PointNT> over;
  OverSegmentationParameters op;
  op.sv_seed_resolution = 0.05f;
  over.setParameters (op);
  over.setInputCloud (cloud);
  SegmentGraph patches;
  ASSERT_TRUE (over.segment (patches));
  typename pcl::PointCloud<PointNT>::Ptr normals (new pcl::PointCloud<PointNT>);
  for (const auto& n : over.getUsedNormals ())
  {
    PointNT m;
    m.normal_x = n.normal_x;
    m.normal_y = n.normal_y;
    m.normal_z = n.normal_z;
    m.curvature = n.curvature;
    normals->push_back (m);
  }
  SegmentRefinement<PointT, PointNT> ref;
  ref.setInputCloud (cloud);
  ref.setInputNormals (normals);
  SegmentGraph out;
  ASSERT_TRUE (ref.refine (patches, out));
  EXPECT_EQ (out.size (), 3u);

  ObjectSegmentationParameters params;
  params.over_segmentation.sv_seed_resolution = 0.05f;
  ObjectSegmentation result;
  ASSERT_TRUE (segmentObjectCandidate<PointT> (cloud, params, result));
  EXPECT_EQ (result.segments.size (), 3u);
}

// ---------------------------------------------------------------- convenience call

TEST (SegmentObjectCandidate, BoxAndCanWithDefaults)
{
  for (const bool is_box : {true, false})
  {
    const Shape s = is_box ? voxelizedNoisyBox (11) : voxelizedNoisyCan (12);
    for (auto method : {OverSegmentationMethod::SUPERVOXELS, OverSegmentationMethod::REGION_GROWING,
                        OverSegmentationMethod::SEEDED_GROWING})
    {
      ObjectSegmentationParameters params;
      params.method = method;
      ObjectSegmentation result;
      ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (s.cloud, params, result));
      std::printf ("%s %s: %zu patches -> %zu segments (%.1f ms + %.2f ms)\n", is_box ? "box" : "can",
                   method == OverSegmentationMethod::SUPERVOXELS
                       ? "supervoxels"
                       : (method == OverSegmentationMethod::REGION_GROWING ? "region growing" : "seeded growing"),
                   result.patches.size (), result.segments.size (), result.over_segmentation_ms, result.refinement_ms);
      EXPECT_EQ (result.segments.size (), is_box ? 3u : 2u);
      EXPECT_EQ (result.normals.size (), s.cloud->size ());
      EXPECT_EQ (result.merges, result.patches.size () - result.segments.size ());
      EXPECT_GT (purity (result.segments, s.part), 0.9);
    }
  }
}

TEST (SegmentObjectCandidate, BadInput)
{
  ObjectSegmentationParameters params;
  ObjectSegmentation result;
  result.merges = 5;
  EXPECT_FALSE (segmentObjectCandidate<pcl::PointXYZ> (Cloud::Ptr (new Cloud), params, result));
  EXPECT_EQ (result.merges, 0u);
  EXPECT_TRUE (result.segments.empty ());
  const Shape s = voxelizedNoisyBox ();
  Normals::Ptr wrong (new Normals);
  wrong->resize (2);
  EXPECT_FALSE (segmentObjectCandidate<pcl::PointXYZ> (s.cloud, nullptr, wrong, params, result));
  EXPECT_FALSE (segmentObjectCandidate<pcl::PointXYZ> (
      s.cloud, pcl::IndicesConstPtr (new pcl::Indices{static_cast<pcl::index_t> (s.cloud->size ())}), nullptr, params,
      result));
  EXPECT_TRUE (result.patches.empty ());
}
