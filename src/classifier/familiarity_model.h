#pragma once
/// \file familiarity_model.h
/// FamiliarityModel: what a ShapeMotifModel keeps about its training objects
/// to reject unfamiliar candidates. Internal (not installed): users see it
/// through ShapeMotifModel's accessors.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/shape_motif_model.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// What a model keeps about its own training objects to tell a candidate
/// unlike all of them (stored in the model file, merged with it).
struct PCL_SHAPE_MOTIF_EXPORT FamiliarityModel
{
  static constexpr std::size_t kBins = 1000; ///< Number of bins of histogram.
  /// Histogram over [0, 1] (kBins bins) of the training objects'
  /// leave-one-out description familiarity; empty for models that predate it.
  std::vector<std::uint64_t> histogram;
  /// Smallest and largest PCA extents of the training objects [m], per
  /// axis (largest first); zero for models that predate it.
  Eigen::Vector3f min_extents = Eigen::Vector3f::Zero ();
  Eigen::Vector3f max_extents = Eigen::Vector3f::Zero (); ///< largest extents per axis [m] (see min_extents)
  /// Smallest ratio of the second to the largest extent of the training
  /// objects (how elongated they get); 0 for models that predate it.
  float min_elongation = 0.f;
  /// The range of one category's training objects' central extents
  /// (ObjectDescription::central_extents).
  struct CategoryExtents
  {
    std::uint64_t count = 0;                        ///< training objects the range comes from
    Eigen::Vector3f min = Eigen::Vector3f::Zero (); ///< smallest central extents [m], largest first
    Eigen::Vector3f max = Eigen::Vector3f::Zero (); ///< largest central extents [m], largest first

    /// \brief Widens the range by \a n objects whose extents span [\a lo, \a hi].
    /// \param[in] n number of objects (0: nothing changes)
    /// \param[in] lo their smallest extents [m]
    /// \param[in] hi their largest extents [m]
    void
    widen (std::uint64_t n, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi)
    {
      if (n == 0)
        return;
      min = count == 0 ? lo : Eigen::Vector3f (min.cwiseMin (lo));
      max = count == 0 ? hi : Eigen::Vector3f (max.cwiseMax (hi));
      count += n;
    }
    /// \brief Equal counts and ranges.
    /// \param[in] o the other range
    /// \return true if both are the same
    bool
    operator== (const CategoryExtents& o) const
    {
      return count == o.count && min == o.min && max == o.max;
    }
  };
  /// Per category (index = label): the range of its training objects'
  /// central extents; count 0 for a category without any. Empty for models
  /// that predate it (they keep none).
  std::vector<CategoryExtents> category_extents;
  /// Fewest training objects of a category whose extents are compared: the
  /// range of fewer says little about the category.
  static constexpr std::uint64_t kMinCategoryObjects = 20;
  /// Share of the training objects the learned threshold rejects.
  double rejection_quantile = ShapeMotifModel::kDefaultRejectionQuantile;

  /// \brief The learned threshold on ShapeMotifResult::familiarity.
  /// \return the rejection_quantile of the histogram (lower edge of the bin
  /// where it falls), in [0, 1]; 0 (reject nothing) without a histogram or
  /// with a quantile of 0
  double
  threshold () const;
  /// \brief Size familiarity of extents in [0, 1].
  /// 1 inside [min / 2, 1.1 max] on every axis and no more elongated than
  /// half the training objects' smallest second-to-largest extent ratio,
  /// falling as exp(-x / 0.1) with x the largest log-ratio by which it lies
  /// outside; 1 when nothing is known. With a \a label and central extents,
  /// these must also lie within [min / 2, 1.2 max] of that category's
  /// training objects' (category_extents), when
  /// it had at least kMinCategoryObjects of them.
  /// \param[in] extents PCA extents of the candidate [m], largest first
  /// \param[in] label the category the candidate is labelled (-1: none)
  /// \param[in] central_extents its 5-95 % spans [m], largest first (zero: none)
  /// \return the size familiarity in [0, 1]
  double
  sizeFamiliarity (const Eigen::Vector3f& extents, int label = -1,
                   const Eigen::Vector3f& central_extents = Eigen::Vector3f::Zero ()) const;
  /// \brief Adds one training object.
  /// \param[in] description_familiarity its leave-one-out description
  /// familiarity (MotifEnsembleResult::description_familiarity), clamped to [0, 1]
  /// \param[in] extents its PCA extents [m], largest first
  /// \param[in] label its category (-1: none; the per-category extents stay as they are)
  /// \param[in] central_extents its 5-95 % spans [m], largest first (zero: the
  /// per-category extents stay as they are)
  void
  add (double description_familiarity, const Eigen::Vector3f& extents, int label = -1,
       const Eigen::Vector3f& central_extents = Eigen::Vector3f::Zero ());
  /// \brief Adds the training objects of another model (histograms summed,
  /// extent ranges widened; the own rejection_quantile is kept).
  /// \param[in] other the familiarity record of the other model
  void
  merge (const FamiliarityModel& other);
  /// \brief Number of training objects recorded.
  /// \return the sum of the histogram (0 for models that predate it)
  std::uint64_t
  count () const;
};

} // namespace shape_motif
} // namespace pcl
