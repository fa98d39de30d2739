#include "motif/propagation.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
std::uint64_t
splitmix (std::uint64_t x)
{
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Priority of a segment set for the occurrence cap: a fixed hash of the sorted
// ids, so the kept subset is deterministic, independent of generation order
// and spread over the object rather than biased to low segment ids.
std::uint64_t
priority (const std::vector<std::uint32_t>& segments)
{
  std::uint64_t h = 0x6A09E667F3BCC909ull;
  for (const auto s : segments)
    h = splitmix (h ^ s);
  return h;
}

struct VectorHash
{
  std::size_t
  operator() (const std::vector<std::uint32_t>& v) const noexcept
  {
    return MotifKeyHash () (v);
  }
};

void
describe (const ObjectGraph& object, Occurrence& occ)
{
  occ.described = object.describe (occ.segments, occ.description);
  if (occ.described)
  {
    for (int i = 0; i < occ.description.size (); ++i)
      if (!std::isfinite (occ.description[i]) || occ.description[i] < 0.0)
        occ.description[i] = 0.0; // JS needs non-negative finite bins
    if (!(occ.description.sum () > 0.0))
      occ.described = false;
  }
}

void
overlapEdges (PropagationLevel& level, std::size_t num_segments)
{
  const auto& occ = level.occurrences;
  std::vector<std::vector<std::uint32_t>> containing (num_segments);
  for (std::uint32_t i = 0; i < occ.size (); ++i)
    for (const auto s : occ[i].segments)
      containing[s].push_back (i);
  std::vector<std::uint32_t> stamp (occ.size (), ~0u);
  for (std::uint32_t i = 0; i < occ.size (); ++i)
  {
    std::vector<std::uint32_t> partners;
    for (const auto s : occ[i].segments)
      for (const auto j : containing[s])
        if (j > i && stamp[j] != i)
        {
          stamp[j] = i;
          partners.push_back (j);
        }
    std::sort (partners.begin (), partners.end ());
    for (const auto j : partners)
      level.instance_edges.emplace_back (i, j);
  }
}
} // namespace

bool
validateObjectGraph (const ObjectGraph& object, unsigned word_level, std::string& error)
{
  const std::size_t n = object.adjacency.size ();
  if (n == 0)
  {
    error = "object graph has no segment";
    return false;
  }
  if (!object.describe_union && (object.description_sums.size () != n || object.point_counts.size () != n))
  {
    error = "description_sums/point_counts size differs from the number of segments";
    return false;
  }
  if (!object.describe_union && object.scatter_weight > 0.0 && object.normal_scatter_sums.size () != n)
  {
    error = "a scatter weight without one normal scatter sum per segment";
    return false;
  }
  if (!(object.scatter_weight >= 0.0 && object.scatter_weight < 1.0))
  {
    error = "scatter weight outside [0, 1)";
    return false;
  }
  for (std::size_t s = 0; s < n; ++s)
    for (const auto t : object.adjacency[s])
    {
      if (t >= n || t == s)
      {
        error = "adjacency of segment " + std::to_string (s) + " names an invalid segment";
        return false;
      }
      const auto& back = object.adjacency[t];
      if (std::find (back.begin (), back.end (), static_cast<std::uint32_t> (s)) == back.end ())
      {
        error = "adjacency is not symmetric";
        return false;
      }
    }
  if (word_level > 0)
  {
    if (object.words.size () < word_level || object.words[word_level - 1].size () != n)
    {
      error = "no words for description level " + std::to_string (word_level);
      return false;
    }
  }
  return true;
}

void
propagate (const ObjectGraph& object, unsigned max_level, unsigned max_occurrences, Propagation& out)
{
  out.levels.clear ();
  const std::size_t n = object.adjacency.size ();
  out.num_segments = n;
  if (n == 0 || max_level == 0)
    return;
  max_occurrences = std::max (1u, max_occurrences);
  PropagationLevel first;
  std::vector<std::uint32_t> ids (n);
  for (std::uint32_t s = 0; s < n; ++s)
    ids[s] = s;
  if (n > max_occurrences)
  {
    std::stable_sort (ids.begin (), ids.end (),
                      [] (std::uint32_t a, std::uint32_t b) { return priority ({a}) < priority ({b}); });
    ids.resize (max_occurrences);
    std::sort (ids.begin (), ids.end ());
  }
  std::vector<int> local (n, -1);
  for (const auto s : ids)
  {
    local[s] = static_cast<int> (first.occurrences.size ());
    Occurrence occ;
    occ.segments = {s};
    describe (object, occ);
    first.occurrences.push_back (std::move (occ));
  }
  for (const auto s : ids)
    for (const auto t : object.adjacency[s])
      if (t > s && local[t] >= 0)
        first.instance_edges.emplace_back (local[s], local[t]);
  std::sort (first.instance_edges.begin (), first.instance_edges.end ());
  first.instance_edges.erase (std::unique (first.instance_edges.begin (), first.instance_edges.end ()),
                              first.instance_edges.end ());
  out.levels.push_back (std::move (first));

  while (out.levels.size () < max_level && !out.levels.back ().instance_edges.empty ())
  {
    const auto& cur = out.levels.back ();
    std::unordered_set<std::vector<std::uint32_t>, VectorHash> unique;
    std::vector<std::vector<std::uint32_t>> sets;
    for (const auto& e : cur.instance_edges)
    {
      const auto& a = cur.occurrences[e.first].segments;
      const auto& b = cur.occurrences[e.second].segments;
      std::vector<std::uint32_t> u;
      u.reserve (a.size () + b.size ());
      std::set_union (a.begin (), a.end (), b.begin (), b.end (), std::back_inserter (u));
      if (unique.insert (u).second)
        sets.push_back (std::move (u));
    }
    if (sets.size () > max_occurrences)
    {
      std::vector<std::pair<std::uint64_t, std::size_t>> prio (sets.size ());
      for (std::size_t i = 0; i < sets.size (); ++i)
        prio[i] = {priority (sets[i]), i};
      std::nth_element (prio.begin (), prio.begin () + max_occurrences, prio.end (),
                        [&] (const auto& x, const auto& y) {
                          return x.first != y.first ? x.first < y.first : sets[x.second] < sets[y.second];
                        });
      std::vector<std::vector<std::uint32_t>> kept;
      kept.reserve (max_occurrences);
      for (std::size_t i = 0; i < max_occurrences; ++i)
        kept.push_back (std::move (sets[prio[i].second]));
      sets.swap (kept);
    }
    std::sort (sets.begin (), sets.end ());
    PropagationLevel next;
    next.occurrences.resize (sets.size ());
    for (std::size_t i = 0; i < sets.size (); ++i)
    {
      next.occurrences[i].segments = std::move (sets[i]);
      describe (object, next.occurrences[i]);
    }
    overlapEdges (next, n);
    out.levels.push_back (std::move (next));
  }
  // Motif edges at the last kept level still need its instance edges.
  // (They are computed by overlapEdges for levels >= 2 already.)
}

void
computeKeys (const ObjectGraph& object, const Propagation& prop, unsigned word_level, bool labeled_graph,
             std::vector<std::vector<MotifKey>>& keys)
{
  const auto& words = object.words[word_level - 1];
  keys.assign (prop.levels.size (), {});
  std::vector<std::uint32_t> w;
  std::vector<std::vector<std::uint32_t>> adj;
  for (std::size_t l = 0; l < prop.levels.size (); ++l)
  {
    const auto& occs = prop.levels[l].occurrences;
    keys[l].resize (occs.size ());
    for (std::size_t i = 0; i < occs.size (); ++i)
    {
      const auto& seg = occs[i].segments;
      w.resize (seg.size ());
      for (std::size_t k = 0; k < seg.size (); ++k)
        w[k] = words[seg[k]];
      if (!labeled_graph)
      {
        keys[l][i] = wordMultisetKey (w);
        continue;
      }
      adj.assign (seg.size (), {});
      for (std::size_t k = 0; k < seg.size (); ++k)
        for (const auto t : object.adjacency[seg[k]])
        {
          const auto it = std::lower_bound (seg.begin (), seg.end (), t);
          if (it != seg.end () && *it == t)
            adj[k].push_back (static_cast<std::uint32_t> (it - seg.begin ()));
        }
      keys[l][i] = canonicalLabeledGraph (w, adj);
    }
  }
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
