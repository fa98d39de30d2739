// ShapeDistributionModel: nearest training shape distribution per category
// (exact linear L1 search, so the result does not depend on an index or on
// threads) and the evidence it adds to the ensemble's scores.

#include "classifier/shape_distribution_model.h"

#include "description/shape_distribution.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
namespace
{
constexpr std::size_t kBins = internal::kShapeDistributionBins;

// L1 distance, abandoned (returning a value >= bound) once a partial sum
// reaches bound: the nearest neighbour is unchanged, most rows stop early.
inline float
boundedL1 (const float* a, const float* b, float bound)
{
  float sum = 0.f;
  for (std::size_t start = 0; start < kBins; start += 64)
  {
    sum += (Eigen::Map<const Eigen::Array<float, 64, 1>> (a + start) -
            Eigen::Map<const Eigen::Array<float, 64, 1>> (b + start))
               .abs ()
               .sum ();
    if (sum >= bound)
      return sum;
  }
  return sum;
}
static_assert (kBins % 64 == 0, "the bounded L1 works in blocks of 64 bins");
} // namespace

std::size_t
ShapeDistributionModel::count () const
{
  std::size_t n = 0;
  for (const auto& c : signatures)
    n += c.size () / kBins;
  return n;
}

bool
ShapeDistributionModel::add (const std::vector<float>& signature, int label)
{
  if (label < 0 || signature.size () != kBins)
    return false;
  if (signatures.size () <= static_cast<std::size_t> (label))
    signatures.resize (static_cast<std::size_t> (label) + 1);
  auto& rows = signatures[static_cast<std::size_t> (label)];
  for (const float v : signature)
    rows.push_back (static_cast<float> (Eigen::half (v)));
  return true;
}

std::vector<double>
ShapeDistributionModel::nearestDistances (const std::vector<float>& signature, int skip_category,
                                          std::size_t skip_row) const
{
  std::vector<double> d (signatures.size (), std::numeric_limits<double>::infinity ());
  if (signature.size () != kBins)
    return d;
  for (std::size_t c = 0; c < signatures.size (); ++c)
  {
    const auto& rows = signatures[c];
    float best = std::numeric_limits<float>::infinity ();
    for (std::size_t r = 0; r * kBins < rows.size (); ++r)
    {
      if (static_cast<int> (c) == skip_category && r == skip_row)
        continue;
      best = std::min (best, boundedL1 (signature.data (), rows.data () + r * kBins, best));
    }
    d[c] = best;
  }
  return d;
}

void
ShapeDistributionModel::weigh (std::vector<double>& scores, const std::vector<double>& distances, double weight,
                               double floor) const
{
  if (!(scale > 0.0) || !(weight > 0.0) || scores.empty ())
    return;
  double d_min = std::numeric_limits<double>::infinity (), d_max = -d_min;
  for (std::size_t c = 0; c < scores.size () && c < distances.size (); ++c)
    if (std::isfinite (distances[c]))
    {
      d_min = std::min (d_min, distances[c]);
      d_max = std::max (d_max, distances[c]);
    }
  if (!std::isfinite (d_min))
    return;
  const double lift = floor > 0.0 ? floor : 0.0;
  const double shrink = 1.0 + static_cast<double> (scores.size ()) * lift;
  double sum = 0.0;
  for (std::size_t c = 0; c < scores.size (); ++c)
  {
    const double d = c < distances.size () && std::isfinite (distances[c]) ? distances[c] : d_max;
    scores[c] = (scores[c] + lift) / shrink * std::exp (-weight * (d - d_min) / scale);
    sum += scores[c];
  }
  if (sum > 0.0)
    for (auto& x : scores)
      x /= sum;
}

double
ShapeDistributionModel::familiarity (double distance, double bound) const
{
  // No bound, no scale, or no training signature of the category to compare
  // with: nothing to judge the whole shape by.
  if (!(bound > 0.0) || !(scale > 0.0) || !std::isfinite (distance))
    return 1.0;
  const double outside = std::log (std::max (distance, 0.0) / (bound * scale));
  return outside > 0.0 ? std::exp (-outside / 0.1) : 1.0;
}

void
ShapeDistributionModel::merge (const ShapeDistributionModel& other)
{
  if (signatures.size () < other.signatures.size ())
    signatures.resize (other.signatures.size ());
  for (std::size_t c = 0; c < other.signatures.size (); ++c)
    signatures[c].insert (signatures[c].end (), other.signatures[c].begin (), other.signatures[c].end ());
  if (other.scale_objects == 0 || !(other.scale > 0.0))
    return;
  if (scale_objects == 0 || !(scale > 0.0))
  {
    scale = other.scale;
    scale_objects = other.scale_objects;
    return;
  }
  const double n = static_cast<double> (scale_objects), m = static_cast<double> (other.scale_objects);
  scale = std::exp ((n * std::log (scale) + m * std::log (other.scale)) / (n + m));
  scale_objects += other.scale_objects;
}

} // namespace shape_motif
} // namespace pcl
