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
struct TsneParameters
{
  /// Clamped to (n - 1) / 3 for small n.
  double perplexity = 30.0;
  int iterations = 1000;
  double learning_rate = 200.0;
  double early_exaggeration = 12.0;
  int exaggeration_iterations = 250;
};

/// Embeds the rows of \a data (n x d) into \a embedding (n x 2). Rows with a
/// non-finite value are rejected (false, message). n = 1 gives (0, 0); n = 0
/// an empty result.
PCL_SHAPE_MOTIF_EXPORT bool
computeTsne (const Eigen::MatrixXd& data, Eigen::MatrixXd& embedding,
             const TsneParameters& parameters = TsneParameters (), std::string* error = nullptr);

/// Fraction of points whose k nearest other points (Euclidean, in
/// \a embedding) have the point's label as strict majority. Used to check
/// that an embedding keeps groups apart.
PCL_SHAPE_MOTIF_EXPORT double
knnPurity (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t k);

/// The background of the stimuli-response space: a grid of cells over the
/// bounding box of \a embedding, each labelled by the majority of the k
/// nearest points to its centre; share = the majority's fraction (drawn as
/// opacity). Ties go to the lower label.
struct RegionGrid
{
  double min_x = 0, min_y = 0, cell_w = 1, cell_h = 1;
  int cols = 0, rows = 0;
  /// Row-major, rows * cols.
  std::vector<std::size_t> majority;
  std::vector<double> share;
};

PCL_SHAPE_MOTIF_EXPORT RegionGrid
computeRegionGrid (const Eigen::MatrixXd& embedding, const std::vector<std::size_t>& labels, std::size_t num_labels,
                   std::size_t k, int cols = 60, int rows = 60);

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
