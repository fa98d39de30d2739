// vfh_nn, esf_nn on generated 2.5D shapes; fpfh_nn, vocabulary_tree on
// synthetic description sets.

#include <gtest/gtest.h>

#include <pcl_shape_motif/evaluation/baselines.h>

#include "synthetic_shapes.h"

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <random>
#include <thread>

using namespace pcl::shape_motif;
using namespace pcl::shape_motif::evaluation;

namespace
{
using shape_motif_test::Cloud;
using shape_motif_test::makeObject;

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
      d.clouds->push_back (makeObject (shape, rng));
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
  const Cloud::Ptr c = makeObject (1, rng);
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
  pool->push_back (makeObject (0, rng));
  pool->push_back (makeObject (1, rng));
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
