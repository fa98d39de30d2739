#include "motif/prototype_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
constexpr std::size_t kLeafSize = 12;
constexpr double kRadiusSlack = 1e-9; // float storage / rounding margin of the pruning tests

inline double
xlog2x (double x)
{
  return x > 0.0 ? x * std::log2 (x) : 0.0;
}
} // namespace

KernelQuery::KernelQuery (const Description& d)
{
  double h = 0.0;
  for (int i = 0; i < kBins; ++i)
  {
    p[i] = std::max (0.0, d[i]);
    sqrt_p[i] = std::sqrt (p[i]);
    h += xlog2x (p[i]);
  }
  half_plogp = 0.5 * h;
}

double
kernelRadius (double sigma, double tolerance)
{
  if (!(tolerance > 0.0) || tolerance >= 1.0)
    return 0.0; // 0 = no pruning
  const double j_cut = sigma * std::sqrt (-2.0 * std::log (tolerance));
  return std::sqrt (2.0 * j_cut);
}

void
PrototypeSet::add (const Description& d)
{
  for (int i = 0; i < kBins; ++i)
    sqrt_values.push_back (static_cast<float> (std::sqrt (std::max (0.0, d[i]))));
}

void
PrototypeSet::append (const PrototypeSet& other)
{
  sqrt_values.insert (sqrt_values.end (), other.sqrt_values.begin (), other.sqrt_values.end ());
}

double
PrototypeSet::halfPlogp (std::size_t i) const
{
  const float* s = &sqrt_values[i * kBins];
  double h = 0.0;
  for (int k = 0; k < kBins; ++k)
  {
    const double v = static_cast<double> (s[k]) * s[k];
    h += xlog2x (v);
  }
  return 0.5 * h;
}

double
PrototypeSet::js (std::size_t i, const KernelQuery& q) const
{
  const float* s = &sqrt_values[i * kBins];
  double mlogm = 0.0;
  for (int k = 0; k < kBins; ++k)
    mlogm += xlog2x (0.5 * (static_cast<double> (s[k]) * s[k] + q.p[k]));
  const double hp = indexed () ? plogp_[i] : halfPlogp (i);
  const double js = hp + q.half_plogp - mlogm;
  return std::min (1.0, std::max (0.0, js));
}

double
PrototypeSet::distance (std::size_t i, const double* sqrt_q) const
{
  const float* s = &sqrt_values[i * kBins];
  double d2 = 0.0;
  for (int k = 0; k < kBins; ++k)
  {
    const double t = static_cast<double> (s[k]) - sqrt_q[k];
    d2 += t * t;
  }
  return std::sqrt (d2);
}

void
PrototypeSet::buildIndex ()
{
  const std::size_t n = size ();
  plogp_.resize (n);
  for (std::size_t i = 0; i < n; ++i)
    plogp_[i] = halfPlogp (i);
  order_.resize (n);
  std::iota (order_.begin (), order_.end (), 0u);
  mu_.assign (n, 0.0);
  build (0, n);
}

void
PrototypeSet::build (std::size_t lo, std::size_t hi)
{
  if (hi - lo <= kLeafSize)
    return;
  // Vantage point: the first element of the range (deterministic).
  const std::uint32_t vp = order_[lo];
  double sv[kBins];
  for (int k = 0; k < kBins; ++k)
    sv[k] = sqrt_values[vp * kBins + k];
  std::vector<std::pair<double, std::uint32_t>> d;
  d.reserve (hi - lo - 1);
  for (std::size_t i = lo + 1; i < hi; ++i)
    d.emplace_back (distance (order_[i], sv), order_[i]);
  const std::size_t half = d.size () / 2;
  std::nth_element (d.begin (), d.begin () + half, d.end ());
  for (std::size_t i = 0; i < d.size (); ++i)
    order_[lo + 1 + i] = d[i].second;
  const std::size_t mid = lo + 1 + half;
  mu_[lo] = d[half].first;
  build (lo + 1, mid);
  build (mid, hi);
}

void
PrototypeSet::search (std::size_t lo, std::size_t hi, const KernelQuery& q, double inv_two_sigma2, double radius,
                      double& sum, std::uint64_t& evaluations) const
{
  if (hi - lo <= kLeafSize)
  {
    for (std::size_t i = lo; i < hi; ++i)
      if (distance (order_[i], q.sqrt_p) <= radius + kRadiusSlack)
      {
        ++evaluations;
        const double j = js (order_[i], q);
        sum += std::exp (-j * j * inv_two_sigma2);
      }
    return;
  }
  const double d = distance (order_[lo], q.sqrt_p);
  if (d <= radius + kRadiusSlack)
  {
    ++evaluations;
    const double j = js (order_[lo], q);
    sum += std::exp (-j * j * inv_two_sigma2);
  }
  const std::size_t mid = lo + 1 + (hi - lo - 1) / 2;
  const double mu = mu_[lo];
  if (d - radius <= mu + kRadiusSlack)
    search (lo + 1, mid, q, inv_two_sigma2, radius, sum, evaluations);
  if (d + radius >= mu - kRadiusSlack)
    search (mid, hi, q, inv_two_sigma2, radius, sum, evaluations);
}

double
PrototypeSet::kernelSum (const KernelQuery& q, double sigma, double radius, bool use_index,
                         std::uint64_t* evaluations) const
{
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  double sum = 0.0;
  const std::size_t n = size ();
  if (use_index && radius > 0.0 && indexed () && order_.size () == n)
  {
    std::uint64_t count = 0;
    search (0, n, q, inv_two_sigma2, radius, sum, count);
    if (evaluations)
      *evaluations += count;
    return sum;
  }
  if (evaluations)
    *evaluations += n;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double j = js (i, q);
    sum += std::exp (-j * j * inv_two_sigma2);
  }
  return sum;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
