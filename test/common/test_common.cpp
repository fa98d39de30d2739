#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/object_graph.h>
#include <pcl_shape_motif/segment_graph.h>

#include "common/binary_io.h"
#include "common/description_rows.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <sys/stat.h>

using namespace pcl::shape_motif;

TEST (Common, VersionString) { EXPECT_FALSE (getVersionString ().empty ()); }

TEST (SegmentGraph, BuildAndQuery)
{
  SegmentGraph g;
  EXPECT_TRUE (g.empty ());
  EXPECT_EQ (g.addSegment ({5, 1, 3}), 0u);
  EXPECT_EQ (g.addSegment ({0, 2}), 1u);
  EXPECT_EQ (g.addSegment ({4}), 2u);
  EXPECT_EQ (g.segment (0), (pcl::Indices{1, 3, 5}));
  EXPECT_TRUE (g.addEdge (1, 0, {2}, {3}));
  EXPECT_TRUE (g.addEdge (0, 1, {3}, {2})); // same edge, no duplicate
  EXPECT_FALSE (g.addEdge (1, 1));
  EXPECT_FALSE (g.addEdge (1, 7));
  EXPECT_TRUE (g.addEdge (1, 2));
  EXPECT_EQ (g.numEdges (), 2u);
  EXPECT_TRUE (g.adjacent (0, 1));
  EXPECT_FALSE (g.adjacent (0, 2));
  EXPECT_EQ (g.neighbors (1), (std::vector<std::uint32_t>{0, 2}));
  ASSERT_NE (g.edge (1, 0), nullptr);
  EXPECT_EQ (g.edge (1, 0)->border_u, (pcl::Indices{3})); // side of segment 0
  EXPECT_EQ (g.edge (1, 0)->border_v, (pcl::Indices{2}));
  EXPECT_EQ (g.edge (0, 2), nullptr);
  const auto labels = g.labels (7);
  EXPECT_EQ (labels, (std::vector<int>{1, 0, 1, 0, 2, 0, -1}));
  EXPECT_EQ (g.numPoints (), 6u);
}

TEST (SegmentGraph, SubgraphKeepsEdgesAndBorders)
{
  SegmentGraph g;
  g.addSegment ({0, 1});
  g.addSegment ({2});
  g.addSegment ({3, 4});
  g.addSegment ({5});
  g.addEdge (0, 1, {1}, {2});
  g.addEdge (1, 2, {2}, {3});
  g.addEdge (2, 3, {4}, {5});
  EXPECT_EQ (g.adjacencyLists (), (std::vector<std::vector<std::uint32_t>>{{1}, {0, 2}, {1, 3}, {2}}));
  const SegmentGraph sub = g.subgraph ({1, 2, 3, 9});
  ASSERT_EQ (sub.size (), 3u);
  EXPECT_EQ (sub.segment (0), (pcl::Indices{2}));
  EXPECT_EQ (sub.numEdges (), 2u);
  EXPECT_EQ (sub.adjacencyLists (), (std::vector<std::vector<std::uint32_t>>{{1}, {0, 2}, {1}}));
  ASSERT_NE (sub.edge (0, 1), nullptr);
  EXPECT_EQ (sub.edge (0, 1)->border_u, (pcl::Indices{2}));
  EXPECT_EQ (sub.edge (0, 1)->border_v, (pcl::Indices{3}));
  // Reversed order: borders follow their segments.
  const SegmentGraph rev = g.subgraph ({2, 1});
  ASSERT_NE (rev.edge (0, 1), nullptr);
  EXPECT_EQ (rev.edge (0, 1)->border_u, (pcl::Indices{3})); // side of the old segment 2, now 0
  EXPECT_EQ (rev.edge (0, 1)->border_v, (pcl::Indices{2}));
  EXPECT_TRUE (g.subgraph ({}).empty ());
}

TEST (ObjectGraph, DescribeUnionFromSums)
{
  ObjectGraph o;
  o.adjacency = {{1}, {0}};
  Description a = Description::Zero (), b = Description::Zero ();
  a[0] = 2.0; // two points, all mass in bin 0
  b[1] = 1.0; // one point, all mass in bin 1
  o.description_sums = {a, b};
  o.point_counts = {2, 1};
  Description d;
  ASSERT_TRUE (o.describe ({0, 1}, d));
  EXPECT_NEAR (d[0], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR (d[1], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR (d.sum (), 1.0, 1e-15);
  EXPECT_FALSE (o.describe ({2}, d));
  o.point_counts = {0, 0};
  EXPECT_FALSE (o.describe ({0}, d));
}

TEST (ObjectGraph, NormalScatterOfUnionsFromSums)
{
  // Two segments: normals along z only, and normals spread around z in the
  // x-y plane; their union's scatter is the sum of theirs.
  ObjectGraph o;
  o.adjacency = {{1}, {0}};
  Description a = Description::Zero (), b = Description::Zero ();
  a[0] = 2.0;
  b[1] = 2.0;
  o.description_sums = {a, b};
  o.point_counts = {2, 2};
  Eigen::Matrix3d za = Eigen::Matrix3d::Zero (), xy = Eigen::Matrix3d::Zero ();
  za (2, 2) = 2.0;             // two normals (0, 0, 1)
  xy (0, 0) = xy (1, 1) = 1.0; // (1, 0, 0) and (0, 1, 0)
  o.normal_scatter_sums = {za, xy};
  // Eigenvalues in closed form (SelfAdjointEigenSolver::computeDirect):
  // accurate to ~1e-9 where they repeat, so a spread of 0 comes out ~1e-4.
  Description d;
  ASSERT_TRUE (o.describe ({0}, d)); // weight 0: the scatter is not used
  EXPECT_EQ (d.tail<kScatterBins> ().cwiseAbs ().maxCoeff (), 0.0);
  EXPECT_EQ (d[0], 1.0);
  o.scatter_weight = 0.25;
  ASSERT_TRUE (o.describe ({0}, d));
  EXPECT_NEAR (d[0], 0.75, 1e-15);
  EXPECT_NEAR (d[kFpfhBins], 0.25, 1e-4);
  EXPECT_NEAR (d[kFpfhBins + 1], 0.0, 1e-4);
  ASSERT_TRUE (o.describe ({1}, d));
  EXPECT_NEAR (d[kFpfhBins], 0.125, 1e-4);
  EXPECT_NEAR (d[kFpfhBins + 1], 0.125, 1e-4);
  ASSERT_TRUE (o.describe ({0, 1}, d)); // eigenvalues 1/2, 1/4, 1/4: spreads sqrt(1/2), 1/2, 1/2
  EXPECT_NEAR (d[0], 0.375, 1e-15);
  EXPECT_NEAR (d[1], 0.375, 1e-15);
  const double spread = std::sqrt (0.5) + 1.0;
  EXPECT_NEAR (d[kFpfhBins], 0.25 * std::sqrt (0.5) / spread, 1e-8);
  EXPECT_NEAR (d[kFpfhBins + 1], 0.25 * 0.5 / spread, 1e-8);
  EXPECT_NEAR (d[kFpfhBins + 2], 0.25 * 0.5 / spread, 1e-8);
  EXPECT_NEAR (d.sum (), 1.0, 1e-8);
  o.normal_scatter_sums.pop_back (); // a weight without a sum per segment
  EXPECT_FALSE (o.describe ({0}, d));
}

TEST (DescriptionRows, PaperDescriptionsAreStoredWithTheFpfhBinsOnly)
{
  std::vector<float> rows (2 * kDescriptionSize, 0.f);
  for (std::size_t k = 0; k < kFpfhBins; ++k)
    rows[k] = rows[kDescriptionSize + k] = static_cast<float> (k + 1);
  EXPECT_EQ (internal::storedBins (rows), kFpfhBins);
  const auto packed = internal::resizeRows (rows, kDescriptionSize, kFpfhBins);
  ASSERT_EQ (packed.size (), 2 * kFpfhBins);
  EXPECT_EQ (packed[kFpfhBins], 1.f);
  EXPECT_EQ (internal::resizeRows (packed, kFpfhBins, kDescriptionSize), rows);
  rows[2 * kDescriptionSize - 1] = 0.5f; // one scatter bin set
  EXPECT_EQ (internal::storedBins (rows), kDescriptionSize);
  EXPECT_EQ (internal::resizeRows (rows, kDescriptionSize, kDescriptionSize), rows);
  EXPECT_EQ (internal::storedBins (std::vector<float> ()), kFpfhBins);
}

TEST (BinaryIO, RoundTripAndBounds)
{
  internal::BinaryWriter w;
  w.write<std::uint32_t> (42);
  w.writeVector (std::vector<double>{1.5, -2.0});
  w.writeString ("box");
  internal::BinaryReader r (w.bytes ());
  EXPECT_EQ (r.read<std::uint32_t> ("u32"), 42u);
  EXPECT_EQ (r.readVector<double> ("vec"), (std::vector<double>{1.5, -2.0}));
  EXPECT_EQ (r.readString ("name"), "box");
  EXPECT_EQ (r.remaining (), 0u);
  EXPECT_THROW (r.read<std::uint8_t> ("past end"), internal::FormatError);

  // A corrupted length must not allocate: it is checked against what remains.
  internal::BinaryWriter bad;
  bad.write<std::uint64_t> (std::uint64_t (1) << 60);
  internal::BinaryReader rb (bad.bytes ());
  EXPECT_THROW (rb.readVector<double> ("huge"), internal::FormatError);
}

TEST (AtomicFile, WriteReplaceAndFailureKeepsOld)
{
  const std::string dir = std::string (PCL_SHAPE_MOTIF_BINARY_DIR) + "/atomic_file_test";
  ::mkdir (dir.c_str (), 0755);
  const std::string path = dir + "/model.bin";
  std::string err;
  ASSERT_TRUE (writeFileAtomic (path, "first", &err)) << err;
  ASSERT_TRUE (writeFileAtomic (path, "second", &err)) << err;
  std::string bytes;
  ASSERT_TRUE (readFile (path, bytes, &err)) << err;
  EXPECT_EQ (bytes, "second");
  // Writing into a folder that does not exist fails and names the problem.
  EXPECT_FALSE (writeFileAtomic (dir + "/no/such/dir/model.bin", "x", &err));
  EXPECT_NE (err.find ("temporary"), std::string::npos);
  EXPECT_FALSE (readFile (dir + "/missing.bin", bytes, &err));
  ASSERT_TRUE (readFile (path, bytes, &err));
  EXPECT_EQ (bytes, "second");
}

#include <pcl_shape_motif/labeled_scene.h>
#include "test_utils.h"

TEST (LabeledScene, ExtractDropsTableNaNAndSmallObjects)
{
  pcl::PointCloud<pcl::PointXYZRGBL> scene;
  auto add = [&] (float x, std::uint32_t label) {
    pcl::PointXYZRGBL p;
    p.x = x;
    p.y = 0.f;
    p.z = 1.f;
    p.label = label;
    scene.push_back (p);
  };
  add (0.f, 0);  // invalid
  add (0.f, 3);  // table
  add (1.f, 21); // object 2
  add (2.f, 22); // object 2, other part
  add (3.f, 35); // object 3
  add (std::numeric_limits<float>::quiet_NaN (), 21);
  const auto objs = extractLabeledObjects (scene, 1);
  ASSERT_EQ (objs.size (), 2u);
  EXPECT_EQ (objs[0].id, 2u);
  EXPECT_EQ (objs[0].indices, (pcl::Indices{2, 3}));
  EXPECT_EQ (objs[0].part_labels, (std::vector<std::uint32_t>{21, 22}));
  EXPECT_EQ (objs[1].id, 3u);
  EXPECT_EQ (extractLabeledObjects (scene, 2).size (), 1u);
}

TEST (LabeledScene, LoadRealSceneAndRejectBadFiles)
{
  pcl::PointCloud<pcl::PointXYZRGBL> scene;
  std::string err;
  EXPECT_FALSE (loadLabeledScene ("/nonexistent/scene.pcd", scene, &err));
  EXPECT_NE (err.find ("no such file"), std::string::npos);
  SHAPE_MOTIF_REQUIRE_MOSD ();
  ASSERT_TRUE (loadLabeledScene (pcl::shape_motif::test::mosdDir () + "/learn0.pcd", scene, &err)) << err;
  EXPECT_EQ (scene.size (), 640u * 480u);
  const auto objs = extractLabeledObjects (scene, 500);
  EXPECT_GE (objs.size (), 1u);
  for (const auto& o : objs)
    EXPECT_GE (o.indices.size (), 500u);
}

#include "common/model_container.h"

TEST (ModelContainer, RoundTripAndEveryKindOfDamage)
{
  const std::string payload = "dictionary+hierarchies";
  const std::string file = internal::wrapModel (payload);
  std::string out, err;
  ASSERT_TRUE (internal::unwrapModel (file, out, &err)) << err;
  EXPECT_EQ (out, payload);

  EXPECT_FALSE (internal::unwrapModel ("", out, &err));
  EXPECT_NE (err.find ("empty"), std::string::npos);
  EXPECT_FALSE (internal::unwrapModel ("# .PCD v0.7", out, &err));
  EXPECT_NE (err.find ("magic"), std::string::npos);
  for (std::size_t cut = 0; cut < file.size (); ++cut)
    EXPECT_FALSE (internal::unwrapModel (file.substr (0, cut), out, &err)) << cut;
  // Every single bit flip is detected (magic, version, size or checksum).
  for (std::size_t byte = 0; byte < file.size (); ++byte)
    for (int bit = 0; bit < 8; ++bit)
    {
      std::string bad = file;
      bad[byte] = static_cast<char> (bad[byte] ^ (1 << bit));
      EXPECT_FALSE (internal::unwrapModel (bad, out, &err)) << byte << ":" << bit;
    }
  EXPECT_FALSE (internal::unwrapModel (internal::wrapModel (payload, internal::kModelFormatVersion + 1), out, &err));
  EXPECT_NE (err.find ("newer"), std::string::npos);
}

TEST (LabeledScene, NonPcdTextFileIsRejectedNotCrashing)
{
  const std::string path = std::string (PCL_SHAPE_MOTIF_BINARY_DIR) + "/not_a_scene.pcd";
  ASSERT_TRUE (writeFileAtomic (path, "root:x:0:0:root:/root:/bin/bash\nhello world\n"));
  pcl::PointCloud<pcl::PointXYZRGBL> scene;
  std::string err;
  EXPECT_FALSE (loadLabeledScene (path, scene, &err));
  EXPECT_NE (err.find (path), std::string::npos) << err;
  EXPECT_TRUE (scene.empty ());
}
