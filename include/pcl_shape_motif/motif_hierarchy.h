#pragma once
/// \file motif_hierarchy.h
/// One shape motif hierarchy H_f = {h^1, h^2, ...} for description level f
/// (paper Sec. "Shape Motif Hierarchy", Alg. 2, Eqs. 1-3). PCL-free: it
/// operates on pcl::shape_motif::ObjectGraph (adjacency, per-segment
/// description sums, words per description level).
///
/// Training (Alg. 2, "UNTIL E != {}" read as "until E = {}"):
/// - level 1: every segment is an occurrence with word motif {w};
/// - level l -> l+1: instance edges join occurrences that are adjacent
///   (l = 1) or share segments (l >= 2); each instance edge yields the
///   occurrence whose segment set is the union and whose word motif is the
///   union constellation; only unique occurrences (by segment set) are kept;
/// - every occurrence finds or creates the motif vertex of its word motif in
///   h^l and adds kappa(segment set) as a prototype of label y; motif edges
///   join the motif vertices of the two ends of every instance edge (self
///   loops, i.e. both ends with the same word motif, are kept and counted);
/// - propagation stops when a level has no instance edge or at max level;
/// - beyond the paper, whole-object motifs (setWholeObjectLevels): at levels
///   1..L an occurrence that covers the entire object also feeds a separate
///   vertex, the whole-object variant of its word motif.
///
/// Word motif identity (MotifIdentity::LABELED_GRAPH, default): the
/// vertex-labelled graph of the occurrence (segments labelled with words,
/// edges = adjacency inside the occurrence); two occurrences share a motif
/// vertex iff the graphs are isomorphic, decided by an exact canonical form
/// (colour refinement + individualization with automorphism pruning).
/// WORD_MULTISET is the ablation: the multiset of words only.
///
/// Bounded combinatorics: at most getMaxLevel() levels, and at most
/// getMaxOccurrencesPerLevel() occurrences per level. When a level has more
/// unique candidate segment sets than that, the ones with the smallest value
/// of a fixed 64-bit hash of the sorted segment ids are kept (ties by the ids):
/// deterministic, independent of generation order and thread count, and
/// spread over the object instead of favouring low segment ids. Cost per
/// object is then O(max_level * K^2 * motif size) worst case.
///
/// Counts kept (no probabilities are stored): per motif vertex and label, the
/// prototypes and n_y(v) = number of training objects that activated v; per
/// level and label, N_y(l) = number of training objects that reached level l;
/// per label N_y = number of training objects.
///
/// Inference (Eqs. 1-3), the query propagated the same way, H unchanged:
/// - alpha(v,g,y) = 1/|P_y(v)| sum_i exp(-JS(p_i,q)^2 / (2 sigma^2)), JS the
///   Jensen-Shannon divergence with log base 2 (in [0,1]); 0 when v is not
///   activated or has no prototype of y. Several query occurrences activating
///   v: the maximum of their alphas (ActivationPooling::MEAN: the mean).
///   Occurrences without a description (no described point) activate but
///   give no stimulus.
/// - P(y|v) = (n_y(v)/N_y) / sum_y' (n_y'(v)/N_y')   (class-balanced reading
///   of "probabilities computed during training"; labels with N_y = 0 get 0).
/// - P(y|l) = (N_y(l)/N_y) / sum_y' (N_y'(l)/N_y')   (the fraction of training
///   objects of y that reached level l, i.e. the "distribution of motif
///   orders" per category, normalized over y).
/// - beta(g,y,l) = sum_v alpha P(y|v) / sum_y' sum_v alpha P(y'|v)  (Eq. 2);
///   a level with zero denominator gives beta = 0 for all y.
/// - whole-object motifs: at levels 1..L a query occurrence that is the entire
///   query activates the whole-object vertex of its motif instead of the open
///   one (its kernel sums exact, without the index's pruning); if that
///   stimulus is zero for every y, the level is computed again with the open
///   vertex (back-off). The segment support below always comes from the
///   open vertex.
/// - gamma(g,y) = sum_l beta P(y|l) / sum_y' sum_l beta P(y'|l)  (Eq. 3);
///   zero denominator (no activation at all) gives gamma = 0 for all y.
///
/// Prototype search: prototypes farther than a proven bound are skipped; the
/// skipped kernel values are each < getKernelTolerance() (default 1e-12), so
/// alpha differs from the brute-force sum by less than that tolerance (plus
/// rounding). See src/motif/prototype_index.h for the bound
/// (JS_2 >= squared Hellinger). setUseIndex(false) gives the brute-force reference.
///
/// Thread safety: const methods (classify, sizes, serialize) are safe to call
/// concurrently; training methods are not.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/object_graph.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// When two occurrences share a motif vertex (MotifHierarchy::setIdentity).
enum class MotifIdentity : std::uint8_t
{
  LABELED_GRAPH = 0, ///< exact: isomorphism of word-labelled graphs (the paper)
  WORD_MULTISET = 1  ///< ablation: multiset of words
};

/// How the alphas (Eq. 1) of several query occurrences activating one motif
/// vertex are combined (MotifHierarchy::setPooling).
enum class ActivationPooling : std::uint8_t
{
  MAX = 0, ///< several occurrences activate v: the largest alpha
  MEAN = 1 ///< the mean alpha
};

/// Per-level response of one hierarchy to one query.
struct PCL_SHAPE_MOTIF_EXPORT MotifHierarchyResponse
{
  /// beta[l - 1][y] (Eq. 2); one entry per level of the hierarchy.
  std::vector<std::vector<double>> beta;
  /// gamma[y] (Eq. 3).
  std::vector<double> gamma;
  /// activated[l - 1]: number of distinct motif vertices activated at level l.
  std::vector<std::uint32_t> activated;
  /// Number of JS kernel evaluations (cost diagnostics of the prototype index).
  std::uint64_t kernel_evaluations = 0;
  /// Familiarity evidence, kept before Eqs. 2-3 normalize it away. For every
  /// described segment of the query (level-1 occurrence, in segment order):
  /// the kernel sum over all labels' prototypes of its word vertex,
  /// sum_y sum_i exp(-JS(p_i,q)^2 / (2 sigma^2)) -- about how many training
  /// segments share its word and its description; 0 for a description no
  /// training segment resembles (or a word never seen).
  std::vector<double> segment_support;
};

/// Size of one motif level (paper Fig. 6b).
struct MotifLevelSize
{
  std::size_t vertices = 0;     ///< motif vertices (open and whole-object ones)
  std::size_t edges = 0;        ///< motif edges (distinct vertex pairs, self loops included)
  std::size_t prototypes = 0;   ///< stored prototypes
  std::size_t descriptions = 0; ///< training descriptions they stand for (= prototypes when exact)
};

/// \brief One shape motif hierarchy H_f for description level f (Alg. 2,
/// Eqs. 1-3; see the file documentation).
///
/// "Before training" means before any training object was added (or merged
/// or loaded); clear() makes a hierarchy untrained again.
class PCL_SHAPE_MOTIF_EXPORT MotifHierarchy
{
public:
  using Ptr = std::shared_ptr<MotifHierarchy>;            ///< Shared pointer to a hierarchy.
  using ConstPtr = std::shared_ptr<const MotifHierarchy>; ///< Shared pointer to a const hierarchy.

  /// \brief An empty hierarchy for one description level.
  /// \param[in] description_level f >= 1: words are taken from ObjectGraph::words[f - 1]
  /// (0 is taken as 1).
  explicit MotifHierarchy (unsigned description_level = 1);
  /// \brief Deep copy.
  /// \param[in] other the hierarchy to copy
  MotifHierarchy (const MotifHierarchy& other);
  /// \brief Deep copy assignment.
  /// \param[in] other the hierarchy to copy
  /// \return *this
  MotifHierarchy&
  operator= (const MotifHierarchy& other);
  /// \brief Move; the moved-from hierarchy may only be assigned to or destroyed.
  MotifHierarchy (MotifHierarchy&&) noexcept;
  /// \brief Move assignment; the moved-from hierarchy may only be assigned to or destroyed.
  /// \return *this
  MotifHierarchy&
  operator= (MotifHierarchy&&) noexcept;
  ~MotifHierarchy ();

  // ---- structural parameters (fixed once trained; must match for merge) ----
  /// \brief Description level f whose words the hierarchy uses.
  /// \return f (>= 1)
  unsigned
  getDescriptionLevel () const;
  /// \brief Maximum motif level m (default 5, the paper's deepest). Only before training.
  /// \param[in] max_level m >= 1
  /// \return false (PCL_ERROR, unchanged) if \a max_level is 0 or the hierarchy is trained
  bool
  setMaxLevel (unsigned max_level);
  /// \brief Maximum motif level.
  /// \return m
  unsigned
  getMaxLevel () const;
  /// \brief Maximum occurrences per level K (default 256). Only before training.
  /// \param[in] k K >= 1
  /// \return false (PCL_ERROR, unchanged) if \a k is 0 or the hierarchy is trained
  bool
  setMaxOccurrencesPerLevel (unsigned k);
  /// \brief Maximum occurrences per level.
  /// \return K
  unsigned
  getMaxOccurrencesPerLevel () const;
  /// \brief Word motif identity (default LABELED_GRAPH). Only before training.
  /// \param[in] identity the identity
  /// \return false (PCL_ERROR, unchanged) if the hierarchy is trained
  bool
  setIdentity (MotifIdentity identity);
  /// \brief Word motif identity.
  /// \return the identity
  MotifIdentity
  getIdentity () const;
  /// \brief Whole-object motifs at motif levels 1..L (default
  /// defaults::kWholeObjectLevels; 0 is the paper; L >= getMaxLevel(): every level).
  /// An occurrence that is the entire object (its l segments are all the
  /// object has) is also a prototype of the whole-object vertex of its word
  /// motif. A query that is entirely one such constellation is matched against
  /// those vertices only (backing off to the open motif when their stimulus
  /// is zero): a lone sphere segment is then compared with training
  /// objects that were one segment, not with every segment of that word (a
  /// teddy's head). Only before training.
  /// \param[in] levels L
  /// \return false (PCL_ERROR, unchanged) if the hierarchy is trained
  bool
  setWholeObjectLevels (unsigned levels);
  /// \brief Motif levels with whole-object motifs.
  /// \return L
  unsigned
  getWholeObjectLevels () const;
  /// \brief Condensation of the prototype sets (default: none, every training
  /// description is a prototype, as in the paper). With a radius R > 0 a
  /// set's prototypes are replaced by weighted representatives so that every
  /// description lies within Jensen-Shannon distance R of its representative
  /// (leader clustering); with a budget K > 0 a set still larger than K is
  /// cut to K by k-centre. Weights are counts, so Eq. 1 keeps its
  /// normalization; alpha then differs from the exact one by at most
  /// getKernelErrorBound(). Training condenses a set whenever it doubled,
  /// so memory follows the condensed size; merge and incremental learning
  /// condense when they end. Only before training.
  /// \param[in] max_prototypes budget K per motif vertex and label (0: none)
  /// \return false (PCL_ERROR, unchanged) if the hierarchy is trained
  bool
  setMaxPrototypes (unsigned max_prototypes);
  /// \brief Prototype budget per motif vertex and label.
  /// \return K (0: none)
  unsigned
  getMaxPrototypes () const;
  /// \brief See setMaxPrototypes; R in [0, 1) (the JS distance's range).
  /// \param[in] radius R in Jensen-Shannon distance (0: none)
  /// \return false (PCL_ERROR, unchanged) if \a radius is outside [0, 1) or
  /// the hierarchy is trained
  bool
  setCondenseRadius (double radius);
  /// \brief Condensation radius.
  /// \return R (0: none)
  double
  getCondenseRadius () const;
  /// \brief Largest bound over the prototype sets on |alpha - alpha_exact| for any
  /// query (at the current sigma): the weight-averaged modulus of continuity
  /// of the kernel at twice the representatives' covering radii, at most
  /// min(1, 1.2805 * 2 r / sqrt(sigma)) for radius r. A worst case over all
  /// queries, typically far above the actual differences. 0 for an exact
  /// hierarchy.
  /// \return the bound, in [0, 1]
  double
  getKernelErrorBound () const;

  // ---- inference parameters (may change at any time; serialized) ----
  /// \brief Kernel bandwidth sigma of Eq. 1 (> 0). Default 0.005, chosen by
  /// measurement: the paper's 0.025 is wide for this package's segment
  /// descriptions (means of many FPFH histograms, so small JS divergences):
  /// broad categories (sack) collected stimuli from every query.
  /// \param[in] sigma finite and > 0; otherwise PCL_ERROR and unchanged
  void
  setSigma (double sigma);
  /// \brief Kernel bandwidth of Eq. 1.
  /// \return sigma
  double
  getSigma () const;
  /// \brief Pooling of the alphas of several query occurrences at one vertex.
  /// \param[in] pooling MAX (default) or MEAN
  void
  setPooling (ActivationPooling pooling);
  /// \brief Pooling of the alphas.
  /// \return the pooling
  ActivationPooling
  getPooling () const;
  /// \brief Kernel values below this are skipped by the prototype index (default
  /// 1e-12; 0 disables pruning).
  /// \param[in] tolerance in [0, 1); otherwise PCL_ERROR and unchanged
  void
  setKernelTolerance (double tolerance);
  /// \brief Kernel values below this are skipped.
  /// \return the tolerance
  double
  getKernelTolerance () const;
  /// \brief Prototype index or brute-force scan (default: index).
  /// \param[in] use_index false: brute-force scan of every prototype (reference)
  void
  setUseIndex (bool use_index);
  /// \brief Whether the prototype index is used.
  /// \return false for the brute-force scan
  bool
  getUseIndex () const;

  // ---- training ----
  /// \brief Alg. 2 for one labelled object (label >= 0). Returns false (and leaves
  /// H unchanged) on an invalid object graph or missing words.
  /// \param[in] object object graph with words at getDescriptionLevel()
  /// \param[in] label y >= 0 (a new label extends getNumberOfLabels())
  /// \return false (PCL_ERROR, unchanged) on a negative label, an invalid
  /// object graph or missing words
  bool
  addTrainingInstance (const ObjectGraph& object, int label);
  /// \brief Adds all motif vertices, prototypes, edges and counts of \a other (same
  /// description level and structural parameters), as if its training objects
  /// had been added after ours.
  /// \param[in] other the hierarchy to add (may be *this)
  /// \param[out] error when given, the reason of a failure
  /// \return false (unchanged) if description level or structural parameters differ
  bool
  merge (const MotifHierarchy& other, std::string* error = nullptr);
  /// \brief Removes everything learned (parameters are kept).
  void
  clear ();

  // ---- inference ----
  /// \brief Eqs. 1-3 for one query. Returns false on an invalid object graph or
  /// missing words (response cleared). A query activating nothing gives
  /// gamma = 0 for every label.
  /// \param[in] object the query's object graph, words at getDescriptionLevel()
  /// \param[out] response beta, gamma, activations and segment support
  /// \return false (PCL_ERROR) on an invalid object graph or missing words
  bool
  classify (const ObjectGraph& object, MotifHierarchyResponse& response) const;

  // ---- introspection ----
  /// \brief Number of labels seen (max label + 1).
  /// \return the number of labels (0: untrained)
  std::size_t
  getNumberOfLabels () const;
  /// \brief N_y per label.
  /// \return the number of training objects of each label
  std::vector<std::uint32_t>
  getTrainingCounts () const;
  /// \brief Number of motif levels that exist (<= max level).
  /// \return the number of levels
  std::size_t
  getNumberOfLevels () const;
  /// \brief Vertices, edges and prototypes of level l (1-based); zeros beyond.
  /// \param[in] level l (1-based)
  /// \return the size of level l (all zero for 0 or beyond getNumberOfLevels())
  MotifLevelSize
  getLevelSize (std::size_t level) const;
  /// \brief alpha(v,q,y) of one query description q at motif vertex v (index in level
  /// l): for tests and diagnostics. Returns 0 for out-of-range indices.
  /// \param[in] level l (1-based)
  /// \param[in] vertex index of v in level l
  /// \param[in] label y
  /// \param[in] q the query description
  /// \return alpha in [0, 1] (Eq. 1); 0 for out-of-range indices or when v has no
  /// prototype of y
  double
  stimulus (std::size_t level, std::size_t vertex, int label, const Description& q) const;
  /// \brief Index of the motif vertex of the word motif key, or -1 (diagnostics).
  /// \param[in] level l (1-based)
  /// \param[in] key the canonical word motif key (format in src/motif/canonical_form.h)
  /// \return the vertex index in level l, or -1 if the level or the key does not exist
  long
  findVertex (std::size_t level, const std::vector<std::uint32_t>& key) const;

  // ---- persistence ----
  /// \brief Exact blob of the hierarchy (parameters, counts, vertices, prototypes, edges).
  /// \return the serialized hierarchy
  std::string
  toBytes () const;
  /// \brief Replaces *this on success; on failure (damaged, truncated or trailing
  /// bytes) *this is unchanged and \a error says why.
  /// \param[in] bytes a blob written by toBytes()
  /// \param[out] error when given, the reason of a failure
  /// \return false if \a bytes is not a valid hierarchy
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

private:
  friend class MotifEnsemble;
  /// The hierarchy's state, with the training, inference and persistence
  /// steps that MotifEnsemble runs on its hierarchies (defined in
  /// src/motif/motif_hierarchy_data.h).
  struct Data;
  std::unique_ptr<Data> d_;
};

} // namespace shape_motif
} // namespace pcl
