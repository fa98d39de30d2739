#include <pcl_shape_motif/motif_hierarchy.h>

#include "common/binary_io.h"
#include "common/description_rows.h"
#include "motif/motif_hierarchy_data.h"
#include "motif/propagation.h"
#include "motif/prototype_pool.h"

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace shape_motif
{
using internal::MotifHierarchyData;
using internal::MotifKey;
using internal::MotifLevel;
using internal::MotifVertex;

namespace
{
constexpr std::uint32_t kHierarchyTag = 0x31484D53; // "SMH1"
// 2: whole-object levels; 3: condensed prototypes; 4: prototypes with normal
// scatter bins (and their number); 5: prototypes as indices of the
// ensemble's pool of distinct rows (written only inside an ensemble blob).
// Each is written only by a hierarchy that needs it, so exact hierarchies of
// the paper's descriptions keep version 2 bytes.
constexpr std::uint32_t kHierarchyVersion = 5;
constexpr std::uint32_t kPooledHierarchyVersion = 5;

template <typename T>
T
at (const std::vector<T>& v, std::size_t i)
{
  return i < v.size () ? v[i] : T (0);
}

// Class-balanced share of label y: (c_y / N_y) / sum_y' (c_y' / N_y').
void
balancedDistribution (const std::vector<std::uint32_t>& counts, const std::vector<std::uint32_t>& objects,
                      std::vector<double>& out)
{
  const std::size_t n = objects.size ();
  out.assign (n, 0.0);
  double sum = 0.0;
  for (std::size_t y = 0; y < n; ++y)
    if (objects[y] > 0)
    {
      out[y] = static_cast<double> (at (counts, y)) / objects[y];
      sum += out[y];
    }
  if (sum > 0.0)
    for (auto& x : out)
      x /= sum;
}

void
fail (std::string* error, const std::string& message)
{
  if (error)
    *error = message;
}
} // namespace

MotifHierarchy::MotifHierarchy (unsigned description_level) : d_ (new Data)
{
  d_->description_level = std::max (1u, description_level);
}

MotifHierarchy::MotifHierarchy (const MotifHierarchy& other) : d_ (new Data (*other.d_)) {}

MotifHierarchy&
MotifHierarchy::operator= (const MotifHierarchy& other)
{
  if (this != &other)
    d_.reset (new Data (*other.d_));
  return *this;
}

MotifHierarchy::MotifHierarchy (MotifHierarchy&&) noexcept = default;
MotifHierarchy&
MotifHierarchy::operator= (MotifHierarchy&&) noexcept = default;
MotifHierarchy::~MotifHierarchy () = default;

unsigned
MotifHierarchy::getDescriptionLevel () const
{
  return d_->description_level;
}

bool
MotifHierarchy::setMaxLevel (unsigned max_level)
{
  if (max_level == 0 || !d_->objects.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setMaxLevel] max level must be >= 1 and set before training\n");
    return false;
  }
  d_->max_level = max_level;
  return true;
}

unsigned
MotifHierarchy::getMaxLevel () const
{
  return d_->max_level;
}

bool
MotifHierarchy::setMaxOccurrencesPerLevel (unsigned k)
{
  if (k == 0 || !d_->objects.empty ())
  {
    PCL_ERROR (
        "[pcl::shape_motif::MotifHierarchy::setMaxOccurrencesPerLevel] K must be >= 1 and set before training\n");
    return false;
  }
  d_->max_occurrences = k;
  return true;
}

unsigned
MotifHierarchy::getMaxOccurrencesPerLevel () const
{
  return d_->max_occurrences;
}

bool
MotifHierarchy::setIdentity (MotifIdentity identity)
{
  if (!d_->objects.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setIdentity] identity must be set before training\n");
    return false;
  }
  d_->identity = identity;
  return true;
}

MotifIdentity
MotifHierarchy::getIdentity () const
{
  return d_->identity;
}

bool
MotifHierarchy::setWholeObjectLevels (unsigned levels)
{
  if (!d_->objects.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setWholeObjectLevels] must be set before training\n");
    return false;
  }
  d_->whole_object_levels = levels;
  return true;
}

unsigned
MotifHierarchy::getWholeObjectLevels () const
{
  return d_->whole_object_levels;
}

bool
MotifHierarchy::setMaxPrototypes (unsigned max_prototypes)
{
  if (!d_->objects.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setMaxPrototypes] must be set before training\n");
    return false;
  }
  d_->max_prototypes = max_prototypes;
  return true;
}

unsigned
MotifHierarchy::getMaxPrototypes () const
{
  return d_->max_prototypes;
}

bool
MotifHierarchy::setCondenseRadius (double radius)
{
  if (!d_->objects.empty () || !(radius >= 0.0) || !(radius < 1.0))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setCondenseRadius] radius must be in [0, 1), before training\n");
    return false;
  }
  d_->condense_radius = radius;
  return true;
}

double
MotifHierarchy::getCondenseRadius () const
{
  return d_->condense_radius;
}

double
MotifHierarchy::getKernelErrorBound () const
{
  double bound = 0.0;
  for (const auto& lv : d_->levels)
    for (const auto& v : lv.vertices)
      for (const auto& p : v.prototypes)
        bound = std::max (bound, p.kernelErrorBound (d_->sigma));
  return bound;
}

void
MotifHierarchy::setSigma (double sigma)
{
  if (!(sigma > 0.0) || !std::isfinite (sigma))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setSigma] sigma must be finite and > 0 (got %g)\n", sigma);
    return;
  }
  d_->sigma = sigma;
}

double
MotifHierarchy::getSigma () const
{
  return d_->sigma;
}

void
MotifHierarchy::setPooling (ActivationPooling pooling)
{
  d_->pooling = pooling;
}

ActivationPooling
MotifHierarchy::getPooling () const
{
  return d_->pooling;
}

void
MotifHierarchy::setKernelTolerance (double tolerance)
{
  if (!(tolerance >= 0.0) || tolerance >= 1.0)
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::setKernelTolerance] tolerance must be in [0, 1)\n");
    return;
  }
  d_->tolerance = tolerance;
}

double
MotifHierarchy::getKernelTolerance () const
{
  return d_->tolerance;
}

void
MotifHierarchy::setUseIndex (bool use_index)
{
  d_->use_index = use_index;
}

bool
MotifHierarchy::getUseIndex () const
{
  return d_->use_index;
}

void
MotifHierarchy::clear ()
{
  d_->objects.clear ();
  d_->levels.clear ();
}

std::size_t
MotifHierarchy::getNumberOfLabels () const
{
  return d_->objects.size ();
}

std::vector<std::uint32_t>
MotifHierarchy::getTrainingCounts () const
{
  return d_->objects;
}

std::size_t
MotifHierarchy::getNumberOfLevels () const
{
  return d_->levels.size ();
}

MotifLevelSize
MotifHierarchy::getLevelSize (std::size_t level) const
{
  MotifLevelSize size;
  if (level == 0 || level > d_->levels.size ())
    return size;
  const auto& lv = d_->levels[level - 1];
  size.vertices = lv.vertices.size ();
  size.edges = lv.edges.size ();
  for (const auto& v : lv.vertices)
    for (const auto& p : v.prototypes)
    {
      size.prototypes += p.size ();
      size.descriptions += p.count ();
    }
  return size;
}

long
MotifHierarchy::findVertex (std::size_t level, const std::vector<std::uint32_t>& key) const
{
  if (level == 0 || level > d_->levels.size ())
    return -1;
  const auto& lookup = d_->levels[level - 1].lookup;
  const auto it = lookup.find (key);
  return it == lookup.end () ? -1 : static_cast<long> (it->second);
}

double
MotifHierarchy::stimulus (std::size_t level, std::size_t vertex, int label, const Description& q) const
{
  if (level == 0 || level > d_->levels.size () || label < 0)
    return 0.0;
  const auto& lv = d_->levels[level - 1];
  if (vertex >= lv.vertices.size () || static_cast<std::size_t> (label) >= lv.vertices[vertex].prototypes.size ())
    return 0.0;
  const auto& set = lv.vertices[vertex].prototypes[label];
  if (set.size () == 0)
    return 0.0;
  const internal::KernelQuery kq (q);
  return set.kernelSum (kq, d_->sigma, internal::kernelRadius (d_->sigma, d_->tolerance), d_->use_index) /
         static_cast<double> (set.count ());
}

// ---------------------------------------------------------------- training

void
MotifHierarchy::Data::insert (const internal::Propagation& prop,
                              const std::vector<std::vector<std::vector<std::uint32_t>>>& keys, int label)
{
  const auto y = static_cast<std::size_t> (label);
  if (this->objects.size () <= y)
    this->objects.resize (y + 1, 0);
  ++this->objects[y];
  std::vector<std::uint32_t> vid, whole_vid;
  for (std::size_t l = 0; l < prop.levels.size () && l < this->max_level; ++l)
  {
    const auto& pl = prop.levels[l];
    if (pl.occurrences.empty ())
      break;
    if (this->levels.size () <= l)
      this->levels.emplace_back ();
    auto& lv = this->levels[l];
    if (lv.reached.size () <= y)
      lv.reached.resize (y + 1, 0);
    ++lv.reached[y];
    vid.resize (pl.occurrences.size ());
    // The occurrence's description becomes a prototype of label y at the vertex of key.
    auto addPrototype = [&] (const MotifKey& key, const internal::Occurrence& occ) {
      const std::uint32_t id = lv.vertexOf (key);
      auto& v = lv.vertices[id];
      if (v.prototypes.size () <= y)
        v.prototypes.resize (y + 1);
      if (occ.described)
        v.prototypes[y].add (occ.description);
      return id;
    };
    for (std::size_t i = 0; i < pl.occurrences.size (); ++i)
    {
      const auto& occ = pl.occurrences[i];
      vid[i] = addPrototype (keys[l][i], occ);
      if (l < this->whole_object_levels && occ.segments.size () == prop.num_segments)
        whole_vid.push_back (addPrototype (internal::wholeObjectKey (keys[l][i]), occ));
    }
    // n_y(v) counts objects, not occurrences.
    std::vector<std::uint32_t> activated (vid);
    activated.insert (activated.end (), whole_vid.begin (), whole_vid.end ());
    whole_vid.clear ();
    std::sort (activated.begin (), activated.end ());
    activated.erase (std::unique (activated.begin (), activated.end ()), activated.end ());
    for (const auto v_id : activated)
    {
      auto& v = lv.vertices[v_id];
      if (v.activations.size () <= y)
        v.activations.resize (y + 1, 0);
      ++v.activations[y];
    }
    for (const auto& e : pl.instance_edges)
    {
      const std::uint64_t a = std::min (vid[e.first], vid[e.second]);
      const std::uint64_t b = std::max (vid[e.first], vid[e.second]);
      lv.pending_edges.push_back ((a << 32) | b);
    }
    if (lv.pending_edges.size () > (1u << 20))
      lv.flushEdges (); // bounds the buffer during long training runs
  }
}

namespace
{
// Condenses the sets over the budget, flushes the edges, (re)builds the indexes.
void
buildIndexes (MotifHierarchyData& d)
{
  std::vector<internal::PrototypeSet*> sets;
  internal::collectSetsToCondense (d, false, sets);
  for (auto* p : sets)
    p->condense (d.max_prototypes, d.condense_radius);
  for (auto& lv : d.levels)
    lv.flushEdges ();
  for (auto& lv : d.levels)
    for (auto& v : lv.vertices)
      for (auto& p : v.prototypes)
        if (!p.indexed ())
          p.buildIndex ();
}
} // namespace

bool
MotifHierarchy::Data::addPropagated (const ObjectGraph& object, const internal::Propagation& prop, int label)
{
  std::vector<std::vector<MotifKey>> keys;
  internal::computeKeys (object, prop, description_level, identity == MotifIdentity::LABELED_GRAPH, keys);
  insert (prop, keys, label);
  return true;
}

bool
MotifHierarchy::addTrainingInstance (const ObjectGraph& object, int label)
{
  std::string error;
  if (label < 0)
    error = "negative label";
  else
    internal::validateObjectGraph (object, d_->description_level, error);
  if (!error.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::addTrainingInstance] %s\n", error.c_str ());
    return false;
  }
  internal::Propagation prop;
  internal::propagate (object, d_->max_level, d_->max_occurrences, prop);
  d_->addPropagated (object, prop, label);
  buildIndexes (*d_);
  return true;
}

bool
MotifHierarchy::merge (const MotifHierarchy& other_in, std::string* error)
{
  const MotifHierarchy other_copy (other_in); // safe for merge (*this)
  const auto& o = *other_copy.d_;
  if (o.description_level != d_->description_level || o.max_level != d_->max_level ||
      o.max_occurrences != d_->max_occurrences || o.identity != d_->identity ||
      o.whole_object_levels != d_->whole_object_levels || o.max_prototypes != d_->max_prototypes ||
      o.condense_radius != d_->condense_radius)
  {
    fail (error, "hierarchies differ in description level, max level, max occurrences, identity, whole-object "
                 "levels or condensation (budget, radius)");
    return false;
  }
  if (d_->objects.size () < o.objects.size ())
    d_->objects.resize (o.objects.size (), 0);
  for (std::size_t y = 0; y < o.objects.size (); ++y)
    d_->objects[y] += o.objects[y];
  for (std::size_t l = 0; l < o.levels.size (); ++l)
  {
    if (d_->levels.size () <= l)
      d_->levels.emplace_back ();
    auto& lv = d_->levels[l];
    const auto& ol = o.levels[l];
    if (lv.reached.size () < ol.reached.size ())
      lv.reached.resize (ol.reached.size (), 0);
    for (std::size_t y = 0; y < ol.reached.size (); ++y)
      lv.reached[y] += ol.reached[y];
    std::vector<std::uint32_t> map (ol.vertices.size ());
    for (std::size_t i = 0; i < ol.vertices.size (); ++i)
    {
      const auto& ov = ol.vertices[i];
      map[i] = lv.vertexOf (ov.key);
      auto& v = lv.vertices[map[i]];
      if (v.activations.size () < ov.activations.size ())
        v.activations.resize (ov.activations.size (), 0);
      for (std::size_t y = 0; y < ov.activations.size (); ++y)
        v.activations[y] += ov.activations[y];
      if (v.prototypes.size () < ov.prototypes.size ())
        v.prototypes.resize (ov.prototypes.size ());
      for (std::size_t y = 0; y < ov.prototypes.size (); ++y)
        if (ov.prototypes[y].size () > 0)
          v.prototypes[y].append (ov.prototypes[y]);
    }
    for (const auto e : ol.edges)
    {
      const std::uint64_t a = map[e >> 32], b = map[e & 0xFFFFFFFFull];
      lv.pending_edges.push_back ((std::min (a, b) << 32) | std::max (a, b));
    }
  }
  buildIndexes (*d_);
  return true;
}

// ---------------------------------------------------------------- inference

bool
MotifHierarchy::Data::classifyPropagated (const ObjectGraph& object, const internal::Propagation& prop,
                                          MotifHierarchyResponse& response, int own_label) const
{
  const auto& d = *this;
  const std::size_t num_labels = d.objects.size ();
  const std::size_t num_levels = d.levels.size ();
  response.beta.assign (num_levels, std::vector<double> (num_labels, 0.0));
  response.gamma.assign (num_labels, 0.0);
  response.activated.assign (num_levels, 0);
  response.segment_support.clear ();
  if (num_labels == 0)
    return true;
  // Leave one out: every count and prototype of the object itself is taken off.
  const bool loo = own_label >= 0 && static_cast<std::size_t> (own_label) < num_labels;
  const std::size_t y0 = loo ? static_cast<std::size_t> (own_label) : 0;
  std::vector<std::uint32_t> objects = d.objects, counts;
  if (loo && objects[y0] > 0)
    --objects[y0];
  auto without = [&] (const std::vector<std::uint32_t>& c) -> const std::vector<std::uint32_t>& {
    if (!loo || c.size () <= y0 || c[y0] == 0)
      return c;
    counts = c;
    --counts[y0];
    return counts;
  };
  std::vector<std::vector<MotifKey>> keys;
  internal::computeKeys (object, prop, d.description_level, d.identity == MotifIdentity::LABELED_GRAPH, keys);
  const double radius = internal::kernelRadius (d.sigma, d.tolerance);
  std::vector<double> p_y_v, alpha (num_labels), num (num_labels);
  struct Hit
  {
    std::uint32_t vertex, occurrence;
    bool support_only; ///< the open motif of a whole-object segment: familiarity only
    bool
    operator<(const Hit& o) const
    {
      return vertex != o.vertex ? vertex < o.vertex : occurrence < o.occurrence;
    }
  };
  std::vector<Hit> hits;
  const std::size_t levels = std::min (num_levels, prop.levels.size ());
  for (std::size_t l = 0; l < levels; ++l)
  {
    const auto& lv = d.levels[l];
    const auto& occs = prop.levels[l].occurrences;
    std::vector<long> support_slot;
    if (l == 0)
    {
      support_slot.assign (occs.size (), -1);
      for (std::size_t i = 0; i < occs.size (); ++i)
        if (occs[i].described)
        {
          support_slot[i] = static_cast<long> (response.segment_support.size ());
          response.segment_support.push_back (0.0);
        }
    }
    // Pass 0 matches the whole query against whole-object motifs; when their
    // stimulus is zero (every kernel value underflows), pass 1 backs off to
    // the open motif.
    for (int pass = 0; pass < 2; ++pass)
    {
      bool whole_hit = false;
      double whole_stimulus = 0.0;
      hits.clear ();
      for (std::size_t i = 0; i < occs.size (); ++i)
      {
        const auto it = lv.lookup.find (keys[l][i]);
        if (pass == 0 && l < d.whole_object_levels && occs[i].segments.size () == prop.num_segments)
        {
          const auto wit = lv.lookup.find (internal::wholeObjectKey (keys[l][i]));
          if (wit != lv.lookup.end ())
          {
            whole_hit = true;
            hits.push_back ({wit->second, static_cast<std::uint32_t> (i), false});
            if (it != lv.lookup.end () && l == 0)
              hits.push_back ({it->second, static_cast<std::uint32_t> (i), true});
            continue;
          }
        }
        if (it != lv.lookup.end ())
          hits.push_back ({it->second, static_cast<std::uint32_t> (i), false});
      }
      std::sort (hits.begin (), hits.end ());
      std::fill (num.begin (), num.end (), 0.0);
      response.activated[l] = 0;
      for (std::size_t a = 0; a < hits.size ();)
      {
        std::size_t b = a;
        bool evidence = false;
        for (; b < hits.size () && hits[b].vertex == hits[a].vertex; ++b)
          evidence = evidence || !hits[b].support_only;
        const auto& v = lv.vertices[hits[a].vertex];
        const bool whole = internal::isWholeObjectKey (v.key);
        if (evidence)
          ++response.activated[l];
        std::fill (alpha.begin (), alpha.end (), 0.0);
        std::size_t described = 0;
        // Leave one out: the object's own occurrences of this motif are
        // prototypes of its label; their kernel sum is taken off.
        internal::PrototypeSet own;
        if (loo)
          for (std::size_t h = a; h < b; ++h)
            if (occs[hits[h].occurrence].described)
              own.add (occs[hits[h].occurrence].description);
        for (std::size_t h = a; h < b; ++h)
        {
          const auto& occ = occs[hits[h].occurrence];
          if (!occ.described)
            continue;
          ++described;
          const internal::KernelQuery q (occ.description);
          const double own_sum = own.size () > 0 ? own.kernelSum (q, d.sigma, 0.0, false, nullptr) : 0.0;
          // The familiarity's support comes from the open level-1 vertices only.
          const bool supports = l == 0 && !whole;
          double support = 0.0;
          for (std::size_t y = 0; y < num_labels && y < v.prototypes.size (); ++y)
          {
            const auto& set = v.prototypes[y];
            if (set.size () == 0)
              continue;
            // Whole-object vertices are small and summed exactly: their
            // decision (and the back-off) does not depend on the index.
            const double sum = whole ? set.kernelSum (q, d.sigma, 0.0, false, &response.kernel_evaluations)
                                     : set.kernelSum (q, d.sigma, radius, d.use_index, &response.kernel_evaluations);
            // The exact sum, or for a condensed set its upper bound (a query
            // at a group's edge may be near members).
            if (supports)
              support += set.radii ().empty () ? sum : set.supportBound (q, d.sigma, whole ? 0.0 : radius, d.use_index);
            double s = sum / static_cast<double> (set.count ());
            if (loo && y == y0)
              s = set.count () > own.size ()
                      ? std::max (0.0, sum - own_sum) / static_cast<double> (set.count () - own.size ())
                      : 0.0;
            if (d.pooling == ActivationPooling::MAX)
              alpha[y] = std::max (alpha[y], s);
            else
              alpha[y] += s;
          }
          if (supports)
            response.segment_support[static_cast<std::size_t> (support_slot[hits[h].occurrence])] =
                std::max (0.0, support - own_sum);
        }
        if (evidence)
        {
          if (d.pooling == ActivationPooling::MEAN && described > 0)
            for (auto& x : alpha)
              x /= static_cast<double> (described);
          if (whole)
            for (const auto x : alpha)
              whole_stimulus += x;
          balancedDistribution (without (v.activations), objects, p_y_v);
          for (std::size_t y = 0; y < num_labels; ++y)
            num[y] += alpha[y] * p_y_v[y];
        }
        a = b;
      }
      double denom = 0.0;
      for (const auto x : num)
        denom += x;
      if (whole_hit && !(whole_stimulus > 0.0))
        continue;
      if (denom > 0.0)
        for (std::size_t y = 0; y < num_labels; ++y)
          response.beta[l][y] = num[y] / denom;
      break;
    }
  }
  std::vector<double> p_y_l, g (num_labels, 0.0);
  for (std::size_t l = 0; l < num_levels; ++l)
  {
    const bool reached = l < prop.levels.size () && !prop.levels[l].occurrences.empty ();
    balancedDistribution (reached ? without (d.levels[l].reached) : d.levels[l].reached, objects, p_y_l);
    for (std::size_t y = 0; y < num_labels; ++y)
      g[y] += response.beta[l][y] * p_y_l[y];
  }
  double denom = 0.0;
  for (const auto x : g)
    denom += x;
  if (denom > 0.0)
    for (std::size_t y = 0; y < num_labels; ++y)
      response.gamma[y] = g[y] / denom;
  return true;
}

bool
MotifHierarchy::classify (const ObjectGraph& object, MotifHierarchyResponse& response) const
{
  response = MotifHierarchyResponse ();
  std::string error;
  if (!internal::validateObjectGraph (object, d_->description_level, error))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifHierarchy::classify] %s\n", error.c_str ());
    return false;
  }
  internal::Propagation prop;
  internal::propagate (object, d_->max_level, d_->max_occurrences, prop);
  return d_->classifyPropagated (object, prop, response);
}

// ---------------------------------------------------------------- persistence

std::string
MotifHierarchy::toBytes () const
{
  internal::BinaryWriter w;
  d_->serialize (w);
  return w.bytes ();
}

bool
MotifHierarchy::fromBytes (const std::string& bytes, std::string* error)
{
  internal::BinaryReader r (bytes);
  MotifHierarchy h;
  if (!h.d_->deserialize (r, error))
    return false;
  if (r.remaining () != 0)
  {
    fail (error, "motif hierarchy: trailing bytes after the hierarchy");
    return false;
  }
  *this = std::move (h);
  return true;
}

void
MotifHierarchy::Data::serialize (internal::BinaryWriter& w, internal::PrototypePool* pool) const
{
  const auto& d = *this;
  const std::size_t num_labels = d.objects.size ();
  const bool condensed = internal::condenses (d);
  // A pool's rows have their own bins: only an unpooled hierarchy looks.
  std::size_t bins = kFpfhBins;
  if (!pool)
    for (const auto& lv : d.levels)
      for (const auto& v : lv.vertices)
        for (const auto& set : v.prototypes)
          if (bins == kFpfhBins)
            bins = internal::storedBins (set.sqrt_values);
  // The oldest version that holds the hierarchy.
  const std::uint32_t version = pool ? kPooledHierarchyVersion : bins != kFpfhBins ? 4u : condensed ? 3u : 2u;
  w.write<std::uint32_t> (kHierarchyTag);
  w.write<std::uint32_t> (version);
  w.write<std::uint32_t> (d.description_level);
  w.write<std::uint32_t> (d.max_level);
  w.write<std::uint32_t> (d.max_occurrences);
  w.write<std::uint8_t> (static_cast<std::uint8_t> (d.identity));
  w.write<std::uint8_t> (static_cast<std::uint8_t> (d.pooling));
  w.write<std::uint8_t> (d.use_index ? 1 : 0);
  w.write<double> (d.sigma);
  w.write<double> (d.tolerance);
  w.write<std::uint32_t> (d.whole_object_levels);
  if (version >= 3)
  {
    w.write<std::uint32_t> (d.max_prototypes);
    w.write<double> (d.condense_radius);
  }
  if (version == 4)
    w.write<std::uint32_t> (static_cast<std::uint32_t> (bins));
  w.writeVector (d.objects);
  w.write<std::uint32_t> (static_cast<std::uint32_t> (d.levels.size ()));
  for (const auto& lv : d.levels)
  {
    std::vector<std::uint32_t> reached (num_labels, 0);
    for (std::size_t y = 0; y < num_labels; ++y)
      reached[y] = at (lv.reached, y);
    w.writeVector (reached);
    w.write<std::uint64_t> (lv.vertices.size ());
    for (const auto& v : lv.vertices)
    {
      w.writeVector (v.key);
      std::vector<std::uint32_t> act (num_labels, 0);
      for (std::size_t y = 0; y < num_labels; ++y)
        act[y] = at (v.activations, y);
      w.writeVector (act);
      static const internal::PrototypeSet empty;
      for (std::size_t y = 0; y < num_labels; ++y)
      {
        const auto& set = y < v.prototypes.size () ? v.prototypes[y] : empty;
        if (pool)
          w.writeVector (pool->addRows (set.sqrt_values));
        else
          w.writeVector (internal::resizeRows (set.sqrt_values, kDescriptionSize, bins));
        // Weights and covering radii of a condensed hierarchy's non-empty sets.
        if (condensed && set.size () > 0)
        {
          w.writeVector (set.weights ());
          w.writeVector (set.radii ());
          w.writeVector (set.spreads ());
        }
      }
    }
    // Sorted edges as LEB128 varints of the deltas (mostly 1-2 bytes each).
    w.write<std::uint64_t> (lv.edges.size ());
    std::uint64_t previous = 0;
    for (const auto e : lv.edges)
    {
      std::uint64_t delta = e - previous;
      previous = e;
      do
      {
        const auto byte = static_cast<std::uint8_t> ((delta & 0x7F) | (delta > 0x7F ? 0x80 : 0));
        w.write<std::uint8_t> (byte);
        delta >>= 7;
      } while (delta > 0);
    }
  }
}

bool
MotifHierarchy::Data::deserialize (internal::BinaryReader& r, std::string* error, const internal::PrototypePool* pool)
{
  try
  {
    if (r.read<std::uint32_t> ("hierarchy tag") != kHierarchyTag)
    {
      fail (error, "not a motif hierarchy blob (bad tag)");
      return false;
    }
    const auto version = r.read<std::uint32_t> ("hierarchy version");
    if (version < 1 || version > kHierarchyVersion)
    {
      fail (error, "unsupported motif hierarchy version " + std::to_string (version));
      return false;
    }
    if ((version == kPooledHierarchyVersion) != (pool != nullptr))
    {
      fail (error, pool ? "motif hierarchy of version " + std::to_string (version) + " in a pooled ensemble"
                        : std::string ("motif hierarchy with pooled prototypes outside an ensemble"));
      return false;
    }
    MotifHierarchyData d;
    d.description_level = r.read<std::uint32_t> ("description level");
    d.max_level = r.read<std::uint32_t> ("max level");
    d.max_occurrences = r.read<std::uint32_t> ("max occurrences");
    const auto identity = r.read<std::uint8_t> ("identity");
    const auto pooling = r.read<std::uint8_t> ("pooling");
    const auto use_index = r.read<std::uint8_t> ("use index");
    d.sigma = r.read<double> ("sigma");
    d.tolerance = r.read<double> ("tolerance");
    // Version 1 (the paper's hierarchy) has no whole-object motifs.
    d.whole_object_levels = version >= 2 ? r.read<std::uint32_t> ("whole-object levels") : 0u;
    if (version >= 3)
    {
      d.max_prototypes = r.read<std::uint32_t> ("prototype budget");
      d.condense_radius = r.read<double> ("condensation radius");
      if (!(d.condense_radius >= 0.0 && d.condense_radius < 1.0) || (version == 3 && !internal::condenses (d)))
        throw internal::FormatError ("invalid condensation parameters");
    }
    const std::size_t bins = version == 4 ? r.read<std::uint32_t> ("description bins") : kFpfhBins;
    if (bins != kFpfhBins && bins != kDescriptionSize)
      throw internal::FormatError ("prototypes of " + std::to_string (bins) + " bins");
    if (d.description_level == 0 || d.max_level == 0 || d.max_occurrences == 0 || identity > 1 || pooling > 1 ||
        use_index > 1 || !(d.sigma > 0.0) || !std::isfinite (d.sigma) || !(d.tolerance >= 0.0) || d.tolerance >= 1.0)
      throw internal::FormatError ("invalid hierarchy parameters");
    d.identity = static_cast<MotifIdentity> (identity);
    d.pooling = static_cast<ActivationPooling> (pooling);
    d.use_index = use_index != 0;
    d.objects = r.readVector<std::uint32_t> ("training counts");
    const std::size_t num_labels = d.objects.size ();
    const auto num_levels = r.read<std::uint32_t> ("number of levels");
    if (num_levels > d.max_level)
      throw internal::FormatError ("more levels than the max level");
    const bool labeled = d.identity == MotifIdentity::LABELED_GRAPH;
    for (std::uint32_t l = 0; l < num_levels; ++l)
    {
      d.levels.emplace_back ();
      auto& lv = d.levels.back ();
      lv.reached = r.readVector<std::uint32_t> ("level counts");
      if (lv.reached.size () != num_labels)
        throw internal::FormatError ("level counts size mismatch");
      for (std::size_t y = 0; y < num_labels; ++y)
        if (lv.reached[y] > d.objects[y])
          throw internal::FormatError ("level count exceeds training count");
      // Every vertex needs at least a key length, activations and prototype lengths.
      const auto num_vertices = r.readCount (8 * (2 + num_labels), "number of motif vertices");
      lv.vertices.resize (static_cast<std::size_t> (num_vertices));
      for (std::size_t i = 0; i < lv.vertices.size (); ++i)
      {
        auto& v = lv.vertices[i];
        v.key = r.readVector<std::uint32_t> ("motif key");
        if (!internal::isWellFormedKey (v.key, labeled) || internal::motifSize (v.key) < l + 1)
          throw internal::FormatError ("malformed motif key");
        if (!lv.lookup.emplace (v.key, static_cast<std::uint32_t> (i)).second)
          throw internal::FormatError ("duplicate motif key");
        v.activations = r.readVector<std::uint32_t> ("activation counts");
        if (v.activations.size () != num_labels)
          throw internal::FormatError ("activation counts size mismatch");
        for (std::size_t y = 0; y < num_labels; ++y)
          if (v.activations[y] > d.objects[y])
            throw internal::FormatError ("activation count exceeds training count");
        v.prototypes.resize (num_labels);
        for (std::size_t y = 0; y < num_labels; ++y)
        {
          std::vector<float> s;
          if (pool)
          {
            // The pool's rows were checked when it was read.
            const auto ids = r.readVector<std::uint32_t> ("prototype indices");
            s.resize (ids.size () * kDescriptionSize);
            for (std::size_t i = 0; i < ids.size (); ++i)
            {
              if (ids[i] >= pool->size ())
                throw internal::FormatError ("prototype index beyond the pool");
              std::copy_n (pool->rows.begin () + static_cast<std::ptrdiff_t> (ids[i] * kDescriptionSize),
                           kDescriptionSize, s.begin () + static_cast<std::ptrdiff_t> (i * kDescriptionSize));
            }
          }
          else
            s = internal::readPrototypeRows (r, bins, "prototypes");
          std::vector<std::uint32_t> weights;
          std::vector<float> radii, spreads;
          if (internal::condenses (d) && !s.empty ())
          {
            weights = r.readVector<std::uint32_t> ("prototype weights");
            radii = r.readVector<float> ("covering radii");
            spreads = r.readVector<float> ("prototype spreads");
          }
          if (!v.prototypes[y].assign (std::move (s), std::move (weights), std::move (radii), std::move (spreads)))
            throw internal::FormatError ("invalid prototype weights, covering radii or spreads");
        }
      }
      const auto num_edges = r.readCount (1, "motif edges");
      lv.edges.resize (static_cast<std::size_t> (num_edges));
      std::uint64_t previous = 0;
      for (std::size_t k = 0; k < lv.edges.size (); ++k)
      {
        std::uint64_t delta = 0;
        for (int shift = 0;; shift += 7)
        {
          const auto byte = r.read<std::uint8_t> ("motif edge");
          if (shift > 63 || (shift == 63 && (byte & 0x7E)))
            throw internal::FormatError ("invalid motif edge encoding");
          delta |= static_cast<std::uint64_t> (byte & 0x7F) << shift;
          if (!(byte & 0x80))
            break;
        }
        if (k > 0 && delta == 0)
          throw internal::FormatError ("duplicate motif edge");
        const std::uint64_t e = previous + delta;
        if (e < previous)
          throw internal::FormatError ("invalid motif edge");
        previous = e;
        const std::uint64_t a = e >> 32, b = e & 0xFFFFFFFFull;
        if (a > b || b >= lv.vertices.size ())
          throw internal::FormatError ("invalid motif edge");
        lv.edges[k] = e;
      }
    }
    buildIndexes (d);
    static_cast<MotifHierarchyData&> (*this) = std::move (d);
    return true;
  }
  catch (const internal::FormatError& e)
  {
    fail (error, std::string ("motif hierarchy: ") + e.what ());
    return false;
  }
}

} // namespace shape_motif
} // namespace pcl
