#pragma once
// Random word-labelled motif graphs (connected, as occurrences are) and
// relabelled copies, for the canonical form's cross-check and timing.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

namespace shape_motif_test
{
struct LabelledGraph
{
  std::vector<std::uint32_t> words;
  std::vector<std::vector<std::uint32_t>> adjacency;
};

/// A connected graph of \a n vertices (a random spanning tree plus each other
/// pair with probability \a density), words drawn from \a alphabet.
inline LabelledGraph
randomMotifGraph (std::uint32_t n, std::uint32_t alphabet, double density, std::mt19937& rng)
{
  LabelledGraph g;
  g.words.resize (n);
  g.adjacency.resize (n);
  std::uniform_int_distribution<std::uint32_t> word (0, alphabet - 1);
  for (auto& w : g.words)
    w = word (rng);
  std::vector<std::vector<char>> edge (n, std::vector<char> (n, 0));
  for (std::uint32_t v = 1; v < n; ++v)
  {
    const std::uint32_t u = std::uniform_int_distribution<std::uint32_t> (0, v - 1) (rng);
    edge[u][v] = edge[v][u] = 1;
  }
  std::bernoulli_distribution extra (density);
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n; ++b)
      if (!edge[a][b] && extra (rng))
        edge[a][b] = edge[b][a] = 1;
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = 0; b < n; ++b)
      if (edge[a][b])
        g.adjacency[a].push_back (b);
  return g;
}

/// \a g with its vertices renumbered at random (an isomorphic copy).
inline LabelledGraph
relabelled (const LabelledGraph& g, std::mt19937& rng)
{
  const auto n = static_cast<std::uint32_t> (g.words.size ());
  std::vector<std::uint32_t> perm (n);
  std::iota (perm.begin (), perm.end (), 0u);
  std::shuffle (perm.begin (), perm.end (), rng);
  LabelledGraph h;
  h.words.resize (n);
  h.adjacency.resize (n);
  for (std::uint32_t a = 0; a < n; ++a)
  {
    h.words[perm[a]] = g.words[a];
    for (const auto b : g.adjacency[a])
      h.adjacency[perm[a]].push_back (perm[b]);
  }
  for (auto& list : h.adjacency)
    std::sort (list.begin (), list.end ());
  return h;
}
} // namespace shape_motif_test
