#pragma once
// Internal: identity of word motifs. A word motif is the vertex-labelled graph
// of an occurrence (segments labelled by their words, edges = adjacency inside
// the occurrence). Two occurrences share a motif vertex iff their keys are
// equal; the key is a canonical form, so equal keys <=> isomorphic labelled
// graphs (a hash only indexes the map, it is never the identity). The
// functions are exported (not installed) for the white-box tests.

#include <pcl_shape_motif/export.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Labelled-graph key: [n, w_0 .. w_{n-1}, m, a_0, b_0, .., a_{m-1}, b_{m-1}]
/// in canonical vertex order (a_k < b_k, pairs sorted).
/// Word-multiset key (ablation): [n, sorted words].
/// A whole-object motif (the occurrence is the entire object) has the top bit
/// of n set: the same constellation, a separate motif vertex.
using MotifKey = std::vector<std::uint32_t>;

constexpr std::uint32_t kWholeObjectBit = 0x80000000u;

/// Number of segments of the motif (n without the whole-object bit).
inline std::uint32_t
motifSize (const MotifKey& key)
{
  return key.empty () ? 0u : key[0] & ~kWholeObjectBit;
}

inline bool
isWholeObjectKey (const MotifKey& key)
{
  return !key.empty () && (key[0] & kWholeObjectBit) != 0;
}

/// The whole-object variant of an (open) key.
inline MotifKey
wholeObjectKey (MotifKey key)
{
  if (!key.empty ())
    key[0] |= kWholeObjectBit;
  return key;
}

struct MotifKeyHash
{
  std::size_t
  operator() (const MotifKey& key) const noexcept
  {
    std::uint64_t h = 0x9E3779B97F4A7C15ull ^ key.size ();
    for (const auto x : key)
    {
      h ^= x + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
      h *= 0xBF58476D1CE4E5B9ull;
    }
    return static_cast<std::size_t> (h ^ (h >> 31));
  }
};

/// Canonical form of the labelled graph (words[i], adjacency[i] = local
/// neighbour ids, symmetric, no self loops) by colour refinement plus
/// individualization with automorphism pruning; exact for any size, fast for
/// the small motifs a hierarchy creates.
PCL_SHAPE_MOTIF_EXPORT MotifKey
canonicalLabeledGraph (const std::vector<std::uint32_t>& words,
                       const std::vector<std::vector<std::uint32_t>>& adjacency);

/// Key of the ablation identity: the sorted multiset of words.
PCL_SHAPE_MOTIF_EXPORT MotifKey
wordMultisetKey (std::vector<std::uint32_t> words);

/// Structural check of a deserialized key.
PCL_SHAPE_MOTIF_EXPORT bool
isWellFormedKey (const MotifKey& key, bool labeled_graph);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
