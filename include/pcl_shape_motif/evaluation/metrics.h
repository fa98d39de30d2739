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
  std::vector<std::size_t> train;
  std::vector<std::size_t> test;
};

/// Draws \a repetitions stratified random splits: in every category with n
/// objects, round(test_fraction * n) objects (clamped to [1, n-1]) go to the
/// test set, the rest to training. A category with a single object goes to
/// training only (one line in \a warnings). Deterministic for a given seed
/// (own generator, no std distributions, so also across standard libraries).
/// Returns false with a message when there are fewer than 2 categories with
/// objects, a label is >= num_categories, test_fraction is not in (0, 1) or
/// repetitions is 0.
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
PCL_SHAPE_MOTIF_EXPORT bool
makeGroupedStratifiedSplits (const std::vector<std::size_t>& labels, const std::vector<std::size_t>& groups,
                             std::size_t num_categories, double test_fraction, std::size_t repetitions,
                             std::uint64_t seed, std::vector<Split>& splits, std::string* error = nullptr,
                             std::vector<std::string>* warnings = nullptr);

/// Index of the best (largest) score; ties go to the lower index; non-finite
/// scores never win. Returns -1 when no score is finite.
PCL_SHAPE_MOTIF_EXPORT int
argmaxScore (const Eigen::VectorXd& scores);

/// 1-based rank of category \a truth in \a scores (1 = best). Ties are broken
/// as in argmaxScore; a non-finite score ranks after every finite one.
PCL_SHAPE_MOTIF_EXPORT std::size_t
rankOf (const Eigen::VectorXd& scores, std::size_t truth);

/// Confusion counts: rows = true category, columns = predicted category.
/// A prediction of -1 (method gave no result) is counted in \a rejected.
struct PCL_SHAPE_MOTIF_EXPORT ConfusionMatrix
{
  explicit ConfusionMatrix (std::size_t num_categories = 0);

  void
  add (std::size_t truth, int predicted);
  void
  add (const ConfusionMatrix& other);

  std::size_t
  getNumCategories () const
  {
    return counts.rows ();
  }
  /// Total number of added outcomes (including rejected).
  std::size_t
  getTotal () const;
  /// Wrong or rejected outcomes / total; NaN when empty.
  double
  getError () const;
  /// Per true category: correct / (row total + rejected of that row); NaN
  /// for a category without test objects.
  std::vector<double>
  getPerCategoryRates () const;
  /// Row-normalized rates (row sums include rejected); rows without test
  /// objects are NaN.
  Eigen::MatrixXd
  getRates () const;

  Eigen::Matrix<std::size_t, Eigen::Dynamic, Eigen::Dynamic> counts;
  std::vector<std::size_t> rejected;
};

/// Mean and sample standard deviation (n - 1; 0 for a single value).
PCL_SHAPE_MOTIF_EXPORT void
meanStd (const std::vector<double>& values, double& mean, double& std_dev);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
