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
/// How the ensemble fuses the hierarchies' gamma into a label (MotifEnsemble::setVoting).
enum class EnsembleVoting : std::uint8_t
{
  SUM = 0,     ///< Eq. 4: argmax of the normalized sum of gamma
  MAJORITY = 1 ///< hard majority vote of the hierarchies' argmax gamma
};

/// Classification of one object graph by a MotifEnsemble (Alg. 3, Eqs. 4-5).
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
  double stimulus_ms = 0.0; ///< per-hierarchy word motif keys, Eq. 1 stimuli and Eqs. 2-3 [ms]
  double fusion_ms = 0.0;   ///< Eqs. 4-5 over the hierarchies [ms]
};

/// \brief Shape motif hierarchy ensemble HE: one MotifHierarchy per description
/// level, trained together and fused by Eqs. 4-5 (see the file documentation).
///
/// Structural parameters can only be set before training; inference
/// parameters may change at any time. Const methods are safe to call
/// concurrently; training methods are not.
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

  using Ptr = std::shared_ptr<MotifEnsemble>;            ///< Shared pointer to an ensemble.
  using ConstPtr = std::shared_ptr<const MotifEnsemble>; ///< Shared pointer to a const ensemble.

  MotifEnsemble ();

  /// \brief Description levels f (>= 1, distinct), one hierarchy each; default {1, 2, 3}.
  /// Only before training.
  /// \param[in] levels the description levels, in hierarchy order
  /// \return false (PCL_ERROR, unchanged) if \a levels is empty, not distinct,
  /// contains 0, or the ensemble is trained
  bool
  setDescriptionLevels (const std::vector<unsigned>& levels);
  /// \brief Description levels of the hierarchies.
  /// \return the levels f, in hierarchy order
  const std::vector<unsigned>&
  getDescriptionLevels () const
  {
    return levels_;
  }

  /// \brief Category names; labels passed to train() index this list. Only before
  /// training (or with the identical list).
  /// \param[in] names the category names (distinct)
  /// \return false (PCL_ERROR, unchanged) on a duplicate name or a different
  /// list for a trained ensemble
  bool
  setCategoryNames (const std::vector<std::string>& names);
  /// \brief Category names.
  /// \return the names; label y is names[y]
  const std::vector<std::string>&
  getCategoryNames () const
  {
    return names_;
  }
  /// \brief Index of a category name, -1 if absent.
  /// \param[in] name the category name
  /// \return its label, or -1 if \a name is not a category
  int
  getCategoryIndex (const std::string& name) const;

  // Structural parameters of every hierarchy (only before training).
  /// \brief Deepest motif level m of every hierarchy (MotifHierarchy::setMaxLevel).
  /// \param[in] max_level m >= 1
  /// \return false (PCL_ERROR, unchanged) if \a max_level is 0 or the ensemble is trained
  bool
  setMaxLevel (unsigned max_level);
  /// \brief Deepest motif level m.
  /// \return m
  unsigned
  getMaxLevel () const
  {
    return max_level_;
  }
  /// \brief Occurrences kept per motif level K (MotifHierarchy::setMaxOccurrencesPerLevel).
  /// \param[in] k K >= 1
  /// \return false (PCL_ERROR, unchanged) if \a k is 0 or the ensemble is trained
  bool
  setMaxOccurrencesPerLevel (unsigned k);
  /// \brief Occurrences kept per motif level.
  /// \return K
  unsigned
  getMaxOccurrencesPerLevel () const
  {
    return max_occurrences_;
  }
  /// \brief Word motif identity of every hierarchy (MotifHierarchy::setIdentity).
  /// \param[in] identity the identity (default LABELED_GRAPH)
  /// \return false (PCL_ERROR, unchanged) if the ensemble is trained
  bool
  setIdentity (MotifIdentity identity);
  /// \brief Word motif identity.
  /// \return the identity of every hierarchy
  MotifIdentity
  getIdentity () const
  {
    return identity_;
  }
  /// \brief See MotifHierarchy::setWholeObjectLevels (default
  /// defaults::kWholeObjectLevels; 0 is the paper).
  /// \param[in] levels whole-object motifs at motif levels 1..\a levels
  /// \return false (PCL_ERROR, unchanged) if the ensemble is trained
  bool
  setWholeObjectLevels (unsigned levels);
  /// \brief Motif levels with whole-object motifs.
  /// \return L (whole-object motifs at levels 1..L)
  unsigned
  getWholeObjectLevels () const
  {
    return whole_object_levels_;
  }
  /// Kernel mass that makes a segment familiar (description_familiarity):
  /// kSupportUnit by default, kScatterSupportUnit for descriptions with
  /// normal scatter. Not stored: the model that owns the ensemble sets it
  /// from its description parameters. False for a value that is not > 0.
  /// \param[in] unit kernel mass (finite, > 0)
  /// \return false (PCL_ERROR, unchanged) if \a unit is not finite and > 0
  bool
  setSupportUnit (double unit);
  /// \brief Kernel mass that makes a segment familiar.
  /// \return the support unit
  double
  getSupportUnit () const
  {
    return support_unit_;
  }
  /// \brief Condensation of every hierarchy: see MotifHierarchy::setMaxPrototypes
  /// (default 0 and 0: exact). Only before training.
  /// \param[in] max_prototypes budget K per motif vertex and label (0: none)
  /// \return false (PCL_ERROR, unchanged) if the ensemble is trained
  bool
  setMaxPrototypes (unsigned max_prototypes);
  /// \brief Prototype budget of every hierarchy.
  /// \return K (0: none)
  unsigned
  getMaxPrototypes () const
  {
    return max_prototypes_;
  }
  /// \brief Condensation radius of every hierarchy (MotifHierarchy::setCondenseRadius).
  /// Only before training.
  /// \param[in] radius R in Jensen-Shannon distance, in [0, 1) (0: none)
  /// \return false (PCL_ERROR, unchanged) if \a radius is outside [0, 1) or
  /// the ensemble is trained
  bool
  setCondenseRadius (double radius);
  /// \brief Condensation radius of every hierarchy.
  /// \return R (0: none)
  double
  getCondenseRadius () const
  {
    return condense_radius_;
  }
  /// \brief Whether toBytes() stores each distinct prototype once, the
  /// hierarchies' sets as indices of it (ensemble blob version 4). True for
  /// ensembles built by this version; an ensemble read from an older blob is
  /// written the way it was read.
  /// \return true when the prototypes are pooled
  bool
  getPoolsPrototypes () const
  {
    return pool_prototypes_;
  }
  /// \brief Distinct prototypes over all hierarchies: the rows a pooled blob stores.
  /// \return the number of bit-distinct prototype descriptions
  std::size_t
  getNumberOfDistinctPrototypes () const;
  /// \brief Largest MotifHierarchy::getKernelErrorBound over the hierarchies.
  /// \return the bound on |alpha - alpha_exact|; 0 for exact hierarchies
  double
  getKernelErrorBound () const;

  // Inference parameters of every hierarchy (any time).
  /// \brief Kernel bandwidth sigma of Eq. 1 (MotifHierarchy::setSigma).
  /// \param[in] sigma finite and > 0; otherwise PCL_ERROR and unchanged
  void
  setSigma (double sigma);
  /// \brief Kernel bandwidth of Eq. 1.
  /// \return sigma
  double
  getSigma () const
  {
    return sigma_;
  }
  /// \brief Pooling of the alphas of several occurrences (MotifHierarchy::setPooling).
  /// \param[in] pooling MAX (default) or MEAN
  void
  setPooling (ActivationPooling pooling);
  /// \brief Kernel values skipped by the prototype index (MotifHierarchy::setKernelTolerance).
  /// \param[in] tolerance in [0, 1) (default 1e-12; 0 disables pruning);
  /// otherwise PCL_ERROR and unchanged
  void
  setKernelTolerance (double tolerance);
  /// \brief Prototype index or brute-force scan (MotifHierarchy::setUseIndex).
  /// \param[in] use_index false: brute-force scan of every prototype
  void
  setUseIndex (bool use_index);
  /// \brief Fusion of the hierarchies: Eq. 4 (SUM, default) or majority vote.
  /// \param[in] voting the voting
  void
  setVoting (EnsembleVoting voting)
  {
    voting_ = voting;
  }
  /// \brief Fusion of the hierarchies.
  /// \return the voting
  EnsembleVoting
  getVoting () const
  {
    return voting_;
  }

  /// \brief Threads for training and batch classification (0 = OpenMP default).
  /// \param[in] threads number of threads, 0 for the OpenMP default
  void
  setNumberOfThreads (unsigned threads)
  {
    threads_ = threads;
  }

  /// \brief Clears the hierarchies and trains on \a objects with \a labels (indices
  /// into the category names). False (model cleared) on any invalid input.
  /// \param[in] objects object graphs with words for every description level
  /// \param[in] labels per object, an index into getCategoryNames()
  /// \return false (PCL_ERROR, model cleared) if sizes differ, no category
  /// names are set, a label is not a category index or a graph is invalid
  bool
  train (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels);
  /// \brief Incremental learning (Alg. 2 on top of the current model).
  /// \param[in] object object graph with words for every description level
  /// \param[in] label an index into getCategoryNames()
  /// \return false (PCL_ERROR, model unchanged) as addTrainingInstances
  bool
  addTrainingInstance (const ObjectGraph& object, int label);
  /// \brief Several objects; all are validated first, none is added if one is invalid.
  /// \param[in] objects object graphs with words for every description level
  /// \param[in] labels per object, an index into getCategoryNames()
  /// \return false (PCL_ERROR, model unchanged) if sizes differ, no category
  /// names are set, a label is not a category index or a graph is invalid
  bool
  addTrainingInstances (const std::vector<ObjectGraph>& objects, const std::vector<int>& labels);
  /// \brief Adds a model trained on another shard (same description levels, category
  /// names and structural parameters; the caller guarantees the same
  /// dictionary). Equivalent to adding the other shard's objects after ours.
  /// \param[in] other the ensemble of the other shard
  /// \param[out] error when given, the reason of a failure
  /// \return false (this ensemble unchanged) if levels, names or structural
  /// parameters differ
  bool
  merge (const MotifEnsemble& other, std::string* error = nullptr);
  /// \brief Removes everything learned (parameters and category names are kept).
  void
  clear ();

  /// \brief Whether anything was learned.
  /// \return true once some hierarchy has a training object
  bool
  isTrained () const;

  /// \brief Alg. 3 / Eqs. 4-5 for one object. False (result reset to unknown) on an
  /// untrained model, an invalid graph or missing words.
  /// \param[in] object the query's object graph, words assigned
  /// \param[out] result label, confidence, responses and per-hierarchy evidence
  /// \param[in] leave_out_label >= 0: \a object is one of the training objects,
  /// of that label; the result is the one a model trained without it would
  /// give (its prototypes and counts are taken off: exact leave one out).
  /// \return false (PCL_ERROR) on an untrained model or an invalid graph;
  /// true for a query that activates nothing (label -1)
  bool
  classify (const ObjectGraph& object, MotifEnsembleResult& result, int leave_out_label = -1) const;
  /// \brief Batch, in parallel (results[i] as classify (objects[i], results[i])).
  /// Returns true if all succeeded.
  /// \param[in] objects the queries' object graphs, words assigned
  /// \param[out] results one result per object (same order)
  /// \return true if every object was classified
  bool
  classify (const std::vector<ObjectGraph>& objects, std::vector<MotifEnsembleResult>& results) const;

  /// \brief Number of hierarchies (one per description level).
  /// \return the number of hierarchies
  std::size_t
  getNumberOfHierarchies () const
  {
    return hierarchies_.size ();
  }
  /// \brief One hierarchy of the ensemble.
  /// \param[in] i index, in the order of getDescriptionLevels()
  /// \return hierarchy \a i (std::out_of_range if \a i is too large)
  const MotifHierarchy&
  getHierarchy (std::size_t i) const
  {
    return hierarchies_.at (i);
  }

  /// \brief Exact blob of the whole ensemble (parameters, names, every hierarchy).
  /// \return the serialized ensemble (thread count and support unit are not stored)
  std::string
  toBytes () const;
  /// \brief Replaces *this on success; unchanged on failure (damaged, truncated or
  /// trailing bytes), with \a error set.
  /// The thread count of this ensemble is kept; the support unit is reset
  /// to kSupportUnit.
  /// \param[in] bytes a blob written by toBytes()
  /// \param[out] error when given, the reason of a failure
  /// \return false if \a bytes is not a valid ensemble
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

private:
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
  bool pool_prototypes_ = true;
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
