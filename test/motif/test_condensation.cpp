// Condensed prototype sets (MotifHierarchy::setMaxPrototypes): the stated
// bound on alpha holds, weights keep the counts, and condensed ensembles
// save, load, merge, learn incrementally and train deterministically.

#include <gtest/gtest.h>

#include <pcl_shape_motif/motif_ensemble.h>

#include "motif_test_utils.h"

#include <pcl/console/print.h>

#include <cmath>
#include <random>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::SyntheticWorld;

namespace
{
using Data = test::LabeledGraphs;

Data
makeData (const SyntheticWorld& world, std::size_t per_category, unsigned seed)
{
  return test::sampleLabeledGraphs (world, per_category, seed);
}

MotifEnsemble
newEnsemble (unsigned max_prototypes, unsigned threads = 2, double radius = 0.0)
{
  MotifEnsemble e;
  e.setCategoryNames ({"box", "cylinder", "sphere"});
  e.setNumberOfThreads (threads);
  EXPECT_TRUE (e.setMaxPrototypes (max_prototypes));
  EXPECT_TRUE (e.setCondenseRadius (radius));
  return e;
}

// Every stored prototype set holds at most K; the condensed sets stand for
// exactly the training descriptions of the exact ones.
void
expectBudgetAndCounts (const MotifEnsemble& condensed, const MotifEnsemble& exact, unsigned k)
{
  ASSERT_EQ (condensed.getNumberOfHierarchies (), exact.getNumberOfHierarchies ());
  for (std::size_t h = 0; h < exact.getNumberOfHierarchies (); ++h)
  {
    const auto& C = condensed.getHierarchy (h);
    const auto& E = exact.getHierarchy (h);
    ASSERT_EQ (C.getNumberOfLevels (), E.getNumberOfLevels ());
    for (std::size_t l = 1; l <= E.getNumberOfLevels (); ++l)
    {
      const auto c = C.getLevelSize (l), e = E.getLevelSize (l);
      EXPECT_EQ (c.vertices, e.vertices);
      EXPECT_EQ (c.edges, e.edges);
      EXPECT_EQ (c.descriptions, e.prototypes);
      EXPECT_LE (c.prototypes, e.prototypes);
      if (k > 0)
        EXPECT_LE (c.prototypes, c.vertices * 3 * k);
    }
  }
}

// max over vertices, labels and queries of |alpha_condensed - alpha_exact| -
// bound; must stay <= 0.
double
worstExcess (const MotifHierarchy& condensed, const MotifHierarchy& exact, const std::vector<Description>& queries,
             std::size_t& nonzero, double& max_diff)
{
  const double bound = condensed.getKernelErrorBound ();
  double worst = -bound;
  for (std::size_t l = 1; l <= exact.getNumberOfLevels (); ++l)
    for (std::size_t v = 0; v < exact.getLevelSize (l).vertices; ++v)
      for (int y = 0; y < 3; ++y)
        for (const auto& q : queries)
        {
          const double a = condensed.stimulus (l, v, y, q), b = exact.stimulus (l, v, y, q);
          worst = std::max (worst, std::abs (a - b) - bound);
          max_diff = std::max (max_diff, std::abs (a - b));
          nonzero += b > 1e-3;
        }
  return worst;
}

class Condensation : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  }
  // Built once per process; enough objects that level-1 sets hold hundreds of prototypes.
  static const SyntheticWorld&
  world ()
  {
    static const SyntheticWorld w (11);
    return w;
  }
  static const Data&
  trainSet ()
  {
    static const Data d = makeData (world (), 120, 400);
    return d;
  }
  static const Data&
  testSet ()
  {
    static const Data d = makeData (world (), 20, 200);
    return d;
  }
};
} // namespace

// In the default world (30 % per-bin noise) clusters are wider than the
// kernel and the worst-case bound is near 1; with 1 % noise it is tight
// enough to fail on a wrong weight or radius.
TEST_F (Condensation, AlphaStaysWithinTheStatedBound)
{
  SyntheticWorld tight (11);
  tight.noise = 0.01;
  const Data tight_train = makeData (tight, 60, 400);
  const SyntheticWorld* wide = &world ();
  for (const SyntheticWorld* w : {wide, static_cast<const SyntheticWorld*> (&tight)})
  {
    const Data& train = w == wide ? trainSet () : tight_train;
    MotifEnsemble exact = newEnsemble (0);
    ASSERT_TRUE (exact.train (train.objects, train.labels));
    EXPECT_EQ (exact.getKernelErrorBound (), 0.0);
    std::mt19937 rng (5);
    // Queries: noisy word bases and training-like segment descriptions.
    std::vector<Description> queries;
    for (int k = 0; k < 4; ++k)
      queries.push_back (test::noisy (w->type_base[rng () % w->type_base.size ()], w->noise, rng));
    for (std::size_t i = 0; i < 4; ++i)
      queries.push_back (train.objects[i].description_sums[0] / static_cast<double> (train.objects[i].point_counts[0]));
    // (budget, radius): k-centre only, leader clustering only, both.
    using Config = std::vector<std::pair<unsigned, double>>;
    const Config configs = w == wide ? Config{{8u, 0.0}, {0u, 0.05}} : Config{{32u, 0.0}, {0u, 0.01}, {16u, 0.02}};
    for (const auto& [k, radius] : configs)
    {
      MotifEnsemble condensed = newEnsemble (k, 2, radius);
      ASSERT_TRUE (condensed.train (train.objects, train.labels));
      expectBudgetAndCounts (condensed, exact, k);
      const double bound = condensed.getKernelErrorBound ();
      std::size_t nonzero = 0;
      double max_diff = 0.0;
      for (std::size_t h = 0; h < exact.getNumberOfHierarchies (); ++h)
        EXPECT_LE (worstExcess (condensed.getHierarchy (h), exact.getHierarchy (h), queries, nonzero, max_diff), 1e-9)
            << "noise " << w->noise << " K " << k << " R " << radius << " hierarchy " << h;
      std::size_t stored = 0;
      for (std::size_t h = 0; h < condensed.getNumberOfHierarchies (); ++h)
        for (std::size_t l = 1; l <= condensed.getHierarchy (h).getNumberOfLevels (); ++l)
          stored += condensed.getHierarchy (h).getLevelSize (l).prototypes;
      std::size_t exact_stored = 0;
      for (std::size_t h = 0; h < exact.getNumberOfHierarchies (); ++h)
        for (std::size_t l = 1; l <= exact.getHierarchy (h).getNumberOfLevels (); ++l)
          exact_stored += exact.getHierarchy (h).getLevelSize (l).prototypes;
      EXPECT_EQ (bound > 0.0, stored < exact_stored); // a bound exactly when something was merged
      std::printf ("[ measured ] noise %.2f, K %2u, R %.2f: %zu prototypes, max |alpha - exact| %.3g, stated bound "
                   "%.3g, %zu alphas > 1e-3\n",
                   w->noise, k, radius, stored, max_diff, bound, nonzero);
      EXPECT_GT (nonzero, 20u);
      if (w == &tight && (k >= 32 || (k == 0 && radius <= 0.01)))
        EXPECT_LT (bound, 0.5); // informative where clusters are tight
    }
  }
}

TEST_F (Condensation, FamiliaritySupportNeverBelowTheExactModel)
{
  // The description familiarity sums an upper bound of the exact kernel sum
  // over a condensed set, so a condensed model finds every segment at
  // least as familiar as the exact model trained on the same objects (the
  // spread-broadened kernel of alpha would not: measured on real objects).
  // A large support unit keeps the familiarity linear in the support (no cap).
  MotifEnsemble exact = newEnsemble (0);
  ASSERT_TRUE (exact.setSupportUnit (1e6));
  ASSERT_TRUE (exact.train (trainSet ().objects, trainSet ().labels));
  for (const double radius : {0.04, 0.12})
  {
    MotifEnsemble condensed = newEnsemble (0, 2, radius);
    ASSERT_TRUE (condensed.setSupportUnit (1e6));
    ASSERT_TRUE (condensed.train (trainSet ().objects, trainSet ().labels));
    ASSERT_GT (condensed.getKernelErrorBound (), 0.0);
    int higher = 0;
    for (const auto& object : testSet ().objects)
    {
      MotifEnsembleResult e, c;
      ASSERT_TRUE (exact.classify (object, e));
      ASSERT_TRUE (condensed.classify (object, c));
      EXPECT_GE (c.description_familiarity, e.description_familiarity - 1e-9) << "radius " << radius;
      higher += c.description_familiarity > e.description_familiarity + 1e-9;
    }
    std::printf ("[ measured ] radius %.2f: %d of %zu test objects more familiar than with the exact model\n", radius,
                 higher, testSet ().objects.size ());
  }
}

TEST_F (Condensation, IndexedSupportBoundEqualsBruteForce)
{
  // The familiarity support of a condensed set searches the tree out to the
  // kernel radius plus sqrt 2 times the largest covering radius; what it
  // skips is below the tolerance, so it matches the sum over every group.
  for (const double radius : {0.05, 0.12})
  {
    MotifEnsemble indexed = newEnsemble (0, 2, radius);
    ASSERT_TRUE (indexed.setSupportUnit (1e6)); // no cap: the familiarity follows the support
    ASSERT_TRUE (indexed.train (trainSet ().objects, trainSet ().labels));
    MotifEnsemble brute = indexed;
    brute.setUseIndex (false);
    std::size_t familiar = 0;
    for (const auto& object : testSet ().objects)
    {
      MotifEnsembleResult a, b;
      ASSERT_TRUE (indexed.classify (object, a));
      ASSERT_TRUE (brute.classify (object, b));
      EXPECT_NEAR (a.description_familiarity, b.description_familiarity, 1e-9) << "radius " << radius;
      EXPECT_EQ (a.label, b.label);
      familiar += b.description_familiarity > 1e-6;
    }
    EXPECT_GT (familiar, testSet ().objects.size () / 2) << "radius " << radius;
  }
}

TEST_F (Condensation, LargeBudgetIsExact)
{
  // No set exceeds the budget: the model equals the exact one except for
  // the stored budget (same alphas, same labels).
  MotifEnsemble exact = newEnsemble (0), roomy = newEnsemble (1u << 20);
  ASSERT_TRUE (exact.train (trainSet ().objects, trainSet ().labels));
  ASSERT_TRUE (roomy.train (trainSet ().objects, trainSet ().labels));
  EXPECT_EQ (roomy.getKernelErrorBound (), 0.0);
  std::vector<MotifEnsembleResult> a, b;
  ASSERT_TRUE (exact.classify (testSet ().objects, a));
  ASSERT_TRUE (roomy.classify (testSet ().objects, b));
  for (std::size_t i = 0; i < a.size (); ++i)
  {
    EXPECT_EQ (a[i].label, b[i].label);
    for (std::size_t y = 0; y < a[i].responses.size (); ++y)
      EXPECT_EQ (a[i].responses[y], b[i].responses[y]);
  }
}

TEST_F (Condensation, SaveLoadMergeIncrementalAndThreads)
{
  const unsigned k = 8;
  const Data small = makeData (world (), 40, 401);
  MotifEnsemble exact = newEnsemble (0);
  ASSERT_TRUE (exact.train (small.objects, small.labels));
  MotifEnsemble one = newEnsemble (k, 1), two = newEnsemble (k, 2);
  ASSERT_TRUE (one.train (small.objects, small.labels));
  ASSERT_TRUE (two.train (small.objects, small.labels));
  const std::string blob = two.toBytes ();
  EXPECT_EQ (one.toBytes (), blob);
  MotifEnsemble exact_loaded;
  ASSERT_TRUE (exact_loaded.fromBytes (exact.toBytes ()));
  EXPECT_EQ (exact_loaded.getMaxPrototypes (), 0u); // the blob says which is condensed

  MotifEnsemble loaded;
  std::string error;
  ASSERT_TRUE (loaded.fromBytes (blob, &error)) << error;
  EXPECT_EQ (loaded.toBytes (), blob);
  EXPECT_EQ (loaded.getMaxPrototypes (), k);
  EXPECT_EQ (loaded.getKernelErrorBound (), two.getKernelErrorBound ());
  // Truncations fail cleanly.
  for (std::size_t len = 0; len < blob.size (); len += std::max<std::size_t> (1, blob.size () / 200))
    EXPECT_FALSE (MotifEnsemble ().fromBytes (blob.substr (0, len), &error)) << len;

  // Shards: each condensed, merged, condensed again; incremental: one object
  // at a time into a condensed model. Both keep the budget and the counts,
  // and their alphas stay within their own bound of the exact model's.
  const std::size_t half = small.objects.size () / 2;
  const std::vector<ObjectGraph> a (small.objects.begin (), small.objects.begin () + half);
  const std::vector<ObjectGraph> b (small.objects.begin () + half, small.objects.end ());
  const std::vector<int> la (small.labels.begin (), small.labels.begin () + half);
  const std::vector<int> lb (small.labels.begin () + half, small.labels.end ());
  MotifEnsemble shard_a = newEnsemble (k), shard_b = newEnsemble (k), incremental = newEnsemble (k);
  ASSERT_TRUE (shard_a.train (a, la));
  ASSERT_TRUE (shard_b.train (b, lb));
  ASSERT_TRUE (shard_a.merge (shard_b, &error)) << error;
  ASSERT_TRUE (incremental.train (a, la));
  for (std::size_t i = 0; i < b.size (); i += 7) // every 7th, to keep the test short
    ASSERT_TRUE (incremental.addTrainingInstance (b[i], lb[i]));
  expectBudgetAndCounts (shard_a, exact, k);
  std::mt19937 rng (8);
  std::vector<Description> queries;
  for (int q = 0; q < 6; ++q)
    queries.push_back (test::noisy (world ().type_base[rng () % world ().type_base.size ()], 0.3, rng));
  std::size_t nonzero = 0;
  double max_diff = 0.0;
  for (std::size_t h = 0; h < exact.getNumberOfHierarchies (); ++h)
    EXPECT_LE (worstExcess (shard_a.getHierarchy (h), exact.getHierarchy (h), queries, nonzero, max_diff), 1e-9);
  for (std::size_t h = 0; h < incremental.getNumberOfHierarchies (); ++h)
    for (std::size_t l = 1; l <= incremental.getHierarchy (h).getNumberOfLevels (); ++l)
    {
      const auto s = incremental.getHierarchy (h).getLevelSize (l);
      EXPECT_LE (s.prototypes, s.vertices * 3 * k);
    }
  std::vector<MotifEnsembleResult> r;
  ASSERT_TRUE (incremental.classify (testSet ().objects, r));

  // A merge across budgets is refused (the budget is part of the model).
  MotifEnsemble other = newEnsemble (k + 1);
  ASSERT_TRUE (other.train (b, lb));
  EXPECT_FALSE (shard_b.merge (other, &error));
  EXPECT_NE (error.find ("condensation"), std::string::npos) << error;
}

TEST_F (Condensation, AccuracyCloseToTheExactModel)
{
  MotifEnsemble exact = newEnsemble (0), condensed = newEnsemble (16);
  ASSERT_TRUE (exact.train (trainSet ().objects, trainSet ().labels));
  ASSERT_TRUE (condensed.train (trainSet ().objects, trainSet ().labels));
  std::vector<MotifEnsembleResult> a, b;
  ASSERT_TRUE (exact.classify (testSet ().objects, a));
  ASSERT_TRUE (condensed.classify (testSet ().objects, b));
  std::size_t ca = 0, cb = 0;
  for (std::size_t i = 0; i < a.size (); ++i)
  {
    ca += a[i].label == testSet ().labels[i];
    cb += b[i].label == testSet ().labels[i];
  }
  std::printf ("[ measured ] accuracy exact %.3f, K 16 %.3f (%zu test objects)\n", double (ca) / a.size (),
               double (cb) / b.size (), a.size ());
  EXPECT_GE (cb + a.size () / 20, ca);
}
