// ShapeMotifHierarchy end to end on small generated shapes: training, save
// and load, determinism, shards and merge, incremental learning, bad input.
#include <gtest/gtest.h>

#include "classifier/learned_state.h"
#include "common/model_container.h"
#include "common/test_shapes.h"

#include "common/atomic_file.h"
#include <pcl_shape_motif/shape_motif_hierarchy.h>
#include <pcl_shape_motif/synthetic_scan.h>

#include <pcl/common/centroid.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <initializer_list>
#include <random>
#include <sys/stat.h>

using namespace pcl::shape_motif;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
using test::makeBall;
using test::makeBox;
using test::makeCan;

struct Data
{
  std::vector<Cloud::ConstPtr> clouds;
  std::vector<int> labels;
};

Data
makeData (unsigned per_category, unsigned seed)
{
  std::mt19937 rng (seed);
  Data d;
  for (unsigned i = 0; i < per_category; ++i)
  {
    d.clouds.push_back (makeBox (rng));
    d.labels.push_back (1);
    d.clouds.push_back (makeBall (rng));
    d.labels.push_back (0);
    d.clouds.push_back (makeCan (rng));
    d.labels.push_back (2);
  }
  return d;
}

// Sorted by name, as a trained model stores them: labels index both.
const std::vector<std::string> kCategories{"ball", "box", "can"};

/// Each of \a values, set by \a set on a copy of \a p, is refused by
/// validateParameters with a message naming \a member.
template <typename Set>
void
expectRefusedNaming (const ShapeMotifParameters& p, const char* member, std::initializer_list<double> values, Set set)
{
  for (const double t : values)
  {
    ShapeMotifParameters q = p;
    set (q, t);
    std::string why;
    EXPECT_FALSE (validateParameters (q, &why)) << member << " " << t;
    EXPECT_NE (why.find (member), std::string::npos) << why;
  }
}

std::string
tempPath (const std::string& name)
{
  const std::string dir = std::string (PCL_SHAPE_MOTIF_BINARY_DIR) + "/classifier_test";
  ::mkdir (dir.c_str (), 0755);
  return dir + "/" + name;
}

/// Expects \a bytes to be a model of format \a format that \a reread reads
/// and writes back to the same bytes.
void
expectFormatRoundTrip (const std::string& bytes, unsigned format, ShapeMotifModel& reread)
{
  ASSERT_GT (bytes.size (), 8u);
  EXPECT_EQ (static_cast<unsigned char> (bytes[8]), format); // the format version after the 8-byte magic
  std::string err;
  ASSERT_TRUE (reread.fromBytes (bytes, &err)) << err;
  EXPECT_EQ (reread.toBytes (), bytes);
}

/// Reads the fuzz corpus's model file \a name into \a model and expects it
/// to write its own bytes again.
void
expectCorpusModelRoundTrip (const std::string& name, ShapeMotifModel& model)
{
  std::string bytes;
  ASSERT_TRUE (readFile (std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/" + name, bytes));
  std::string err;
  ASSERT_TRUE (model.fromBytes (bytes, &err)) << err;
  EXPECT_EQ (model.toBytes (), bytes);
}

class ShapeMotifHierarchyTest : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    train_ = new Data (makeData (10, 1));
    test_ = new Data (makeData (4, 2));
    model_ = new ShapeMotifHierarchy<pcl::PointXYZ> ();
    model_->setNumberOfThreads (2);
    // Ten training shapes per category: with six, the held-out shapes were
    // often less familiar than any training shape is to the others, so the
    // learned threshold depended on whether one or two odd training shapes
    // happened to be there. With 30 training objects the default 4 %
    // quantile is the least familiar one alone; 10 % is the third least
    // familiar.
    ASSERT_TRUE (model_->setRejectionQuantile (0.1));
    // Exact prototypes: these tests check what holds exactly (merge and
    // incremental learning equal training on the union, the paper format);
    // condensed models have their own tests.
    ShapeMotifParameters p = model_->getParameters ();
    p.condense_radius = 0.0;
    ASSERT_TRUE (model_->setParameters (p));
    ASSERT_TRUE (model_->train (train_->clouds, train_->labels, kCategories));
  }
  /// Trains \a m with parameters \a p on the suite's training shapes.
  static void
  trainWith (ShapeMotifHierarchy<pcl::PointXYZ>& m, const ShapeMotifParameters& p)
  {
    m.setNumberOfThreads (2);
    ASSERT_TRUE (m.setParameters (p));
    ASSERT_TRUE (m.train (train_->clouds, train_->labels, kCategories));
  }
  static void
  TearDownTestSuite ()
  {
    delete train_;
    delete test_;
    delete model_;
  }
  static Data* train_;
  static Data* test_;
  static ShapeMotifHierarchy<pcl::PointXYZ>* model_;
};
Data* ShapeMotifHierarchyTest::train_ = nullptr;
Data* ShapeMotifHierarchyTest::test_ = nullptr;
ShapeMotifHierarchy<pcl::PointXYZ>* ShapeMotifHierarchyTest::model_ = nullptr;
} // namespace

TEST_F (ShapeMotifHierarchyTest, ClassifiesHeldOutShapesWellAboveChance)
{
  std::size_t correct = 0;
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult r;
    ASSERT_TRUE (model_->classify (test_->clouds[i], r));
    ASSERT_EQ (r.responses.size (), 3u);
    EXPECT_GE (r.confidence, 0.0);
    EXPECT_LE (r.confidence, 1.0);
    EXPECT_GE (r.segments, 1u);
    correct += r.label == test_->labels[i];
  }
  const double accuracy = static_cast<double> (correct) / test_->clouds.size ();
  std::cout << "held-out accuracy on box/ball/can: " << accuracy << " (" << correct << "/" << test_->clouds.size ()
            << ")\n";
  EXPECT_GE (accuracy, 0.75);
}

TEST_F (ShapeMotifHierarchyTest, SetInputCloudPathMatchesConstPath)
{
  ShapeMotifHierarchy<pcl::PointXYZ> copy;
  ASSERT_TRUE (copy.fromBytes (model_->toBytes ()));
  copy.setInputCloud (test_->clouds[0]);
  ShapeMotifResult a, b;
  ASSERT_TRUE (copy.classify (a));
  ASSERT_TRUE (model_->classify (test_->clouds[0], b));
  EXPECT_EQ (a.label, b.label);
  EXPECT_EQ (a.responses, b.responses);
}

TEST_F (ShapeMotifHierarchyTest, CandidateInAnotherFrameWithItsSensorPoseIsDescribedAsInTheCameraFrame)
{
  // A user's clustering often hands candidates over in a robot's frame. The
  // front end works in the sensor's frame (the input's sensor_origin_ and
  // sensor_orientation_), where the training scans are: the normals face the
  // sensor and the grids follow its axes. A 2.5D view moved by a rigid
  // motion together with its sensor pose is described as in the camera
  // frame up to float rounding (which moves the odd point on a cell wall into
  // the next cell, and region growing follows), and gets the same label. The
  // motion puts the view behind the frame's origin, where a sensor assumed at
  // the origin (what pcl::transformPointCloud leaves: it does not move
  // sensor_origin_) sees the surface from the back.
  SyntheticScanGenerator gen;
  Eigen::Affine3f robot = Eigen::Affine3f::Identity ();
  robot.translate (Eigen::Vector3f (0.13f, -0.41f, -1.27f));
  robot.rotate (Eigen::AngleAxisf (0.7f, Eigen::Vector3f (1.f, 2.f, -0.5f).normalized ()));
  // Largest relative change of a segment's description sum (1: other segments).
  auto change = [] (const ObjectDescription& a, const ObjectDescription& b) {
    if (a.graph.description_sums.size () != b.graph.description_sums.size ())
      return 1.0;
    double worst = 0.0;
    for (std::size_t s = 0; s < a.graph.description_sums.size (); ++s)
      worst = std::max (worst, (a.graph.description_sums[s] - b.graph.description_sums[s]).norm () /
                                   a.graph.description_sums[s].norm ());
    return worst;
  };
  std::vector<double> with_pose_change, without_pose_change;
  for (const ShapeCategory c : {ShapeCategory::BOX, ShapeCategory::BALL, ShapeCategory::CAN})
    for (int inst = 0; inst < 2; ++inst)
    {
      SyntheticScan scan;
      ASSERT_TRUE (gen.generate ({c, inst, 0}, scan));
      auto moved = std::make_shared<Cloud> ();
      for (const auto& p : *scan.cloud)
      {
        pcl::PointXYZ q;
        q.getVector3fMap () = robot * p.getVector3fMap ();
        moved->push_back (q);
      }
      ObjectDescription camera, without_pose, with_pose;
      ASSERT_TRUE (model_->describe (scan.cloud, camera));
      ASSERT_TRUE (model_->describe (moved, without_pose));
      moved->sensor_origin_.head<3> () = robot.translation ();
      moved->sensor_orientation_ = Eigen::Quaternionf (robot.rotation ());
      ASSERT_TRUE (model_->describe (moved, with_pose));
      with_pose_change.push_back (change (camera, with_pose));
      without_pose_change.push_back (change (camera, without_pose));
      // Handed back in the caller's frame: where the camera's points are, moved.
      Eigen::Vector4f c_camera, c_moved;
      pcl::compute3DCentroid (*camera.cloud, c_camera);
      pcl::compute3DCentroid (*with_pose.cloud, c_moved);
      EXPECT_LT ((c_moved.head<3> () - robot * c_camera.head<3> ()).norm (), 1e-3f) << scan.instance.description;
      ShapeMotifResult a, b;
      ASSERT_TRUE (model_->classify (scan.cloud, a));
      ASSERT_TRUE (model_->classify (moved, b));
      EXPECT_EQ (a.label, b.label) << scan.instance.description;
    }
  std::sort (with_pose_change.begin (), with_pose_change.end ());
  std::sort (without_pose_change.begin (), without_pose_change.end ());
  const double median = with_pose_change[with_pose_change.size () / 2];
  std::cout << "relative change of the segment descriptions of " << with_pose_change.size () << " moved views: median "
            << median << " with the sensor pose, at least " << without_pose_change[0] << " without\n";
  EXPECT_LT (median, 0.15);                // measured 0.08
  EXPECT_GT (without_pose_change[0], 0.3); // measured 0.48
}

TEST_F (ShapeMotifHierarchyTest, SaveLoadRoundTripGivesIdenticalResponses)
{
  const std::string path = tempPath ("roundtrip.smh");
  std::string err;
  ASSERT_TRUE (model_->save (path, &err)) << err;
  ShapeMotifHierarchy<pcl::PointXYZ> loaded;
  ASSERT_TRUE (loaded.load (path, &err)) << err;
  EXPECT_EQ (loaded.toBytes (), model_->toBytes ());
  EXPECT_EQ (loaded.getCategoryNames (), kCategories);
  for (std::size_t i = 0; i < 3; ++i)
  {
    ShapeMotifResult a, b;
    ASSERT_TRUE (model_->classify (test_->clouds[i], a));
    ASSERT_TRUE (loaded.classify (test_->clouds[i], b));
    EXPECT_EQ (a.label, b.label);
    EXPECT_EQ (a.responses, b.responses);
    EXPECT_EQ (a.confidence, b.confidence);
  }
}

TEST_F (ShapeMotifHierarchyTest, CorruptModelFilesFailCleanlyAndLeaveModelUnchanged)
{
  const std::string bytes = model_->toBytes ();
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ASSERT_TRUE (m.fromBytes (bytes));
  std::string err;
  EXPECT_FALSE (m.fromBytes (bytes.substr (0, bytes.size () / 2), &err));
  EXPECT_FALSE (err.empty ());
  std::string flipped = bytes;
  flipped[flipped.size () / 3] ^= 0x10;
  EXPECT_FALSE (m.fromBytes (flipped, &err));
  EXPECT_NE (err.find ("checksum"), std::string::npos) << err;
  EXPECT_FALSE (m.load (tempPath ("does_not_exist.smh"), &err));
  EXPECT_EQ (m.toBytes (), bytes); // unchanged by the failed loads
}

TEST_F (ShapeMotifHierarchyTest, TrainingIsDeterministicWhateverTheThreadCount)
{
  ShapeMotifHierarchy<pcl::PointXYZ> one;
  one.setNumberOfThreads (1);
  ASSERT_TRUE (one.setParameters (model_->getParameters ()));
  ASSERT_TRUE (one.setRejectionQuantile (getFamiliarityModel (*model_).rejection_quantile));
  ASSERT_TRUE (one.train (train_->clouds, train_->labels, kCategories));
  EXPECT_TRUE (one.toBytes () == model_->toBytes ()); // (bytes not printed)
  // Condensed prototypes too.
  ShapeMotifParameters p = model_->getParameters ();
  p.condense_radius = 0.08;
  ShapeMotifHierarchy<pcl::PointXYZ> c1, c2;
  c1.setNumberOfThreads (1);
  c2.setNumberOfThreads (2);
  ASSERT_TRUE (c1.setParameters (p));
  ASSERT_TRUE (c2.setParameters (p));
  ASSERT_TRUE (c1.train (train_->clouds, train_->labels, kCategories));
  ASSERT_TRUE (c2.train (train_->clouds, train_->labels, kCategories));
  const auto level1 = c1.getEnsemble ().getHierarchy (0).getLevelSize (1);
  EXPECT_LT (level1.prototypes, level1.descriptions); // the radius groups something
  EXPECT_TRUE (c1.toBytes () == c2.toBytes ());
}

TEST_F (ShapeMotifHierarchyTest, ObjectDescribedByAnotherModelGetsThisModelsWords)
{
  // Model B (another dictionary seed) classifies a description made by A:
  // B must use its own words, as if it had described the object itself, and
  // the const overload must agree with the mutable one.
  ShapeMotifHierarchy<pcl::PointXYZ> other;
  ShapeMotifParameters p = model_->getParameters ();
  p.seed = 7;
  ASSERT_TRUE (other.setParameters (p));
  ASSERT_TRUE (other.train (train_->clouds, train_->labels, kCategories));
  for (std::size_t i = 0; i < 3; ++i)
  {
    ObjectDescription by_a, by_b;
    ASSERT_TRUE (model_->describe (test_->clouds[i], by_a));
    ASSERT_TRUE (other.describe (test_->clouds[i], by_b));
    ASSERT_NE (by_a.words_dictionary, by_b.words_dictionary);
    ShapeMotifResult own, foreign, foreign_const;
    ASSERT_TRUE (other.classify (by_b, own));
    const ObjectDescription& const_a = by_a;
    ASSERT_TRUE (other.classify (const_a, foreign_const));
    EXPECT_NE (by_a.words_dictionary, by_b.words_dictionary); // const: untouched
    ASSERT_TRUE (other.classify (by_a, foreign));
    EXPECT_EQ (by_a.words_dictionary, by_b.words_dictionary); // re-assigned with B's words
    EXPECT_EQ (by_a.graph.words, by_b.graph.words);
    EXPECT_EQ (foreign.responses, own.responses);
    EXPECT_EQ (foreign_const.responses, own.responses);
    EXPECT_EQ (foreign.label, own.label);
  }
}

TEST_F (ShapeMotifHierarchyTest, ShardsWithSharedDictionaryMergeToUnion)
{
  // Shards A and B trained with the dictionary of the full model, merged,
  // equal the full data trained with that same dictionary.
  Data a, b;
  for (std::size_t i = 0; i < train_->clouds.size (); ++i)
  {
    Data& d = i % 2 ? b : a;
    d.clouds.push_back (train_->clouds[i]);
    d.labels.push_back (train_->labels[i]);
  }
  auto describeAll = [&] (const ShapeMotifHierarchy<pcl::PointXYZ>& m, const Data& d) {
    std::vector<ObjectDescription> out (d.clouds.size ());
    for (std::size_t i = 0; i < d.clouds.size (); ++i)
      EXPECT_TRUE (m.describe (d.clouds[i], out[i]));
    return out;
  };
  ShapeMotifHierarchy<pcl::PointXYZ> shard_a, shard_b, full;
  ASSERT_TRUE (shard_a.adoptDictionary (*model_));
  ASSERT_TRUE (shard_b.adoptDictionary (*model_));
  ASSERT_TRUE (full.adoptDictionary (*model_));
  auto da = describeAll (shard_a, a), db = describeAll (shard_b, b);
  ASSERT_TRUE (shard_a.trainWithCurrentDictionary (da, a.labels, kCategories));
  ASSERT_TRUE (shard_b.trainWithCurrentDictionary (db, b.labels, kCategories));
  Data ab = a;
  ab.clouds.insert (ab.clouds.end (), b.clouds.begin (), b.clouds.end ());
  ab.labels.insert (ab.labels.end (), b.labels.begin (), b.labels.end ());
  auto dab = describeAll (full, ab);
  ASSERT_TRUE (full.trainWithCurrentDictionary (dab, ab.labels, kCategories));
  std::string err;
  ASSERT_TRUE (shard_a.merge (shard_b, &err)) << err;
  EXPECT_EQ (shard_a.learnedBytes (), full.learnedBytes ());
  // The familiarity record: same objects and extents; each shard's objects
  // were left out of their shard only, so the thresholds may differ.
  EXPECT_EQ (getFamiliarityModel (shard_a).count (), getFamiliarityModel (full).count ());
  EXPECT_EQ (getFamiliarityModel (shard_a).max_extents, getFamiliarityModel (full).max_extents);
  EXPECT_EQ (getFamiliarityModel (shard_a).min_extents, getFamiliarityModel (full).min_extents);
  shard_a.setFamiliarityThreshold (0.0);
  full.setFamiliarityThreshold (0.0);
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult r1, r2;
    ASSERT_TRUE (shard_a.classify (test_->clouds[i], r1));
    ASSERT_TRUE (full.classify (test_->clouds[i], r2));
    EXPECT_EQ (r1.familiarity, r2.familiarity);
    // The hierarchies answer alike; the shape distributions' scale is the
    // shards' combined (ShapeDistributionModel::merge), not the union's, so
    // the final responses may differ a little.
    ASSERT_EQ (r1.hierarchies.size (), r2.hierarchies.size ());
    for (std::size_t h = 0; h < r1.hierarchies.size (); ++h)
      for (std::size_t y = 0; y < r1.hierarchies[h].gamma.size (); ++y)
        EXPECT_NEAR (r1.hierarchies[h].gamma[y], r2.hierarchies[h].gamma[y], 1e-12);
  }
  const auto& sa = getShapeDistributionModel (shard_a);
  EXPECT_EQ (sa.scale_objects, getShapeDistributionModel (full).scale_objects);
  EXPECT_GT (sa.scale, 0.0);
  // Incremental: A, then B's objects one by one, equals the union.
  ShapeMotifHierarchy<pcl::PointXYZ> inc;
  ASSERT_TRUE (inc.adoptDictionary (*model_));
  auto da2 = describeAll (inc, a);
  ASSERT_TRUE (inc.trainWithCurrentDictionary (da2, a.labels, kCategories));
  for (std::size_t i = 0; i < b.clouds.size (); ++i)
    ASSERT_TRUE (inc.addTrainingInstance (b.clouds[i], b.labels[i]));
  EXPECT_EQ (inc.learnedBytes (), full.learnedBytes ());
  EXPECT_EQ (getFamiliarityModel (inc).count (), getFamiliarityModel (full).count ());
  inc.setFamiliarityThreshold (0.0);
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult r1, r2;
    ASSERT_TRUE (inc.classify (test_->clouds[i], r1));
    ASSERT_TRUE (full.classify (test_->clouds[i], r2));
    ASSERT_EQ (r1.hierarchies.size (), r2.hierarchies.size ());
    for (std::size_t h = 0; h < r1.hierarchies.size (); ++h)
      for (std::size_t y = 0; y < r1.hierarchies[h].gamma.size (); ++y)
        EXPECT_NEAR (r1.hierarchies[h].gamma[y], r2.hierarchies[h].gamma[y], 1e-12);
  }
  // Different parameters (here the dictionary's seed) refuse to merge, and
  // the error names the first that differs.
  ShapeMotifHierarchy<pcl::PointXYZ> other;
  ShapeMotifParameters p = shard_b.getParameters ();
  p.seed = 99;
  ASSERT_TRUE (other.setParameters (p));
  ASSERT_TRUE (other.train (b.clouds, b.labels, kCategories));
  EXPECT_FALSE (shard_b.merge (other, &err));
  EXPECT_NE (
      err.find ("different pipeline parameters (seed " + std::to_string (shard_b.getParameters ().seed) + " and 99)"),
      std::string::npos)
      << err;
}

TEST_F (ShapeMotifHierarchyTest, UnknownCandidatesAreRejectedKnownOnesAccepted)
{
  const double threshold = model_->getFamiliarityThreshold ();
  EXPECT_GT (threshold, 0.0);
  EXPECT_LT (threshold, 1.0);
  EXPECT_EQ (getFamiliarityModel (*model_).count (), train_->clouds.size ());
  // Held-out objects of the trained categories: the correctly labelled ones stay accepted.
  int correct = 0, kept = 0;
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult r;
    ASSERT_TRUE (model_->classify (test_->clouds[i], r));
    const std::string& truth = kCategories[static_cast<std::size_t> (test_->labels[i])];
    if (r.name == truth || r.rejected_name == truth)
    {
      ++correct;
      kept += r.rejected ? 0 : 1;
    }
    EXPECT_GE (r.familiarity, 0.0);
    EXPECT_LE (r.familiarity, 1.0);
  }
  // The threshold is the 10 % quantile of 30 training objects' familiarities,
  // so a held-out known object falls below it about one time in ten: 10 of
  // the 12 are kept (11 with the absolute flatness of format-12 models,
  // whose threshold came out lower).
  EXPECT_GE (kept, 0.8 * correct);
  // What a scene pipeline hands over besides objects: rejected, the responses still given.
  SyntheticScanGenerator gen;
  for (const UnknownKind kind : {UnknownKind::NOISE_BLOB, UnknownKind::ROOM_CORNER, UnknownKind::DOME,
                                 UnknownKind::TABLE_EDGE, UnknownKind::ROD})
    for (int instance = 0; instance < 2; ++instance)
    {
      Cloud::Ptr cloud (new Cloud);
      ASSERT_TRUE (gen.generateUnknown (kind, instance, *cloud));
      ShapeMotifResult r;
      ASSERT_TRUE (model_->classify (cloud, r));
      EXPECT_TRUE (r.rejected) << unknownKindName (kind) << " familiarity " << r.familiarity;
      if (!r.rejected)
        continue;
      EXPECT_EQ (r.label, -1);
      EXPECT_EQ (r.name, "unknown");
      EXPECT_EQ (r.confidence, 0.0);
      EXPECT_EQ (r.responses.size (), kCategories.size ());
      const bool activated = std::any_of (r.responses.begin (), r.responses.end (), [] (double x) { return x > 0; });
      EXPECT_EQ (r.rejected_name.empty (), !activated);
    }
}

TEST_F (ShapeMotifHierarchyTest, FamiliarityThresholdIsStoredAndOverridable)
{
  const std::string path = tempPath ("familiarity.smh");
  ASSERT_TRUE (model_->save (path));
  ShapeMotifHierarchy<pcl::PointXYZ> loaded;
  ASSERT_TRUE (loaded.load (path));
  EXPECT_EQ (loaded.getFamiliarityThreshold (), model_->getFamiliarityThreshold ());
  EXPECT_EQ (getFamiliarityModel (loaded).histogram, getFamiliarityModel (*model_).histogram);
  EXPECT_EQ (getFamiliarityModel (loaded).max_extents, getFamiliarityModel (*model_).max_extents);
  Cloud::Ptr blob (new Cloud);
  ASSERT_TRUE (SyntheticScanGenerator ().generateUnknown (UnknownKind::ROOM_CORNER, 0, *blob));
  ShapeMotifResult r;
  ASSERT_TRUE (loaded.classify (blob, r));
  EXPECT_TRUE (r.rejected);
  loaded.setFamiliarityThreshold (0.0); // rejects nothing
  ShapeMotifResult kept;
  ASSERT_TRUE (loaded.classify (blob, kept));
  EXPECT_FALSE (kept.rejected);
  EXPECT_EQ (kept.name, r.rejected_name);
  EXPECT_EQ (kept.familiarity, r.familiarity);
  loaded.setFamiliarityThreshold (-1.0); // the learned one again
  EXPECT_EQ (loaded.getFamiliarityThreshold (), model_->getFamiliarityThreshold ());
  // The rejection quantile is a training choice, stored with the model.
  ShapeMotifHierarchy<pcl::PointXYZ> strict;
  EXPECT_FALSE (strict.setRejectionQuantile (0.7));
  ASSERT_TRUE (strict.setRejectionQuantile (0.5));
  ASSERT_TRUE (strict.train (train_->clouds, train_->labels, kCategories));
  EXPECT_GE (strict.getFamiliarityThreshold (), model_->getFamiliarityThreshold ());
  ShapeMotifModel reread;
  ASSERT_TRUE (reread.fromBytes (strict.toBytes ()));
  EXPECT_EQ (getFamiliarityModel (reread).rejection_quantile, 0.5);
  // A format-1 model (no familiarity record) loads and rejects nothing.
  ShapeMotifModel old;
  std::string err;
  ASSERT_TRUE (
      old.load (std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_format1.smh", &err))
      << err;
  EXPECT_EQ (old.getFamiliarityThreshold (), 0.0);
  EXPECT_EQ (getFamiliarityModel (old).count (), 0u);
  EXPECT_EQ (old.getParameters ().whole_object_levels, 0u);
  // A format-2 model (before whole-object motifs) loads as the paper's hierarchy.
  ShapeMotifModel two;
  ASSERT_TRUE (
      two.load (std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_format2.smh", &err))
      << err;
  EXPECT_EQ (two.getParameters ().whole_object_levels, 0u);
  EXPECT_GT (getFamiliarityModel (two).count (), 0u);
  // A condensed model keeps its radius, budget and bound through a file.
  ShapeMotifModel condensed;
  ASSERT_TRUE (condensed.load (
      std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_condensed.smh", &err))
      << err;
  EXPECT_GT (condensed.getParameters ().scatter_weight, 0.0);
  EXPECT_EQ (condensed.getParameters ().condense_radius, 0.1);
  EXPECT_EQ (condensed.getParameters ().max_prototypes, 2u);
  EXPECT_GT (condensed.getEnsemble ().getKernelErrorBound (), 0.0);
  EXPECT_EQ (two.getParameters ().condense_radius, 0.0); // older formats are exact
  EXPECT_EQ (model_->getParameters ().whole_object_levels, defaults::kWholeObjectLevels);
  // Formats 3 and 4 (before normal scatter descriptions) load with the
  // paper's mean FPFH descriptions and write their own bytes again.
  for (const char* name : {"tiny_model_format3.smh", "tiny_model_format4.smh"})
  {
    const std::string path = std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/" + name;
    ShapeMotifModel m;
    ASSERT_TRUE (m.load (path, &err)) << name << ": " << err;
    EXPECT_EQ (m.getParameters ().scatter_weight, 0.0) << name;
    std::ifstream in (path, std::ios::binary);
    const std::string bytes ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char> ());
    EXPECT_EQ (m.toBytes (), bytes) << name;
  }
}

TEST_F (ShapeMotifHierarchyTest, ScatterWeightIsStoredAndZeroKeepsThePaperFormat)
{
  // The container's format version: 4 bytes after the 8-byte magic.
  auto format = [] (const std::string& bytes) {
    return bytes.size () < 12 ? 0u : static_cast<unsigned> (static_cast<unsigned char> (bytes[8]));
  };
  EXPECT_EQ (model_->getParameters ().scatter_weight, defaults::kScatterWeight);
  const std::string bytes = model_->toBytes ();
  // The single-segment weight (and the shape distribution bound, noise-relative flatness, both guards, ...).
  EXPECT_EQ (format (bytes), 15u);
  ShapeMotifModel reread;
  ASSERT_TRUE (reread.fromBytes (bytes));
  EXPECT_EQ (reread.getParameters ().scatter_weight, defaults::kScatterWeight);
  EXPECT_EQ (reread.toBytes (), bytes);

  ShapeMotifParameters p = model_->getParameters ();
  p.scatter_weight = 0.0;
  p.category_size_familiarity = false;
  p.point_budget = 0;
  p.shape_distribution_weight = 0.0;
  p.segmentation.refinement.min_flat_border_points = 1;   // the crease guard before format 11
  p.segmentation.refinement.min_face_alignment = 0.0;     // no face guard before format 12
  p.segmentation.refinement.curvature_noise_factor = 0.0; // absolute flatness before format 13
  ShapeMotifHierarchy<pcl::PointXYZ> paper;
  ASSERT_NO_FATAL_FAILURE (trainWith (paper, p));
  const std::string paper_bytes = paper.toBytes ();
  EXPECT_EQ (format (paper_bytes), 8u);           // pooled prototypes
  EXPECT_LT (paper_bytes.size (), bytes.size ()); // 33 bins per prototype, not 36, and no shape distributions
  // Both label the held-out shapes; with the same segmentation (the paper
  // model's front end, here with the default scatter weight) the
  // descriptions differ only by the scatter bins.
  ShapeMotifParameters scatter = p;
  scatter.scatter_weight = defaults::kScatterWeight;
  ShapeMotifHierarchy<pcl::PointXYZ> scattered; // describe () needs no training
  ASSERT_TRUE (scattered.setParameters (scatter));
  ObjectDescription a, b;
  ASSERT_TRUE (scattered.describe (test_->clouds[0], a));
  ASSERT_TRUE (paper.describe (test_->clouds[0], b));
  ASSERT_EQ (a.graph.size (), b.graph.size ());
  Description da, db;
  ASSERT_TRUE (a.graph.describe ({0}, da));
  ASSERT_TRUE (b.graph.describe ({0}, db));
  EXPECT_EQ (db.tail<kScatterBins> ().cwiseAbs ().maxCoeff (), 0.0);
  EXPECT_NEAR (da.tail<kScatterBins> ().sum (), defaults::kScatterWeight, 1e-9);
  EXPECT_LT ((da.head<kFpfhBins> () - (1.0 - defaults::kScatterWeight) * db.head<kFpfhBins> ()).cwiseAbs ().maxCoeff (),
             1e-12);

  p.scatter_weight = 1.0;
  EXPECT_FALSE (paper.setParameters (p));
}

TEST (FamiliarityModel, QuantileSizeAndMerge)
{
  FamiliarityModel f;
  EXPECT_EQ (f.threshold (), 0.0);
  EXPECT_EQ (f.sizeFamiliarity (Eigen::Vector3f (5.f, 5.f, 5.f)), 1.0) << "no extents known: no size check";
  for (int i = 0; i < 100; ++i)
    f.add ((i + 0.5) / 100.0, Eigen::Vector3f (0.2f, 0.1f, 0.05f));
  EXPECT_EQ (f.count (), 100u);
  f.rejection_quantile = 0.05;
  EXPECT_NEAR (f.threshold (), 0.045, 1e-12); // the 5th smallest value's bin
  EXPECT_EQ (f.sizeFamiliarity (Eigen::Vector3f (0.2f, 0.1f, 0.05f)), 1.0);
  EXPECT_EQ (f.sizeFamiliarity (Eigen::Vector3f (0.21f, 0.105f, 0.026f)), 1.0); // within 1.1 max, min / 2
  EXPECT_LT (f.sizeFamiliarity (Eigen::Vector3f (0.5f, 0.1f, 0.05f)), 0.001);   // 2.5 x the largest
  EXPECT_LT (f.sizeFamiliarity (Eigen::Vector3f (0.2f, 0.1f, 0.01f)), 0.2);     // 5 x flatter
  EXPECT_EQ (f.min_elongation, 0.5f);
  EXPECT_EQ (f.sizeFamiliarity (Eigen::Vector3f (0.2f, 0.05f, 0.05f)), 1.0);   // half as elongated
  EXPECT_LT (f.sizeFamiliarity (Eigen::Vector3f (0.2f, 0.02f, 0.02f)), 0.001); // a rod
  FamiliarityModel g;
  for (int i = 0; i < 100; ++i)
    g.add (0.95, Eigen::Vector3f (0.4f, 0.1f, 0.05f));
  f.merge (g);
  EXPECT_EQ (f.count (), 200u);
  EXPECT_NEAR (f.threshold (), 0.095, 1e-12); // 10 of 200
  EXPECT_EQ (f.max_extents, Eigen::Vector3f (0.4f, 0.1f, 0.05f));
  EXPECT_EQ (f.min_elongation, 0.25f);
}

TEST (FamiliarityModel, SizeOfTheLabelledCategory)
{
  // Category 0: plate-sized (0.25 m), category 1: large and flat (0.6 m).
  FamiliarityModel f;
  const Eigen::Vector3f plate (0.25f, 0.2f, 0.02f), large (0.6f, 0.4f, 0.03f);
  for (std::uint64_t i = 0; i < FamiliarityModel::kMinCategoryObjects; ++i)
  {
    f.add (0.9, plate, 0, plate);
    f.add (0.9, large, 1, large);
  }
  ASSERT_EQ (f.category_extents.size (), 2u);
  EXPECT_EQ (f.category_extents[0].max, plate);
  const Eigen::Vector3f wall (0.5f, 0.3f, 0.02f); // within all training objects, twice a plate
  EXPECT_GT (f.sizeFamiliarity (wall), 0.99) << "all objects: familiar";
  EXPECT_GT (f.sizeFamiliarity (wall, 1, wall), 0.99) << "labelled large: familiar";
  EXPECT_LT (f.sizeFamiliarity (wall, 0, wall), 0.01) << "labelled plate: twice the largest plate";
  EXPECT_GT (f.sizeFamiliarity (wall, 0), 0.99) << "no central extents: no category check";
  EXPECT_GT (f.sizeFamiliarity (plate * 1.15f, 0, plate * 1.15f), 0.99) << "within 1.2 x the largest plate";
  EXPECT_GT (f.sizeFamiliarity (wall, 5, wall), 0.99) << "a category without extents: no category check";
  FamiliarityModel few;
  few.add (0.9, large); // the range of all objects covers 1.5 plates
  for (int i = 0; i < 5; ++i)
    few.add (0.9, plate, 0, plate);
  EXPECT_GT (few.sizeFamiliarity (plate * 1.5f, 0, plate * 1.5f), 0.99) << "too few plates to say";
  // Merging widens each category's range; a category only the other knows is taken over.
  FamiliarityModel g;
  g.add (0.9, wall, 0, wall);
  g.add (0.9, plate, 2, plate);
  f.merge (g);
  ASSERT_EQ (f.category_extents.size (), 3u);
  EXPECT_EQ (f.category_extents[0].max, Eigen::Vector3f (0.5f, 0.3f, 0.02f));
  EXPECT_EQ (f.category_extents[0].min, plate);
  EXPECT_EQ (f.category_extents[2].max, plate);
  EXPECT_EQ (f.category_extents[0].count, FamiliarityModel::kMinCategoryObjects + 1);
  EXPECT_GT (f.sizeFamiliarity (wall, 0, wall), 0.99);
}

TEST_F (ShapeMotifHierarchyTest, CategoryExtentsAreStoredAndOldFormatsGoWithout)
{
  const auto& fam = getFamiliarityModel (*model_);
  ASSERT_EQ (fam.category_extents.size (), kCategories.size ());
  for (const auto& e : fam.category_extents)
    EXPECT_GT (e.max[0], 0.f);
  EXPECT_TRUE (model_->getParameters ().category_size_familiarity);
  ShapeMotifModel reread;
  ASSERT_TRUE (reread.fromBytes (model_->toBytes ()));
  EXPECT_EQ (getFamiliarityModel (reread).category_extents, fam.category_extents);
  std::string err;
  const std::string path = std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_format4.smh";
  ShapeMotifModel old;
  ASSERT_TRUE (old.load (path, &err)) << err;
  EXPECT_FALSE (old.getParameters ().category_size_familiarity);
  EXPECT_TRUE (getFamiliarityModel (old).category_extents.empty ());
  // Format 5 (normal scatter, before per-category sizes) loads and writes its own bytes.
  const std::string path5 =
      std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_format5.smh";
  ShapeMotifModel five;
  ASSERT_TRUE (five.load (path5, &err)) << err;
  EXPECT_GT (five.getParameters ().scatter_weight, 0.0);
  EXPECT_FALSE (five.getParameters ().category_size_familiarity);
  std::string bytes5;
  ASSERT_TRUE (readFile (path5, bytes5));
  EXPECT_EQ (five.toBytes (), bytes5);
}

TEST_F (ShapeMotifHierarchyTest, PointBudgetIsStoredAndOldFormatsGoWithout)
{
  EXPECT_EQ (model_->getParameters ().point_budget, defaults::kPointBudget);
  ShapeMotifModel reread;
  ASSERT_TRUE (reread.fromBytes (model_->toBytes ()));
  EXPECT_EQ (reread.getParameters ().point_budget, defaults::kPointBudget);
  // Format 6 (before the point budget) loads without one and writes its own bytes.
  const std::string path6 =
      std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/tiny_model_format6.smh";
  std::string err;
  ShapeMotifModel six;
  ASSERT_TRUE (six.load (path6, &err)) << err;
  EXPECT_EQ (six.getParameters ().point_budget, 0u);
  EXPECT_TRUE (six.getParameters ().category_size_familiarity);
  std::string bytes6;
  ASSERT_TRUE (readFile (path6, bytes6));
  EXPECT_EQ (six.toBytes (), bytes6);
}

TEST_F (ShapeMotifHierarchyTest, PooledPrototypesAreFormat8AndFormat7WritesItsOwnBytes)
{
  // The corpus's tiny model as written before pooled prototypes (format 7)
  // and with them (format 8): the same model, so the same answers; each file
  // writes its own bytes again.
  const std::string dir = std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/";
  std::string err, bytes7, bytes8;
  ASSERT_TRUE (readFile (dir + "tiny_model_format7.smh", bytes7));
  ASSERT_TRUE (readFile (dir + "tiny_model_format8.smh", bytes8));
  ShapeMotifModel seven, eight;
  ASSERT_TRUE (seven.fromBytes (bytes7, &err)) << err;
  ASSERT_TRUE (eight.fromBytes (bytes8, &err)) << err;
  EXPECT_FALSE (seven.getEnsemble ().getPoolsPrototypes ());
  EXPECT_TRUE (eight.getEnsemble ().getPoolsPrototypes ());
  EXPECT_EQ (static_cast<unsigned char> (bytes7[8]), 7u);
  EXPECT_EQ (static_cast<unsigned char> (bytes8[8]), 8u);
  EXPECT_EQ (seven.toBytes (), bytes7);
  EXPECT_EQ (eight.toBytes (), bytes8);
  ShapeMotifHierarchy<pcl::PointXYZ> a, b;
  ASSERT_TRUE (a.fromBytes (bytes7, &err)) << err;
  ASSERT_TRUE (b.fromBytes (bytes8, &err)) << err;
  for (std::size_t i = 0; i < 3 && i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult ra, rb;
    ASSERT_TRUE (a.classify (test_->clouds[i], ra));
    ASSERT_TRUE (b.classify (test_->clouds[i], rb));
    EXPECT_EQ (ra.label, rb.label);
    EXPECT_EQ (ra.responses, rb.responses);
  }
}

TEST_F (ShapeMotifHierarchyTest, ShapeDistributionsAreFormat10AndWeighTheEnsemblesFlooredScores)
{
  const ShapeMotifParameters p = model_->getParameters ();
  ASSERT_GT (p.shape_distribution_weight, 0.0);
  ASSERT_GT (p.shape_distribution_floor, 0.0);
  const ShapeDistributionModel& sd = getShapeDistributionModel (*model_);
  EXPECT_EQ (sd.count (), train_->clouds.size ()); // one per training object
  EXPECT_GT (sd.scale, 0.0);
  EXPECT_EQ (sd.scale_objects, train_->clouds.size ());
  // The corpus's tiny models of formats 10 and 9 write their own bytes
  // again; format 9 (before the floor) reads with floor 0, older formats (no
  // shape distributions) with weight 0.
  const std::string dir = std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/../fuzz/corpus/model/";
  std::string bytes10, bytes9, bytes8, err;
  ASSERT_TRUE (readFile (dir + "tiny_model_format10.smh", bytes10));
  ASSERT_TRUE (readFile (dir + "tiny_model_format9.smh", bytes9));
  ASSERT_TRUE (readFile (dir + "tiny_model_format8.smh", bytes8));
  ShapeMotifModel ten, nine, eight;
  ASSERT_TRUE (ten.fromBytes (bytes10, &err)) << err;
  ASSERT_TRUE (nine.fromBytes (bytes9, &err)) << err;
  ASSERT_TRUE (eight.fromBytes (bytes8, &err)) << err;
  EXPECT_EQ (static_cast<unsigned char> (bytes10[8]), 10u);
  EXPECT_EQ (static_cast<unsigned char> (bytes9[8]), 9u);
  EXPECT_EQ (ten.toBytes (), bytes10);
  EXPECT_EQ (nine.toBytes (), bytes9);
  EXPECT_EQ (ten.getParameters ().shape_distribution_floor, defaults::kShapeDistributionFloor);
  EXPECT_EQ (nine.getParameters ().shape_distribution_floor, 0.0);
  EXPECT_GT (nine.getParameters ().shape_distribution_weight, 0.0);
  EXPECT_EQ (getShapeDistributionModel (ten).count (), 2u);
  EXPECT_EQ (getShapeDistributionModel (nine).count (), 2u);
  EXPECT_EQ (eight.getParameters ().shape_distribution_weight, 0.0);
  EXPECT_EQ (getShapeDistributionModel (eight).count (), 0u);
  // A format-9 model (its payload found by the fuzzer) whose shape
  // distribution category count is corrupt fails with an error instead of
  // allocating for it.
  std::string corrupt;
  ASSERT_TRUE (readFile (dir + "regression_shape_distribution_categories.smh", corrupt));
  EXPECT_EQ (static_cast<unsigned char> (corrupt[8]), 9u);
  ShapeMotifModel bad;
  EXPECT_FALSE (bad.fromBytes (corrupt, &err));
  EXPECT_NE (err.find ("shape distribution"), std::string::npos) << err;
  EXPECT_FALSE (bad.isTrained ());

  // The same model without the evidence: the ensemble's scores as they are.
  ShapeMotifParameters q = p;
  q.shape_distribution_weight = 0.0;
  ShapeMotifHierarchy<pcl::PointXYZ> plain;
  plain.setNumberOfThreads (2);
  ASSERT_TRUE (plain.setParameters (q));
  ASSERT_TRUE (plain.setRejectionQuantile (getFamiliarityModel (*model_).rejection_quantile));
  ASSERT_TRUE (plain.train (train_->clouds, train_->labels, kCategories));
  EXPECT_EQ (getShapeDistributionModel (plain).count (), 0u);
  // Nothing rejected here: the scores are what is compared.
  ShapeMotifHierarchy<pcl::PointXYZ> weighed;
  ASSERT_TRUE (weighed.fromBytes (model_->toBytes ()));
  weighed.setFamiliarityThreshold (0.0);
  plain.setFamiliarityThreshold (0.0);
  bool moved = false;
  int single = 0;
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ObjectDescription od, plain_od;
    ShapeMotifResult a, b;
    ASSERT_TRUE (weighed.describe (test_->clouds[i], od));
    ASSERT_TRUE (plain.describe (test_->clouds[i], plain_od));
    EXPECT_EQ (od.shape_distribution.size (), 640u);
    EXPECT_TRUE (plain_od.shape_distribution.empty ());
    ASSERT_TRUE (weighed.ShapeMotifModel::classify (od, a));
    ASSERT_TRUE (plain.ShapeMotifModel::classify (plain_od, b));
    ASSERT_GE (a.label, 0);
    ASSERT_GE (b.label, 0);
    // The evidence is Eq. 4's scores, floored, times exp(-w (d_c - min d) / s),
    // normalized; w is the single-segment weight for an object of one segment.
    ASSERT_EQ (a.segments, b.segments);
    single += a.segments == 1 ? 1 : 0;
    std::vector<double> expected = b.scores;
    sd.weigh (expected, sd.nearestDistances (od.shape_distribution),
              a.segments == 1 ? p.shape_distribution_single_segment_weight : p.shape_distribution_weight,
              p.shape_distribution_floor);
    ASSERT_EQ (a.scores.size (), expected.size ());
    for (std::size_t c = 0; c < expected.size (); ++c)
      EXPECT_NEAR (a.scores[c], expected[c], 1e-12);
    EXPECT_EQ (a.label, static_cast<int> (std::max_element (a.scores.begin (), a.scores.end ()) - a.scores.begin ()));
    EXPECT_EQ (a.responses, a.scores); // the soft responses are the final evidence
    ASSERT_EQ (a.hierarchies.size (), b.hierarchies.size ());
    for (std::size_t h = 0; h < a.hierarchies.size (); ++h)
      EXPECT_EQ (a.hierarchies[h].gamma, b.hierarchies[h].gamma); // Eq. 3 is the hierarchies' own
    moved = moved || std::abs (a.scores[static_cast<std::size_t> (a.label)] -
                               b.scores[static_cast<std::size_t> (a.label)]) > 1e-6;
  }
  EXPECT_TRUE (moved) << "the shape distributions never changed a score";
  EXPECT_GT (single, 0) << "no single-segment test object: its weight is not checked";
  q.shape_distribution_weight = -1.0;
  std::string why;
  EXPECT_FALSE (validateParameters (q, &why));
  EXPECT_NE (why.find ("shape_distribution_weight"), std::string::npos) << why;
  q.shape_distribution_weight = 1.0;
  q.shape_distribution_samples = 0;
  EXPECT_FALSE (validateParameters (q, &why));
  EXPECT_NE (why.find ("shape_distribution_samples"), std::string::npos) << why;
  q.shape_distribution_samples = p.shape_distribution_samples;
  for (const double floor : {-0.01, 1.5, std::numeric_limits<double>::quiet_NaN ()})
  {
    q.shape_distribution_floor = floor;
    EXPECT_FALSE (validateParameters (q, &why)) << floor;
    EXPECT_NE (why.find ("shape_distribution_floor"), std::string::npos) << why;
  }
  // Floor 0 with the evidence is format 9 again, read back the same.
  q.shape_distribution_floor = 0.0;
  EXPECT_TRUE (validateParameters (q, &why)) << why;
  ShapeMotifModel unfloored;
  ASSERT_TRUE (unfloored.fromBytes (nine.toBytes (), &err)) << err;
  EXPECT_EQ (unfloored.getParameters ().shape_distribution_floor, 0.0);
}

TEST_F (ShapeMotifHierarchyTest, FlatBorderRuleIsFormat11AndOlderModelsKeepTheirs)
{
  // The default crease guard needs three flat border points: format 11, or
  // 12 with the face guard, 13 with noise-relative flatness, 14 with the
  // shape distribution bound, 15 with the single-segment weight. The corpus's
  // format-10 tiny model reads with the rule of its time (any flat point) and
  // writes its own bytes again.
  ShapeMotifParameters p = model_->getParameters ();
  EXPECT_EQ (p.segmentation.refinement.min_flat_border_points, 3u);
  EXPECT_EQ (p.segmentation.refinement.min_flat_border_share, 0.0);
  p.segmentation.refinement.min_face_alignment = 0.0;
  p.segmentation.refinement.curvature_noise_factor = 0.0;
  p.shape_distribution_bound = 0.0;
  p.shape_distribution_single_segment_weight = 0.0;
  ShapeMotifHierarchy<pcl::PointXYZ> flat_rule;
  ASSERT_NO_FATAL_FAILURE (trainWith (flat_rule, p));
  ShapeMotifModel ten;
  ASSERT_NO_FATAL_FAILURE (expectCorpusModelRoundTrip ("tiny_model_format10.smh", ten));
  EXPECT_EQ (ten.getParameters ().segmentation.refinement.min_flat_border_points, 1u);
  EXPECT_EQ (ten.getParameters ().segmentation.refinement.min_flat_border_share, 0.0);

  // The format-11 model reads back the same, and the refinement the model
  // runs is the stored one.
  ShapeMotifHierarchy<pcl::PointXYZ> reread;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (flat_rule.toBytes (), 11u, reread));
  EXPECT_EQ (reread.getParameters ().segmentation.refinement.min_flat_border_points, 3u);
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult a, b;
    ASSERT_TRUE (flat_rule.classify (test_->clouds[i], a));
    ASSERT_TRUE (reread.classify (test_->clouds[i], b));
    EXPECT_EQ (a.responses, b.responses);
  }

  // Trained with the old rule (any flat point), a model is written in format 10 again.
  ShapeMotifParameters q = p;
  q.segmentation.refinement.min_flat_border_points = 1;
  ShapeMotifHierarchy<pcl::PointXYZ> any_flat;
  ASSERT_NO_FATAL_FAILURE (trainWith (any_flat, q));
  ShapeMotifModel old_read;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (any_flat.toBytes (), 10u, old_read));
  EXPECT_EQ (old_read.getParameters ().segmentation.refinement.min_flat_border_points, 1u);

  // A share outside [0, 1] is refused, naming the member.
  std::string why;
  for (const double share : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN ()})
  {
    q.segmentation.refinement.min_flat_border_share = share;
    EXPECT_FALSE (validateParameters (q, &why)) << share;
    EXPECT_NE (why.find ("min_flat_border_share"), std::string::npos) << why;
  }
  q.segmentation.refinement.min_flat_border_share = 0.5;
  EXPECT_TRUE (validateParameters (q, &why)) << why;
  // So is a merge threshold Alg. 1 would refuse (sigma lies in [0, 1]).
  q.segmentation.refinement.merge_threshold = 1.5;
  EXPECT_FALSE (validateParameters (q, &why));
  EXPECT_NE (why.find ("merge_threshold"), std::string::npos) << why;
}

TEST_F (ShapeMotifHierarchyTest, FaceGuardIsFormat12AndOlderModelsKeepTheirs)
{
  // With the face guard, absolute flatness, no shape distribution bound and
  // no single-segment weight a model is format 12, and the guard is what it runs. The corpus's format-11
  // tiny model reads without it (an alignment of 0) and writes its own bytes
  // again.
  ShapeMotifParameters p = model_->getParameters ();
  EXPECT_EQ (p.segmentation.refinement.min_face_alignment, defaults::kMinFaceAlignment);
  EXPECT_EQ (p.segmentation.refinement.min_face_points, defaults::kMinFacePoints);
  EXPECT_EQ (p.segmentation.refinement.face_planarity, defaults::kFacePlanarity);
  p.segmentation.refinement.curvature_noise_factor = 0.0;
  p.shape_distribution_bound = 0.0;
  p.shape_distribution_single_segment_weight = 0.0;
  ShapeMotifHierarchy<pcl::PointXYZ> guarded;
  ASSERT_NO_FATAL_FAILURE (trainWith (guarded, p));
  ShapeMotifHierarchy<pcl::PointXYZ> reread;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (guarded.toBytes (), 12u, reread));
  EXPECT_EQ (reread.getParameters ().segmentation.refinement.min_face_alignment, defaults::kMinFaceAlignment);

  ShapeMotifModel eleven;
  ASSERT_NO_FATAL_FAILURE (expectCorpusModelRoundTrip ("tiny_model_format11.smh", eleven));
  EXPECT_EQ (eleven.getParameters ().segmentation.refinement.min_face_alignment, 0.0);
  EXPECT_EQ (eleven.getParameters ().segmentation.refinement.min_flat_border_points, 3u);

  // A model trained with an alignment of 0 has no guard and is written in
  // format 11 (FlatBorderRuleIsFormat11AndOlderModelsKeepTheirs).
  // Out-of-range guard values are refused, naming the member.
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  expectRefusedNaming (p, "min_face_alignment", {-0.1, 1.5, nan},
                       [] (ShapeMotifParameters& q, double t) { q.segmentation.refinement.min_face_alignment = t; });
  expectRefusedNaming (p, "face_planarity", {-0.1, 1.5, nan},
                       [] (ShapeMotifParameters& q, double t) { q.segmentation.refinement.face_planarity = t; });
}

TEST_F (ShapeMotifHierarchyTest, NoiseRelativeFlatnessIsFormat13AndOlderModelsKeepTheirs)
{
  // The default refinement's flatness follows the candidate's noise: format
  // 13, read back with its factor and quantile, and what the model runs. The
  // corpus's format-12 tiny model reads with the absolute threshold alone
  // (a factor of 0) and writes its own bytes again. Without the shape
  // distribution bound (ShapeDistributionBoundIsFormat14...) and the
  // single-segment weight (SingleSegmentWeightIsFormat15...) it is format 13.
  ShapeMotifParameters p = model_->getParameters ();
  EXPECT_EQ (p.segmentation.refinement.curvature_noise_factor, defaults::kCurvatureNoiseFactor);
  EXPECT_EQ (p.segmentation.refinement.curvature_noise_quantile, defaults::kCurvatureNoiseQuantile);
  p.shape_distribution_bound = 0.0;
  p.shape_distribution_single_segment_weight = 0.0;
  ShapeMotifHierarchy<pcl::PointXYZ> unbounded;
  ASSERT_NO_FATAL_FAILURE (trainWith (unbounded, p));
  ShapeMotifHierarchy<pcl::PointXYZ> reread;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (unbounded.toBytes (), 13u, reread));
  EXPECT_EQ (reread.getParameters ().segmentation.refinement.curvature_noise_factor, defaults::kCurvatureNoiseFactor);
  EXPECT_EQ (reread.getParameters ().shape_distribution_bound, 0.0);
  for (std::size_t i = 0; i < 3 && i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult a, b;
    ASSERT_TRUE (unbounded.classify (test_->clouds[i], a));
    ASSERT_TRUE (reread.classify (test_->clouds[i], b));
    EXPECT_EQ (a.responses, b.responses);
    EXPECT_EQ (b.shape_distribution_familiarity, 1.0);
  }

  ShapeMotifModel twelve;
  ASSERT_NO_FATAL_FAILURE (expectCorpusModelRoundTrip ("tiny_model_format12.smh", twelve));
  EXPECT_EQ (twelve.getParameters ().segmentation.refinement.curvature_noise_factor, 0.0);
  EXPECT_EQ (twelve.getParameters ().segmentation.refinement.min_face_alignment, defaults::kMinFaceAlignment);

  // Out-of-range values are refused, naming the member.
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  expectRefusedNaming (p, "curvature_noise_factor", {-0.1, 1e4, nan}, [] (ShapeMotifParameters& q, double t) {
    q.segmentation.refinement.curvature_noise_factor = t;
  });
  expectRefusedNaming (p, "curvature_noise_quantile", {-0.1, 1.5, nan}, [] (ShapeMotifParameters& q, double t) {
    q.segmentation.refinement.curvature_noise_quantile = t;
  });
}

TEST_F (ShapeMotifHierarchyTest, ShapeDistributionBoundIsFormat14AndRejectsAnUnfamiliarWholeShape)
{
  // The default model bounds the shape distribution familiarity, and reads
  // back with its bound (a bound without the single-segment weight is format
  // 14: SingleSegmentWeightIsFormat15...). The corpus's format-13 tiny model
  // reads without one (a bound of 0) and writes its own bytes again.
  const ShapeMotifParameters p = model_->getParameters ();
  EXPECT_EQ (p.shape_distribution_bound, defaults::kShapeDistributionBound);
  ShapeMotifHierarchy<pcl::PointXYZ> reread;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (model_->toBytes (), 15u, reread));
  EXPECT_EQ (reread.getParameters ().shape_distribution_bound, defaults::kShapeDistributionBound);
  ShapeMotifModel thirteen;
  ASSERT_NO_FATAL_FAILURE (expectCorpusModelRoundTrip ("tiny_model_format13.smh", thirteen));
  EXPECT_EQ (thirteen.getParameters ().shape_distribution_bound, 0.0);
  EXPECT_EQ (thirteen.getParameters ().segmentation.refinement.curvature_noise_factor, defaults::kCurvatureNoiseFactor);

  // The familiarity is the product of its three parts; the shape part
  // follows the distance to the nearest training signature of the label's
  // category. The same parts with a whole shape no training object has are
  // rejected, whatever their descriptions' familiarity.
  const ShapeDistributionModel& sd = getShapeDistributionModel (*model_);
  int accepted = 0;
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ObjectDescription od;
    ShapeMotifResult r;
    ASSERT_TRUE (model_->describe (test_->clouds[i], od));
    ASSERT_TRUE (model_->ShapeMotifModel::classify (od, r));
    const std::string& name = r.rejected ? r.rejected_name : r.name;
    const auto label =
        static_cast<std::size_t> (std::find (kCategories.begin (), kCategories.end (), name) - kCategories.begin ());
    ASSERT_LT (label, kCategories.size ()) << name;
    EXPECT_EQ (r.shape_distribution_familiarity,
               sd.familiarity (sd.nearestDistances (od.shape_distribution)[label], p.shape_distribution_bound));
    EXPECT_NEAR (r.familiarity, r.description_familiarity * r.size_familiarity * r.shape_distribution_familiarity,
                 1e-12);
    if (r.rejected)
      continue;
    ++accepted;
    od.shape_distribution.assign (od.shape_distribution.size (), 1.f);
    ShapeMotifResult far;
    ASSERT_TRUE (model_->ShapeMotifModel::classify (od, far));
    EXPECT_LT (far.shape_distribution_familiarity, 1e-3);
    EXPECT_EQ (far.description_familiarity, r.description_familiarity);
    EXPECT_TRUE (far.rejected);
  }
  EXPECT_GT (accepted, 0);

  // Out-of-range bounds are refused, naming the member.
  expectRefusedNaming (p, "shape_distribution_bound", {-0.1, 1e4, std::numeric_limits<double>::quiet_NaN ()},
                       [] (ShapeMotifParameters& q, double t) { q.shape_distribution_bound = t; });
}

TEST_F (ShapeMotifHierarchyTest, SingleSegmentWeightIsFormat15AndWeighsOnlySingleSegmentObjects)
{
  // The default model weighs the shape distribution of a single-segment
  // object with a weight of its own: format 15, read back with it. The
  // corpus's format-14 tiny model reads with its shape distribution bound and
  // without the weight (0), and writes its own bytes again.
  const ShapeMotifParameters p = model_->getParameters ();
  EXPECT_EQ (p.shape_distribution_single_segment_weight, defaults::kShapeDistributionSingleSegmentWeight);
  EXPECT_NE (p.shape_distribution_single_segment_weight, p.shape_distribution_weight);
  ShapeMotifHierarchy<pcl::PointXYZ> reread;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (model_->toBytes (), 15u, reread));
  EXPECT_EQ (reread.getParameters ().shape_distribution_single_segment_weight,
             defaults::kShapeDistributionSingleSegmentWeight);
  ShapeMotifModel fourteen;
  ASSERT_NO_FATAL_FAILURE (expectCorpusModelRoundTrip ("tiny_model_format14.smh", fourteen));
  EXPECT_EQ (fourteen.getParameters ().shape_distribution_bound, defaults::kShapeDistributionBound);
  EXPECT_EQ (fourteen.getParameters ().shape_distribution_single_segment_weight, 0.0);

  // Without it the model is format 14, and only single-segment objects get
  // other scores: the ensemble and the signatures are the same.
  ShapeMotifParameters q = p;
  q.shape_distribution_single_segment_weight = 0.0;
  ShapeMotifHierarchy<pcl::PointXYZ> alike;
  ASSERT_NO_FATAL_FAILURE (trainWith (alike, q));
  ShapeMotifModel alike_read;
  ASSERT_NO_FATAL_FAILURE (expectFormatRoundTrip (alike.toBytes (), 14u, alike_read));
  EXPECT_EQ (alike_read.getParameters ().shape_distribution_single_segment_weight, 0.0);
  int single = 0, several = 0;
  bool moved = false;
  for (std::size_t i = 0; i < test_->clouds.size (); ++i)
  {
    ShapeMotifResult a, b;
    ASSERT_TRUE (model_->classify (test_->clouds[i], a));
    ASSERT_TRUE (alike.classify (test_->clouds[i], b));
    ASSERT_EQ (a.segments, b.segments);
    if (a.segments == 1)
    {
      ++single;
      moved = moved || a.scores != b.scores;
    }
    else
    {
      ++several;
      EXPECT_EQ (a.scores, b.scores) << i;
    }
  }
  EXPECT_GT (single, 0);
  EXPECT_GT (several, 0);
  EXPECT_TRUE (moved) << "the single-segment weight never changed a score";

  // Out-of-range weights are refused, naming the member.
  expectRefusedNaming (p, "shape_distribution_single_segment_weight",
                       {-0.1, 1e4, std::numeric_limits<double>::quiet_NaN ()},
                       [] (ShapeMotifParameters& q, double t) { q.shape_distribution_single_segment_weight = t; });
}

TEST (ShapeDistributionModel, NearestWeighAndMerge)
{
  ShapeDistributionModel m;
  std::vector<float> a (640, 0.f), b (640, 0.f), c (640, 0.f);
  a[0] = 1.f;
  b[1] = 1.f;
  c[0] = 0.5f;
  c[1] = 0.5f;
  EXPECT_FALSE (m.add (std::vector<float> (639, 0.f), 0)); // not 640 bins
  EXPECT_FALSE (m.add (a, -1));
  ASSERT_TRUE (m.add (a, 0));
  ASSERT_TRUE (m.add (b, 2)); // category 1 stays empty
  ASSERT_TRUE (m.add (c, 2));
  EXPECT_EQ (m.count (), 3u);
  ASSERT_EQ (m.signatures.size (), 3u);
  auto d = m.nearestDistances (a);
  ASSERT_EQ (d.size (), 3u);
  EXPECT_EQ (d[0], 0.0);
  EXPECT_TRUE (std::isinf (d[1]));
  EXPECT_DOUBLE_EQ (d[2], 1.0);     // c, not b (2.0)
  d = m.nearestDistances (c, 2, 1); // c itself left out: b
  EXPECT_DOUBLE_EQ (d[2], 1.0);
  EXPECT_DOUBLE_EQ (m.nearestDistances (b, 2, 0)[2], 1.0);
  // Stored rounded to half precision.
  std::vector<float> third (640, 0.f);
  third[5] = 1.f / 3.f;
  ASSERT_TRUE (m.add (third, 1));
  EXPECT_EQ (m.signatures[1][5], static_cast<float> (Eigen::half (1.f / 3.f)));
  EXPECT_NE (m.signatures[1][5], 1.f / 3.f);

  // Weighing: no scale, nothing changes; then exp(-w (d - min d) / s).
  std::vector<double> scores{0.5, 0.25, 0.25};
  const std::vector<double> dist{0.0, std::numeric_limits<double>::infinity (), 2.0};
  m.weigh (scores, dist, 1.0);
  EXPECT_EQ (scores, (std::vector<double>{0.5, 0.25, 0.25}));
  m.scale = 2.0;
  m.weigh (scores, dist, 1.0);
  const double f = std::exp (-1.0); // category 2: (2 - 0) / 2; category 1 (no distance) gets the worst factor
  const double z = 0.5 + 0.25 * f + 0.25 * f;
  EXPECT_NEAR (scores[0], 0.5 / z, 1e-12);
  EXPECT_NEAR (scores[1], 0.25 * f / z, 1e-12);
  EXPECT_NEAR (scores[2], 0.25 * f / z, 1e-12);
  std::vector<double> same{0.2, 0.8, 0.0};
  m.weigh (same, dist, 0.0); // weight 0: the ensemble alone
  EXPECT_EQ (same, (std::vector<double>{0.2, 0.8, 0.0}));
  // A floor: (S_c + f) / (1 + C f) before the factors, so a category the
  // ensemble gave 0 can still win on a clear shape distribution.
  std::vector<double> floored{0.0, 0.0, 1.0};
  const std::vector<double> near0{0.0, 0.0, 20.0};
  m.weigh (floored, near0, 1.0, 0.01);
  const double g = std::exp (-10.0), lift = 0.01 / 1.03, top = 1.01 / 1.03;
  const double zf = 2.0 * lift + top * g;
  EXPECT_NEAR (floored[0], lift / zf, 1e-12);
  EXPECT_NEAR (floored[1], lift / zf, 1e-12);
  EXPECT_NEAR (floored[2], top * g / zf, 1e-12);
  EXPECT_GT (floored[0], floored[2]);
  std::vector<double> unfloored{0.0, 0.0, 1.0};
  m.weigh (unfloored, near0, 1.0, 0.0); // without the floor the ensemble's veto stands
  EXPECT_EQ (unfloored[0], 0.0);
  EXPECT_NEAR (unfloored[2], 1.0, 1e-12);

  // Familiarity under a bound b: 1 up to b x scale, (b s / d)^10 beyond it.
  EXPECT_EQ (m.familiarity (6.9, 3.5), 1.0); // scale 2: up to 7
  EXPECT_NEAR (m.familiarity (7.7, 3.5), std::pow (1.1, -10.0), 1e-12);
  EXPECT_EQ (m.familiarity (std::numeric_limits<double>::infinity (), 3.5), 1.0); // no signature to compare with
  EXPECT_EQ (m.familiarity (100.0, 0.0), 1.0);                                    // no bound
  EXPECT_EQ (ShapeDistributionModel ().familiarity (100.0, 3.5), 1.0);            // no scale

  // Merge: rows appended per category, scales combined by their objects.
  m.scale_objects = 3;
  ShapeDistributionModel o;
  ASSERT_TRUE (o.add (b, 3));
  o.scale = 0.5;
  o.scale_objects = 1;
  m.merge (o);
  EXPECT_EQ (m.count (), 5u);
  ASSERT_EQ (m.signatures.size (), 4u);
  EXPECT_EQ (m.signatures[3].size (), 640u);
  EXPECT_NEAR (m.scale, std::exp ((3.0 * std::log (2.0) + std::log (0.5)) / 4.0), 1e-12);
  EXPECT_EQ (m.scale_objects, 4u);
}

TEST_F (ShapeMotifHierarchyTest, PrecomputedSegmentsAreUsed)
{
  // Label the points of a box by octant of x: two given segments.
  const auto& cloud = test_->clouds[0];
  auto labels = std::make_shared<std::vector<std::uint32_t>> ();
  for (const auto& p : *cloud)
    labels->push_back (p.x < 0.f ? 1u : 2u);
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ASSERT_TRUE (m.fromBytes (model_->toBytes ()));
  ShapeMotifParameters p = m.getParameters ();
  ObjectDescription d;
  ASSERT_TRUE (m.describe (cloud, d, nullptr, labels));
  EXPECT_LE (d.graph.size (), 2u);
  EXPECT_EQ (d.patches, 2u);
  ShapeMotifResult r;
  EXPECT_TRUE (m.classify (cloud, r, nullptr, labels));
  auto bad = std::make_shared<std::vector<std::uint32_t>> (3, 0u);
  EXPECT_FALSE (m.classify (cloud, r, nullptr, bad));
  EXPECT_EQ (r.label, -1);
}

TEST (ShapeMotifHierarchyBadInput, UntrainedEmptyNaNAndMismatches)
{
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ShapeMotifResult r;
  std::mt19937 rng (3);
  auto box = makeBox (rng);
  EXPECT_FALSE (m.classify (box, r)); // untrained
  EXPECT_EQ (r.label, -1);
  EXPECT_EQ (r.name, "unknown");
  EXPECT_FALSE (m.classify (r)); // no input
  std::string err;
  EXPECT_FALSE (m.save (tempPath ("untrained.smh"), &err));

  ObjectDescription d;
  EXPECT_FALSE (m.describe (std::make_shared<Cloud> (), d)); // empty
  auto nan = std::make_shared<Cloud> ();
  for (int i = 0; i < 100; ++i)
    nan->push_back (pcl::PointXYZ (NAN, NAN, NAN));
  EXPECT_FALSE (m.describe (nan, d)); // all NaN
  auto two = std::make_shared<Cloud> ();
  two->push_back (pcl::PointXYZ (0, 0, 1));
  two->push_back (pcl::PointXYZ (0.01f, 0, 1));
  EXPECT_FALSE (m.describe (two, d)); // fewer than 3 finite points
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> (5, 1);
  EXPECT_FALSE (m.describe (box, d, normals)); // wrong size
  EXPECT_TRUE (m.describe (box, d));           // a real candidate describes fine untrained
  EXPECT_GE (d.graph.size (), 1u);
  EXPECT_TRUE (d.graph.words.empty ());

  m.setInputCloud (box);
  auto idx = std::make_shared<pcl::Indices> (pcl::Indices{0, 1, static_cast<int> (box->size ())});
  m.setIndices (idx);
  EXPECT_FALSE (m.classify (r)); // untrained and index out of range

  ShapeMotifParameters p;
  p.description_levels = {9};
  p.dictionary_levels = 7;
  EXPECT_FALSE (m.setParameters (p));
  p = ShapeMotifParameters ();
  p.fpfh_radius = -1;
  EXPECT_FALSE (m.setParameters (p));
  // Non-finite values are never valid, whatever the range says.
  for (const double bad : {std::numeric_limits<double>::infinity (), std::numeric_limits<double>::quiet_NaN ()})
  {
    p = ShapeMotifParameters ();
    p.sigma = bad;
    std::string why;
    EXPECT_FALSE (validateParameters (p, &why));
    EXPECT_EQ (why, "sigma must be > 0");
    p = ShapeMotifParameters ();
    p.segmentation.contact_radius = static_cast<float> (bad);
    EXPECT_FALSE (validateParameters (p));
  }

  Data d2 = makeData (1, 5);
  EXPECT_FALSE (m.train (d2.clouds, {0, 1}, kCategories));    // sizes differ
  EXPECT_FALSE (m.train (d2.clouds, {0, 1, 7}, kCategories)); // label out of range
  EXPECT_FALSE (m.isTrained ());
}

TEST_F (ShapeMotifHierarchyTest, TrainTakesCloudsAsPtrOrConstPtrAlike)
{
  std::vector<Cloud::Ptr> clouds;
  for (const auto& c : train_->clouds)
    clouds.push_back (std::make_shared<Cloud> (*c));
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  m.setNumberOfThreads (2);
  ASSERT_TRUE (m.setRejectionQuantile (0.1));
  ASSERT_TRUE (m.setParameters (model_->getParameters ()));
  ASSERT_TRUE (m.train (clouds, train_->labels, kCategories));
  EXPECT_EQ (m.toBytes (), model_->toBytes ()); // model_ was trained on the same clouds as ConstPtr
}

TEST_F (ShapeMotifHierarchyTest, CategoryOrderOfTheCallerDoesNotChangeTheModel)
{
  // The suite's categories listed in another order, each label remapped to
  // its name's index in that list.
  const std::vector<std::string> reordered{"can", "box", "ball"};
  ASSERT_NE (reordered, kCategories);
  std::vector<int> labels;
  for (const int y : train_->labels)
    labels.push_back (
        static_cast<int> (std::find (reordered.begin (), reordered.end (), kCategories[static_cast<std::size_t> (y)]) -
                          reordered.begin ()));
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  m.setNumberOfThreads (2);
  ASSERT_TRUE (m.setRejectionQuantile (0.1));
  ASSERT_TRUE (m.setParameters (model_->getParameters ()));
  ASSERT_TRUE (m.train (train_->clouds, labels, reordered));
  EXPECT_EQ (m.getCategoryNames (), (std::vector<std::string>{"ball", "box", "can"}));
  EXPECT_EQ (model_->getCategoryNames (), m.getCategoryNames ());
  EXPECT_EQ (m.toBytes (), model_->toBytes ());

  // Keeping a dictionary, as shards do: the same.
  std::vector<ObjectDescription> first, second;
  for (const auto& c : train_->clouds)
  {
    first.emplace_back ();
    ASSERT_TRUE (model_->describe (c, first.back ()));
  }
  second = first;
  ShapeMotifHierarchy<pcl::PointXYZ> a, b;
  ASSERT_TRUE (a.adoptDictionary (*model_));
  ASSERT_TRUE (b.adoptDictionary (*model_));
  ASSERT_TRUE (a.trainWithCurrentDictionary (first, train_->labels, kCategories));
  ASSERT_TRUE (b.trainWithCurrentDictionary (second, labels, reordered));
  EXPECT_EQ (a.getCategoryNames (), m.getCategoryNames ());
  EXPECT_EQ (a.toBytes (), b.toBytes ());
}

TEST (ShapeMotifHierarchyBadInput, ErrorsSayWhichProblemAndHowMany)
{
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ObjectDescription d;
  std::string err;

  EXPECT_FALSE (m.describe (std::make_shared<Cloud> (), d, nullptr, nullptr, &err));
  EXPECT_EQ (err, "The object candidate is empty (0 points).");

  auto nan = std::make_shared<Cloud> ();
  for (int i = 0; i < 100; ++i)
    nan->push_back (pcl::PointXYZ (NAN, NAN, NAN));
  nan->push_back (pcl::PointXYZ (0, std::numeric_limits<float>::infinity (), 1));
  EXPECT_FALSE (m.describe (nan, d, nullptr, nullptr, &err));
  EXPECT_EQ (err, "The object candidate has no point with a finite position (101 points, all NaN or infinite).");

  auto two = std::make_shared<Cloud> (*nan);
  two->push_back (pcl::PointXYZ (0, 0, 1));
  two->push_back (pcl::PointXYZ (0.01f, 0, 1));
  EXPECT_FALSE (m.describe (two, d, nullptr, nullptr, &err));
  EXPECT_EQ (err, "The object candidate has only 2 points with a finite position (of 103 points); at least 3 are "
                  "needed.");

  // Four points in one voxel: one point remains after the grid.
  auto one_voxel = std::make_shared<Cloud> ();
  for (int i = 0; i < 4; ++i)
    one_voxel->push_back (pcl::PointXYZ (0.0021f, 0.0021f, 1.0021f));
  EXPECT_FALSE (m.describe (one_voxel, d, nullptr, nullptr, &err));
  EXPECT_EQ (err, "Only 1 point of the object candidate remains after the 0.0050 m voxel grid (of 4 points with a "
                  "finite position); at least 3 are needed.");

  // Points 10 cm apart: none has a neighbour within the normal radius.
  auto sparse = std::make_shared<Cloud> ();
  for (int i = 0; i < 20; ++i)
    sparse->push_back (pcl::PointXYZ (0.1f * static_cast<float> (i), 0, 1));
  EXPECT_FALSE (m.describe (sparse, d, nullptr, nullptr, &err));
  EXPECT_EQ (err, "No point of the object candidate has a finite normal (20 points after the voxel grid, normal "
                  "radius 0.0150 m).");

  std::mt19937 rng (3);
  const auto box = makeBox (rng);
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> (5, 1);
  EXPECT_FALSE (m.describe (box, d, normals, nullptr, &err));
  EXPECT_EQ (err, "5 normals given for " + std::to_string (box->size ()) + " points.");

  // The same box in millimetres: about 100 to 200 units across.
  auto millimetres = std::make_shared<Cloud> (*box);
  for (auto& p : *millimetres)
    p.getVector3fMap () *= 1000.f;
  EXPECT_FALSE (m.describe (millimetres, d, nullptr, nullptr, &err));
  EXPECT_EQ (err.rfind ("The object candidate is ", 0), 0u) << err;
  EXPECT_NE (err.find (" m across (its bounding box's largest side); pcl_shape_motif works in metres and object "
                       "candidates are at most 10 m across -- is the cloud in millimetres?"),
             std::string::npos)
      << err;
  EXPECT_FALSE (ShapeMotifModel::checkCandidateExtent (*millimetres));
  EXPECT_TRUE (ShapeMotifModel::checkCandidateExtent (*box));
  EXPECT_TRUE (m.describe (box, d, nullptr, nullptr, &err)); // a real candidate still describes
  // Exactly at the bound is fine; a bit more is not.
  auto line = std::make_shared<Cloud> ();
  line->push_back (pcl::PointXYZ (0, 0, 1));
  line->push_back (pcl::PointXYZ (ShapeMotifModel::kMaxCandidateExtent, 0, 1));
  EXPECT_TRUE (ShapeMotifModel::checkCandidateExtent (*line));
  line->push_back (pcl::PointXYZ (0, 0, 1.f + 1.05f * ShapeMotifModel::kMaxCandidateExtent));
  EXPECT_FALSE (ShapeMotifModel::checkCandidateExtent (*line, &err));
  EXPECT_EQ (err.rfind ("The object candidate is 10.5 m across", 0), 0u) << err;
}

TEST_F (ShapeMotifHierarchyTest, ClassifyGivesTheSameErrorsAsDescribe)
{
  std::mt19937 rng (4);
  auto millimetres = makeBox (rng);
  for (auto& p : *millimetres)
    p.getVector3fMap () *= 1000.f;
  ShapeMotifResult r;
  std::string err, described;
  ObjectDescription d;
  EXPECT_FALSE (model_->describe (millimetres, d, nullptr, nullptr, &described));
  EXPECT_FALSE (model_->classify (millimetres, r, nullptr, nullptr, &err));
  EXPECT_EQ (err, described);
  EXPECT_NE (err.find ("is the cloud in millimetres?"), std::string::npos) << err;
  EXPECT_EQ (r.label, -1);

  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ASSERT_TRUE (m.fromBytes (model_->toBytes ()));
  m.setInputCloud (millimetres);
  err.clear ();
  EXPECT_FALSE (m.classify (r, &err));
  EXPECT_EQ (err, described);
  m.setInputCloud (std::make_shared<Cloud> ());
  EXPECT_FALSE (m.classify (r, &err));
  EXPECT_EQ (err, "The object candidate is empty (0 points).");

  ShapeMotifHierarchy<pcl::PointXYZ> untrained;
  EXPECT_FALSE (untrained.classify (millimetres, r, nullptr, nullptr, &err));
  EXPECT_EQ (err, "The model is not trained (train or load one).");
}

TEST (ShapeMotifHierarchyFrontEnd, UndescribedSegmentsLeaveBothGraphsAlike)
{
  // A lone point far from the object is a given segment of its own with no
  // normal, hence no described point: it must leave the segment graph and
  // the object graph alike, and literal unions must still describe the
  // remaining segments as if it had never been there.
  std::mt19937 rng (5);
  const auto box = makeBox (rng);
  auto with_lone = std::make_shared<Cloud> ();
  with_lone->push_back (pcl::PointXYZ (3.f, 3.f, 3.f));
  auto labels = std::make_shared<std::vector<std::uint32_t>> (1, 0u);
  auto plain_labels = std::make_shared<std::vector<std::uint32_t>> ();
  for (const auto& p : *box)
  {
    with_lone->push_back (p);
    labels->push_back (p.x < 0.f ? 1u : 2u);
    plain_labels->push_back (p.x < 0.f ? 1u : 2u);
  }
  ShapeMotifParameters params;
  params.literal_unions = true;
  params.refine_given_segments = false;
  ShapeMotifHierarchy<pcl::PointXYZ> m;
  ASSERT_TRUE (m.setParameters (params));
  ObjectDescription with, without;
  ASSERT_TRUE (m.describe (with_lone, with, nullptr, labels));
  ASSERT_TRUE (m.describe (box, without, nullptr, plain_labels));
  EXPECT_EQ (with.patches, 3u);
  ASSERT_EQ (with.graph.size (), 2u);
  ASSERT_EQ (with.segments.size (), 2u);
  EXPECT_EQ (with.graph.adjacency, with.segments.adjacencyLists ());
  EXPECT_EQ (with.graph.adjacency, without.graph.adjacency);
  EXPECT_EQ (with.segments.numEdges (), without.segments.numEdges ());
  EXPECT_EQ (with.graph.point_counts, without.graph.point_counts);
  for (const std::vector<std::uint32_t> set : {std::vector<std::uint32_t>{0}, {1}, {0, 1}})
  {
    Description a, b;
    ASSERT_TRUE (with.graph.describe (set, a));
    ASSERT_TRUE (without.graph.describe (set, b));
    EXPECT_LT ((a - b).cwiseAbs ().maxCoeff (), 1e-9);
  }
  Description d;
  EXPECT_FALSE (with.graph.describe ({2}, d));
}
