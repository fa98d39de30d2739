// The building blocks of shape_motif_eval --incremental-curve: the learning
// and held-out halves never share a scene, and the learning order gives k
// objects per category after k rounds, drawn from the learning half only.
#include "common/incremental_curve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

namespace
{
using shape_motif_apps::IncrementalSetup;

/// Two categories, 6 and 4 scenes of 1-4 objects each.
IncrementalSetup
twoCategories ()
{
  IncrementalSetup s;
  s.num_categories = 3; // category 2 has no object
  s.objects_per_category = {1, 3, 10};
  s.seed = 7;
  std::size_t scene = 0;
  for (std::size_t c = 0; c < 2; ++c)
    for (std::size_t g = 0; g < (c == 0 ? 6u : 4u); ++g, ++scene)
      for (std::size_t o = 0; o < 1 + (g + c) % 4; ++o)
      {
        s.objects.push_back (100 + s.objects.size ());
        s.labels.push_back (c);
        s.scenes.push_back (scene);
      }
  return s;
}
} // namespace

TEST (IncrementalCurve, HalvesAreSceneDisjointAndStratified)
{
  const IncrementalSetup s = twoCategories ();
  std::vector<pcl::shape_motif::evaluation::Split> halves;
  std::string error;
  ASSERT_TRUE (shape_motif_apps::incrementalHalves (s, 5, halves, &error)) << error;
  ASSERT_EQ (halves.size (), 5u);
  for (const auto& h : halves)
  {
    std::set<std::size_t> learn_scenes, test_scenes, all;
    std::map<std::size_t, std::size_t> learn_per_category, test_per_category;
    for (const auto i : h.train)
    {
      learn_scenes.insert (s.scenes[i]);
      ++learn_per_category[s.labels[i]];
      all.insert (i);
    }
    for (const auto i : h.test)
    {
      test_scenes.insert (s.scenes[i]);
      ++test_per_category[s.labels[i]];
      all.insert (i);
    }
    for (const auto g : learn_scenes)
      EXPECT_EQ (test_scenes.count (g), 0u) << "scene " << g << " on both sides";
    EXPECT_EQ (all.size (), s.objects.size ());
    EXPECT_EQ (h.train.size () + h.test.size (), s.objects.size ());
    for (std::size_t c = 0; c < 2; ++c)
    {
      EXPECT_GT (learn_per_category[c], 0u) << "category " << c;
      EXPECT_GT (test_per_category[c], 0u) << "category " << c;
    }
  }
  // The halves differ between runs (else the runs measure one half 5 times).
  EXPECT_NE (halves[0].test, halves[1].test);

  // One category alone cannot be halved into a curve of categories.
  IncrementalSetup one = s;
  for (auto& l : one.labels)
    l = 0;
  EXPECT_FALSE (shape_motif_apps::incrementalHalves (one, 5, halves, &error));
  EXPECT_FALSE (error.empty ());
  IncrementalSetup ragged = s;
  ragged.scenes.pop_back ();
  EXPECT_FALSE (shape_motif_apps::incrementalHalves (ragged, 5, halves, &error));
}

TEST (IncrementalCurve, LearningOrderTakesKPerCategoryRoundRobinFromTheLearningHalf)
{
  const IncrementalSetup s = twoCategories ();
  std::vector<pcl::shape_motif::evaluation::Split> halves;
  ASSERT_TRUE (shape_motif_apps::incrementalHalves (s, 3, halves, nullptr));
  for (std::size_t r = 0; r < halves.size (); ++r)
  {
    std::vector<std::size_t> order, round_of;
    shape_motif_apps::learningOrder (s, halves[r], r, order, round_of);
    ASSERT_EQ (order.size (), round_of.size ());
    // Every learning object exactly once, no held-out object.
    std::vector<std::size_t> sorted = order, learn = halves[r].train;
    std::sort (sorted.begin (), sorted.end ());
    std::sort (learn.begin (), learn.end ());
    EXPECT_EQ (sorted, learn);
    EXPECT_TRUE (std::is_sorted (round_of.begin (), round_of.end ()));
    std::map<std::size_t, std::size_t> available;
    for (const auto i : halves[r].train)
      ++available[s.labels[i]];
    for (std::size_t k = 1; k <= 10; ++k)
    {
      std::map<std::size_t, std::size_t> taken;
      for (std::size_t j = 0; j < order.size () && round_of[j] < k; ++j)
        ++taken[s.labels[order[j]]];
      for (std::size_t c = 0; c < 2; ++c)
        EXPECT_EQ (taken[c], std::min (k, available[c])) << "run " << r << ", k " << k << ", category " << c;
    }
    // The same run gives the same order.
    std::vector<std::size_t> again, again_rounds;
    shape_motif_apps::learningOrder (s, halves[r], r, again, again_rounds);
    EXPECT_EQ (again, order);
  }
  // Another run of the same half draws another order.
  std::vector<std::size_t> a, b, ra, rb;
  shape_motif_apps::learningOrder (s, halves[0], 0, a, ra);
  shape_motif_apps::learningOrder (s, halves[0], 1, b, rb);
  EXPECT_NE (a, b);
}
