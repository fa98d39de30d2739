#pragma once
/// \file hierarchical_dictionary.h
/// The hierarchical dictionary D = {d_1, ..., d_n} of the paper (Sec.
/// "Hierarchical Description of Object Segments", Table "Nomenclature --
/// Hierarchical Dictionary"): description level f holds 2^f visual words
/// (cluster centres) obtained by divisive k-means with k = 2.

#include <pcl_shape_motif/common.h>
#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/object_graph.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/** \brief Divisive binary k-means dictionary of segment descriptions.
 *
 * Training (train()): the whole set is split by k-means (k = 2, L2,
 * k-means++ seeding, Lloyd iterations until no assignment changes or
 * getMaxIterations(), best of getNumberOfRestarts() runs by SSE); each child's members are split again, recursively,
 * down to getNumberOfLevels() levels. Word j of level f (0-based j) has the
 * children 2j and 2j+1 at level f+1, so level f holds exactly 2^f words.
 *
 * Degenerate nodes are carried down unchanged: a node with fewer than 2
 * members, or whose members are all identical, gets two children that are
 * both copies of its centre; all its members (if any) go to child 2j, child
 * 2j+1 has none. An empty node's centre is its parent's centre. Nearest-word
 * ties are broken towards the lower word index, so such a copy 2j+1 is
 * never preferred over 2j. If Lloyd's iteration empties one of the two
 * clusters, that cluster is re-seeded with the member farthest from the
 * other centre; a split that still leaves a side empty is carried down.
 *
 * Input rows with a non-finite value are rejected (PCL_WARN with their
 * count) and ignored; training fails (PCL_ERROR, returns false, dictionary
 * left untrained) when no valid row remains. Fewer descriptions than 2^n
 * are fine: the deep nodes are carried down.
 *
 * Deterministic: the random generator of each node is seeded from
 * (getSeed(), level, word), so the result depends only on the data, the seed
 * and the parameters.
 *
 * Word assignment omega_f(p) (getWord()): by default the nearest word of
 * level f by L2, as the paper states; WordAssignment::TREE_DESCENT descends
 * from level 1, choosing the nearer of the two children at each level
 * (vocabulary-tree style, 2 distances per level instead of 2^f).
 */
class PCL_SHAPE_MOTIF_EXPORT HierarchicalDictionary
{
public:
  using Ptr = std::shared_ptr<HierarchicalDictionary>;            ///< Shared pointer to a dictionary.
  using ConstPtr = std::shared_ptr<const HierarchicalDictionary>; ///< Shared pointer to a const dictionary.

  /// How getWord() picks the word of a description (setWordAssignment).
  enum class WordAssignment : std::uint8_t
  {
    NEAREST = 0,     ///< nearest word of the level (paper)
    TREE_DESCENT = 1 ///< nearest child, level by level
  };

  /// Word of a segment that has no description (point count 0).
  static constexpr std::uint32_t kNoWord = std::numeric_limits<std::uint32_t>::max ();
  /// Largest supported number of levels (2^16 words at the deepest level).
  static constexpr unsigned int kMaxLevels = 16;
  static constexpr unsigned int kDefaultLevels = 7;    ///< Default number of levels n (setNumberOfLevels).
  static constexpr unsigned int kDefaultRestarts = 10; ///< Default k-means runs per split (setNumberOfRestarts).

  HierarchicalDictionary () = default;

  /// \brief Number of description levels n (1..kMaxLevels; default 7, as the paper's
  /// trained dictionary). Takes effect at the next train().
  /// \param[in] n number of levels; train() fails for a value outside 1..kMaxLevels
  void
  setNumberOfLevels (unsigned int n)
  {
    levels_requested_ = n;
  }

  /// \brief Number of description levels.
  /// \return the levels of the trained dictionary; while untrained, the
  /// requested number (setNumberOfLevels)
  unsigned int
  getNumberOfLevels () const
  {
    return isTrained () ? static_cast<unsigned int> (words_.size ()) : levels_requested_;
  }

  /// \brief Seed of the k-means++ seeding (default 42); each node's generator is
  /// seeded from it, the level and the word. Takes effect at the next train().
  /// \param[in] seed the seed
  void
  setSeed (std::uint64_t seed)
  {
    seed_ = seed;
  }

  /// \brief Seed of the k-means++ seeding.
  /// \return the seed
  std::uint64_t
  getSeed () const
  {
    return seed_;
  }

  /// \brief Maximum Lloyd iterations per split (default 100).
  /// \param[in] n maximum iterations (0 is taken as 1)
  void
  setMaxIterations (unsigned int n)
  {
    max_iterations_ = n;
  }

  /// \brief Maximum Lloyd iterations per split.
  /// \return the maximum set with setMaxIterations
  unsigned int
  getMaxIterations () const
  {
    return max_iterations_;
  }

  /// \brief k-means runs per split (each with its own k-means++ seeding); the run
  /// with the lowest sum of squared distances is kept. Default 10: with a
  /// single run (plain k-means, as in the paper) the level-1 split of mOSD
  /// segments often cuts off a small outlier group instead of separating
  /// planar from curved.
  /// \param[in] n runs per split (0 is taken as 1)
  void
  setNumberOfRestarts (unsigned int n)
  {
    restarts_ = n;
  }

  /// \brief k-means runs per split.
  /// \return the number set with setNumberOfRestarts
  unsigned int
  getNumberOfRestarts () const
  {
    return restarts_;
  }

  /// \brief Word assignment omega_f (default NEAREST, the paper); takes effect at once.
  /// \param[in] a the assignment
  void
  setWordAssignment (WordAssignment a)
  {
    assignment_ = a;
  }

  /// \brief Word assignment omega_f.
  /// \return the assignment
  WordAssignment
  getWordAssignment () const
  {
    return assignment_;
  }

  /** \brief Train on \a descriptions (rows with non-finite values ignored).
   * \param[in] descriptions the segment descriptions kappa to cluster
   * \return false (PCL_ERROR, dictionary cleared) if the level count is out of
   * range or no valid description is given.
   */
  bool
  train (const std::vector<Description>& descriptions);

  /// \brief Whether the dictionary holds words.
  /// \return true when it holds words (after a successful train(), or
  /// fromBytes() of a trained dictionary)
  bool
  isTrained () const
  {
    return !words_.empty ();
  }

  /// \brief Removes the words and word sizes (parameters are kept).
  void
  clear ();

  /// \brief Words (centres) of level f (1-based); empty if f is out of range.
  /// \param[in] f description level (1-based)
  /// \return the 2^f words of level f, or an empty list
  const std::vector<Description>&
  getWords (unsigned int f) const;

  /// \brief Training descriptions that ended in each word of level f (1-based).
  /// \param[in] f description level (1-based)
  /// \return one count per word of level f; empty if f is out of range
  const std::vector<std::uint32_t>&
  getWordSizes (unsigned int f) const;

  /// \brief omega_f(p): word of \a p at level f (1-based), by getWordAssignment().
  /// kNoWord if untrained, f out of range or \a p non-finite.
  /// \param[in] p a segment description
  /// \param[in] f description level (1-based)
  /// \return the word index in [0, 2^f), or kNoWord
  std::uint32_t
  getWord (const Description& p, unsigned int f) const;

  /// \brief Words of \a p at levels 1..n (element f-1 is level f).
  /// \param[in] p a segment description
  /// \return n words (empty if untrained); all kNoWord if \a p is non-finite
  std::vector<std::uint32_t>
  getWords (const Description& p) const;

  /** \brief Fill graph.words[f-1][s] for every level f and segment s, from the
   * single-segment descriptions description_sums[s] / point_counts[s]
   * (never describe_union). Segments with count 0 get kNoWord.
   * \param[in,out] graph object graph with description sums and point counts;
   * its words are replaced
   * \return false (PCL_ERROR, graph.words cleared) if untrained or the sums and
   * counts do not match the adjacency size.
   */
  bool
  assign (ObjectGraph& graph) const;

  /** \brief Category distribution of the words of levels 1..max_level (Fig. 5a).
   * result[f-1][w][c] = number of \a descriptions with category \a labels[i] == c
   * assigned to word w of level f. Rows with a non-finite value or a label
   * >= num_categories are not counted. Empty if untrained or the sizes differ.
   * \param[in] descriptions the segment descriptions
   * \param[in] labels category of each description
   * \param[in] num_categories number of categories c
   * \param[in] max_level last level counted (at most the trained levels)
   * \return the counts per level, word and category; empty (PCL_ERROR) if
   * untrained or the sizes of \a descriptions and \a labels differ
   */
  std::vector<std::vector<std::vector<std::size_t>>>
  categoryDistribution (const std::vector<Description>& descriptions, const std::vector<std::uint32_t>& labels,
                        std::size_t num_categories, unsigned int max_level = 3) const;

  /// \brief The dictionary (parameters, words, word sizes) as a byte blob.
  /// \return the serialized dictionary
  std::string
  toBytes () const;

  /// \brief Read a blob written by toBytes(). On failure (damaged, truncated or
  /// trailing bytes) returns false, sets \a error (if given) and leaves this
  /// dictionary unchanged.
  /// \param[in] bytes the blob
  /// \param[out] error when given, the reason of a failure
  /// \return true if the dictionary was replaced
  bool
  fromBytes (const std::string& bytes, std::string* error = nullptr);

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return "HierarchicalDictionary"
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

private:
  std::string class_name_ = "HierarchicalDictionary";
  std::uint32_t
  nearest (const Description& p, unsigned int f) const;

  unsigned int levels_requested_ = kDefaultLevels;
  std::uint64_t seed_ = 42;
  unsigned int max_iterations_ = 100;
  unsigned int restarts_ = kDefaultRestarts;
  WordAssignment assignment_ = WordAssignment::NEAREST;

  /// words_[f-1]: the 2^f centres of level f.
  std::vector<std::vector<Description>> words_;
  /// word_sizes_[f-1][w]: training members of word w of level f.
  std::vector<std::vector<std::uint32_t>> word_sizes_;
};

} // namespace shape_motif
} // namespace pcl
