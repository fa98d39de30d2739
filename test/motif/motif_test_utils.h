#pragma once
// Helpers for the motif tests: hand-built and random ObjectGraphs.

#include <pcl_shape_motif/object_graph.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace test
{
inline void
addEdge (ObjectGraph& g, std::uint32_t a, std::uint32_t b)
{
  auto& la = g.adjacency[a];
  auto& lb = g.adjacency[b];
  if (std::find (la.begin (), la.end (), b) != la.end ())
    return;
  la.push_back (b);
  lb.push_back (a);
  std::sort (la.begin (), la.end ());
  std::sort (lb.begin (), lb.end ());
}

/// A graph of n segments; each segment's description is \a desc[s] (normalized)
/// summed over \a count points; words[f-1] filled from \a words.
inline ObjectGraph
makeObject (std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges,
            const std::vector<std::vector<std::uint32_t>>& words, const std::vector<Description>& desc,
            std::uint32_t count = 1)
{
  ObjectGraph g;
  g.adjacency.resize (n);
  for (const auto& e : edges)
    addEdge (g, e.first, e.second);
  g.words = words;
  g.description_sums.resize (n);
  g.point_counts.assign (n, count);
  for (std::size_t s = 0; s < n; ++s)
    g.description_sums[s] = desc[s] / desc[s].sum () * static_cast<double> (count);
  return g;
}

/// A random normalized description near \a base (relative noise \a noise);
/// like the paper's, its normal scatter bins are 0.
inline Description
noisy (const Description& base, double noise, std::mt19937& rng)
{
  std::uniform_real_distribution<double> u (-1.0, 1.0);
  Description d = Description::Zero ();
  for (std::size_t i = 0; i < kFpfhBins; ++i)
    d[static_cast<Eigen::Index> (i)] = std::max (1e-6, base[static_cast<Eigen::Index> (i)] * (1.0 + noise * u (rng)));
  return d / d.sum ();
}

inline Description
randomDescription (std::mt19937& rng)
{
  std::gamma_distribution<double> g (2.0, 1.0);
  Description d = Description::Zero ();
  for (std::size_t i = 0; i < kFpfhBins; ++i)
    d[static_cast<Eigen::Index> (i)] = g (rng) + 0.05;
  return d / d.sum ();
}

/// Synthetic object of category c in {0,1,2}: segment types 0..7 drawn from a
/// category-dependent distribution (with confusions), words t/4, t/2, t at
/// description levels 1..3, descriptions near a per-type base plus a
/// category-specific shift, random connected adjacency.
struct SyntheticWorld
{
  std::vector<Description> type_base;
  std::vector<Description> category_shift;
  double noise = 0.3; ///< relative per-bin noise of segment descriptions

  explicit SyntheticWorld (unsigned seed)
  {
    std::mt19937 rng (seed);
    for (int t = 0; t < 8; ++t)
      type_base.push_back (randomDescription (rng));
    for (int c = 0; c < 3; ++c)
      category_shift.push_back (randomDescription (rng));
  }

  ObjectGraph
  sample (int c, std::mt19937& rng, std::size_t min_segments = 4, std::size_t max_segments = 9) const
  {
    static const int prefs[3][4] = {{0, 1, 2, 1}, {2, 3, 4, 5}, {5, 6, 7, 6}};
    std::uniform_int_distribution<std::size_t> ns (min_segments, max_segments);
    const std::size_t n = ns (rng);
    std::uniform_real_distribution<double> u (0.0, 1.0);
    std::uniform_int_distribution<int> any (0, 7), pref (0, 3);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::uint32_t s = 1; s < n; ++s)
    {
      std::uniform_int_distribution<std::uint32_t> parent (0, s - 1);
      edges.emplace_back (parent (rng), s);
    }
    for (std::uint32_t s = 0; s < n; ++s)
      for (std::uint32_t t = s + 1; t < n; ++t)
        if (u (rng) < 0.12)
          edges.emplace_back (s, t);
    std::vector<std::vector<std::uint32_t>> words (3, std::vector<std::uint32_t> (n));
    std::vector<Description> desc (n);
    for (std::size_t s = 0; s < n; ++s)
    {
      const int t = u (rng) < 0.25 ? any (rng) : prefs[c][pref (rng)];
      words[0][s] = t / 4;
      words[1][s] = t / 2;
      words[2][s] = t;
      desc[s] = noisy (0.8 * type_base[t] + 0.2 * category_shift[c], noise, rng);
    }
    return makeObject (n, edges, words, desc, 50);
  }
};

/// Labelled object graphs of the three categories of a SyntheticWorld.
struct LabeledGraphs
{
  std::vector<ObjectGraph> objects;
  std::vector<int> labels;
};

/// \a per_category objects of each category, interleaved, from \a seed.
inline LabeledGraphs
sampleLabeledGraphs (const SyntheticWorld& world, std::size_t per_category, unsigned seed)
{
  std::mt19937 rng (seed);
  LabeledGraphs d;
  for (std::size_t i = 0; i < per_category; ++i)
    for (int c = 0; c < 3; ++c)
    {
      d.objects.push_back (world.sample (c, rng));
      d.labels.push_back (c);
    }
  return d;
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
