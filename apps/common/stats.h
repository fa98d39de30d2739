#pragma once
// The apps' one definition of the median, nearest-rank quantiles and elapsed
// milliseconds (bench, gap report, segment demo).
#include <chrono>
#include <vector>

namespace shape_motif_apps
{
/// Median: the middle value, the mean of the two middle ones for an even
/// count; NaN when \a v is empty.
double
median (std::vector<double> v);

/// Quantile \a q in (0, 1] by nearest rank; q = 0.5 is the median above. NaN when \a v is empty.
double
quantile (std::vector<double> v, double q);

/// Wall time since \a t0 [ms].
double
msSince (std::chrono::steady_clock::time_point t0);
} // namespace shape_motif_apps
