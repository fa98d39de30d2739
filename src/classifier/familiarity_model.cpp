// FamiliarityModel: the learned rejection threshold, the size familiarity
// and the records of training objects, added and merged.

#include "classifier/familiarity_model.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pcl
{
namespace shape_motif
{
double
FamiliarityModel::threshold () const
{
  const std::uint64_t n = count ();
  if (n == 0 || rejection_quantile <= 0.0)
    return 0.0;
  // The smallest bin edge below which at least the quantile's share of the training objects lie.
  const double target = rejection_quantile * static_cast<double> (n);
  std::uint64_t below = 0;
  for (std::size_t b = 0; b < histogram.size (); ++b)
  {
    below += histogram[b];
    if (static_cast<double> (below) >= target)
      return static_cast<double> (b) / static_cast<double> (kBins);
  }
  return 1.0;
}

double
FamiliarityModel::sizeFamiliarity (const Eigen::Vector3f& extents, int label,
                                   const Eigen::Vector3f& central_extents) const
{
  if (!(max_extents[0] > 0.f))
    return 1.0;
  double outside = 0.0;
  if (label >= 0 && static_cast<std::size_t> (label) < category_extents.size () &&
      category_extents[static_cast<std::size_t> (label)].count >= kMinCategoryObjects && central_extents[0] > 0.f)
  {
    const Eigen::Vector3f& lo = category_extents[static_cast<std::size_t> (label)].min;
    const Eigen::Vector3f& hi = category_extents[static_cast<std::size_t> (label)].max;
    for (int k = 0; k < 3; ++k)
    {
      const double e = std::max (1e-6, static_cast<double> (central_extents[k]));
      outside = std::max (outside, std::log (e / (1.2 * hi[k])));
      if (lo[k] > 0.f)
        outside = std::max (outside, std::log (0.5 * lo[k] / e));
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    const double e = std::max (1e-6, static_cast<double> (extents[k]));
    outside = std::max (outside, std::log (e / (1.1 * max_extents[k])));
    if (min_extents[k] > 0.f)
      outside = std::max (outside, std::log (0.5 * min_extents[k] / e));
  }
  if (min_elongation > 0.f && extents[0] > 0.f)
    outside = std::max (
        outside, std::log (0.5 * min_elongation / std::max (1e-6, static_cast<double> (extents[1] / extents[0]))));
  return std::exp (-outside / 0.1);
}

void
FamiliarityModel::add (double description_familiarity, const Eigen::Vector3f& extents, int label,
                       const Eigen::Vector3f& central_extents)
{
  if (label >= 0 && central_extents[0] > 0.f)
  {
    const auto c = static_cast<std::size_t> (label);
    if (category_extents.size () <= c)
      category_extents.resize (c + 1);
    category_extents[c].widen (1, central_extents, central_extents);
  }
  if (histogram.size () != kBins)
    histogram.assign (kBins, 0);
  const double f = std::clamp (description_familiarity, 0.0, 1.0);
  ++histogram[std::min (kBins - 1, static_cast<std::size_t> (f * static_cast<double> (kBins)))];
  const float elongation = extents[0] > 0.f ? extents[1] / extents[0] : 0.f;
  if (count () == 1 || !(max_extents[0] > 0.f))
  {
    min_extents = extents;
    max_extents = extents;
    min_elongation = elongation;
  }
  else
  {
    min_extents = min_extents.cwiseMin (extents);
    max_extents = max_extents.cwiseMax (extents);
    min_elongation = std::min (min_elongation, elongation);
  }
}

void
FamiliarityModel::merge (const FamiliarityModel& other)
{
  if (other.count () == 0)
    return;
  if (count () == 0)
  {
    const double q = rejection_quantile;
    *this = other;
    rejection_quantile = q;
    return;
  }
  for (std::size_t b = 0; b < kBins; ++b)
    histogram[b] += other.histogram[b];
  min_extents = min_extents.cwiseMin (other.min_extents);
  max_extents = max_extents.cwiseMax (other.max_extents);
  min_elongation = std::min (min_elongation, other.min_elongation);
  if (category_extents.size () < other.category_extents.size ())
    category_extents.resize (other.category_extents.size ());
  for (std::size_t c = 0; c < other.category_extents.size (); ++c)
  {
    const auto& o = other.category_extents[c];
    category_extents[c].widen (o.count, o.min, o.max);
  }
}

std::uint64_t
FamiliarityModel::count () const
{
  return std::accumulate (histogram.begin (), histogram.end (), std::uint64_t{0});
}

} // namespace shape_motif
} // namespace pcl
