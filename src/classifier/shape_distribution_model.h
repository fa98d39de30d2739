#pragma once
/// \file shape_distribution_model.h
/// ShapeDistributionModel: a ShapeMotifModel's shape distribution evidence
/// (its training objects' whole-object signatures). Internal (not
/// installed).

#include <pcl_shape_motif/export.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// \brief Shape distribution evidence: the training objects' whole-object
/// shape distributions per category, and the distance scale that makes the
/// evidence's weight independent of the number of samples. Signatures are
/// stored rounded to half precision (as the model file keeps them), so a
/// model classifies the same before and after save and load.
struct PCL_SHAPE_MOTIF_EXPORT ShapeDistributionModel
{
  /// Per category, the signatures of its training objects, rows of 640 bins.
  std::vector<std::vector<float>> signatures;
  /// Distance scale s: the median L1 distance of a training object to its
  /// nearest other training object of its category (0: not fitted).
  double scale = 0.0;
  /// Training objects the scale was measured on (the weight when merging).
  std::uint64_t scale_objects = 0;

  /// \brief Number of stored signatures.
  /// \return the signatures of all categories
  std::size_t
  count () const;
  /// \brief Stores \a signature (rounded to half precision) for \a label.
  /// \param[in] signature 640 bins
  /// \param[in] label category index (>= 0; the category lists grow)
  /// \return false (nothing stored) for a wrong size or a negative label
  bool
  add (const std::vector<float>& signature, int label);
  /// \brief L1 distance of \a signature to the nearest stored signature of
  /// every category (infinity for a category without one).
  /// \param[in] signature 640 bins
  /// \param[in] skip_category with \a skip_row, one stored signature to
  /// leave out (-1: none)
  /// \param[in] skip_row row of \a skip_category to leave out
  /// \return one distance per category
  std::vector<double>
  nearestDistances (const std::vector<float>& signature, int skip_category = -1, std::size_t skip_row = 0) const;
  /// \brief Floors \a scores at \a floor (S_c -> (S_c + floor) / (1 + C floor)
  /// for C categories), multiplies them by exp(-weight (d_c - min d) / scale)
  /// and normalizes them to sum 1. A category without a finite distance gets
  /// the smallest factor of the others. Nothing changes when no distance is
  /// finite, the scale is not positive or the scores are all 0.
  /// \param[in,out] scores normalized ensemble scores per category
  /// \param[in] distances nearestDistances of the object
  /// \param[in] weight w >= 0
  /// \param[in] floor in [0, 1]: the least score a category keeps before it
  /// is weighed (0: the scores as they are)
  void
  weigh (std::vector<double>& scores, const std::vector<double>& distances, double weight, double floor = 0.0) const;
  /// \brief Familiarity of a nearest distance \a distance under \a bound:
  /// 1 up to bound x scale, exp(-x / 0.1) beyond it, x = log (distance /
  /// (bound x scale)) (as FamiliarityModel::sizeFamiliarity treats extents).
  /// \param[in] distance L1 distance to the nearest training signature of a category
  /// \param[in] bound b >= 0 (0: no bound)
  /// \return in [0, 1]; 1 when the bound or the scale is not positive or the
  /// distance is not finite (the category has no training signature)
  double
  familiarity (double distance, double bound) const;
  /// \brief Adds the other model's signatures; the scale becomes the
  /// geometric mean of both, weighted by their scale_objects.
  /// \param[in] other another model's shape distributions
  void
  merge (const ShapeDistributionModel& other);
};

} // namespace shape_motif
} // namespace pcl
