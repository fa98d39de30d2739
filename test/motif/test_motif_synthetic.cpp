// The ensemble on random synthetic object graphs of three categories:
// accuracy above chance, persistence, incremental learning, merge, exact
// prototype index, bounded cost, thread-count independence.

#include <gtest/gtest.h>

#include <pcl_shape_motif/motif_ensemble.h>

#include "motif_test_utils.h"

#include <pcl/common/time.h> // pcl::StopWatch
#include <pcl/console/print.h>

#include <omp.h>

#include <ctime>
#include <cmath>
#include <random>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::SyntheticWorld;

namespace
{

// Process CPU time in ms (the build machine is shared: wall time is noisy).
double
cpuMs ()
{
  return 1000.0 * static_cast<double> (std::clock ()) / CLOCKS_PER_SEC;
}

using Dataset = test::LabeledGraphs;

Dataset
makeDataset (const SyntheticWorld& world, std::size_t per_category, unsigned seed)
{
  return test::sampleLabeledGraphs (world, per_category, seed);
}

std::string
bytesOf (const MotifEnsemble& e)
{
  return e.toBytes ();
}

MotifEnsemble
newEnsemble ()
{
  MotifEnsemble e;
  e.setCategoryNames ({"box", "cylinder", "sphere"});
  return e;
}

void
expectSameResults (const std::vector<MotifEnsembleResult>& a, const std::vector<MotifEnsembleResult>& b, double tol)
{
  ASSERT_EQ (a.size (), b.size ());
  for (std::size_t i = 0; i < a.size (); ++i)
  {
    ASSERT_EQ (a[i].label, b[i].label) << "object " << i;
    ASSERT_NEAR (a[i].confidence, b[i].confidence, tol);
    ASSERT_EQ (a[i].responses.size (), b[i].responses.size ());
    for (std::size_t y = 0; y < a[i].responses.size (); ++y)
      ASSERT_NEAR (a[i].responses[y], b[i].responses[y], tol) << "object " << i;
    ASSERT_EQ (a[i].hierarchies.size (), b[i].hierarchies.size ());
    for (std::size_t h = 0; h < a[i].hierarchies.size (); ++h)
    {
      const auto& ba = a[i].hierarchies[h].beta;
      const auto& bb = b[i].hierarchies[h].beta;
      ASSERT_EQ (ba.size (), bb.size ());
      for (std::size_t l = 0; l < ba.size (); ++l)
        for (std::size_t y = 0; y < ba[l].size (); ++y)
          ASSERT_NEAR (ba[l][y], bb[l][y], tol);
    }
  }
}

class SyntheticMotif : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
    world_ = new SyntheticWorld (11);
    train_ = new Dataset (makeDataset (*world_, 40, 100));
    test_ = new Dataset (makeDataset (*world_, 30, 200));
  }

  static void
  TearDownTestSuite ()
  {
    delete world_;
    delete train_;
    delete test_;
  }

  static SyntheticWorld* world_;
  static Dataset* train_;
  static Dataset* test_;
};

SyntheticWorld* SyntheticMotif::world_ = nullptr;
Dataset* SyntheticMotif::train_ = nullptr;
Dataset* SyntheticMotif::test_ = nullptr;
} // namespace

TEST_F (SyntheticMotif, EnsembleBeatsChanceAndReportsSizes)
{
  MotifEnsemble e = newEnsemble ();
  pcl::StopWatch watch;
  ASSERT_TRUE (e.train (train_->objects, train_->labels));
  const double train_ms = watch.getTime ();
  std::vector<MotifEnsembleResult> results;
  const double c0 = cpuMs ();
  std::uint64_t evaluations = 0;
  for (std::size_t i = 0; i < test_->objects.size (); ++i)
  {
    results.emplace_back ();
    ASSERT_TRUE (e.classify (test_->objects[i], results.back ()));
    for (const auto& h : results.back ().hierarchies)
      evaluations += h.kernel_evaluations;
  }
  const double classify_ms = (cpuMs () - c0) / test_->objects.size ();
  std::size_t correct = 0;
  std::vector<std::size_t> correct_h (e.getNumberOfHierarchies (), 0);
  for (std::size_t i = 0; i < results.size (); ++i)
  {
    correct += results[i].label == test_->labels[i];
    for (std::size_t h = 0; h < e.getNumberOfHierarchies (); ++h)
    {
      const auto& g = results[i].hierarchies[h].gamma;
      const auto best = std::max_element (g.begin (), g.end ()) - g.begin ();
      correct_h[h] += g[best] > 0 && best == test_->labels[i];
    }
  }
  const double acc = static_cast<double> (correct) / results.size ();
  std::printf ("[ measured ] train %zu objects: %.1f ms wall (%d threads); classify: %.3f ms CPU/object, %.0f JS "
               "evaluations/object; ensemble accuracy %.3f",
               train_->objects.size (), train_ms, omp_get_max_threads (), classify_ms,
               static_cast<double> (evaluations) / results.size (), acc);
  for (std::size_t h = 0; h < correct_h.size (); ++h)
    std::printf (", H%u %.3f", e.getDescriptionLevels ()[h], static_cast<double> (correct_h[h]) / results.size ());
  std::printf ("\n");
  for (std::size_t h = 0; h < e.getNumberOfHierarchies (); ++h)
  {
    const auto& H = e.getHierarchy (h);
    std::printf ("[ measured ] H%u:", H.getDescriptionLevel ());
    for (std::size_t l = 1; l <= H.getNumberOfLevels (); ++l)
    {
      const auto s = H.getLevelSize (l);
      std::printf (" l%zu v=%zu e=%zu p=%zu;", l, s.vertices, s.edges, s.prototypes);
    }
    std::printf ("\n");
  }
  std::printf ("[ measured ] model blob %zu bytes\n", bytesOf (e).size ());
  EXPECT_GT (acc, 0.6); // chance is 1/3
}

TEST_F (SyntheticMotif, SaveLoadRoundTripIsExact)
{
  MotifEnsemble e = newEnsemble ();
  ASSERT_TRUE (e.train (train_->objects, train_->labels));
  const std::string blob = bytesOf (e);
  MotifEnsemble loaded;
  std::string error;
  ASSERT_TRUE (loaded.fromBytes (blob, &error)) << error;
  EXPECT_FALSE (MotifEnsemble ().fromBytes (blob + "x", &error));
  EXPECT_NE (error.find ("trailing"), std::string::npos) << error;
  EXPECT_EQ (bytesOf (loaded), blob);
  EXPECT_EQ (loaded.getCategoryNames (), e.getCategoryNames ());
  std::vector<MotifEnsembleResult> a, b;
  ASSERT_TRUE (e.classify (test_->objects, a));
  ASSERT_TRUE (loaded.classify (test_->objects, b));
  expectSameResults (a, b, 0.0);
}

TEST_F (SyntheticMotif, PooledBlobStoresEachDistinctPrototypeOnce)
{
  // Every hierarchy holds the same occurrence descriptions: the ensemble blob
  // stores them once, each hierarchy on its own holds them all.
  MotifEnsemble e = newEnsemble ();
  ASSERT_TRUE (e.train (train_->objects, train_->labels));
  ASSERT_TRUE (e.getPoolsPrototypes ());
  ASSERT_EQ (e.getNumberOfHierarchies (), 3u);
  std::size_t separate = 0, prototypes = 0;
  for (std::size_t i = 0; i < e.getNumberOfHierarchies (); ++i)
  {
    separate += e.getHierarchy (i).toBytes ().size ();
    for (std::size_t l = 1; l <= e.getHierarchy (i).getNumberOfLevels (); ++l)
      prototypes += e.getHierarchy (i).getLevelSize (l).prototypes;
  }
  const std::string blob = bytesOf (e);
  std::printf ("[ measured ] %zu prototypes: ensemble blob %zu bytes, the hierarchies on their own %zu\n", prototypes,
               blob.size (), separate);
  // Two of every three copies gone, at least 33 four-byte bins each, less a
  // four-byte index per prototype.
  ASSERT_LT (blob.size (), separate);
  EXPECT_GE (separate - blob.size (), prototypes * (2 * 33 * 4 / 3 - 4));
  // A hierarchy blob stands alone: it never refers to a pool.
  MotifHierarchy h;
  std::string error;
  ASSERT_TRUE (h.fromBytes (e.getHierarchy (1).toBytes (), &error)) << error;
  EXPECT_EQ (h.toBytes (), e.getHierarchy (1).toBytes ());
}

TEST_F (SyntheticMotif, TruncatedOrCorruptBlobFailsCleanly)
{
  MotifEnsemble e = newEnsemble ();
  Dataset small = makeDataset (*world_, 4, 300);
  ASSERT_TRUE (e.train (small.objects, small.labels));
  const std::string blob = bytesOf (e);
  const std::string reference = blob;
  // Every truncation fails with a message and leaves the target untouched.
  MotifEnsemble target = newEnsemble ();
  ASSERT_TRUE (target.train (small.objects, small.labels));
  const std::string before = bytesOf (target);
  for (std::size_t len = 0; len < blob.size (); len += std::max<std::size_t> (1, blob.size () / 400))
  {
    std::string error;
    ASSERT_FALSE (target.fromBytes (blob.substr (0, len), &error)) << "length " << len;
    ASSERT_FALSE (error.empty ());
  }
  EXPECT_EQ (bytesOf (target), before);
  // Wrong tag / future version.
  for (const std::size_t pos : {0, 4})
  {
    std::string bad = blob;
    bad[pos] = static_cast<char> (bad[pos] + 7);
    std::string error;
    EXPECT_FALSE (target.fromBytes (bad, &error));
    EXPECT_NE (error.find (pos == 0 ? "tag" : "version"), std::string::npos) << error;
  }
  // Random byte corruption: never a crash; a successful load must be usable.
  std::mt19937 rng (9);
  std::uniform_int_distribution<std::size_t> where (0, blob.size () - 1);
  std::size_t rejected = 0;
  for (int trial = 0; trial < 300; ++trial)
  {
    std::string bad = blob;
    for (int k = 0; k < 4; ++k)
      bad[where (rng)] ^= static_cast<char> (1 + rng () % 255);
    std::string error;
    MotifEnsemble m;
    if (!m.fromBytes (bad, &error))
    {
      ++rejected;
      EXPECT_FALSE (error.empty ());
      continue;
    }
    MotifEnsembleResult res;
    m.classify (small.objects[0], res);
  }
  EXPECT_GT (rejected, 0u);
}

TEST_F (SyntheticMotif, IncrementalAndMergeEqualBatch)
{
  const std::size_t half = train_->objects.size () / 2;
  const std::vector<ObjectGraph> a (train_->objects.begin (), train_->objects.begin () + half);
  const std::vector<ObjectGraph> b (train_->objects.begin () + half, train_->objects.end ());
  const std::vector<int> la (train_->labels.begin (), train_->labels.begin () + half);
  const std::vector<int> lb (train_->labels.begin () + half, train_->labels.end ());

  MotifEnsemble batch = newEnsemble ();
  ASSERT_TRUE (batch.train (train_->objects, train_->labels));
  MotifEnsemble incremental = newEnsemble ();
  ASSERT_TRUE (incremental.train (a, la));
  for (std::size_t i = 0; i < b.size (); ++i)
    ASSERT_TRUE (incremental.addTrainingInstance (b[i], lb[i]));
  MotifEnsemble shard_a = newEnsemble (), shard_b = newEnsemble ();
  ASSERT_TRUE (shard_a.train (a, la));
  ASSERT_TRUE (shard_b.train (b, lb));
  std::string error;
  ASSERT_TRUE (shard_a.merge (shard_b, &error)) << error;

  EXPECT_EQ (bytesOf (incremental), bytesOf (batch));
  EXPECT_EQ (bytesOf (shard_a), bytesOf (batch));
  std::vector<MotifEnsembleResult> rb, ri, rm;
  ASSERT_TRUE (batch.classify (test_->objects, rb));
  ASSERT_TRUE (incremental.classify (test_->objects, ri));
  ASSERT_TRUE (shard_a.classify (test_->objects, rm));
  expectSameResults (rb, ri, 1e-12);
  expectSameResults (rb, rm, 1e-12);

  // Structural mismatch is reported.
  MotifEnsemble other = newEnsemble ();
  ASSERT_TRUE (other.setMaxLevel (3));
  ASSERT_TRUE (other.train (b, lb));
  EXPECT_FALSE (shard_b.merge (other, &error));
  EXPECT_FALSE (error.empty ());
}

TEST_F (SyntheticMotif, IndexedStimulusEqualsBruteForce)
{
  // A larger training set so that motif vertices hold hundreds of prototypes.
  const Dataset big = makeDataset (*world_, 120, 400);
  MotifEnsemble e = newEnsemble ();
  ASSERT_TRUE (e.train (big.objects, big.labels));
  std::vector<MotifEnsembleResult> indexed, brute;
  pcl::StopWatch watch;
  ASSERT_TRUE (e.classify (test_->objects, indexed));
  const double ti = watch.getTime ();
  e.setUseIndex (false);
  watch.reset ();
  ASSERT_TRUE (e.classify (test_->objects, brute));
  const double tb = watch.getTime ();
  std::printf ("[ measured ] %zu queries, %zu training objects: indexed %.1f ms, brute force %.1f ms\n",
               test_->objects.size (), big.objects.size (), ti, tb);
  expectSameResults (indexed, brute, 1e-9);

  // Direct alpha comparison on random queries for every vertex with prototypes.
  std::mt19937 rng (17);
  const auto& H = e.getHierarchy (0);
  MotifHierarchy indexed_h (H), brute_h (H);
  indexed_h.setUseIndex (true);
  brute_h.setUseIndex (false);
  double max_diff = 0.0;
  std::size_t compared = 0, nonzero = 0, largest = 0;
  for (std::size_t l = 1; l <= H.getNumberOfLevels (); ++l)
    for (std::size_t v = 0; v < H.getLevelSize (l).vertices; ++v)
      for (int y = 0; y < 3; ++y)
        for (int k = 0; k < 3; ++k)
        {
          const int t = static_cast<int> (rng () % 8);
          const Description q = test::noisy (world_->type_base[t], 0.3, rng);
          const double ai = indexed_h.stimulus (l, v, y, q), ab = brute_h.stimulus (l, v, y, q);
          max_diff = std::max (max_diff, std::abs (ai - ab));
          ++compared;
          nonzero += ab > 1e-6;
        }
  for (std::size_t l = 1; l <= H.getNumberOfLevels (); ++l)
    largest = std::max (largest, H.getLevelSize (l).prototypes);
  std::printf ("[ measured ] alpha compared %zu (non-negligible %zu): max |indexed - brute| = %.3g\n", compared,
               nonzero, max_diff);
  EXPECT_GT (nonzero, 10u);
  EXPECT_LE (max_diff, 1e-9);
}

TEST_F (SyntheticMotif, FiftySegmentObjectIsBounded)
{
  std::mt19937 rng (23);
  // A 5 x 10 grid with diagonals: hundreds of thousands of connected subsets.
  ObjectGraph g;
  const std::size_t n = 50;
  g.adjacency.resize (n);
  auto id = [] (std::size_t r, std::size_t c) { return static_cast<std::uint32_t> (r * 10 + c); };
  for (std::size_t r = 0; r < 5; ++r)
    for (std::size_t c = 0; c < 10; ++c)
    {
      if (c + 1 < 10)
        test::addEdge (g, id (r, c), id (r, c + 1));
      if (r + 1 < 5)
        test::addEdge (g, id (r, c), id (r + 1, c));
      if (r + 1 < 5 && c + 1 < 10)
        test::addEdge (g, id (r, c), id (r + 1, c + 1));
    }
  g.words.assign (3, std::vector<std::uint32_t> (n));
  for (std::size_t s = 0; s < n; ++s)
  {
    const std::uint32_t t = rng () % 8;
    g.words[0][s] = t / 4;
    g.words[1][s] = t / 2;
    g.words[2][s] = t;
    g.description_sums.push_back (test::randomDescription (rng) * 30.0);
    g.point_counts.push_back (30);
  }
  MotifEnsemble e = newEnsemble ();
  pcl::StopWatch watch;
  ASSERT_TRUE (e.train ({g}, {0}));
  const double train_ms = watch.getTime ();
  MotifEnsembleResult res;
  watch.reset ();
  ASSERT_TRUE (e.classify (g, res));
  const double classify_ms = watch.getTime ();
  std::printf ("[ measured ] 50-segment grid object: train %.1f ms, classify %.1f ms\n", train_ms, classify_ms);
  EXPECT_EQ (res.label, 0);
  const auto& H = e.getHierarchy (2);
  EXPECT_EQ (H.getNumberOfLevels (), e.getMaxLevel ());
  for (std::size_t l = 1; l <= H.getNumberOfLevels (); ++l)
    EXPECT_LE (H.getLevelSize (l).prototypes, e.getMaxOccurrencesPerLevel ());
  EXPECT_LT (train_ms + classify_ms, 20000.0);
}

TEST_F (SyntheticMotif, ResultsIndependentOfThreadCount)
{
  MotifEnsemble one = newEnsemble (), two = newEnsemble ();
  one.setNumberOfThreads (1);
  two.setNumberOfThreads (2);
  ASSERT_TRUE (one.train (train_->objects, train_->labels));
  ASSERT_TRUE (two.train (train_->objects, train_->labels));
  EXPECT_EQ (bytesOf (one), bytesOf (two));
  std::vector<MotifEnsembleResult> a, b;
  ASSERT_TRUE (one.classify (test_->objects, a));
  ASSERT_TRUE (two.classify (test_->objects, b));
  expectSameResults (a, b, 0.0);
}

TEST_F (SyntheticMotif, MultisetAblationAndMeanPoolingRun)
{
  MotifEnsemble e = newEnsemble ();
  ASSERT_TRUE (e.setIdentity (MotifIdentity::WORD_MULTISET));
  ASSERT_TRUE (e.train (train_->objects, train_->labels));
  e.setPooling (ActivationPooling::MEAN);
  std::vector<MotifEnsembleResult> r;
  ASSERT_TRUE (e.classify (test_->objects, r));
  std::size_t correct = 0;
  for (std::size_t i = 0; i < r.size (); ++i)
    correct += r[i].label == test_->labels[i];
  std::printf ("[ measured ] multiset identity + mean pooling accuracy %.3f\n",
               static_cast<double> (correct) / r.size ());
  EXPECT_GT (static_cast<double> (correct) / r.size (), 0.5);
}
