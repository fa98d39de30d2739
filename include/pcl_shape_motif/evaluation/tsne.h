#pragma once
/// \file tsne.h
/// Exact t-SNE (van der Maaten & Hinton 2008) for the stimuli-response space
/// of the paper (Fig. 11): O(n^2) per iteration, meant for up to a few
/// thousand points. Deterministic: PCA initialization, no random numbers.

#include <pcl_shape_motif/export.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
/// Settings of computeTsne.
struct TsneParameters
{
  /// Clamped to (n - 1) / 3 for small n.
  double perplexity = 30.0;
  int iterations = 1000;             ///< Gradient-descent iterations, >= 1.
  double learning_rate = 200.0;      ///< Step size of the gradient descent, > 0.
  double early_exaggeration = 12.0;  ///< Factor on the input affinities in the first iterations.
  int exaggeration_iterations = 250; ///< Number of early-exaggeration iterations (momentum 0.5, then 0.8).
};

/// Embeds the rows of \a data (n x d) into \a embedding (n x 2). Rows with a
/// non-finite value are rejected (false, message). n = 1 gives (0, 0); n = 0
/// an empty result.
/// \param[in] data one point per row
/// \param[out] embedding the 2-D positions, one row per point (0 x 2 on failure)
/// \param[in] parameters perplexity, iterations and step settings
/// \param[out] error a message on failure (may be null)
/// \return false for non-finite data, or a non-positive perplexity, iteration
/// count or learning rate (when n > 1)
PCL_SHAPE_MOTIF_EXPORT bool
computeTsne (const Eigen::MatrixXd& data, Eigen::MatrixXd& embedding,
             const TsneParameters& parameters = TsneParameters (), std::string* error = nullptr);

/// Fraction of points whose k nearest other points (Euclidean, in
/// \a embedding) have the point's label as strict majority. Used to check
/// that an embedding keeps groups apart.
/// \param[in] embedding one point per row
/// \param[in] labels label of each point
/// \param[in] k number of neighbours (at most n - 1 are used)
/// \return the fraction in [0, 1]; NaN for fewer than 2 points, labels of
/// another size or k = 0
PCL_SHAPE_MOTIF_EXPORT double
knnPurity (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t k);

/// The background of the stimuli-response space: a grid of cells over the
/// bounding box of \a embedding, each labelled by the majority of the k
/// nearest points to its centre; share = the majority's fraction (drawn as
/// opacity). Ties go to the lower label.
struct RegionGrid
{
  /// \var min_x
  /// smallest x of the grid (embedding units)
  /// \var min_y
  /// smallest y of the grid (embedding units)
  /// \var cell_w
  /// width of a cell (embedding units)
  /// \var cell_h
  /// height of a cell (embedding units)
  double min_x = 0, min_y = 0, cell_w = 1, cell_h = 1;
  /// Number of columns (x).
  int cols = 0, rows = 0; ///< Number of rows (y).
  /// Row-major, rows * cols.
  std::vector<std::size_t> majority;
  std::vector<double> share; ///< Per cell (row-major): fraction of the k nearest points with the majority label.
};

/// Computes the RegionGrid of \a embedding: the bounding box plus a 5 %
/// margin on every side, split into \a cols x \a rows cells.
/// \param[in] embedding 2-D points, one per row
/// \param[in] labels label of each point; labels >= num_labels count for none
/// \param[in] num_labels number of labels
/// \param[in] k number of nearest points per cell (clamped to [1, n])
/// \param[in] cols number of columns, >= 1
/// \param[in] rows number of rows, >= 1
/// \return the grid; empty (cols = rows = 0) for no points, labels of another
/// size, num_labels = 0, cols or rows < 1 or an embedding not n x 2
PCL_SHAPE_MOTIF_EXPORT RegionGrid
computeRegionGrid (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t num_labels,
                   std::size_t k, int cols = 60, int rows = 60);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
