// vfh_nn, esf_nn, sac_primitives on generated 2.5D shapes; fpfh_nn,
// vocabulary_tree on synthetic description sets.

#include <gtest/gtest.h>

#include <pcl_shape_motif/evaluation/baselines.h>

#include "common/test_shapes.h"

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

using namespace pcl::shape_motif;
using namespace pcl::shape_motif::evaluation;

namespace
{
using test::Cloud;
using test::makeSampledObject;

struct ShapeData
{
  std::shared_ptr<CloudPool> clouds = std::make_shared<CloudPool> ();
  std::vector<std::size_t> labels;
};

ShapeData
makeShapes (int per_class, unsigned seed)
{
  std::mt19937 rng (seed);
  ShapeData d;
  for (int shape = 0; shape < 2; ++shape)
    for (int i = 0; i < per_class; ++i)
    {
      d.clouds->push_back (makeSampledObject (shape, rng));
      d.labels.push_back (shape);
    }
  return d;
}

double
evaluateError (Method& m, const std::vector<std::size_t>& labels, std::size_t nc, MethodResult& res)
{
  EvaluationSetup setup;
  setup.labels = labels;
  setup.num_categories = nc;
  EXPECT_TRUE (makeStratifiedSplits (labels, nc, 0.25, 2, 11, setup.splits));
  std::string error;
  EXPECT_TRUE (runEvaluation (m, setup, res, &error)) << error;
  return res.error_mean;
}
} // namespace

TEST (GlobalBaselines, VfhAndEsfSeparateSpheresFromBoxes)
{
  const ShapeData d = makeShapes (16, 5);
  for (auto kind : {GlobalDescriptorNN::Descriptor::VFH, GlobalDescriptorNN::Descriptor::ESF})
  {
    GlobalDescriptorNN m (kind, d.clouds);
    MethodResult res;
    const double err = evaluateError (m, d.labels, 2, res);
    EXPECT_LT (err, 0.2) << m.getName () << " (chance: 0.5)";
    EXPECT_EQ (res.confusion.getTotal (), 2u * 8u);
    EXPECT_GT (res.seconds_per_object, 0.0);
  }
}

TEST (GlobalBaselines, EsfIsDeterministicAndSeeded)
{
  std::mt19937 rng (1);
  const Cloud::Ptr c = makeSampledObject (1, rng);
  Eigen::VectorXf a, b, other;
  std::string error;
  ASSERT_TRUE (computeEsfSignature (*c, a, 42, &error)) << error;
  ASSERT_EQ (a.size (), 640);
  // PCL's own ESF reseeds from time(): make sure a second passes in between.
  std::this_thread::sleep_for (std::chrono::milliseconds (1100));
  ASSERT_TRUE (computeEsfSignature (*c, b, 42));
  EXPECT_EQ ((a - b).cwiseAbs ().maxCoeff (), 0.0f);
  ASSERT_TRUE (computeEsfSignature (*c, other, 43));
  EXPECT_GT ((a - other).cwiseAbs ().maxCoeff (), 0.0f);
  EXPECT_NEAR (a.sum (), 1.0f, 1e-3f);
}

TEST (GlobalBaselines, DegenerateCloudsFailInsteadOfHanging)
{
  Eigen::VectorXf s;
  std::string error;
  // Coincident points: no triangle at all (PCL's ESF would loop forever).
  Cloud same;
  for (int i = 0; i < 200; ++i)
    same.push_back (pcl::PointXYZ (0.1f, 0.2f, 1.0f));
  const auto t0 = std::chrono::steady_clock::now ();
  EXPECT_FALSE (computeEsfSignature (same, s, 42, &error));
  EXPECT_EQ (s.size (), 0);
  // Collinear points: finishes (PCL's float Heron test lets some through).
  Cloud line;
  for (int i = 0; i < 200; ++i)
    line.push_back (pcl::PointXYZ (0.001f * i, 0.0f, 1.0f));
  computeEsfSignature (line, s, 42, &error);
  EXPECT_LT (std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count (), 20.0);
  Cloud two;
  two.push_back (pcl::PointXYZ (0, 0, 1));
  two.push_back (pcl::PointXYZ (0, 1, 1));
  EXPECT_FALSE (computeEsfSignature (two, s, 42, &error));
  EXPECT_FALSE (computeVfhSignature (two, s, 10, &error));
  EXPECT_FALSE (error.empty ());
  Cloud nan_cloud;
  for (int i = 0; i < 10; ++i)
    nan_cloud.push_back (pcl::PointXYZ (std::nanf (""), 0, 1));
  EXPECT_FALSE (computeVfhSignature (nan_cloud, s, 10, &error));
  // A method whose test object has no descriptor rejects it (scores false).
  auto pool = std::make_shared<CloudPool> ();
  std::mt19937 rng (2);
  pool->push_back (makeSampledObject (0, rng));
  pool->push_back (makeSampledObject (1, rng));
  pool->push_back (two.makeShared ());
  GlobalDescriptorNN m (GlobalDescriptorNN::Descriptor::VFH, pool);
  ASSERT_TRUE (m.prepare ({0, 1, 2}, &error));
  ASSERT_TRUE (m.train ({0, 1}, {0, 1}, 2, &error)) << error;
  Eigen::VectorXd scores;
  EXPECT_TRUE (m.score (0, scores));
  EXPECT_EQ (argmaxScore (scores), 0);
  EXPECT_FALSE (m.score (2, scores));
}

namespace
{
/// Synthetic description sets: 3 categories; every category mixes segments
/// of 3 prototypes, one of them shared with the next category, so single
/// segments are ambiguous but sets are not.
std::shared_ptr<DescriptionPool>
makeDescriptionSets (int per_class, unsigned seed, std::vector<std::size_t>& labels)
{
  std::mt19937 rng (seed);
  std::uniform_real_distribution<double> u (0.0, 1.0);
  std::vector<Description> protos (6);
  for (auto& p : protos)
  {
    for (int i = 0; i < p.size (); ++i)
      p[i] = std::pow (u (rng), 3.0);
    p /= p.sum ();
  }
  auto pool = std::make_shared<DescriptionPool> ();
  labels.clear ();
  for (int c = 0; c < 3; ++c)
    for (int o = 0; o < per_class; ++o)
    {
      DescriptionSet set;
      const int segments = 6 + static_cast<int> (u (rng) * 8);
      for (int s = 0; s < segments; ++s)
      {
        const double r = u (rng);
        const int proto = r < 0.4 ? 2 * c : r < 0.8 ? 2 * c + 1 : (2 * c + 2) % 6;
        Description d = protos[proto];
        for (int i = 0; i < d.size (); ++i)
          d[i] = std::max (0.0, d[i] + 0.01 * (u (rng) - 0.5));
        set.push_back (d / d.sum ());
      }
      pool->push_back (set);
      labels.push_back (c);
    }
  return pool;
}
} // namespace

TEST (DescriptionBaselines, FpfhNNAndVocabularyTreeWellAboveChance)
{
  std::vector<std::size_t> labels;
  auto pool = makeDescriptionSets (24, 4, labels);
  FpfhNN fpfh (pool);
  MethodResult r1;
  EXPECT_LT (evaluateError (fpfh, labels, 3, r1), 0.2) << "fpfh_nn (chance 0.67)";
  VocabularyTreeMethod vt (pool);
  MethodResult r2;
  EXPECT_LT (evaluateError (vt, labels, 3, r2), 0.2) << "vocabulary_tree (chance 0.67)";
  EXPECT_GT (vt.getTree ().getNumNodes (), 8u);
  EXPECT_LE (vt.getTree ().getNumLeaves (), 262144u); // 8^6
}

TEST (DescriptionBaselines, VocabularyTreeDeterministicAndSelfNearest)
{
  std::vector<std::size_t> labels;
  auto pool = makeDescriptionSets (10, 9, labels);
  std::vector<const DescriptionSet*> db;
  for (const auto& s : *pool)
    db.push_back (&s);
  VocabularyTree a, b;
  VocabularyTree::Parameters p;
  std::string error;
  ASSERT_TRUE (a.build (db, p, &error)) << error;
  ASSERT_TRUE (b.build (db, p, &error));
  EXPECT_EQ (a.getNumNodes (), b.getNumNodes ());
  std::vector<double> da, dbv;
  for (std::size_t q = 0; q < pool->size (); q += 7)
  {
    ASSERT_TRUE (a.queryDistances ((*pool)[q], da));
    ASSERT_TRUE (b.queryDistances ((*pool)[q], dbv));
    EXPECT_EQ (da, dbv);
    EXPECT_NEAR (da[q], 0.0, 1e-12);
    for (double d : da)
    {
      EXPECT_GE (d, -1e-12);
      EXPECT_LE (d, 2.0 + 1e-12);
    }
  }
  // Bad input.
  VocabularyTree empty;
  EXPECT_FALSE (empty.build ({}, p, &error));
  DescriptionSet none;
  EXPECT_FALSE (a.queryDistances (none, da));
  p.branching = 1;
  EXPECT_FALSE (empty.build (db, p, &error));
}

TEST (DescriptionBaselines, EmptyDescriptionSets)
{
  auto pool = std::make_shared<DescriptionPool> (3);
  (*pool)[0].push_back (Description::Constant (1.0 / 33));
  FpfhNN m (pool);
  std::string error;
  ASSERT_TRUE (m.train ({0, 1}, {0, 1}, 2, &error)) << error;
  Eigen::VectorXd s;
  EXPECT_FALSE (m.score (2, s));
  (*pool)[2].push_back (Description::Constant (1.0 / 33));
  ASSERT_TRUE (m.score (2, s));
  EXPECT_EQ (argmaxScore (s), 0);
  EXPECT_TRUE (std::isinf (s[1])); // category 1 has no training descriptions
  FpfhNN none (std::make_shared<DescriptionPool> (2));
  EXPECT_FALSE (none.train ({0, 1}, {0, 1}, 2, &error));
}

// ---------------------------------------------------------------- sac_primitives

namespace
{
/// 2.5D views of a ball, a box and a can (test/common/test_shapes.h), noise
/// 1 mm; \a per_class of each, labels in \a categories order ball, box, can.
struct PrimitiveData
{
  std::shared_ptr<CloudPool> clouds = std::make_shared<CloudPool> ();
  std::vector<std::size_t> labels;
};

PrimitiveData
makePrimitives (int per_class, unsigned seed)
{
  std::mt19937 rng (seed);
  PrimitiveData d;
  for (int i = 0; i < per_class; ++i)
  {
    d.clouds->push_back (test::makeBall (rng));
    d.labels.push_back (0);
    d.clouds->push_back (test::makeBox (rng));
    d.labels.push_back (1);
    d.clouds->push_back (test::makeCylinderSide (rng));
    d.labels.push_back (2);
  }
  return d;
}

std::vector<std::size_t>
allObjects (const CloudPool& pool)
{
  std::vector<std::size_t> ids (pool.size ());
  for (std::size_t i = 0; i < ids.size (); ++i)
    ids[i] = i;
  return ids;
}

const std::vector<std::string> kPrimitiveCategories = {"ball", "box", "can"};
} // namespace

TEST (SacPrimitives, LabelsBallBoxAndCylinderSide)
{
  const PrimitiveData d = makePrimitives (4, 3);
  SacPrimitives m (d.clouds, kPrimitiveCategories);
  std::string error;
  ASSERT_TRUE (m.prepare (allObjects (*d.clouds), &error)) << error;
  // t_box below the default: two planes cover only 60-70 % of a box with
  // three visible faces.
  m.setThresholds (0.95, 0.5);
  for (std::size_t o = 0; o < d.clouds->size (); ++o)
  {
    const SacPrimitiveFeatures* f = m.getFeatures (o);
    ASSERT_NE (f, nullptr) << o;
    EXPECT_EQ (m.classify (*f), static_cast<int> (d.labels[o]))
        << "object " << o << " (" << kPrimitiveCategories[d.labels[o]] << "): f_s " << f->sphere << " f_c "
        << f->cylinder << " f_p1 " << f->plane1 << " f_p2 " << f->plane2 << " points " << f->points;
    if (d.labels[o] == 2)
      EXPECT_GT (f->cylinder, 0.9) << o;
  }
  // Balls and cylinder sides are right with the default thresholds too.
  m.setThresholds (SacPrimitives::kDefaultBallThreshold, SacPrimitives::kDefaultBoxThreshold);
  for (std::size_t o = 0; o < d.clouds->size (); ++o)
    if (d.labels[o] != 1)
      EXPECT_EQ (m.classify (*m.getFeatures (o)), static_cast<int> (d.labels[o])) << o;
  // Through the Method interface (no training objects: the defaults): the
  // answer scores 1, the other primitives their fit fraction - 1.
  ASSERT_TRUE (m.train ({}, {}, 3, &error)) << error;
  Eigen::VectorXd s;
  ASSERT_TRUE (m.score (0, s));
  ASSERT_EQ (s.size (), 3);
  EXPECT_EQ (argmaxScore (s), 0);
  EXPECT_EQ (s[0], 1.0);
  EXPECT_LE (s[1], 0.0);
  EXPECT_LE (s[2], 0.0);
  ASSERT_TRUE (m.score (2, s));
  EXPECT_EQ (argmaxScore (s), 2);
}

TEST (SacPrimitives, LearnedThresholdsSeparateTheTrainingSet)
{
  // 3 mm more noise pulls the balls' sphere fraction (about 0.8) and the
  // boxes' two-plane fraction (0.4-0.75) below the defaults, so
  // t_ball = 0.95, t_box = 0.85 call everything can; learned thresholds
  // must separate the set again.
  PrimitiveData d = makePrimitives (5, 8);
  std::mt19937 rng (4);
  std::normal_distribution<float> noise (0.f, 0.003f);
  for (auto& c : *d.clouds)
  {
    auto noisy = std::make_shared<Cloud> (*c);
    for (auto& q : *noisy)
    {
      q.x += noise (rng);
      q.y += noise (rng);
      q.z += noise (rng);
    }
    c = noisy;
  }
  SacPrimitives m (d.clouds, kPrimitiveCategories);
  std::string error;
  ASSERT_TRUE (m.prepare (allObjects (*d.clouds), &error)) << error;
  auto accuracy = [&] () {
    std::size_t right = 0;
    for (std::size_t o = 0; o < d.clouds->size (); ++o)
      right += m.getFeatures (o) && m.classify (*m.getFeatures (o)) == static_cast<int> (d.labels[o]) ? 1 : 0;
    return static_cast<double> (right) / static_cast<double> (d.clouds->size ());
  };
  const double default_accuracy = accuracy ();
  ASSERT_TRUE (m.train (allObjects (*d.clouds), d.labels, 3, &error)) << error;
  const double learned_accuracy = accuracy ();
  EXPECT_LT (default_accuracy, 0.7);
  EXPECT_EQ (learned_accuracy, 1.0) << "t_ball " << m.getBallThreshold () << " t_box " << m.getBoxThreshold ();
  EXPECT_GE (m.getBallThreshold (), 0.1);
  EXPECT_LE (m.getBallThreshold (), 0.99);
  EXPECT_GE (m.getBoxThreshold (), 0.1);
  EXPECT_LE (m.getBoxThreshold (), 0.99);
  // Training again forgets the previous thresholds: the same result.
  const double t_ball = m.getBallThreshold (), t_box = m.getBoxThreshold ();
  m.setThresholds (0.5, 0.5);
  ASSERT_TRUE (m.train (allObjects (*d.clouds), d.labels, 3, &error));
  EXPECT_EQ (m.getBallThreshold (), t_ball);
  EXPECT_EQ (m.getBoxThreshold (), t_box);
  // Without training objects of the answerable categories: the defaults.
  ASSERT_TRUE (m.train ({}, {}, 3, &error));
  EXPECT_EQ (m.getBallThreshold (), SacPrimitives::kDefaultBallThreshold);
  EXPECT_EQ (m.getBoxThreshold (), SacPrimitives::kDefaultBoxThreshold);
}

TEST (SacPrimitives, DeterministicAcrossRunsAndThreads)
{
  const PrimitiveData d = makePrimitives (3, 5);
  EvaluationSetup setup;
  setup.labels = d.labels;
  setup.num_categories = 3;
  ASSERT_TRUE (makeStratifiedSplits (d.labels, 3, 0.34, 2, 7, setup.splits));
  std::vector<MethodResult> results;
  for (int threads : {1, 2, 1})
  {
    SacPrimitives m (d.clouds, kPrimitiveCategories);
    m.setNumberOfThreads (threads);
    MethodResult res;
    std::string error;
    ASSERT_TRUE (runEvaluation (m, setup, res, &error)) << error;
    results.push_back (std::move (res));
  }
  for (std::size_t k = 1; k < results.size (); ++k)
  {
    ASSERT_EQ (results[k].records.size (), results[0].records.size ());
    for (std::size_t i = 0; i < results[0].records.size (); ++i)
    {
      EXPECT_EQ (results[k].records[i].predicted, results[0].records[i].predicted);
      ASSERT_EQ (results[k].records[i].scores.size (), results[0].records[i].scores.size ());
      EXPECT_TRUE (results[k].records[i].scores == results[0].records[i].scores);
    }
  }
  SacPrimitiveFeatures a, b;
  ASSERT_TRUE (computeSacPrimitiveFeatures (*(*d.clouds)[1], a));
  ASSERT_TRUE (computeSacPrimitiveFeatures (*(*d.clouds)[1], b));
  EXPECT_EQ (a.sphere, b.sphere);
  EXPECT_EQ (a.cylinder, b.cylinder);
  EXPECT_EQ (a.plane1, b.plane1);
  EXPECT_EQ (a.plane2, b.plane2);
}

TEST (SacPrimitives, BadInputAndMissingCategories)
{
  SacPrimitiveFeatures f;
  std::string error;
  Cloud empty, few, same, line, nan_cloud;
  EXPECT_FALSE (computeSacPrimitiveFeatures (empty, f, SacPrimitiveParameters (), &error));
  EXPECT_FALSE (error.empty ());
  for (int i = 0; i < 5; ++i)
    few.push_back (pcl::PointXYZ (0.01f * i, 0.0f, 1.0f));
  EXPECT_FALSE (computeSacPrimitiveFeatures (few, f));
  // Coincident points: one voxel.
  for (int i = 0; i < 200; ++i)
    same.push_back (pcl::PointXYZ (0.1f, 0.2f, 1.0f));
  EXPECT_FALSE (computeSacPrimitiveFeatures (same, f));
  for (int i = 0; i < 50; ++i)
    nan_cloud.push_back (pcl::PointXYZ (std::nanf (""), 0, 1));
  EXPECT_FALSE (computeSacPrimitiveFeatures (nan_cloud, f));
  // Collinear points: no sphere, plane or cylinder, but no crash either.
  for (int i = 0; i < 200; ++i)
    line.push_back (pcl::PointXYZ (0.006f * i, 0.0f, 1.0f));
  computeSacPrimitiveFeatures (line, f);

  // An object without features is rejected; categories other than ball,
  // box and can always get -infinity.
  auto pool = std::make_shared<CloudPool> ();
  std::mt19937 rng (6);
  pool->push_back (test::makeBox (rng));
  pool->push_back (few.makeShared ());
  pool->push_back (line.makeShared ());
  SacPrimitives m (pool, {"teddy", "box", "can"});
  ASSERT_TRUE (m.canAnswerAny ());
  ASSERT_TRUE (m.prepare ({0, 1, 2}, &error)) << error;
  ASSERT_TRUE (m.train ({0, 1, 2}, {1, 0, 2}, 3, &error)) << error;
  Eigen::VectorXd s;
  ASSERT_TRUE (m.score (0, s));
  EXPECT_TRUE (std::isinf (s[0]) && s[0] < 0);
  EXPECT_EQ (argmaxScore (s), 1);
  EXPECT_FALSE (m.score (1, s));
  EXPECT_FALSE (m.train ({0}, {0}, 2, &error)); // 2 categories, 3 names
  SacPrimitives none (pool, {"teddy", "plate"});
  EXPECT_FALSE (none.canAnswerAny ());
  EXPECT_FALSE (none.train ({0}, {0}, 2, &error));
  // Only box and can: the ball rule is skipped, the box one decides.
  SacPrimitives box_only (pool, {"box"});
  ASSERT_TRUE (box_only.prepare ({0}, &error));
  ASSERT_TRUE (box_only.train ({0}, {0}, 1, &error));
  ASSERT_TRUE (box_only.score (0, s));
  EXPECT_EQ (argmaxScore (s), 0);
}
