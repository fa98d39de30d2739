#include "motif/canonical_form.h"

#include <algorithm>
#include <numeric>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
// Individualization-refinement search for the lexicographically smallest leaf
// certificate. Colours are cell start positions of an ordered partition, so a
// discrete partition is a vertex ordering. Every step (refinement, choice of
// the target cell) depends only on the coloured graph, never on vertex ids,
// which makes the minimum over leaves a canonical form. Subtrees that an
// already found automorphism (fixing the current prefix) maps onto explored
// ones are skipped: they yield the same certificates.
class CanonicalSearch
{
public:
  CanonicalSearch (const std::vector<std::uint32_t>& words, const std::vector<std::vector<std::uint32_t>>& adjacency)
      : words_ (words), adj_ (adjacency), n_ (static_cast<int> (words.size ()))
  {}

  MotifKey
  run ()
  {
    std::vector<std::uint32_t> sorted_words (words_);
    std::sort (sorted_words.begin (), sorted_words.end ());
    std::vector<int> colour (n_);
    for (int v = 0; v < n_; ++v)
      colour[v] = static_cast<int> (std::lower_bound (sorted_words.begin (), sorted_words.end (), words_[v]) -
                                    sorted_words.begin ());
    std::vector<int> prefix;
    search (colour, prefix);
    return best_;
  }

private:
  void
  refine (std::vector<int>& colour) const
  {
    std::vector<std::vector<int>> sig (n_);
    std::vector<int> order (n_);
    int classes = countClasses (colour);
    for (;;)
    {
      for (int v = 0; v < n_; ++v)
      {
        auto& s = sig[v];
        s.clear ();
        s.push_back (colour[v]);
        for (const auto u : adj_[v])
          s.push_back (colour[u]);
        std::sort (s.begin () + 1, s.end ());
      }
      std::iota (order.begin (), order.end (), 0);
      std::sort (order.begin (), order.end (), [&] (int a, int b) { return sig[a] < sig[b]; });
      std::vector<int> next (n_);
      int start = 0, new_classes = 0;
      for (int i = 0; i < n_; ++i)
      {
        if (i == 0 || sig[order[i]] != sig[order[i - 1]])
        {
          start = i;
          ++new_classes;
        }
        next[order[i]] = start;
      }
      colour.swap (next);
      if (new_classes == classes)
        return;
      classes = new_classes;
    }
  }

  int
  countClasses (const std::vector<int>& colour) const
  {
    std::vector<int> c (colour);
    std::sort (c.begin (), c.end ());
    return static_cast<int> (std::unique (c.begin (), c.end ()) - c.begin ());
  }

  MotifKey
  certificate (const std::vector<int>& pos) const
  {
    MotifKey key;
    key.reserve (2 + n_ + 2 * n_);
    key.push_back (static_cast<std::uint32_t> (n_));
    std::vector<std::uint32_t> w (n_);
    for (int v = 0; v < n_; ++v)
      w[pos[v]] = words_[v];
    key.insert (key.end (), w.begin (), w.end ());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (int v = 0; v < n_; ++v)
      for (const auto u : adj_[v])
        if (pos[v] < pos[u])
          edges.emplace_back (pos[v], pos[u]);
    std::sort (edges.begin (), edges.end ());
    key.push_back (static_cast<std::uint32_t> (edges.size ()));
    for (const auto& e : edges)
    {
      key.push_back (e.first);
      key.push_back (e.second);
    }
    return key;
  }

  // Orbit representative of v under the found automorphisms fixing prefix.
  bool
  sameOrbitAsExplored (int v, const std::vector<int>& explored, const std::vector<int>& prefix) const
  {
    if (explored.empty () || automorphisms_.empty ())
      return false;
    std::vector<int> parent (n_);
    std::iota (parent.begin (), parent.end (), 0);
    auto find = [&] (int x) {
      while (parent[x] != x)
        x = parent[x] = parent[parent[x]];
      return x;
    };
    bool any = false;
    for (const auto& g : automorphisms_)
    {
      bool fixes = true;
      for (const auto p : prefix)
        if (g[p] != p)
        {
          fixes = false;
          break;
        }
      if (!fixes)
        continue;
      any = true;
      for (int x = 0; x < n_; ++x)
        parent[find (x)] = find (g[x]);
    }
    if (!any)
      return false;
    const int rv = find (v);
    for (const auto e : explored)
      if (find (e) == rv)
        return true;
    return false;
  }

  void
  search (std::vector<int> colour, std::vector<int>& prefix)
  {
    refine (colour);
    // Target cell: the first non-singleton cell of the ordered partition.
    std::vector<int> count (n_, 0);
    for (const auto c : colour)
      ++count[c];
    int target = -1;
    for (int c = 0; c < n_; ++c)
      if (count[c] > 1)
      {
        target = c;
        break;
      }
    if (target < 0)
    {
      MotifKey cert = certificate (colour);
      if (best_.empty () || cert < best_)
      {
        best_.swap (cert);
        best_pos_ = colour;
      }
      else if (cert == best_)
      {
        // Same certificate: v -> the vertex at the same position in the best leaf.
        std::vector<int> inv (n_), g (n_);
        for (int v = 0; v < n_; ++v)
          inv[best_pos_[v]] = v;
        for (int v = 0; v < n_; ++v)
          g[v] = inv[colour[v]];
        automorphisms_.push_back (std::move (g));
      }
      return;
    }
    std::vector<int> explored;
    for (int v = 0; v < n_; ++v)
    {
      if (colour[v] != target || sameOrbitAsExplored (v, explored, prefix))
        continue;
      std::vector<int> child (colour);
      for (int u = 0; u < n_; ++u)
        if (u != v && colour[u] == target)
          child[u] = target + 1;
      prefix.push_back (v);
      search (std::move (child), prefix);
      prefix.pop_back ();
      explored.push_back (v);
    }
  }

  const std::vector<std::uint32_t>& words_;
  const std::vector<std::vector<std::uint32_t>>& adj_;
  const int n_;
  MotifKey best_;
  std::vector<int> best_pos_;
  std::vector<std::vector<int>> automorphisms_;
};
} // namespace

MotifKey
canonicalLabeledGraph (const std::vector<std::uint32_t>& words,
                       const std::vector<std::vector<std::uint32_t>>& adjacency)
{
  const std::size_t n = words.size ();
  if (n == 1)
    return MotifKey{1u, words[0], 0u};
  if (n == 2)
  {
    const bool edge = !adjacency[0].empty ();
    MotifKey key{2u, std::min (words[0], words[1]), std::max (words[0], words[1])};
    if (edge)
      key.insert (key.end (), {1u, 0u, 1u});
    else
      key.push_back (0u);
    return key;
  }
  return CanonicalSearch (words, adjacency).run ();
}

MotifKey
wordMultisetKey (std::vector<std::uint32_t> words)
{
  std::sort (words.begin (), words.end ());
  MotifKey key;
  key.reserve (words.size () + 1);
  key.push_back (static_cast<std::uint32_t> (words.size ()));
  key.insert (key.end (), words.begin (), words.end ());
  return key;
}

bool
isWellFormedKey (const MotifKey& key, bool labeled_graph)
{
  if (motifSize (key) == 0)
    return false;
  const std::size_t n = motifSize (key);
  if (!labeled_graph)
    return key.size () == n + 1 && std::is_sorted (key.begin () + 1, key.end ());
  if (key.size () < n + 2)
    return false;
  const std::size_t m = key[n + 1];
  if (key.size () != n + 2 + 2 * m)
    return false;
  for (std::size_t k = 0; k < m; ++k)
  {
    const auto a = key[n + 2 + 2 * k], b = key[n + 3 + 2 * k];
    if (a >= b || b >= n)
      return false;
  }
  return true;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
