// ConfidenceCalibration: the temperature of the confidence, fitted and merged.

#include "classifier/confidence_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
double
ConfidenceCalibration::probability (const std::vector<double>& scores, std::size_t label) const
{
  if (label >= scores.size () || !(scores[label] > 0.0))
    return 0.0;
  double sum = 0.0;
  for (const double x : scores)
    sum += x > 0.0 ? std::pow (x / scores[label], 1.0 / temperature) : 0.0;
  return 1.0 / sum;
}

void
ConfidenceCalibration::fit (const std::vector<std::vector<double>>& scores, const std::vector<int>& labels)
{
  temperature = 1.0;
  objects = 0;
  constexpr double kFloor = 1e-6;
  double best = std::numeric_limits<double>::infinity ();
  for (int k = 0; k <= 240; ++k)
  {
    const double t = 0.05 * std::pow (100.0, k / 240.0);
    double nll = 0.0;
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < scores.size (); ++i)
    {
      const auto& s = scores[i];
      const auto y = static_cast<std::size_t> (labels[i]);
      if (labels[i] < 0 || y >= s.size () || *std::max_element (s.begin (), s.end ()) <= 0.0)
        continue;
      double log_sum = -std::numeric_limits<double>::infinity ();
      for (const double x : s)
      {
        const double v = std::log (std::max (x, kFloor)) / t;
        log_sum = std::max (log_sum, v) + std::log1p (std::exp (-std::abs (log_sum - v)));
      }
      nll += log_sum - std::log (std::max (s[y], kFloor)) / t;
      ++n;
    }
    if (n > 0 && nll < best)
    {
      best = nll;
      temperature = t;
      objects = n;
    }
  }
}

void
ConfidenceCalibration::merge (const ConfidenceCalibration& other)
{
  if (other.objects == 0)
    return;
  const double n = static_cast<double> (objects), m = static_cast<double> (other.objects);
  temperature = std::exp ((n * std::log (temperature) + m * std::log (other.temperature)) / (n + m));
  objects += other.objects;
}

} // namespace shape_motif
} // namespace pcl
