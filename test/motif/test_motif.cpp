// Motif hierarchies and the ensemble on hand-built object graphs: Eqs. 1-5
// computed by hand, motif identity, persistence, bad input.

#include <gtest/gtest.h>

#include <pcl_shape_motif/motif_ensemble.h>
#include <pcl_shape_motif/motif_hierarchy.h>

#include "motif/canonical_form.h"
#include "motif_test_utils.h"

#include <pcl/console/print.h>

#include <chrono>
#include <cmath>
#include <numeric>
#include <random>

using namespace pcl::shape_motif;
using pcl::shape_motif::test::makeObject;
using pcl::shape_motif::test::noisy;
using pcl::shape_motif::test::randomDescription;

namespace
{
constexpr double kSigma = 0.025;

// Reference JS divergence (log base 2), written independently of the engine.
double
referenceJs (const Description& p, const Description& q)
{
  double js = 0.0;
  for (int i = 0; i < p.size (); ++i)
  {
    const double m = 0.5 * (p[i] + q[i]);
    if (p[i] > 0)
      js += 0.5 * p[i] * std::log2 (p[i] / m);
    if (q[i] > 0)
      js += 0.5 * q[i] * std::log2 (q[i] / m);
  }
  return js;
}

double
K (const Description& p, const Description& q)
{
  const double js = referenceJs (p, q);
  return std::exp (-js * js / (2.0 * kSigma * kSigma));
}

std::vector<double>
normalized (std::vector<double> v)
{
  const double s = std::accumulate (v.begin (), v.end (), 0.0);
  for (auto& x : v)
    x /= s;
  return v;
}

// Two categories, three training objects with known words (paper notation):
//   A (label 0): segments 0-1 adjacent, words d1 = [0,1], d2 = [0,1]
//   B (label 0): one segment,           words d1 = [0],   d2 = [0]
//   C (label 1): segments 0-1 adjacent, words d1 = [0,0], d2 = [0,1]
struct HandCase : public ::testing::Test
{
  Description dA0, dA1, dB0, dC0, dC1, q0, q1;
  ObjectGraph A, B, C;

  void
  SetUp () override
  {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
    std::mt19937 rng (7);
    const Description base0 = randomDescription (rng), base1 = randomDescription (rng);
    dA0 = noisy (base0, 0.5, rng);
    dB0 = noisy (base0, 0.5, rng);
    dC0 = noisy (base0, 0.5, rng);
    dC1 = noisy (base0, 0.5, rng);
    q0 = noisy (base0, 0.5, rng);
    dA1 = noisy (base1, 0.5, rng);
    q1 = noisy (base1, 0.5, rng);
    A = makeObject (2, {{0, 1}}, {{0, 1}, {0, 1}}, {dA0, dA1});
    B = makeObject (1, {}, {{0}, {0}}, {dB0});
    C = makeObject (2, {{0, 1}}, {{0, 0}, {0, 1}}, {dC0, dC1});
  }

  static Description
  mean (const Description& a, const Description& b)
  {
    return 0.5 * (a + b);
  }
};
} // namespace

TEST_F (HandCase, HierarchyMatchesEquations1to3)
{
  MotifHierarchy h (1);
  h.setSigma (kSigma);                      // the hand values below are worked out at the paper's sigma
  ASSERT_TRUE (h.setWholeObjectLevels (0)); // the paper's hierarchy
  ASSERT_TRUE (h.addTrainingInstance (A, 0));
  ASSERT_TRUE (h.addTrainingInstance (B, 0));
  ASSERT_TRUE (h.addTrainingInstance (C, 1));
  ASSERT_EQ (h.getNumberOfLevels (), 2u);
  EXPECT_EQ (h.getLevelSize (1).vertices, 2u);   // {w0}, {w1}
  EXPECT_EQ (h.getLevelSize (1).edges, 2u);      // w0-w1 (A), w0-w0 (C, self loop)
  EXPECT_EQ (h.getLevelSize (1).prototypes, 5u); // A: 2, B: 1, C: 2
  EXPECT_EQ (h.getLevelSize (2).vertices, 2u);   // w0-w1, w0-w0
  EXPECT_EQ (h.getLevelSize (2).edges, 0u);

  // Query Q: words [0,1].
  const ObjectGraph Q = makeObject (2, {{0, 1}}, {{0, 1}, {0, 1}}, {q0, q1});
  MotifHierarchyResponse r;
  ASSERT_TRUE (h.classify (Q, r));
  // Level 1: v0 = {w0}: P(y|v0) = (2/2, 1/1) normalized = (.5, .5); v1 = {w1}: (1, 0).
  const double a00 = (K (dA0, q0) + K (dB0, q0)) / 2, a01 = (K (dC0, q0) + K (dC1, q0)) / 2;
  const double a10 = K (dA1, q1);
  const auto beta1 = normalized ({a00 * 0.5 + a10 * 1.0, a01 * 0.5});
  // Level 2: only A's motif (w0-w1), label 0 -> beta2 = (1, 0).
  EXPECT_GT (K (mean (dA0, dA1), mean (q0, q1)), 1e-6);
  const std::vector<double> beta2 = {1.0, 0.0};
  // P(y|1) = (2/2, 1/1) -> (.5,.5); P(y|2) = (1/2, 1/1) -> (1/3, 2/3).
  const auto gamma = normalized ({beta1[0] * 0.5 + beta2[0] / 3.0, beta1[1] * 0.5 + beta2[1] * 2.0 / 3.0});
  ASSERT_EQ (r.beta.size (), 2u);
  for (int y = 0; y < 2; ++y)
  {
    EXPECT_NEAR (r.beta[0][y], beta1[y], 1e-6);
    EXPECT_NEAR (r.beta[1][y], beta2[y], 1e-6);
    EXPECT_NEAR (r.gamma[y], gamma[y], 1e-6);
  }
  EXPECT_EQ (r.activated[0], 2u);
  EXPECT_EQ (r.activated[1], 1u);

  // Query Q2: words [0,0]: both segments activate v0 -> max over occurrences.
  const ObjectGraph Q2 = makeObject (2, {{0, 1}}, {{0, 0}, {0, 0}}, {q0, q1});
  ASSERT_TRUE (h.classify (Q2, r));
  const double m0 = std::max ((K (dA0, q0) + K (dB0, q0)) / 2, (K (dA0, q1) + K (dB0, q1)) / 2);
  const double m1 = std::max ((K (dC0, q0) + K (dC1, q0)) / 2, (K (dC0, q1) + K (dC1, q1)) / 2);
  const auto b1 = normalized ({m0 * 0.5, m1 * 0.5});
  EXPECT_GT (K (mean (dC0, dC1), mean (q0, q1)), 1e-6);
  const auto g2 = normalized ({b1[0] * 0.5, b1[1] * 0.5 + 1.0 * 2.0 / 3.0});
  for (int y = 0; y < 2; ++y)
  {
    EXPECT_NEAR (r.beta[0][y], b1[y], 1e-6);
    EXPECT_NEAR (r.gamma[y], g2[y], 1e-6);
  }
  EXPECT_NEAR (r.beta[1][1], 1.0, 1e-12);

  // Mean pooling.
  h.setPooling (ActivationPooling::MEAN);
  ASSERT_TRUE (h.classify (Q2, r));
  const double e0 = ((K (dA0, q0) + K (dB0, q0)) / 2 + (K (dA0, q1) + K (dB0, q1)) / 2) / 2;
  const double e1 = ((K (dC0, q0) + K (dC1, q0)) / 2 + (K (dC0, q1) + K (dC1, q1)) / 2) / 2;
  const auto bm = normalized ({e0, e1});
  for (int y = 0; y < 2; ++y)
    EXPECT_NEAR (r.beta[0][y], bm[y], 1e-6);
}

TEST_F (HandCase, WholeObjectMotifsMatchLoneSegmentsWithLoneSegments)
{
  // E (label 1): two adjacent segments, both word w0, descriptions near a third base.
  std::mt19937 rng (11);
  const Description base2 = randomDescription (rng);
  const Description dE0 = noisy (base2, 0.5, rng), dE1 = noisy (base2, 0.5, rng);
  const ObjectGraph E = makeObject (2, {{0, 1}}, {{0, 0}, {0, 0}}, {dE0, dE1});
  MotifHierarchy h (1), paper (1);
  h.setSigma (kSigma);
  paper.setSigma (kSigma);
  EXPECT_EQ (h.getWholeObjectLevels (), defaults::kWholeObjectLevels); // every level it has
  ASSERT_TRUE (paper.setWholeObjectLevels (0));
  for (auto* m : {&h, &paper})
  {
    ASSERT_TRUE (m->addTrainingInstance (A, 0));
    ASSERT_TRUE (m->addTrainingInstance (B, 0));
    ASSERT_TRUE (m->addTrainingInstance (C, 1));
    ASSERT_TRUE (m->addTrainingInstance (E, 1));
  }
  // Level 1: {w0}, {w1} and the whole-object {w0} of B, the only one-segment object.
  EXPECT_EQ (h.getLevelSize (1).vertices, 3u);
  EXPECT_EQ (h.getLevelSize (1).prototypes, 8u); // 7 open + B's whole-object prototype
  EXPECT_EQ (paper.getLevelSize (1).vertices, 2u);
  EXPECT_FALSE (h.setWholeObjectLevels (0)); // structural: only before training

  // A lone w0 segment is compared with B alone: P(y|whole {w0}) = (1, 0).
  const ObjectGraph Q = makeObject (1, {}, {{0}}, {q0});
  MotifHierarchyResponse r, rp;
  ASSERT_TRUE (h.classify (Q, r));
  ASSERT_TRUE (paper.classify (Q, rp));
  EXPECT_GT (K (dB0, q0), 1e-6);
  EXPECT_NEAR (r.beta[0][0], 1.0, 1e-12);
  EXPECT_NEAR (r.gamma[0], 1.0, 1e-12);
  EXPECT_EQ (r.activated[0], 1u);
  // The paper's hierarchy pools every w0 segment: C and E (label 1) weigh in.
  EXPECT_GT (rp.gamma[1], 0.01);
  // The support (familiarity) still comes from the open vertex, as in the paper's hierarchy.
  ASSERT_EQ (r.segment_support.size (), 1u);
  ASSERT_EQ (rp.segment_support.size (), 1u);
  EXPECT_NEAR (r.segment_support[0], rp.segment_support[0], 1e-12);

  // Back-off: when every whole-object kernel value underflows (disjoint
  // descriptions: JS = 1), the level is computed with the open vertex.
  Description bin0 = Description::Zero (), bin1 = Description::Zero ();
  bin0[0] = 1.0;
  bin1[1] = 1.0;
  MotifHierarchy hb (1), pb (1);
  ASSERT_TRUE (pb.setWholeObjectLevels (0));
  for (auto* m : {&hb, &pb})
  {
    m->setSigma (kSigma);
    ASSERT_TRUE (m->addTrainingInstance (makeObject (1, {}, {{0}}, {bin0}), 0));
    ASSERT_TRUE (m->addTrainingInstance (makeObject (2, {{0, 1}}, {{0, 0}}, {bin1, bin1}), 1));
  }
  const ObjectGraph Q2 = makeObject (1, {}, {{0}}, {bin1});
  ASSERT_EQ (K (bin0, bin1), 0.0);
  ASSERT_TRUE (hb.classify (Q2, r));
  ASSERT_TRUE (pb.classify (Q2, rp));
  for (int y = 0; y < 2; ++y)
    EXPECT_EQ (r.gamma[y], rp.gamma[y]);
  EXPECT_GT (r.gamma[1], 0.99);

  // Two-segment queries are unchanged at level 1 (whole-object motifs only at level 1 here).
  const ObjectGraph Q3 = makeObject (2, {{0, 1}}, {{0, 1}, {0, 1}}, {q0, q1});
  ASSERT_TRUE (h.classify (Q3, r));
  ASSERT_TRUE (paper.classify (Q3, rp));
  for (int y = 0; y < 2; ++y)
    EXPECT_NEAR (r.gamma[y], rp.gamma[y], 1e-12);

  // Persistence keeps the levels; a version-1 blob (before whole-object motifs) loads as the paper's.
  MotifHierarchy loaded;
  ASSERT_TRUE (loaded.fromBytes (h.toBytes ()));
  EXPECT_EQ (loaded.getWholeObjectLevels (), defaults::kWholeObjectLevels);
  ASSERT_TRUE (loaded.classify (Q, rp));
  EXPECT_NEAR (rp.gamma[0], 1.0, 1e-12);
  std::string v1 = paper.toBytes ();
  const std::size_t at = 4 + 4 + 4 + 4 + 4 + 3 + 8 + 8; // tag .. tolerance, then the whole-object levels
  v1[4] = 1;                                            // version 1 (little endian)
  v1.erase (at, 4);
  MotifHierarchy old;
  std::string error;
  ASSERT_TRUE (old.fromBytes (v1, &error)) << error;
  EXPECT_EQ (old.getWholeObjectLevels (), 0u);
  ASSERT_TRUE (old.classify (Q, r));
  ASSERT_TRUE (paper.classify (Q, rp));
  for (int y = 0; y < 2; ++y)
    EXPECT_EQ (r.gamma[y], rp.gamma[y]);
  // Merging needs equal whole-object levels.
  EXPECT_FALSE (h.merge (paper, &error));
  EXPECT_NE (error.find ("whole-object"), std::string::npos);
}

TEST_F (HandCase, SegmentSupportKeepsTheEvidenceAndLeavesOneOut)
{
  MotifEnsemble e;
  e.setSigma (kSigma);
  ASSERT_TRUE (e.setDescriptionLevels ({1}));
  ASSERT_TRUE (e.setCategoryNames ({"box", "ball"}));
  ASSERT_TRUE (e.train ({A, B, C}, {0, 0, 1}));
  // H1, vertex {w0}: prototypes dA0, dB0 (y0) and dC0, dC1 (y1); {w1}: dA1 (y0).
  MotifEnsembleResult plain, loo;
  ASSERT_TRUE (e.classify (C, plain));
  ASSERT_TRUE (e.classify (C, loo, 1));
  ASSERT_EQ (plain.hierarchies[0].segment_support.size (), 2u);
  ASSERT_EQ (loo.hierarchies[0].segment_support.size (), 2u);
  const double others0 = K (dA0, dC0) + K (dB0, dC0), others1 = K (dA0, dC1) + K (dB0, dC1);
  const double own0 = K (dC0, dC0) + K (dC1, dC0), own1 = K (dC0, dC1) + K (dC1, dC1);
  EXPECT_NEAR (plain.hierarchies[0].segment_support[0], others0 + own0, 1e-5);
  EXPECT_NEAR (plain.hierarchies[0].segment_support[1], others1 + own1, 1e-5);
  // Leave one out: C's own prototypes (both segments have word w0) are taken off.
  EXPECT_NEAR (loo.hierarchies[0].segment_support[0], others0, 1e-5);
  EXPECT_NEAR (loo.hierarchies[0].segment_support[1], others1, 1e-5);
  // Familiarity: mean of min(1, support / unit) over the segments.
  auto familiar = [] (double s) { return std::min (1.0, s / MotifEnsemble::kSupportUnit); };
  EXPECT_NEAR (loo.description_familiarity, 0.5 * (familiar (others0) + familiar (others1)), 1e-5);
  EXPECT_NEAR (plain.description_familiarity, 1.0, 1e-9);
  // Exact leave one out: B left out of {A, B, C} answers as a model trained on {A, C}.
  MotifEnsemble ac;
  ac.setSigma (kSigma);
  ASSERT_TRUE (ac.setDescriptionLevels ({1}));
  ASSERT_TRUE (ac.setCategoryNames ({"box", "ball"}));
  ASSERT_TRUE (ac.train ({A, C}, {0, 1}));
  MotifEnsembleResult b_loo, b_ac;
  ASSERT_TRUE (e.classify (B, b_loo, 0));
  ASSERT_TRUE (ac.classify (B, b_ac));
  EXPECT_EQ (b_loo.label, b_ac.label);
  for (int y = 0; y < 2; ++y)
    EXPECT_NEAR (b_loo.responses[y], b_ac.responses[y], 1e-9);
  EXPECT_NEAR (b_loo.description_familiarity, b_ac.description_familiarity, 1e-9);
  // A query unlike every prototype has no support: familiarity 0.
  Description far = Description::Zero ();
  far[0] = 1.0;
  const ObjectGraph Q = makeObject (1, {}, {{0}}, {far});
  MotifEnsembleResult unknown;
  ASSERT_TRUE (e.classify (Q, unknown));
  ASSERT_EQ (unknown.hierarchies[0].segment_support.size (), 1u);
  EXPECT_LT (unknown.hierarchies[0].segment_support[0], 1e-6);
  EXPECT_LT (unknown.description_familiarity, 1e-5);
}

TEST_F (HandCase, EnsembleMatchesEquations4and5)
{
  MotifEnsemble e;
  e.setSigma (kSigma); // the hand values below are worked out at the paper's sigma
  ASSERT_TRUE (e.setDescriptionLevels ({1, 2}));
  ASSERT_TRUE (e.setCategoryNames ({"box", "ball"}));
  ASSERT_TRUE (e.train ({A, B, C}, {0, 0, 1}));
  const ObjectGraph Q = makeObject (2, {{0, 1}}, {{0, 1}, {0, 1}}, {q0, q1});
  MotifEnsembleResult res;
  ASSERT_TRUE (e.classify (Q, res));

  // H1 as in the hierarchy test.
  const double a00 = (K (dA0, q0) + K (dB0, q0)) / 2, a01 = (K (dC0, q0) + K (dC1, q0)) / 2;
  const auto beta1 = normalized ({a00 * 0.5 + K (dA1, q1), a01 * 0.5});
  const auto gamma1 = normalized ({beta1[0] * 0.5 + 1.0 / 3.0, beta1[1] * 0.5});
  // H2 (words d2: A = [0,1], B = [0], C = [0,1]):
  //   v0 {w0}: P = (2/2, 1/1) -> (.5,.5); v1 {w1}: (1/2, 1/1) -> (1/3, 2/3);
  //   level 2 (w0-w1): prototypes kappa(A) (y0) and kappa(C) (y1), P = (1/3, 2/3).
  const auto h2b1 = normalized ({a00 * 0.5 + K (dA1, q1) / 3.0, K (dC0, q0) * 0.5 + K (dC1, q1) * 2.0 / 3.0});
  const Description kq = mean (q0, q1);
  const auto h2b2 = normalized ({K (mean (dA0, dA1), kq) / 3.0, K (mean (dC0, dC1), kq) * 2.0 / 3.0});
  const auto gamma2 = normalized ({h2b1[0] * 0.5 + h2b2[0] / 3.0, h2b1[1] * 0.5 + h2b2[1] * 2.0 / 3.0});

  ASSERT_EQ (res.hierarchies.size (), 2u);
  for (int y = 0; y < 2; ++y)
  {
    EXPECT_NEAR (res.hierarchies[0].gamma[y], gamma1[y], 1e-6);
    EXPECT_NEAR (res.hierarchies[1].beta[0][y], h2b1[y], 1e-6);
    EXPECT_NEAR (res.hierarchies[1].beta[1][y], h2b2[y], 1e-6);
    EXPECT_NEAR (res.hierarchies[1].gamma[y], gamma2[y], 1e-6);
    EXPECT_NEAR (res.responses[y], (gamma1[y] + gamma2[y]) / 2.0, 1e-6); // Eq. 5
    EXPECT_NEAR (res.scores[y], (gamma1[y] + gamma2[y]) / 2.0, 1e-6);    // Eq. 4 (sum of gammas = 2)
  }
  const int expected = gamma1[0] + gamma2[0] >= gamma1[1] + gamma2[1] ? 0 : 1;
  EXPECT_EQ (res.label, expected);
  EXPECT_EQ (res.name, e.getCategoryNames ()[expected]);
  EXPECT_NEAR (res.confidence, (gamma1[expected] + gamma2[expected]) / 2.0, 1e-6);

  // Majority voting: each hierarchy votes for its argmax gamma.
  e.setVoting (EnsembleVoting::MAJORITY);
  MotifEnsembleResult mv;
  ASSERT_TRUE (e.classify (Q, mv));
  const int v1 = gamma1[1] > gamma1[0] ? 1 : 0, v2 = gamma2[1] > gamma2[0] ? 1 : 0;
  if (v1 == v2)
    EXPECT_EQ (mv.label, v1);
  else
    EXPECT_EQ (mv.label, expected); // tie of votes -> Eq. 4 score
}

TEST_F (HandCase, UnknownWordsGiveUnknown)
{
  MotifEnsemble e;
  ASSERT_TRUE (e.setDescriptionLevels ({1, 2}));
  ASSERT_TRUE (e.setCategoryNames ({"box", "ball"}));
  ASSERT_TRUE (e.train ({A, B, C}, {0, 0, 1}));
  const ObjectGraph Q = makeObject (2, {{0, 1}}, {{77, 78}, {91, 92}}, {q0, q1});
  MotifEnsembleResult res;
  ASSERT_TRUE (e.classify (Q, res));
  EXPECT_EQ (res.label, -1);
  EXPECT_EQ (res.name, "unknown");
  EXPECT_EQ (res.confidence, 0.0);
  ASSERT_EQ (res.responses.size (), 2u);
  for (int y = 0; y < 2; ++y)
  {
    EXPECT_EQ (res.responses[y], 0.0);
    EXPECT_EQ (res.scores[y], 0.0);
  }
}

TEST (MotifCanonicalForm, IsomorphicGraphsShareKeyRandomized)
{
  std::mt19937 rng (3);
  for (int trial = 0; trial < 300; ++trial)
  {
    const std::size_t n = 1 + trial % 10;
    std::vector<std::uint32_t> w (n);
    std::uniform_int_distribution<std::uint32_t> word (0, trial % 3);
    for (auto& x : w)
      x = word (rng);
    std::vector<std::vector<std::uint32_t>> adj (n);
    std::bernoulli_distribution edge (0.4);
    for (std::uint32_t a = 0; a < n; ++a)
      for (std::uint32_t b = a + 1; b < n; ++b)
        if (edge (rng))
        {
          adj[a].push_back (b);
          adj[b].push_back (a);
        }
    std::vector<std::uint32_t> perm (n);
    std::iota (perm.begin (), perm.end (), 0u);
    std::shuffle (perm.begin (), perm.end (), rng);
    std::vector<std::uint32_t> w2 (n);
    std::vector<std::vector<std::uint32_t>> adj2 (n);
    for (std::uint32_t a = 0; a < n; ++a)
    {
      w2[perm[a]] = w[a];
      for (const auto b : adj[a])
        adj2[perm[a]].push_back (perm[b]);
    }
    const auto k1 = internal::canonicalLabeledGraph (w, adj);
    const auto k2 = internal::canonicalLabeledGraph (w2, adj2);
    ASSERT_EQ (k1, k2) << "trial " << trial;
    ASSERT_TRUE (internal::isWellFormedKey (k1, true));
    // Flipping one word (to a new word) changes the key.
    std::vector<std::uint32_t> w3 (w);
    w3[0] = 99;
    EXPECT_NE (internal::canonicalLabeledGraph (w3, adj), k1);
  }
}

TEST (MotifCanonicalForm, DistinguishesRegularGraphsAndIsFastOnSymmetricOnes)
{
  // C6 vs two disjoint triangles: same words, same degrees; refinement alone cannot tell.
  auto cycle = [] (std::size_t n, std::size_t offset, std::vector<std::vector<std::uint32_t>>& adj) {
    for (std::size_t i = 0; i < n; ++i)
    {
      const auto a = static_cast<std::uint32_t> (offset + i), b = static_cast<std::uint32_t> (offset + (i + 1) % n);
      adj[a].push_back (b);
      adj[b].push_back (a);
    }
  };
  std::vector<std::vector<std::uint32_t>> c6 (6), tt (6);
  cycle (6, 0, c6);
  cycle (3, 0, tt);
  cycle (3, 3, tt);
  const std::vector<std::uint32_t> w (6, 1);
  EXPECT_NE (internal::canonicalLabeledGraph (w, c6), internal::canonicalLabeledGraph (w, tt));
  // K12 with equal words: automorphism pruning keeps it fast.
  const std::size_t n = 12;
  std::vector<std::vector<std::uint32_t>> k (n);
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = 0; b < n; ++b)
      if (a != b)
        k[a].push_back (b);
  const auto t0 = std::chrono::steady_clock::now ();
  const auto key = internal::canonicalLabeledGraph (std::vector<std::uint32_t> (n, 0), k);
  const double ms = std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - t0).count ();
  EXPECT_EQ (key[n + 1], n * (n - 1) / 2);
  EXPECT_LT (ms, 2000.0);
}

TEST (MotifIdentityTest, IsomorphicMotifsShareAVertexNonIsomorphicDoNot)
{
  std::mt19937 rng (5);
  std::vector<Description> d (3);
  for (auto& x : d)
    x = randomDescription (rng);
  // Path a-b-a listed in two segment orders (isomorphic).
  const ObjectGraph p1 = makeObject (3, {{0, 1}, {1, 2}}, {{0, 1, 0}}, d);
  const ObjectGraph p2 = makeObject (3, {{0, 1}, {0, 2}}, {{1, 0, 0}}, d);
  // Path a-a-b: same word multiset {a,a,b}, not isomorphic to a-b-a.
  const ObjectGraph p3 = makeObject (3, {{0, 1}, {1, 2}}, {{0, 0, 1}}, d);

  // Whole-object motifs at level 1 only: the counts below are of the word motifs.
  MotifHierarchy h (1);
  ASSERT_TRUE (h.setWholeObjectLevels (1));
  ASSERT_TRUE (h.addTrainingInstance (p1, 0));
  ASSERT_TRUE (h.addTrainingInstance (p2, 0));
  ASSERT_EQ (h.getNumberOfLevels (), 3u);
  EXPECT_EQ (h.getLevelSize (3).vertices, 1u);
  EXPECT_EQ (h.getLevelSize (3).prototypes, 2u);
  ASSERT_TRUE (h.addTrainingInstance (p3, 1));
  EXPECT_EQ (h.getLevelSize (3).vertices, 2u);

  MotifHierarchy m (1);
  ASSERT_TRUE (m.setWholeObjectLevels (1));
  ASSERT_TRUE (m.setIdentity (MotifIdentity::WORD_MULTISET));
  ASSERT_TRUE (m.addTrainingInstance (p1, 0));
  ASSERT_TRUE (m.addTrainingInstance (p2, 0));
  ASSERT_TRUE (m.addTrainingInstance (p3, 1));
  EXPECT_EQ (m.getLevelSize (3).vertices, 1u);
  EXPECT_EQ (m.getLevelSize (3).prototypes, 3u);
  // A triangle a,a,b is a different labelled graph from both paths.
  const ObjectGraph tri = makeObject (3, {{0, 1}, {1, 2}, {0, 2}}, {{0, 0, 1}}, d);
  ASSERT_TRUE (h.addTrainingInstance (tri, 1));
  EXPECT_EQ (h.getLevelSize (3).vertices, 3u);
}

TEST (MotifBadInput, RejectsInvalidGraphsCleanly)
{
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  std::mt19937 rng (1);
  const Description d = randomDescription (rng);
  MotifEnsemble e;
  ASSERT_TRUE (e.setCategoryNames ({"a", "b"}));
  const ObjectGraph good = makeObject (2, {{0, 1}}, {{0, 1}, {0, 1}, {0, 1}}, {d, d});
  ObjectGraph empty;
  ObjectGraph no_words = good;
  no_words.words.resize (2);
  ObjectGraph asym = good;
  asym.adjacency[1].clear ();
  ObjectGraph out_of_range = good;
  out_of_range.adjacency[0].push_back (5);
  for (const auto* g : {&empty, &no_words, &asym, &out_of_range})
  {
    EXPECT_FALSE (e.train ({good, *g}, {0, 1}));
    EXPECT_FALSE (e.isTrained ());
  }
  EXPECT_FALSE (e.train ({good}, {2}));  // label out of range
  EXPECT_FALSE (e.train ({good}, {-1})); // negative label
  EXPECT_FALSE (e.train ({good}, {0, 1}));
  MotifEnsembleResult res;
  EXPECT_FALSE (e.classify (good, res)); // untrained
  EXPECT_EQ (res.label, -1);
  ASSERT_TRUE (e.train ({good}, {0}));
  EXPECT_FALSE (e.classify (no_words, res));
  EXPECT_EQ (res.label, -1);
  EXPECT_TRUE (e.classify (good, res));
  EXPECT_EQ (res.label, 0);
  EXPECT_FALSE (e.setMaxLevel (3)); // trained: structural parameters are fixed
  MotifEnsemble other;
  ASSERT_TRUE (other.setCategoryNames ({"a", "c"}));
  ASSERT_TRUE (other.train ({good}, {1}));
  std::string error;
  EXPECT_FALSE (e.merge (other, &error));
  EXPECT_NE (error.find ("category"), std::string::npos);
}
