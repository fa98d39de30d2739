// Reliability, bad-input matrix on the library API: each case asserts its
// specific outcome (false/empty result, cleared output, "unknown" result),
// never a crash, a hang or an unbounded run.
#include <gtest/gtest.h>

#include "common/temp_dir.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/hierarchical_dictionary.h>
#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/segment_description.h>
#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include "common/test_shapes.h"

#include <pcl/io/pcd_io.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sys/resource.h>
#include <sys/stat.h>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::Cloud;
using Classifier = ShapeMotifHierarchy<pcl::PointXYZ>;

namespace
{
std::string
makeTempDir ()
{
  return pcl::shape_motif::test::makeTempDir ("shape_motif_reliab_");
}

void
writeText (const std::string& path, const std::string& text)
{
  std::ofstream f (path, std::ios::binary);
  f << text;
}

void
expectUnknown (const ShapeMotifResult& r)
{
  EXPECT_EQ (r.label, -1);
  EXPECT_EQ (r.name, "unknown");
  EXPECT_EQ (r.confidence, 0.0);
}

// One tiny model (2 boxes, 2 balls) shared by the suite.
class TrainedModel : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    model_ = new Classifier ();
    ShapeMotifParameters p;
    // Given segments are kept as they are, so that the wall keeps its 225.
    p.refine_given_segments = false;
    ASSERT_TRUE (model_->setParameters (p));
    model_->setNumberOfThreads (2);
    test::makeBoxesAndBalls (2, 11, clouds_, labels_);
    ASSERT_TRUE (model_->train (clouds_, labels_, {"box", "ball"}));
  }
  static void
  TearDownTestSuite ()
  {
    delete model_;
    model_ = nullptr;
    clouds_.clear ();
    labels_.clear ();
  }
  static Classifier* model_;
  static std::vector<Cloud::ConstPtr> clouds_;
  static std::vector<int> labels_;
};
Classifier* TrainedModel::model_ = nullptr;
std::vector<Cloud::ConstPtr> TrainedModel::clouds_;
std::vector<int> TrainedModel::labels_;
} // namespace

TEST_F (TrainedModel, EmptyAllNaNAndFewerThanThreeFinitePointsAreRejected)
{
  ShapeMotifResult r;
  ObjectDescription d;
  auto empty = std::make_shared<Cloud> ();
  EXPECT_FALSE (model_->classify (empty, r));
  expectUnknown (r);
  EXPECT_FALSE (model_->describe (empty, d));
  EXPECT_TRUE (d.graph.size () == 0 && !d.cloud);

  auto nan = std::make_shared<Cloud> ();
  for (int i = 0; i < 500; ++i)
    nan->push_back (pcl::PointXYZ (NAN, i * 0.001f, INFINITY));
  EXPECT_FALSE (model_->classify (nan, r));
  expectUnknown (r);

  auto two = std::make_shared<Cloud> (*nan);
  two->push_back (pcl::PointXYZ (0, 0, 1));
  two->push_back (pcl::PointXYZ (0.01f, 0, 1));
  EXPECT_FALSE (model_->classify (two, r));
  expectUnknown (r);

  // Three finite points that survive the voxel grid: a valid (if degenerate)
  // candidate must not crash; whatever it returns, the result is consistent.
  auto three = std::make_shared<Cloud> (*two);
  three->push_back (pcl::PointXYZ (0, 0.01f, 1));
  if (model_->classify (three, r))
    EXPECT_EQ (r.responses.size (), 2u);
  else
    expectUnknown (r);
}

TEST_F (TrainedModel, SensorPoseThatIsNotFiniteIsRejected)
{
  // The front end works in the sensor's frame: a pose it cannot invert is bad
  // input, not a cloud of NaN points.
  std::mt19937 rng (3);
  auto box = test::makeBox (rng, test::reliabilityGrid ());
  ShapeMotifResult r;
  ASSERT_TRUE (model_->classify (box, r));
  auto nan_origin = std::make_shared<Cloud> (*box);
  nan_origin->sensor_origin_.x () = NAN;
  EXPECT_FALSE (model_->classify (nan_origin, r));
  expectUnknown (r);
  auto zero_rotation = std::make_shared<Cloud> (*box);
  zero_rotation->sensor_orientation_ = Eigen::Quaternionf (0.f, 0.f, 0.f, 0.f);
  EXPECT_FALSE (model_->classify (zero_rotation, r));
  expectUnknown (r);
}

TEST_F (TrainedModel, NormalsOfAnotherSizeAndNaNNormals)
{
  const auto& box = clouds_[0];
  ShapeMotifResult r;
  auto fewer = std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (box->size () - 1), 1);
  EXPECT_FALSE (model_->classify (box, r, fewer));
  expectUnknown (r);
  auto more = std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (box->size () + 1), 1);
  EXPECT_FALSE (model_->classify (box, r, more));

  // All normals NaN: no point can be described -> false.
  auto nan = std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (box->size ()), 1);
  for (auto& n : *nan)
    n.normal_x = n.normal_y = n.normal_z = NAN;
  EXPECT_FALSE (model_->classify (box, r, nan));
  expectUnknown (r);

  // Half of them NaN (the rest facing the camera): still classified.
  auto half = std::make_shared<pcl::PointCloud<pcl::Normal>> (*nan);
  for (std::size_t i = 0; i < half->size (); i += 2)
  {
    (*half)[i].normal_x = 0.f;
    (*half)[i].normal_y = 0.f;
    (*half)[i].normal_z = -1.f;
  }
  EXPECT_TRUE (model_->classify (box, r, half));
  EXPECT_EQ (r.responses.size (), 2u);
}

TEST_F (TrainedModel, IndicesOutOfRangeAreRejected)
{
  Classifier m;
  ASSERT_TRUE (m.fromBytes (model_->toBytes ()));
  m.setInputCloud (clouds_[0]);
  ShapeMotifResult r;
  for (const int bad : {static_cast<int> (clouds_[0]->size ()), -1, 1 << 30})
  {
    m.setIndices (std::make_shared<pcl::Indices> (pcl::Indices{0, 1, 2, bad}));
    EXPECT_FALSE (m.classify (r)) << bad;
    expectUnknown (r);
  }
  // In-range indices work.
  pcl::Indices all (clouds_[0]->size ());
  for (std::size_t i = 0; i < all.size (); ++i)
    all[i] = static_cast<int> (i);
  m.setIndices (std::make_shared<pcl::Indices> (all));
  EXPECT_TRUE (m.classify (r));
}

TEST_F (TrainedModel, SegmentLabelsThatDoNotCoverTheCloud)
{
  const auto& box = clouds_[0];
  ShapeMotifResult r;
  auto short_labels = std::make_shared<std::vector<std::uint32_t>> (box->size () / 2, 1u);
  EXPECT_FALSE (model_->classify (box, r, nullptr, short_labels));
  expectUnknown (r);
  auto long_labels = std::make_shared<std::vector<std::uint32_t>> (box->size () + 5, 1u);
  EXPECT_FALSE (model_->classify (box, r, nullptr, long_labels));
  ObjectDescription d;
  EXPECT_FALSE (model_->describe (box, d, nullptr, std::make_shared<std::vector<std::uint32_t>> ()));
}

TEST_F (TrainedModel, OneSegmentIsAValidCandidate)
{
  const auto& ball = clouds_[1];
  auto one = std::make_shared<std::vector<std::uint32_t>> (ball->size (), 7u);
  ShapeMotifResult r;
  ASSERT_TRUE (model_->classify (ball, r, nullptr, one));
  EXPECT_EQ (r.segments, 1u);
  ASSERT_EQ (r.responses.size (), 2u);
  EXPECT_GE (r.confidence, 0.0);
  EXPECT_LE (r.confidence, 1.0);
}

TEST_F (TrainedModel, CandidatesOverThePointBudgetAreGriddedCoarserAndKeepTheirSize)
{
  // A 1.6 x 1.0 m wall at 3 mm spacing: 178 000 points, 64 000 on the 5 mm
  // grid (a rectangle: the PCA axes of a square are not defined).
  std::mt19937 rng (9);
  std::normal_distribution<float> noise (0.f, 0.0005f);
  auto wall = std::make_shared<Cloud> ();
  for (float x = -0.8f; x < 0.8f; x += 0.003f)
    for (float y = -0.5f; y < 0.5f; y += 0.003f)
      wall->push_back (pcl::PointXYZ (x, y, 1.0f + noise (rng)));
  const unsigned budget = model_->getParameters ().point_budget;
  ASSERT_GT (budget, 0u);
  ObjectDescription d;
  ASSERT_TRUE (model_->describe (wall, d));
  EXPECT_LE (d.cloud->size (), budget);
  EXPECT_GT (d.cloud->size (), budget / 4) << "the leaf grows no more than needed";
  Classifier unbounded;
  ShapeMotifParameters p = model_->getParameters ();
  p.point_budget = 0;
  ASSERT_TRUE (unbounded.setParameters (p));
  ObjectDescription full;
  ASSERT_TRUE (unbounded.describe (wall, full));
  EXPECT_GT (full.cloud->size (), 4 * budget);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR (d.extents[k], full.extents[k], 0.01f) << "extent " << k;
  ShapeMotifResult r;
  ASSERT_TRUE (model_->classify (wall, r));
  EXPECT_LT (r.size_familiarity, 0.01) << "ten times the training objects";

  // Objects within the budget are described exactly as without one.
  ObjectDescription a, b;
  ASSERT_TRUE (model_->describe (clouds_[0], a));
  ASSERT_TRUE (unbounded.describe (clouds_[0], b));
  ASSERT_EQ (a.cloud->size (), b.cloud->size ());
  ASSERT_EQ (a.graph.size (), b.graph.size ());
  for (std::size_t s = 0; s < a.graph.size (); ++s)
    EXPECT_EQ (a.graph.description_sums[s], b.graph.description_sums[s]);

  // Given segments: with more labels than the budget has points, the grid
  // stops at the candidate's extent (one voxel per label) instead of looping.
  p.point_budget = 500;
  Classifier small;
  ASSERT_TRUE (small.setParameters (p));
  auto patch = std::make_shared<Cloud> ();
  auto ids = std::make_shared<std::vector<std::uint32_t>> ();
  for (std::uint32_t i = 0; i < 600; ++i)
  {
    patch->push_back (pcl::PointXYZ (0.002f * static_cast<float> (i % 30), 0.002f * static_cast<float> (i / 30), 1.f));
    ids->push_back (i);
  }
  ObjectDescription many;
  ASSERT_TRUE (small.describe (patch, many, nullptr, ids));
  EXPECT_EQ (many.cloud->size (), patch->size ());
}

TEST_F (TrainedModel, TwoHundredTwentyFiveSegmentsFinishInBoundedTimeAndMemory)
{
  std::mt19937 rng (5);
  std::vector<std::uint32_t> labels;
  auto wall = test::makeWall (15, labels, rng);
  auto wall_labels = std::make_shared<std::vector<std::uint32_t>> (labels);
  rusage before{};
  ::getrusage (RUSAGE_SELF, &before);
  const auto t0 = std::chrono::steady_clock::now ();
  ShapeMotifResult r;
  ASSERT_TRUE (model_->classify (wall, r, nullptr, wall_labels));
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count ();
  rusage after{};
  ::getrusage (RUSAGE_SELF, &after);
  std::cout << "wall: " << wall->size () << " points, " << r.segments << " segments, classified in " << seconds
            << " s (description " << r.timings.description_ms << " ms, motifs " << r.timings.motif_ms
            << " ms), peak RSS " << after.ru_maxrss / 1024 << " MB\n";
  EXPECT_GE (r.segments, 200u);
  // Bounded by the per-level occurrence cap (max_occurrences_per_level): a few
  // seconds in Release; the bound leaves room for a loaded machine and ASan.
  EXPECT_LT (seconds, 60.0);
  EXPECT_LT (after.ru_maxrss, 2L * 1024 * 1024); // < 2 GB peak RSS [kB]
  EXPECT_EQ (r.responses.size (), 2u);
}

TEST_F (TrainedModel, WordsThatNeverOccurredInTrainingGiveUnknown)
{
  // Every dictionary word was seen by the dictionary's own training set, so
  // train the ensemble of a second model on one box only (same dictionary)
  // and give the query words no box segment had.
  Classifier few;
  ASSERT_TRUE (few.adoptDictionary (*model_));
  std::vector<ObjectDescription> train (1);
  ASSERT_TRUE (few.describe (clouds_[0], train[0]));
  ASSERT_TRUE (few.trainWithCurrentDictionary (train, {0}, {"box", "ball"}));
  const auto& levels = few.getParameters ().description_levels;
  ObjectDescription q;
  ASSERT_TRUE (few.describe (clouds_[1], q));
  ASSERT_EQ (q.graph.words.size (), few.getParameters ().dictionary_levels);
  for (const unsigned f : levels)
  {
    std::set<std::uint32_t> seen (train[0].graph.words[f - 1].begin (), train[0].graph.words[f - 1].end ());
    std::uint32_t unseen = 0;
    while (seen.count (unseen))
      ++unseen;
    ASSERT_LT (unseen, few.getDictionary ().getWords (f).size ()) << "every word of level " << f << " was seen";
    for (auto& w : q.graph.words[f - 1])
      w = unseen;
  }
  ShapeMotifResult r;
  ASSERT_TRUE (few.ShapeMotifModel::classify (q, r));
  expectUnknown (r);
  ASSERT_EQ (r.responses.size (), 2u);
  for (std::size_t y = 0; y < 2; ++y)
  {
    EXPECT_EQ (r.responses[y], 0.0);
    EXPECT_EQ (r.scores[y], 0.0);
  }
}

TEST (UntrainedModel, ClassifyFailsWithUnknownAndSaveFails)
{
  Classifier m;
  std::mt19937 rng (3);
  auto box = test::makeBox (rng, test::reliabilityGrid ());
  ShapeMotifResult r;
  r.label = 5;
  EXPECT_FALSE (m.classify (box, r));
  expectUnknown (r);
  m.setInputCloud (box);
  EXPECT_FALSE (m.classify (r));
  expectUnknown (r);
  ObjectDescription d;
  ASSERT_TRUE (m.describe (box, d));
  EXPECT_FALSE (m.ShapeMotifModel::classify (d, r));
  expectUnknown (r);
  const std::string dir = makeTempDir ();
  std::string err;
  EXPECT_FALSE (m.save (dir + "/untrained.smh", &err));
  EXPECT_FALSE (err.empty ());
  struct stat st
  {};
  EXPECT_NE (::stat ((dir + "/untrained.smh").c_str (), &st), 0); // nothing written
  EXPECT_FALSE (m.addTrainingInstance (box, 0));
  // Training on nothing or on undescribable objects fails and stays untrained.
  EXPECT_FALSE (m.train (std::vector<Cloud::ConstPtr>{}, {}, {"box"}));
  EXPECT_FALSE (m.train (std::vector<Cloud::ConstPtr>{std::make_shared<Cloud> ()}, {0}, {"box"}));
  EXPECT_FALSE (m.train (std::vector<Cloud::ConstPtr>{nullptr}, {0}, {"box"}));
  EXPECT_FALSE (m.isTrained ());
}

TEST (SegmentRefinementBadInput, OutOfRangeEmptyAndMismatchedNormals)
{
  std::mt19937 rng (4);
  std::vector<std::uint32_t> labels;
  auto wall = test::makeWall (2, labels, rng, 0.2f);
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (wall->size ()), 1);
  for (auto& n : *normals)
    n.normal_z = -1.f;
  SegmentGraph g;
  pcl::Indices a, b;
  for (std::size_t i = 0; i < wall->size (); ++i)
    (labels[i] == 1 ? a : b).push_back (static_cast<int> (i));
  g.addSegment (a);
  g.addSegment (b);
  g.addEdge (0, 1);
  SegmentRefinement<pcl::PointXYZ> ref;
  SegmentGraph out;
  out.addSegment ({0});
  EXPECT_FALSE (ref.refine (g, out)); // no input cloud
  EXPECT_TRUE (out.empty ());
  ref.setInputCloud (wall);
  ref.setInputNormals (std::make_shared<pcl::PointCloud<pcl::Normal>> (3, 1));
  EXPECT_FALSE (ref.refine (g, out)); // normals of another size
  ref.setInputNormals (normals);
  EXPECT_FALSE (ref.refine (SegmentGraph (), out)); // empty graph
  SegmentGraph bad = g;
  bad.addSegment ({static_cast<int> (wall->size ())});
  out.addSegment ({0});
  EXPECT_FALSE (ref.refine (bad, out)); // segment index out of range
  EXPECT_TRUE (out.empty ());
  ref.setMergeThreshold (1.5);
  EXPECT_FALSE (ref.refine (g, out));
  ref.setMergeThreshold (0.3);
  ASSERT_TRUE (ref.refine (g, out)); // coplanar halves merge
  EXPECT_EQ (out.size (), 1u);
}

TEST (SegmentDescriptionBadInput, MismatchesAndNaNNormals)
{
  std::mt19937 rng (6);
  std::vector<std::uint32_t> labels;
  auto wall = test::makeWall (2, labels, rng, 0.2f);
  auto g = std::make_shared<SegmentGraph> ();
  pcl::Indices a, b;
  for (std::size_t i = 0; i < wall->size (); ++i)
    (labels[i] == 1 ? a : b).push_back (static_cast<int> (i));
  g->addSegment (a);
  g->addSegment (b);
  g->addEdge (0, 1);
  SegmentDescriptionEstimation<pcl::PointXYZ> est;
  ObjectGraph og;
  est.setInputCloud (wall);
  est.setSegmentGraph (g);
  est.setInputNormals (
      std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (wall->size () - 1), 1));
  EXPECT_FALSE (est.compute (og)); // normals of another size
  EXPECT_EQ (og.size (), 0u);
  // NaN normals on segment 0: it is undescribed, segment 1 still is.
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> (static_cast<std::uint32_t> (wall->size ()), 1);
  for (std::size_t i = 0; i < wall->size (); ++i)
  {
    (*normals)[i].normal_x = labels[i] == 1 ? NAN : 0.f;
    (*normals)[i].normal_y = labels[i] == 1 ? NAN : 0.f;
    (*normals)[i].normal_z = labels[i] == 1 ? NAN : -1.f;
  }
  est.setInputNormals (normals);
  ASSERT_TRUE (est.compute (og));
  ASSERT_EQ (og.size (), 2u);
  EXPECT_EQ (og.point_counts[0], 0u);
  EXPECT_GT (og.point_counts[1], 0u);
  ASSERT_TRUE (est.hasUndescribedSegments ());
  EXPECT_EQ (est.getUndescribedSegments ().front (), 0u);
  Description dsc;
  EXPECT_FALSE (og.describe ({0}, dsc));
  EXPECT_TRUE (og.describe ({0, 1}, dsc));
  // A segment index outside the cloud.
  auto bad = std::make_shared<SegmentGraph> (*g);
  bad->addSegment ({static_cast<int> (wall->size ()) + 3});
  est.setSegmentGraph (bad);
  EXPECT_FALSE (est.compute (og));
  EXPECT_EQ (og.size (), 0u);
}

TEST (DictionaryAndEnsembleBadInput, UntrainedAndMalformedObjects)
{
  HierarchicalDictionary dict;
  ObjectGraph og;
  og.adjacency.resize (1);
  og.description_sums.assign (1, Description::Constant (1.0 / kDescriptionSize));
  og.point_counts.assign (1, 1);
  EXPECT_FALSE (dict.assign (og)); // untrained
  EXPECT_TRUE (og.words.empty ());
  Description nan_row = Description::Constant (NAN);
  EXPECT_FALSE (dict.train ({}));
  EXPECT_FALSE (dict.train ({nan_row}));
  EXPECT_FALSE (dict.isTrained ());

  MotifEnsemble e;
  MotifEnsembleResult r;
  EXPECT_FALSE (e.classify (og, r)); // untrained
  EXPECT_EQ (r.label, -1);
  ASSERT_TRUE (e.setCategoryNames ({"a", "b"}));
  ASSERT_TRUE (e.setDescriptionLevels ({1}));
  EXPECT_FALSE (e.train ({og}, {0})); // no words
  og.words = {{0}};
  EXPECT_FALSE (e.train ({og}, {0, 1})); // sizes differ
  EXPECT_FALSE (e.train ({og}, {5}));    // label out of range
  ASSERT_TRUE (e.train ({og}, {0}));
  ObjectGraph broken = og;
  broken.adjacency = {{3}}; // neighbour outside the graph
  EXPECT_FALSE (e.classify (broken, r));
  EXPECT_EQ (r.label, -1);
  ObjectGraph no_words = og;
  no_words.words.clear ();
  EXPECT_FALSE (e.classify (no_words, r));
}

TEST (DatasetBadInput, FilesAndFolders)
{
  const std::string dir = makeTempDir ();
  ASSERT_FALSE (dir.empty ());
  std::string err;
  // Non-PCD text, truncated binary PCD, PCD without x/y/z, empty PCD.
  writeText (dir + "/text.pcd", "solid cube\nfacet normal 0 0 1\n");
  EXPECT_FALSE (checkPcdFile (dir + "/text.pcd", &err));
  EXPECT_NE (err.find ("text.pcd"), std::string::npos) << err;
  std::mt19937 rng (1);
  auto box = test::makeBox (rng, test::reliabilityGrid ());
  ASSERT_EQ (pcl::io::savePCDFileBinary (dir + "/full.pcd", *box), 0);
  std::string bytes;
  {
    std::ifstream f (dir + "/full.pcd", std::ios::binary);
    bytes.assign (std::istreambuf_iterator<char> (f), {});
  }
  writeText (dir + "/truncated.pcd", bytes.substr (0, bytes.size () / 2));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::vector<std::uint32_t> labels;
  EXPECT_FALSE (loadObjectCloud (dir + "/truncated.pcd", cloud, labels, &err));
  EXPECT_NE (err.find ("truncated.pcd"), std::string::npos) << err;
  EXPECT_TRUE (cloud.empty ());
  pcl::PointCloud<pcl::Normal> normals (10, 1);
  ASSERT_EQ (pcl::io::savePCDFileASCII (dir + "/noxyz.pcd", normals), 0);
  EXPECT_FALSE (loadObjectCloud (dir + "/noxyz.pcd", cloud, labels, &err));
  EXPECT_NE (err.find ("noxyz.pcd"), std::string::npos) << err;
  EXPECT_FALSE (loadObjectCloud (dir + "/text.pcd", cloud, labels, &err));
  EXPECT_FALSE (loadObjectCloud (dir + "/missing.pcd", cloud, labels, &err));
  EXPECT_TRUE (loadObjectCloud (dir + "/full.pcd", cloud, labels, &err)) << err;
  EXPECT_EQ (cloud.size (), box->size ());
  // The VIEWPOINT is the sensor pose the normals face: kept.
  auto seen = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> (*box);
  seen->sensor_origin_ = Eigen::Vector4f (0.5f, -1.f, 2.f, 0.f);
  seen->sensor_orientation_ = Eigen::Quaternionf (Eigen::AngleAxisf (0.3f, Eigen::Vector3f::UnitY ()));
  ASSERT_EQ (pcl::io::savePCDFileBinary (dir + "/seen.pcd", *seen), 0);
  ASSERT_TRUE (loadObjectCloud (dir + "/seen.pcd", cloud, labels, &err)) << err;
  EXPECT_TRUE (cloud.sensor_origin_.isApprox (seen->sensor_origin_));
  EXPECT_TRUE (cloud.sensor_orientation_.isApprox (seen->sensor_orientation_));
  {
    std::ifstream f (dir + "/seen.pcd", std::ios::binary);
    std::string b ((std::istreambuf_iterator<char> (f)), {});
    const std::size_t at = b.find ("VIEWPOINT");
    ASSERT_NE (at, std::string::npos);
    b.replace (at, b.find ('\n', at) - at, "VIEWPOINT nan 0 0 1 0 0 0");
    writeText (dir + "/nanview.pcd", b);
  }
  // PCDReader does not parse "nan" there (the origin stays 0): the loaded
  // origin is finite either way.
  if (loadObjectCloud (dir + "/nanview.pcd", cloud, labels, &err))
    EXPECT_TRUE (cloud.sensor_origin_.allFinite ());
  else
    EXPECT_NE (err.find ("VIEWPOINT"), std::string::npos) << err;

  // Dataset folders.
  const std::string ds = dir + "/ds";
  ::mkdir (ds.c_str (), 0755);
  ::mkdir ((ds + "/box").c_str (), 0755);
  ASSERT_EQ (pcl::io::savePCDFileBinary (ds + "/box/one.pcd", *box), 0);
  Dataset d;
  // A single category with a single object: loads (training decides later).
  ASSERT_TRUE (loadDataset (ds, d, DatasetLoadOptions (), &err)) << err;
  EXPECT_EQ (d.categories, std::vector<std::string> ({"box"}));
  EXPECT_EQ (d.objects.size (), 1u);
  DatasetLoadOptions two;
  two.min_categories = 2;
  EXPECT_FALSE (loadDataset (ds, d, two, &err));
  EXPECT_TRUE (d.objects.empty ());
  // An empty category is left out with a warning; a README is ignored.
  ::mkdir ((ds + "/empty").c_str (), 0755);
  writeText (ds + "/box/README.txt", "not a cloud");
  ASSERT_TRUE (loadDataset (ds, d, DatasetLoadOptions (), &err)) << err;
  EXPECT_EQ (d.categories, std::vector<std::string> ({"box"}));
  ASSERT_EQ (d.warnings.size (), 1u);
  EXPECT_NE (d.warnings[0].find ("empty"), std::string::npos) << d.warnings[0];
  // A non-PCD file named .pcd: an error naming it, or a warning when skipped.
  writeText (ds + "/box/zz_bad.pcd", "hello\n");
  EXPECT_FALSE (loadDataset (ds, d, DatasetLoadOptions (), &err));
  EXPECT_NE (err.find ("zz_bad.pcd"), std::string::npos) << err;
  EXPECT_TRUE (d.objects.empty () && d.categories.empty ());
  DatasetLoadOptions skip;
  skip.skip_bad_files = true;
  ASSERT_TRUE (loadDataset (ds, d, skip, &err)) << err;
  EXPECT_EQ (d.objects.size (), 1u);
  EXPECT_EQ (d.warnings.size (), 2u);
  // Only an empty category: an error.
  const std::string only_empty = dir + "/only_empty";
  ::mkdir (only_empty.c_str (), 0755);
  ::mkdir ((only_empty + "/nothing").c_str (), 0755);
  EXPECT_FALSE (loadDataset (only_empty, d, DatasetLoadOptions (), &err));
  EXPECT_FALSE (err.empty ());
  EXPECT_FALSE (loadDataset (dir + "/no_such_folder", d, DatasetLoadOptions (), &err));
  EXPECT_FALSE (loadDataset (dir + "/full.pcd", d, DatasetLoadOptions (), &err));
  test::removeTree (dir);
}

TEST (ClassifierBadInput, SingleCategoryAndOneObjectPerCategory)
{
  std::vector<Cloud::ConstPtr> clouds;
  std::vector<int> labels;
  test::makeBoxesAndBalls (1, 21, clouds, labels);
  // One object per category trains and classifies.
  Classifier two;
  ASSERT_TRUE (two.train (clouds, labels, {"box", "ball"}));
  ShapeMotifResult r;
  ASSERT_TRUE (two.classify (clouds[0], r));
  EXPECT_EQ (r.responses.size (), 2u);
  // A single category: every answer is that category (or unknown), never an
  // index outside it.
  Classifier one;
  ASSERT_TRUE (one.train (std::vector<Cloud::ConstPtr>{clouds[0]}, {0}, {"box"}));
  ASSERT_TRUE (one.classify (clouds[1], r));
  ASSERT_EQ (r.responses.size (), 1u);
  EXPECT_TRUE (r.label == 0 || r.label == -1);
  ASSERT_TRUE (one.classify (clouds[0], r));
  EXPECT_EQ (r.label, 0);
  EXPECT_EQ (r.name, "box");
}
