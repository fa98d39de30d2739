#pragma once
// Internal: the state of one MotifHierarchy (MotifHierarchy::Data).

#include <pcl_shape_motif/motif_hierarchy.h>

#include "motif/canonical_form.h"
#include "motif/prototype_index.h"

#include <cstdint>
#include <algorithm>
#include <string>
#include <unordered_map>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
class BinaryWriter;
class BinaryReader;
struct Propagation;
struct PrototypePool;

struct MotifVertex
{
  MotifKey key;
  std::vector<std::uint32_t> activations; ///< n_y(v), indexed by label (may be shorter: 0)
  std::vector<PrototypeSet> prototypes;   ///< P_y(v), indexed by label (may be shorter: empty)
};

struct MotifLevel
{
  std::vector<MotifVertex> vertices; ///< in creation order
  std::unordered_map<MotifKey, std::uint32_t, MotifKeyHash> lookup;
  /// Motif edges (a << 32) | b with a <= b, sorted and unique; new edges are
  /// appended to pending_edges and merged by flushEdges () (8 bytes per edge
  /// instead of a node-based set).
  std::vector<std::uint64_t> edges;
  std::vector<std::uint64_t> pending_edges;

  /// Index of the vertex of \a key, created (appended) when new.
  std::uint32_t
  vertexOf (const MotifKey& key)
  {
    const auto it = lookup.try_emplace (key, static_cast<std::uint32_t> (vertices.size ())).first;
    if (it->second == vertices.size ())
    {
      vertices.emplace_back ();
      vertices.back ().key = key;
    }
    return it->second;
  }

  void
  flushEdges ()
  {
    if (pending_edges.empty ())
      return;
    std::sort (pending_edges.begin (), pending_edges.end ());
    pending_edges.erase (std::unique (pending_edges.begin (), pending_edges.end ()), pending_edges.end ());
    std::vector<std::uint64_t> merged;
    merged.reserve (edges.size () + pending_edges.size ());
    std::set_union (edges.begin (), edges.end (), pending_edges.begin (), pending_edges.end (),
                    std::back_inserter (merged));
    edges.swap (merged);
    pending_edges.clear ();
    pending_edges.shrink_to_fit ();
  }
  std::vector<std::uint32_t> reached; ///< N_y(l), indexed by label
};

struct MotifHierarchyData
{
  unsigned description_level = 1;
  unsigned max_level = defaults::kMaxMotifLevel;
  unsigned max_occurrences = defaults::kMaxOccurrencesPerLevel;
  MotifIdentity identity = MotifIdentity::LABELED_GRAPH;
  unsigned whole_object_levels = defaults::kWholeObjectLevels;
  unsigned max_prototypes = 0;  ///< condensation budget per vertex and label (0: none)
  double condense_radius = 0.0; ///< condensation radius, JS distance (0: none)
  double sigma = defaults::kSigma;
  ActivationPooling pooling = ActivationPooling::MAX;
  double tolerance = 1e-12;
  bool use_index = true;

  std::vector<std::uint32_t> objects; ///< N_y
  std::vector<MotifLevel> levels;
};

/// Whether the hierarchy condenses its prototype sets.
inline bool
condenses (const MotifHierarchyData& d)
{
  return d.max_prototypes > 0 || d.condense_radius > 0.0;
}

/// The prototype sets of a condensing hierarchy that need condensing: with
/// \a streaming (during training) those that doubled since they were last
/// condensed (at least 64 prototypes), so memory follows the condensed size;
/// otherwise every set with new prototypes (over the budget, without a radius).
inline void
collectSetsToCondense (MotifHierarchyData& d, bool streaming, std::vector<PrototypeSet*>& out)
{
  if (!condenses (d))
    return;
  for (auto& lv : d.levels)
    for (auto& v : lv.vertices)
      for (auto& p : v.prototypes)
      {
        const std::size_t fresh = p.unsettled (), n = p.size ();
        if (fresh == 0)
          continue;
        if (streaming ? n < 2 * std::max<std::size_t> (n - fresh, 64)
                      : !(d.condense_radius > 0.0) && n <= d.max_prototypes)
          continue;
        out.push_back (&p);
      }
}

} // namespace internal

/// The state of one MotifHierarchy, with the steps that MotifEnsemble runs
/// on its hierarchies (it propagates an object once for all of them).
struct MotifHierarchy::Data : internal::MotifHierarchyData
{
  /// With \a pool, prototypes are written as indices of its rows (added as
  /// they come) and read back from them.
  void
  serialize (internal::BinaryWriter& writer, internal::PrototypePool* pool = nullptr) const;
  /// Replaces the state on success; unchanged on failure, with \a error set.
  bool
  deserialize (internal::BinaryReader& reader, std::string* error, const internal::PrototypePool* pool = nullptr);
  bool
  addPropagated (const ObjectGraph& object, const internal::Propagation& prop, int label);
  /// \a own_label >= 0: \a object is a training object of that label; its
  /// own prototypes and counts are left out (exact leave one out).
  bool
  classifyPropagated (const ObjectGraph& object, const internal::Propagation& prop, MotifHierarchyResponse& response,
                      int own_label = -1) const;
  void
  insert (const internal::Propagation& prop, const std::vector<std::vector<std::vector<std::uint32_t>>>& keys,
          int label);
};

} // namespace shape_motif
} // namespace pcl
