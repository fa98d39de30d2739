#pragma once
/// \file metrics.h
/// The paper's evaluation protocol (Sec. "Evaluation"): stratified random
/// splits per category, repeated; test error mean +- std over repetitions,
/// per-category rates, confusion matrices and rank-k rates.

#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// One train/test split: indices into the object list, each ascending.
struct Split
{
  std::vector<std::size_t> train; ///< Indices of the training objects.
  std::vector<std::size_t> test;  ///< Indices of the test objects.
};

/// Draws \a repetitions stratified random splits: in every category with n
/// objects, round(test_fraction * n) objects (clamped to [1, n-1]) go to the
/// test set, the rest to training. A category with a single object goes to
/// training only (one line in \a warnings). Deterministic for a given seed
/// (own generator, no std distributions, so also across standard libraries).
/// Returns false with a message when there are fewer than 2 categories with
/// objects, a label is >= num_categories, test_fraction is not in (0, 1) or
/// repetitions is 0.
/// \param[in] labels category of each object
/// \param[in] num_categories number of categories (every label is below it)
/// \param[in] test_fraction share of each category's objects to test on, in (0, 1)
/// \param[in] repetitions number of splits to draw, >= 1
/// \param[in] seed seed of the generator
/// \param[out] splits the \a repetitions splits (cleared first)
/// \param[out] error a message on failure (may be null)
/// \param[out] warnings lines appended for single-object categories (may be null)
/// \return true on success
PCL_SHAPE_MOTIF_EXPORT bool
makeStratifiedSplits (const std::vector<std::size_t>& labels, std::size_t num_categories, double test_fraction,
                      std::size_t repetitions, std::uint64_t seed, std::vector<Split>& splits,
                      std::string* error = nullptr, std::vector<std::string>* warnings = nullptr);

/// As makeStratifiedSplits, but objects of one group (e.g. the objects of
/// one scene, seen under the same conditions) always fall on the same side:
/// per category the groups are shuffled and taken into the test set until
/// it holds at least round(test_fraction * n) objects, keeping at least one
/// group for training. A group belongs to the category of its first object
/// and moves as a whole. \a groups holds a group id per object. Fails (false,
/// message) when fewer than 2 categories have 2 or more groups.
/// \param[in] labels category of each object
/// \param[in] groups group id of each object (same size as \a labels)
/// \param[in] num_categories number of categories (every label is below it)
/// \param[in] test_fraction share of each category's objects to test on, in (0, 1)
/// \param[in] repetitions number of splits to draw, >= 1
/// \param[in] seed seed of the generator
/// \param[out] splits the \a repetitions splits (cleared first)
/// \param[out] error a message on failure (may be null)
/// \param[out] warnings lines appended for single-group categories (may be null)
/// \return true on success; false also for the failures of makeStratifiedSplits
/// and when \a groups and \a labels differ in size
PCL_SHAPE_MOTIF_EXPORT bool
makeGroupedStratifiedSplits (const std::vector<std::size_t>& labels, const std::vector<std::size_t>& groups,
                             std::size_t num_categories, double test_fraction, std::size_t repetitions,
                             std::uint64_t seed, std::vector<Split>& splits, std::string* error = nullptr,
                             std::vector<std::string>* warnings = nullptr);

/// Index of the best (largest) score; ties go to the lower index; non-finite
/// scores never win. Returns -1 when no score is finite.
/// \param[in] scores one score per category
/// \return the index of the best score, or -1
PCL_SHAPE_MOTIF_EXPORT int
argmaxScore (const Eigen::VectorXd& scores);

/// 1-based rank of category \a truth in \a scores (1 = best). Ties are broken
/// as in argmaxScore; a non-finite score ranks after every finite one.
/// \param[in] scores one score per category
/// \param[in] truth the category to rank
/// \return its rank in [1, scores.size ()]; scores.size () + 1 when \a truth
/// is not below scores.size ()
PCL_SHAPE_MOTIF_EXPORT std::size_t
rankOf (const Eigen::VectorXd& scores, std::size_t truth);

/// Confusion counts: rows = true category, columns = predicted category.
/// A prediction of -1 (method gave no result) is counted in \a rejected.
struct PCL_SHAPE_MOTIF_EXPORT ConfusionMatrix
{
  /// An all-zero matrix.
  /// \param[in] num_categories number of rows and columns
  explicit ConfusionMatrix (std::size_t num_categories = 0);

  /// Counts one outcome; a \a truth out of range is ignored.
  /// \param[in] truth true category (row)
  /// \param[in] predicted predicted category (column); -1 or out of range
  /// counts as rejected
  void
  add (std::size_t truth, int predicted);
  /// Adds the counts of \a other; ignored when its size differs.
  /// \param[in] other a matrix over the same categories
  void
  add (const ConfusionMatrix& other);

  /// Number of categories (rows and columns).
  /// \return counts.rows ()
  std::size_t
  getNumCategories () const
  {
    return counts.rows ();
  }
  /// Total number of added outcomes (including rejected).
  /// \return the sum of counts and rejected
  std::size_t
  getTotal () const;
  /// Wrong or rejected outcomes / total; NaN when empty.
  /// \return the error as a fraction in [0, 1], or NaN
  double
  getError () const;
  /// Per true category: correct / (row total + rejected of that row); NaN
  /// for a category without test objects.
  /// \return one rate in [0, 1] (or NaN) per category
  std::vector<double>
  getPerCategoryRates () const;
  /// Row-normalized rates (row sums include rejected); rows without test
  /// objects are NaN.
  /// \return a num_categories x num_categories matrix of fractions
  Eigen::MatrixXd
  getRates () const;

  Eigen::Matrix<std::size_t, Eigen::Dynamic, Eigen::Dynamic> counts; ///< [true][predicted] outcome counts.
  std::vector<std::size_t> rejected; ///< Per true category: outcomes without a prediction.
};

/// Mean and sample standard deviation (n - 1; 0 for a single value).
/// \param[in] values the values; both results are NaN when it is empty
/// \param[out] mean their mean
/// \param[out] std_dev their sample standard deviation
PCL_SHAPE_MOTIF_EXPORT void
meanStd (const std::vector<double>& values, double& mean, double& std_dev);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
