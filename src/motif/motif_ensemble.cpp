#include <pcl_shape_motif/motif_ensemble.h>

#include "common/binary_io.h"
#include "common/description_rows.h"
#include "motif/motif_hierarchy_data.h"
#include "motif/propagation.h"
#include "motif/prototype_pool.h"

#include <pcl/console/print.h>

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace pcl
{
namespace shape_motif
{
namespace
{
constexpr std::uint32_t kEnsembleTag = 0x31454D53; // "SME1"
// 2: whole-object levels; 3: condensation budget and radius (written only when
// condensing); 4: the distinct prototypes stored once, before the hierarchies,
// with the condensation parameters always.
constexpr std::uint32_t kEnsembleVersion = 4;
constexpr std::size_t kTrainChunk = 64; // objects propagated in parallel before in-order insertion

void
fail (std::string* error, const std::string& message)
{
  if (error)
    *error = message;
}

int
threadCount (unsigned threads)
{
  return threads > 0 ? static_cast<int> (threads) : omp_get_max_threads ();
}
} // namespace

MotifEnsemble::MotifEnsemble () { rebuildHierarchies (); }

void
MotifEnsemble::rebuildHierarchies ()
{
  hierarchies_.clear ();
  for (const auto f : levels_)
  {
    MotifHierarchy h (f);
    h.setMaxLevel (max_level_);
    h.setMaxOccurrencesPerLevel (max_occurrences_);
    h.setIdentity (identity_);
    h.setWholeObjectLevels (whole_object_levels_);
    h.setMaxPrototypes (max_prototypes_);
    h.setCondenseRadius (condense_radius_);
    h.setSigma (sigma_);
    h.setPooling (pooling_);
    h.setKernelTolerance (tolerance_);
    h.setUseIndex (use_index_);
    hierarchies_.push_back (std::move (h));
  }
}

bool
MotifEnsemble::isTrained () const
{
  for (const auto& h : hierarchies_)
    if (h.getNumberOfLabels () > 0)
      return true;
  return false;
}

void
MotifEnsemble::clear ()
{
  rebuildHierarchies ();
}

bool
MotifEnsemble::setDescriptionLevels (const std::vector<unsigned>& levels)
{
  std::set<unsigned> unique (levels.begin (), levels.end ());
  if (levels.empty () || unique.size () != levels.size () || unique.count (0) || isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setDescriptionLevels] need distinct levels >= 1, before training\n");
    return false;
  }
  levels_ = levels;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setCategoryNames (const std::vector<std::string>& names)
{
  if (isTrained () && names != names_)
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setCategoryNames] cannot rename categories of a trained model\n");
    return false;
  }
  std::set<std::string> unique (names.begin (), names.end ());
  if (unique.size () != names.size ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setCategoryNames] duplicate category name\n");
    return false;
  }
  names_ = names;
  return true;
}

int
MotifEnsemble::getCategoryIndex (const std::string& name) const
{
  const auto it = std::find (names_.begin (), names_.end (), name);
  return it == names_.end () ? -1 : static_cast<int> (it - names_.begin ());
}

bool
MotifEnsemble::setMaxLevel (unsigned max_level)
{
  if (max_level == 0 || isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setMaxLevel] max level must be >= 1, before training\n");
    return false;
  }
  max_level_ = max_level;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setMaxOccurrencesPerLevel (unsigned k)
{
  if (k == 0 || isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setMaxOccurrencesPerLevel] K must be >= 1, before training\n");
    return false;
  }
  max_occurrences_ = k;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setIdentity (MotifIdentity identity)
{
  if (isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setIdentity] identity must be set before training\n");
    return false;
  }
  identity_ = identity;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setSupportUnit (double unit)
{
  if (!(unit > 0.0 && std::isfinite (unit)))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setSupportUnit] %g is not > 0.\n", unit);
    return false;
  }
  support_unit_ = unit;
  return true;
}

bool
MotifEnsemble::setWholeObjectLevels (unsigned levels)
{
  if (isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setWholeObjectLevels] must be set before training\n");
    return false;
  }
  whole_object_levels_ = levels;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setMaxPrototypes (unsigned max_prototypes)
{
  if (isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setMaxPrototypes] must be set before training\n");
    return false;
  }
  max_prototypes_ = max_prototypes;
  rebuildHierarchies ();
  return true;
}

bool
MotifEnsemble::setCondenseRadius (double radius)
{
  if (isTrained () || !(radius >= 0.0) || !(radius < 1.0))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setCondenseRadius] radius must be in [0, 1), before training\n");
    return false;
  }
  condense_radius_ = radius;
  rebuildHierarchies ();
  return true;
}

double
MotifEnsemble::getKernelErrorBound () const
{
  double bound = 0.0;
  for (const auto& h : hierarchies_)
    bound = std::max (bound, h.getKernelErrorBound ());
  return bound;
}

void
MotifEnsemble::condense (bool streaming)
{
  std::vector<internal::PrototypeSet*> sets;
  for (auto& h : hierarchies_)
    internal::collectSetsToCondense (*h.d_, streaming, sets);
  const long n = static_cast<long> (sets.size ());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threadCount(threads_))
  for (long i = 0; i < n; ++i)
    sets[i]->condense (max_prototypes_, condense_radius_);
}

void
MotifEnsemble::setSigma (double sigma)
{
  if (!(sigma > 0.0) || !std::isfinite (sigma))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setSigma] sigma must be finite and > 0\n");
    return;
  }
  sigma_ = sigma;
  for (auto& h : hierarchies_)
    h.setSigma (sigma);
}

void
MotifEnsemble::setPooling (ActivationPooling pooling)
{
  pooling_ = pooling;
  for (auto& h : hierarchies_)
    h.setPooling (pooling);
}

void
MotifEnsemble::setKernelTolerance (double tolerance)
{
  if (!(tolerance >= 0.0) || tolerance >= 1.0)
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::setKernelTolerance] tolerance must be in [0, 1)\n");
    return;
  }
  tolerance_ = tolerance;
  for (auto& h : hierarchies_)
    h.setKernelTolerance (tolerance);
}

void
MotifEnsemble::setUseIndex (bool use_index)
{
  use_index_ = use_index;
  for (auto& h : hierarchies_)
    h.setUseIndex (use_index);
}

bool
MotifEnsemble::validate (const ObjectGraph& object, std::string& error) const
{
  for (const auto f : levels_)
    if (!internal::validateObjectGraph (object, f, error))
      return false;
  return true;
}

void
MotifEnsemble::finalizeIndexes ()
{
  condense (false);
  std::vector<internal::PrototypeSet*> dirty;
  for (auto& h : hierarchies_)
    for (auto& lv : h.d_->levels)
      lv.flushEdges ();
  for (auto& h : hierarchies_)
    for (auto& lv : h.d_->levels)
      for (auto& v : lv.vertices)
        for (auto& p : v.prototypes)
          if (!p.indexed ())
            dirty.push_back (&p);
  const long n = static_cast<long> (dirty.size ());
#pragma omp parallel for schedule(dynamic, 16) num_threads(threadCount(threads_))
  for (long i = 0; i < n; ++i)
    dirty[i]->buildIndex ();
}

bool
MotifEnsemble::addTrainingInstances (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels)
{
  if (objects.size () != labels.size ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::addTrainingInstances] %zu objects but %zu labels\n", objects.size (),
               labels.size ());
    return false;
  }
  if (names_.empty ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::addTrainingInstances] set the category names first\n");
    return false;
  }
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    std::string error;
    if (labels[i] < 0 || static_cast<std::size_t> (labels[i]) >= names_.size ())
      error = "label " + std::to_string (labels[i]) + " is not a category index";
    else
      validate (objects[i], error);
    if (!error.empty ())
    {
      PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::addTrainingInstances] object %zu: %s\n", i, error.c_str ());
      return false;
    }
  }
  const std::size_t num_h = hierarchies_.size ();
  const bool labeled = identity_ == MotifIdentity::LABELED_GRAPH;
  for (std::size_t start = 0; start < objects.size (); start += kTrainChunk)
  {
    const std::size_t end = std::min (objects.size (), start + kTrainChunk);
    std::vector<internal::Propagation> props (end - start);
    std::vector<std::vector<std::vector<internal::MotifKey>>> keys ((end - start) * num_h);
    const long count = static_cast<long> (end - start);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threadCount(threads_))
    for (long i = 0; i < count; ++i)
    {
      const auto& obj = objects[start + i];
      internal::propagate (obj, max_level_, max_occurrences_, props[i]);
      for (std::size_t h = 0; h < num_h; ++h)
        internal::computeKeys (obj, props[i], levels_[h], labeled, keys[i * num_h + h]);
    }
    for (long i = 0; i < count; ++i)
      for (std::size_t h = 0; h < num_h; ++h)
        hierarchies_[h].d_->insert (props[i], keys[i * num_h + h], labels[start + i]);
    condense (true);
  }
  // Every hierarchy knows every category, even one absent from this shard.
  for (auto& h : hierarchies_)
    if (h.d_->objects.size () < names_.size ())
      h.d_->objects.resize (names_.size (), 0);
  finalizeIndexes ();
  return true;
}

bool
MotifEnsemble::train (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels)
{
  rebuildHierarchies ();
  if (!addTrainingInstances (objects, labels))
  {
    rebuildHierarchies ();
    return false;
  }
  return true;
}

bool
MotifEnsemble::addTrainingInstance (const ObjectGraph& object, int label)
{
  return addTrainingInstances (std::vector<ObjectGraph>{object}, std::vector<int>{label});
}

bool
MotifEnsemble::merge (const MotifEnsemble& other, std::string* error)
{
  if (other.levels_ != levels_)
  {
    fail (error, "models have different description levels");
    return false;
  }
  if (other.names_ != names_)
  {
    fail (error, "models have different category names");
    return false;
  }
  if (other.max_level_ != max_level_ || other.max_occurrences_ != max_occurrences_ || other.identity_ != identity_ ||
      other.whole_object_levels_ != whole_object_levels_ || other.max_prototypes_ != max_prototypes_ ||
      other.condense_radius_ != condense_radius_)
  {
    fail (error, "models differ in max level, max occurrences per level, motif identity, whole-object levels or "
                 "condensation (budget, radius)");
    return false;
  }
  std::vector<MotifHierarchy> merged (hierarchies_);
  for (std::size_t h = 0; h < merged.size (); ++h)
    if (!merged[h].merge (other.hierarchies_[h], error))
      return false;
  // Categories absent from both shards still have a slot.
  for (auto& h : merged)
    if (h.d_->objects.size () < names_.size ())
      h.d_->objects.resize (names_.size (), 0);
  hierarchies_.swap (merged);
  return true;
}

bool
MotifEnsemble::classify (const ObjectGraph& object, MotifEnsembleResult& result, int leave_out_label) const
{
  result = MotifEnsembleResult ();
  const std::size_t num_labels = names_.size ();
  result.scores.assign (num_labels, 0.0);
  result.responses.assign (num_labels, 0.0);
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::classify] the model is not trained\n");
    return false;
  }
  std::string error;
  if (!validate (object, error))
  {
    PCL_ERROR ("[pcl::shape_motif::MotifEnsemble::classify] %s\n", error.c_str ());
    return false;
  }
  using Clock = std::chrono::steady_clock;
  auto ms = [] (Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli> (b - a).count ();
  };
  const auto t0 = Clock::now ();
  internal::Propagation prop;
  internal::propagate (object, max_level_, max_occurrences_, prop);
  const auto t1 = Clock::now ();
  result.propagation_ms = ms (t0, t1);
  result.hierarchies.resize (hierarchies_.size ());
  std::vector<double> sum (num_labels, 0.0);
  std::vector<unsigned> votes (num_labels, 0);
  for (std::size_t h = 0; h < hierarchies_.size (); ++h)
  {
    auto& r = result.hierarchies[h];
    hierarchies_[h].d_->classifyPropagated (object, prop, r, leave_out_label);
    r.gamma.resize (num_labels, 0.0);
    for (auto& b : r.beta)
      b.resize (num_labels, 0.0);
    int best = -1;
    for (std::size_t y = 0; y < num_labels; ++y)
    {
      sum[y] += r.gamma[y];
      if (r.gamma[y] > 0.0 && (best < 0 || r.gamma[y] > r.gamma[best]))
        best = static_cast<int> (y);
    }
    if (best >= 0)
      ++votes[best];
    double familiar = 0.0;
    for (const double support : r.segment_support)
      familiar += std::min (1.0, support / support_unit_);
    if (!r.segment_support.empty ())
      result.description_familiarity += familiar / static_cast<double> (r.segment_support.size ());
  }
  if (!hierarchies_.empty ())
    result.description_familiarity /= static_cast<double> (hierarchies_.size ());
  const auto t2 = Clock::now ();
  result.stimulus_ms = ms (t1, t2);
  struct FusionTimer
  {
    MotifEnsembleResult& r;
    Clock::time_point t;
    ~FusionTimer () { r.fusion_ms = std::chrono::duration<double, std::milli> (Clock::now () - t).count (); }
  } fusion_timer{result, t2};
  double total = 0.0;
  for (std::size_t y = 0; y < num_labels; ++y)
  {
    total += sum[y];
    result.responses[y] = sum[y] / static_cast<double> (hierarchies_.size ());
  }
  if (!(total > 0.0))
    return true; // unknown: nothing activated
  for (std::size_t y = 0; y < num_labels; ++y)
    result.scores[y] = sum[y] / total;
  int best = 0;
  for (std::size_t y = 1; y < num_labels; ++y)
  {
    const bool better =
        voting_ == EnsembleVoting::MAJORITY
            ? (votes[y] > votes[best] || (votes[y] == votes[best] && result.scores[y] > result.scores[best]))
            : result.scores[y] > result.scores[best];
    if (better)
      best = static_cast<int> (y);
  }
  result.label = best;
  result.name = names_[best];
  result.confidence = result.scores[best];
  return true;
}

bool
MotifEnsemble::classify (const std::vector<ObjectGraph>& objects, std::vector<MotifEnsembleResult>& results) const
{
  results.assign (objects.size (), MotifEnsembleResult ());
  const long n = static_cast<long> (objects.size ());
  int failures = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threadCount(threads_)) reduction(+ : failures)
  for (long i = 0; i < n; ++i)
    if (!classify (objects[i], results[i]))
      ++failures;
  return failures == 0;
}

std::string
MotifEnsemble::toBytes () const
{
  internal::BinaryWriter w;
  const bool condensed = max_prototypes_ > 0 || condense_radius_ > 0.0;
  w.write<std::uint32_t> (kEnsembleTag);
  w.write<std::uint32_t> (pool_prototypes_ ? kEnsembleVersion : condensed ? 3u : 2u);
  w.writeVector (std::vector<std::uint32_t> (levels_.begin (), levels_.end ()));
  w.write<std::uint64_t> (names_.size ());
  for (const auto& n : names_)
    w.writeString (n);
  w.write<std::uint32_t> (max_level_);
  w.write<std::uint32_t> (max_occurrences_);
  w.write<std::uint8_t> (static_cast<std::uint8_t> (identity_));
  w.write<std::uint8_t> (static_cast<std::uint8_t> (pooling_));
  w.write<std::uint8_t> (static_cast<std::uint8_t> (voting_));
  w.write<std::uint8_t> (use_index_ ? 1 : 0);
  w.write<double> (sigma_);
  w.write<double> (tolerance_);
  w.write<std::uint32_t> (whole_object_levels_);
  if (condensed || pool_prototypes_)
  {
    w.write<std::uint32_t> (max_prototypes_);
    w.write<double> (condense_radius_);
  }
  if (!pool_prototypes_)
  {
    for (const auto& h : hierarchies_)
      h.d_->serialize (w);
    return w.bytes ();
  }
  // The hierarchies fill the pool as they are written; the pool goes first.
  internal::PrototypePool pool;
  internal::BinaryWriter hierarchies;
  for (const auto& h : hierarchies_)
    h.d_->serialize (hierarchies, &pool);
  const std::size_t bins = internal::storedBins (pool.rows);
  w.write<std::uint32_t> (static_cast<std::uint32_t> (bins));
  w.writeVector (internal::resizeRows (pool.rows, kDescriptionSize, bins));
  w.writeBytes (hierarchies.bytes ());
  return w.bytes ();
}

bool
MotifEnsemble::fromBytes (const std::string& bytes, std::string* error)
{
  internal::BinaryReader r (bytes);
  try
  {
    if (r.read<std::uint32_t> ("ensemble tag") != kEnsembleTag)
    {
      fail (error, "not a motif ensemble blob (bad tag)");
      return false;
    }
    const auto version = r.read<std::uint32_t> ("ensemble version");
    if (version < 1 || version > kEnsembleVersion)
    {
      fail (error, "unsupported motif ensemble version " + std::to_string (version));
      return false;
    }
    MotifEnsemble e;
    const auto levels = r.readVector<std::uint32_t> ("description levels");
    const auto num_names = r.readCount (8, "category names");
    std::vector<std::string> names;
    for (std::uint64_t i = 0; i < num_names; ++i)
      names.push_back (r.readString ("category name"));
    e.max_level_ = r.read<std::uint32_t> ("max level");
    e.max_occurrences_ = r.read<std::uint32_t> ("max occurrences");
    const auto identity = r.read<std::uint8_t> ("identity");
    const auto pooling = r.read<std::uint8_t> ("pooling");
    const auto voting = r.read<std::uint8_t> ("voting");
    const auto use_index = r.read<std::uint8_t> ("use index");
    e.sigma_ = r.read<double> ("sigma");
    e.tolerance_ = r.read<double> ("tolerance");
    e.whole_object_levels_ = version >= 2 ? r.read<std::uint32_t> ("whole-object levels") : 0u;
    if (version >= 3)
    {
      e.max_prototypes_ = r.read<std::uint32_t> ("prototype budget");
      e.condense_radius_ = r.read<double> ("condensation radius");
      if (!(e.condense_radius_ >= 0.0 && e.condense_radius_ < 1.0) ||
          (version == 3 && e.max_prototypes_ == 0 && e.condense_radius_ == 0.0))
        throw internal::FormatError ("invalid condensation parameters");
    }
    e.pool_prototypes_ = version >= 4;
    internal::PrototypePool pool;
    if (e.pool_prototypes_)
    {
      const std::size_t bins = r.read<std::uint32_t> ("prototype bins");
      if (bins != kFpfhBins && bins != kDescriptionSize)
        throw internal::FormatError ("prototypes of " + std::to_string (bins) + " bins");
      pool.rows = internal::readPrototypeRows (r, bins, "prototype pool");
    }
    std::set<std::uint32_t> unique (levels.begin (), levels.end ());
    std::set<std::string> unique_names (names.begin (), names.end ());
    if (levels.empty () || unique.size () != levels.size () || unique.count (0) ||
        unique_names.size () != names.size () || e.max_level_ == 0 || e.max_occurrences_ == 0 || identity > 1 ||
        pooling > 1 || voting > 1 || use_index > 1 || !(e.sigma_ > 0.0) || !std::isfinite (e.sigma_) ||
        !(e.tolerance_ >= 0.0) || e.tolerance_ >= 1.0)
      throw internal::FormatError ("invalid ensemble parameters");
    e.levels_.assign (levels.begin (), levels.end ());
    e.names_ = names;
    e.identity_ = static_cast<MotifIdentity> (identity);
    e.pooling_ = static_cast<ActivationPooling> (pooling);
    e.voting_ = static_cast<EnsembleVoting> (voting);
    e.use_index_ = use_index != 0;
    e.hierarchies_.clear ();
    for (const auto f : e.levels_)
    {
      MotifHierarchy h;
      std::string herror;
      if (!h.d_->deserialize (r, &herror, e.pool_prototypes_ ? &pool : nullptr))
        throw internal::FormatError (herror);
      if (h.getDescriptionLevel () != f || h.getMaxLevel () != e.max_level_ ||
          h.getMaxOccurrencesPerLevel () != e.max_occurrences_ || h.getIdentity () != e.identity_ ||
          h.getWholeObjectLevels () != e.whole_object_levels_ || h.getMaxPrototypes () != e.max_prototypes_ ||
          h.getCondenseRadius () != e.condense_radius_ || h.getNumberOfLabels () > e.names_.size ())
        throw internal::FormatError ("hierarchy inconsistent with the ensemble parameters");
      e.hierarchies_.push_back (std::move (h));
    }
    if (r.remaining () != 0)
    {
      fail (error, "motif ensemble: trailing bytes after the ensemble");
      return false;
    }
    e.threads_ = threads_;
    *this = std::move (e);
    return true;
  }
  catch (const internal::FormatError& ex)
  {
    fail (error, std::string ("motif ensemble: ") + ex.what ());
    return false;
  }
}

std::size_t
MotifEnsemble::getNumberOfDistinctPrototypes () const
{
  internal::PrototypePool pool;
  for (const auto& h : hierarchies_)
    for (const auto& lv : h.d_->levels)
      for (const auto& v : lv.vertices)
        for (const auto& set : v.prototypes)
          pool.addRows (set.sqrt_values);
  return pool.size ();
}

} // namespace shape_motif
} // namespace pcl
