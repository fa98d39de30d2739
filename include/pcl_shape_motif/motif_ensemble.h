#pragma once
/// \file motif_ensemble.h
/// Shape motif hierarchy ensemble HE = {H_f : f in description levels}
/// (paper Sec. "Shape Motif Hierarchy Ensemble", Alg. 3, Eqs. 4-5), PCL-free,
/// on pcl::shape_motif::ObjectGraph whose words[f - 1] are filled for every
/// description level f of the ensemble.
///
/// - y* = argmax_y  sum_i gamma_i(y) / sum_y' sum_i gamma_i(y')   (Eq. 4);
///   EnsembleVoting::MAJORITY: every hierarchy votes for its argmax gamma,
///   most votes wins, ties broken by the Eq. 4 score, then by the lower label.
/// - confidence = the normalized Eq. 4 score of y* (both votings).
/// - responses r_y = 1/|D| sum_i gamma_i(y)  (Eq. 5, not normalized over y).
/// - A query that activates no motif vertex in any hierarchy (e.g. its words
///   never occurred in training) gets all responses 0, label -1 ("unknown")
///   and confidence 0. Exact ties of Eq. 4 go to the lower label index.
///
/// Every hierarchy propagates the same segment sets (they depend on the
/// adjacency only), so an object is propagated once and its occurrence
/// descriptions are shared; each hierarchy adds its own word motif keys.
///
/// Determinism: training propagates objects in parallel and inserts them in
/// object order, so the serialized bytes do not depend on the thread count;
/// train(A) + addTrainingInstances(B) and merge of models trained on A and B
/// give the same model as train(A u B) (same bytes when B's categories are
/// the same) when the hierarchies are exact. With a prototype budget the
/// condensation runs at other points of the three (after each chunk of
/// training objects, after each incremental call, after the merge), so the
/// representatives differ; each stays within its stated error bound of the
/// exact model (see MotifHierarchy::setMaxPrototypes). Batch classification runs objects in parallel; every result is
/// computed independently, so it does not depend on the thread count.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/motif_hierarchy.h>
#include <pcl_shape_motif/object_graph.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
enum class EnsembleVoting : std::uint8_t
{
  SUM = 0,     ///< Eq. 4: argmax of the normalized sum of gamma
  MAJORITY = 1 ///< hard majority vote of the hierarchies' argmax gamma
};

struct PCL_SHAPE_MOTIF_EXPORT MotifEnsembleResult
{
  int label = -1;                ///< y*, -1 = unknown
  std::string name = "unknown";  ///< category name of y*
  double confidence = 0.0;       ///< normalized Eq. 4 score of y*
  std::vector<double> scores;    ///< normalized Eq. 4 score per label (all 0 if unknown)
  std::vector<double> responses; ///< r_y (Eq. 5) per label
  /// Description familiarity in [0, 1]: the share of the query's segments
  /// whose description has training company, averaged over the hierarchies
  /// (mean over described segments of min(1, segment_support / support unit),
  /// see setSupportUnit).
  /// Eqs. 2-5 normalize this evidence away; it says whether the query looks
  /// like anything trained at all. 0 when nothing is described.
  double description_familiarity = 0.0;
  /// Per hierarchy (same order as getDescriptionLevels()): beta per motif
  /// level and label (Eq. 2), gamma per label (Eq. 3).
  std::vector<MotifHierarchyResponse> hierarchies;
  /// Wall time [ms] of classify(): propagation of the query (once for all
  /// hierarchies), per-hierarchy keys + stimuli + Eqs. 2-3, and Eqs. 4-5.
  double propagation_ms = 0.0;
  double stimulus_ms = 0.0;
  double fusion_ms = 0.0;
};

class PCL_SHAPE_MOTIF_EXPORT MotifEnsemble
{
public:
  /// Kernel mass that makes a segment familiar: about a third of one training
  /// segment with an identical description (chosen by measurement among 0.1,
  /// 0.3, 1 and 3 for the paper's mean FPFH descriptions: it separated noise
  /// and clutter from held-out objects best).
  static constexpr double kSupportUnit = 0.3;
  /// The same for descriptions with normal scatter, which give every segment
  /// more company (chosen among 0.3, 1 and 3 the same way).
  static constexpr double kScatterSupportUnit = 1.0;

  using Ptr = std::shared_ptr<MotifEnsemble>;
  using ConstPtr = std::shared_ptr<const MotifEnsemble>;

  MotifEnsemble ();

  /// Description levels f (>= 1, distinct), one hierarchy each; default {1, 2, 3}.
  /// Only before training.
  bool
  setDescriptionLevels (const std::vector<unsigned>& levels);
  const std::vector<unsigned>&
  getDescriptionLevels () const
  {
    return levels_;
  }

  /// Category names; labels passed to train() index this list. Only before
  /// training (or with the identical list).
  bool
  setCategoryNames (const std::vector<std::string>& names);
  const std::vector<std::string>&
  getCategoryNames () const
  {
    return names_;
  }
  /// Index of a category name, -1 if absent.
  int
  getCategoryIndex (const std::string& name) const;

  // Structural parameters of every hierarchy (only before training).
  bool
  setMaxLevel (unsigned max_level);
  unsigned
  getMaxLevel () const
  {
    return max_level_;
  }
  bool
  setMaxOccurrencesPerLevel (unsigned k);
  unsigned
  getMaxOccurrencesPerLevel () const
  {
    return max_occurrences_;
  }
  bool
  setIdentity (MotifIdentity identity);
  MotifIdentity
  getIdentity () const
  {
    return identity_;
  }
  /// See MotifHierarchy::setWholeObjectLevels (default 1; 0 is the paper).
  bool
  setWholeObjectLevels (unsigned levels);
  unsigned
  getWholeObjectLevels () const
  {
    return whole_object_levels_;
  }
  /// Kernel mass that makes a segment familiar (description_familiarity):
  /// kSupportUnit by default, kScatterSupportUnit for descriptions with
  /// normal scatter. Not stored: the model that owns the ensemble sets it
  /// from its description parameters. False for a value that is not > 0.
  bool
  setSupportUnit (double unit);
  double
  getSupportUnit () const
  {
    return support_unit_;
  }
  /// Condensation of every hierarchy: see MotifHierarchy::setMaxPrototypes
  /// (default 0 and 0: exact). Only before training.
  bool
  setMaxPrototypes (unsigned max_prototypes);
  unsigned
  getMaxPrototypes () const
  {
    return max_prototypes_;
  }
  bool
  setCondenseRadius (double radius);
  double
  getCondenseRadius () const
  {
    return condense_radius_;
  }
  /// Largest MotifHierarchy::getKernelErrorBound over the hierarchies.
  double
  getKernelErrorBound () const;

  // Inference parameters of every hierarchy (any time).
  void
  setSigma (double sigma);
  double
  getSigma () const
  {
    return sigma_;
  }
  void
  setPooling (ActivationPooling pooling);
  void
  setKernelTolerance (double tolerance);
  void
  setUseIndex (bool use_index);
  void
  setVoting (EnsembleVoting voting)
  {
    voting_ = voting;
  }
  EnsembleVoting
  getVoting () const
  {
    return voting_;
  }

  /// Threads for training and batch classification (0 = OpenMP default).
  void
  setNumberOfThreads (unsigned threads)
  {
    threads_ = threads;
  }

  /// Clears the hierarchies and trains on \a objects with \a labels (indices
  /// into the category names). False (model cleared) on any invalid input.
  bool
  train (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels);
  /// Incremental learning (Alg. 2 on top of the current model).
  bool
  addTrainingInstance (const ObjectGraph& object, int label);
  /// Several objects; all are validated first, none is added if one is invalid.
  bool
  addTrainingInstances (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels);
  /// Adds a model trained on another shard (same description levels, category
  /// names and structural parameters; the caller guarantees the same
  /// dictionary). Equivalent to adding the other shard's objects after ours.
  bool
  merge (const MotifEnsemble& other, std::string* error = nullptr);
  void
  clear ();

  bool
  isTrained () const;

  /// Alg. 3 / Eqs. 4-5 for one object. False (result reset to unknown) on an
  /// untrained model, an invalid graph or missing words.
  /// \param object the query's object graph, words assigned
  /// \param result label, confidence, responses and per-hierarchy evidence
  /// \param leave_out_label >= 0: \a object is one of the training objects,
  /// of that label; the result is the one a model trained without it would
  /// give (its prototypes and counts are taken off: exact leave one out).
  bool
  classify (const ObjectGraph& object, MotifEnsembleResult& result, int leave_out_label = -1) const;
  /// Batch, in parallel (results[i] as classify (objects[i], results[i])).
  /// Returns true if all succeeded.
  bool
  classify (const std::vector<ObjectGraph>& objects, std::vector<MotifEnsembleResult>& results) const;

  std::size_t
  getNumberOfHierarchies () const
  {
    return hierarchies_.size ();
  }
  const MotifHierarchy&
  getHierarchy (std::size_t i) const
  {
    return hierarchies_.at (i);
  }

  /// Exact blob of the whole ensemble (parameters, names, every hierarchy).
  std::string
  toBytes () const;
  /// Replaces *this on success; unchanged on failure (damaged, truncated or
  /// trailing bytes), with \a error set.
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

private:
  void
  serialize (internal::BinaryWriter& writer) const;
  bool
  deserialize (internal::BinaryReader& reader, std::string* error);
  void
  rebuildHierarchies ();
  bool
  validate (const ObjectGraph& object, std::string& error) const;
  void
  finalizeIndexes ();
  /// Condenses (in parallel) the sets collectSetsToCondense picks.
  void
  condense (bool streaming);

  std::vector<unsigned> levels_{1, 2, 3};
  std::vector<std::string> names_;
  unsigned max_level_ = defaults::kMaxMotifLevel;
  unsigned max_occurrences_ = defaults::kMaxOccurrencesPerLevel;
  MotifIdentity identity_ = MotifIdentity::LABELED_GRAPH;
  unsigned whole_object_levels_ = defaults::kWholeObjectLevels;
  unsigned max_prototypes_ = 0;
  double condense_radius_ = 0.0;
  double support_unit_ = kSupportUnit;
  double sigma_ = defaults::kSigma;
  ActivationPooling pooling_ = ActivationPooling::MAX;
  double tolerance_ = 1e-12;
  bool use_index_ = true;
  EnsembleVoting voting_ = EnsembleVoting::SUM;
  unsigned threads_ = 0;
  std::vector<MotifHierarchy> hierarchies_;
};

} // namespace shape_motif
} // namespace pcl
