#include "common/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shape_motif_apps
{
double
median (std::vector<double> v)
{
  if (v.empty ())
    return std::numeric_limits<double>::quiet_NaN ();
  std::sort (v.begin (), v.end ());
  const std::size_t m = v.size () / 2;
  return v.size () % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double
quantile (std::vector<double> v, double q)
{
  if (v.empty ())
    return std::numeric_limits<double>::quiet_NaN ();
  if (q == 0.5)
    return median (std::move (v));
  std::sort (v.begin (), v.end ());
  const auto rank = static_cast<std::size_t> (std::ceil (q * static_cast<double> (v.size ())));
  return v[std::min (v.size (), std::max<std::size_t> (rank, 1)) - 1];
}

double
msSince (std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - t0).count ();
}
} // namespace shape_motif_apps
