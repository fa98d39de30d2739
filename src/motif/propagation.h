#pragma once
// Internal: the word-independent part of Alg. 2. Which segment sets occur at
// which motif level depends only on the adjacency, so an object is propagated
// once and the occurrences (and their descriptions kappa) are shared by every
// hierarchy of the ensemble; each hierarchy only adds its word motif keys.

#include <pcl_shape_motif/object_graph.h>

#include "motif/canonical_form.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
struct Occurrence
{
  std::vector<std::uint32_t> segments; ///< sorted segment ids
  Description description;             ///< kappa of the union (valid if described)
  bool described = false;
};

struct PropagationLevel
{
  std::vector<Occurrence> occurrences; ///< unique by segment set, sorted lexicographically
  /// Instance edges (i < j indices into occurrences): adjacent segments at
  /// level 1, occurrences sharing segments at levels >= 2.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> instance_edges;
};

struct Propagation
{
  std::vector<PropagationLevel> levels; ///< levels[l - 1] = motif level l
  std::size_t num_segments = 0;         ///< segments of the object
};

/// Checks the object graph (sizes, symmetric in-range adjacency, words of
/// \a word_level if > 0). Returns false with a message.
bool
validateObjectGraph (const ObjectGraph& object, unsigned word_level, std::string& error);

/// Alg. 2 propagation of the segment sets up to \a max_level, keeping at most
/// \a max_occurrences occurrences per level (rule in motif_hierarchy.h).
void
propagate (const ObjectGraph& object, unsigned max_level, unsigned max_occurrences, Propagation& out);

/// Word motif keys of all occurrences of \a prop with words of level f.
void
computeKeys (const ObjectGraph& object, const Propagation& prop, unsigned word_level, bool labeled_graph,
             std::vector<std::vector<MotifKey>>& keys);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
