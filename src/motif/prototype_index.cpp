#include "motif/prototype_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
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
  if (!weights_.empty ())
  {
    weights_.push_back (1);
    radii_.push_back (0.0f);
    spreads_.push_back (0.0f);
    ++count_;
  }
}

void
PrototypeSet::append (const PrototypeSet& other)
{
  if (other.size () == 0)
    return;
  if (!weights_.empty () || !other.weights_.empty ())
  {
    if (weights_.empty ())
    {
      weights_.assign (size (), 1u);
      radii_.assign (size (), 0.0f);
      spreads_.assign (size (), 0.0f);
      count_ = size ();
    }
    if (other.weights_.empty ())
    {
      weights_.insert (weights_.end (), other.size (), 1u);
      radii_.insert (radii_.end (), other.size (), 0.0f);
      spreads_.insert (spreads_.end (), other.size (), 0.0f);
    }
    else
    {
      weights_.insert (weights_.end (), other.weights_.begin (), other.weights_.end ());
      radii_.insert (radii_.end (), other.radii_.begin (), other.radii_.end ());
      spreads_.insert (spreads_.end (), other.spreads_.begin (), other.spreads_.end ());
    }
    count_ += other.count ();
  }
  sqrt_values.insert (sqrt_values.end (), other.sqrt_values.begin (), other.sqrt_values.end ());
}

double
PrototypeSet::kernelErrorBound (double sigma) const
{
  if (weights_.empty () || count_ == 0)
    return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < weights_.size (); ++i)
    sum += static_cast<double> (weights_[i]) * kernelModulus (2.0 * radii_[i], sigma);
  return sum / static_cast<double> (count_);
}

bool
PrototypeSet::assign (std::vector<float> values, std::vector<std::uint32_t> weights, std::vector<float> radii,
                      std::vector<float> spreads)
{
  if (values.size () % kBins != 0 || weights.size () != radii.size () || weights.size () != spreads.size ())
    return false;
  if (!weights.empty () && weights.size () != values.size () / kBins)
    return false;
  for (std::size_t i = 0; i < radii.size (); ++i)
    // The spread is a mean squared distance of members within the radius.
    if (!(radii[i] >= 0.0f) || !std::isfinite (radii[i]) || !(spreads[i] >= 0.0f) ||
        !(spreads[i] <= radii[i] * radii[i] * 1.0001f + 1e-12f))
      return false;
  std::uint64_t count = 0;
  for (const auto w : weights)
  {
    if (w == 0)
      return false;
    count += w;
  }
  sqrt_values = std::move (values);
  weights_ = std::move (weights);
  radii_ = std::move (radii);
  spreads_ = std::move (spreads);
  count_ = count;
  settled_ = weights_.empty () ? 0 : size ();
  order_.clear ();
  mu_.clear ();
  plogp_.clear ();
  return true;
}

namespace
{
// Densities and entropies of a set's prototypes, for JS distances between them.
struct PairGeometry
{
  std::vector<double> p, hp;

  explicit PairGeometry (const std::vector<float>& sqrt_values)
      : p (sqrt_values.size ()), hp (sqrt_values.size () / kBins, 0.0)
  {
    for (std::size_t i = 0; i < sqrt_values.size (); ++i)
      p[i] = static_cast<double> (sqrt_values[i]) * sqrt_values[i];
    for (std::size_t i = 0; i < hp.size (); ++i)
    {
      for (int k = 0; k < kBins; ++k)
        hp[i] += xlog2x (p[i * kBins + k]);
      hp[i] *= 0.5;
    }
  }

  /// Jensen-Shannon distance sqrt(JS_2).
  double
  operator() (std::size_t a, std::size_t b) const
  {
    const double* pa = &p[a * kBins];
    const double* pb = &p[b * kBins];
    double m = 0.0;
    for (int k = 0; k < kBins; ++k)
      m += xlog2x (0.5 * (pa[k] + pb[k]));
    return std::sqrt (std::min (1.0, std::max (0.0, hp[a] + hp[b] - m)));
  }
};

// Lower bound of the JS distance: JS_2 >= H^2 = 1/2 ||sqrt p - sqrt q||^2.
inline double
hellinger (const float* a, const float* b)
{
  double d2 = 0.0;
  for (int k = 0; k < kBins; ++k)
  {
    const double t = static_cast<double> (a[k]) - b[k];
    d2 += t * t;
  }
  return std::sqrt (0.5 * d2);
}
} // namespace

void
PrototypeSet::regroup (std::size_t groups, const std::vector<std::uint32_t>& nearest)
{
  const std::size_t n = size ();
  // Each group is represented by its weighted mean: a mixture of
  // distributions is a distribution, and the kernel sum of a cluster differs
  // from W k(mean, q) only to second order in its spread (to first order
  // for any single member).
  std::vector<std::uint32_t> weights (groups, 0);
  std::vector<double> mean (groups * kBins, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto c = nearest[i];
    const double w = weight (i);
    weights[c] += static_cast<std::uint32_t> (w);
    for (int k = 0; k < kBins; ++k)
    {
      const double v = sqrt_values[i * kBins + k];
      mean[c * kBins + k] += w * v * v;
    }
  }
  std::vector<float> values (groups * kBins);
  for (std::size_t c = 0; c < groups; ++c)
    for (int k = 0; k < kBins; ++k)
      values[c * kBins + k] = static_cast<float> (std::sqrt (mean[c * kBins + k] / weights[c]));
  // Covering radii measured against the stored (float) representatives.
  std::vector<float> both (values);
  both.insert (both.end (), sqrt_values.begin (), sqrt_values.end ());
  const PairGeometry jsd (both);
  std::vector<double> reach (groups, 0.0), spread (groups, 0.0);
  for (std::size_t i = 0; i < n; ++i)
  {
    const auto c = nearest[i];
    const double d = jsd (c, groups + i);
    const double r = d + coveringRadius (i);
    reach[c] = std::max (reach[c], r);
    // Mean squared distance of the members (parallel axes: a member that is
    // itself a group brings its own spread).
    spread[c] += weight (i) * (d * d + (spreads_.empty () ? 0.0 : static_cast<double> (spreads_[i])));
  }
  std::vector<float> radii (groups), spreads (groups);
  for (std::size_t c = 0; c < groups; ++c)
  {
    spreads[c] = static_cast<float> (spread[c] / weights[c]);
    // Rounded up (with a margin for the distance's own rounding): the stored radius stays a bound.
    const double r = reach[c] * (1.0 + 1e-9) + 1e-12;
    radii[c] = static_cast<float> (r);
    if (static_cast<double> (radii[c]) < r)
      radii[c] = std::nextafter (radii[c], std::numeric_limits<float>::infinity ());
  }
  count_ = 0;
  for (const auto w : weights)
    count_ += w;
  sqrt_values.swap (values);
  weights_.swap (weights);
  radii_.swap (radii);
  spreads_.swap (spreads);
  order_.clear ();
  mu_.clear ();
  plogp_.clear ();
}

bool
PrototypeSet::condenseByRadius (double max_radius)
{
  const std::size_t n = size ();
  const PairGeometry jsd (sqrt_values);
  std::vector<std::uint32_t> leaders, nearest (n, 0);
  for (std::size_t i = 0; i < n; ++i)
  {
    long best = -1;
    double best_d = max_radius;
    const float* si = &sqrt_values[i * kBins];
    for (std::size_t c = 0; c < leaders.size (); ++c)
    {
      if (hellinger (si, &sqrt_values[leaders[c] * kBins]) > best_d)
        continue;
      const double d = jsd (i, leaders[c]);
      if (d <= best_d && (best < 0 || d < best_d))
      {
        best = static_cast<long> (c);
        best_d = d;
      }
    }
    if (best < 0)
    {
      nearest[i] = static_cast<std::uint32_t> (leaders.size ());
      leaders.push_back (static_cast<std::uint32_t> (i));
    }
    else
      nearest[i] = static_cast<std::uint32_t> (best);
  }
  if (leaders.size () == n)
    return false;
  regroup (leaders.size (), nearest);
  return true;
}

bool
PrototypeSet::condenseToSize (std::size_t max_size)
{
  const std::size_t n = size ();
  const PairGeometry jsd (sqrt_values);
  std::vector<std::uint32_t> centres{0};
  std::vector<std::uint32_t> nearest (n, 0); // index into centres
  std::vector<double> dist (n);
  for (std::size_t i = 0; i < n; ++i)
    dist[i] = i == 0 ? 0.0 : jsd (i, 0);
  std::vector<double> to_new;
  while (centres.size () < max_size)
  {
    std::size_t f = 0;
    for (std::size_t i = 1; i < n; ++i)
      if (dist[i] > dist[f])
        f = i;
    if (dist[f] <= 0.0)
      break; // the rest are duplicates of centres
    // A prototype whose centre c is at least twice its distance from the new
    // centre f cannot be nearer to f: d(i,f) >= d(c,f) - d(i,c) >= d(i,c).
    to_new.resize (centres.size ());
    for (std::size_t c = 0; c < centres.size (); ++c)
      to_new[c] = jsd (centres[c], f);
    const auto id = static_cast<std::uint32_t> (centres.size ());
    centres.push_back (static_cast<std::uint32_t> (f));
    for (std::size_t i = 0; i < n; ++i)
    {
      if (dist[i] <= 0.0 || to_new[nearest[i]] >= 2.0 * dist[i])
        continue;
      const double d = i == f ? 0.0 : jsd (i, f);
      if (d < dist[i])
      {
        dist[i] = d;
        nearest[i] = id;
      }
    }
  }
  if (centres.size () == n)
    return false;
  regroup (centres.size (), nearest);
  return true;
}

bool
PrototypeSet::condense (std::size_t max_size, double max_radius)
{
  bool changed = false;
  if (max_radius > 0.0 && size () > 1)
    changed = condenseByRadius (max_radius);
  if (max_size > 0 && size () > max_size)
    changed = condenseToSize (max_size) || changed;
  settled_ = size ();
  return changed;
}

namespace
{
constexpr int kUSteps = 512;      // grid of u per unit
constexpr int kTSteps = 256;      // table of t per unit (a multiple of the u grid)
constexpr int kTMax = 4;          // beyond t = 4 the modulus is 1 up to 1e-6
constexpr double kSlope = 1.2805; // max |g'| = 1.280494, rounded up
constexpr double kUMax = 3.0;     // g (3) = exp (-40.5)

// modulus[j] >= sup_u [g(u) - g(u + j / kTSteps)].
const std::vector<double>&
modulusTable ()
{
  static const std::vector<double> table = [] {
    const int nu = static_cast<int> (kUMax * kUSteps);
    const int stride = kUSteps / kTSteps;
    const int nt = kTMax * kTSteps;
    std::vector<double> g (static_cast<std::size_t> (nu + stride * nt + 1));
    for (std::size_t i = 0; i < g.size (); ++i)
    {
      const double u = static_cast<double> (i) / kUSteps;
      g[i] = std::exp (-0.5 * u * u * u * u);
    }
    std::vector<double> m (static_cast<std::size_t> (nt + 1));
    // The continuous sup is within slope * step of the grid's: |d/du (g(u) - g(u + t))| <= 2 kSlope
    // and every u is within half a step of the grid.
    const double pad = kSlope / kUSteps;
    for (int j = 0; j <= nt; ++j)
    {
      double best = 0.0;
      for (int i = 0; i <= nu; ++i)
        best = std::max (best, g[static_cast<std::size_t> (i)] - g[static_cast<std::size_t> (i + stride * j)]);
      m[static_cast<std::size_t> (j)] = std::min (1.0, best + pad);
    }
    return m;
  }();
  return table;
}
} // namespace

double
kernelModulus (double r, double sigma)
{
  if (!(r > 0.0))
    return 0.0;
  const double t = r / std::sqrt (sigma);
  const double linear = kSlope * t;
  const double j = std::ceil (t * kTSteps); // rounded up: the modulus grows with t
  const double tabled = j > kTMax * kTSteps ? 1.0 : modulusTable ()[static_cast<std::size_t> (j)];
  return std::min ({1.0, linear, tabled});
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
  max_radius_ = radii_.empty () ? 0.0 : static_cast<double> (*std::max_element (radii_.begin (), radii_.end ()));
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

template <typename Visit>
void
PrototypeSet::visitWithin (std::size_t lo, std::size_t hi, const double* sqrt_q, double radius, Visit& visit) const
{
  if (hi - lo <= kLeafSize)
  {
    for (std::size_t i = lo; i < hi; ++i)
    {
      const double e = distance (order_[i], sqrt_q);
      if (e <= radius + kRadiusSlack)
        visit (order_[i], e);
    }
    return;
  }
  const double d = distance (order_[lo], sqrt_q);
  if (d <= radius + kRadiusSlack)
    visit (order_[lo], d);
  const std::size_t mid = lo + 1 + (hi - lo - 1) / 2;
  const double mu = mu_[lo];
  if (d - radius <= mu + kRadiusSlack)
    visitWithin (lo + 1, mid, sqrt_q, radius, visit);
  if (d + radius >= mu - kRadiusSlack)
    visitWithin (mid, hi, sqrt_q, radius, visit);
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
    auto visit = [&] (std::uint32_t i, double) {
      ++count;
      sum += term (i, js (i, q) + spread (i), inv_two_sigma2);
    };
    visitWithin (0, n, q.sqrt_p, radius, visit);
    if (evaluations)
      *evaluations += count;
    return sum;
  }
  if (evaluations)
    *evaluations += n;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double j = js (i, q) + spread (i);
    sum += term (i, j, inv_two_sigma2);
  }
  return sum;
}

double
PrototypeSet::supportBound (const KernelQuery& q, double sigma, double radius, bool use_index) const
{
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma);
  double sum = 0.0;
  auto bound = [&] (std::size_t i) {
    const double d = std::max (0.0, std::sqrt (std::max (0.0, js (i, q))) - coveringRadius (i));
    return term (i, d * d, inv_two_sigma2);
  };
  const std::size_t n = size ();
  if (use_index && radius > 0.0 && indexed () && order_.size () == n)
  {
    auto visit = [&] (std::uint32_t i, double e) {
      if (e <= radius + std::sqrt (2.0) * coveringRadius (i) + kRadiusSlack)
        sum += bound (i);
    };
    visitWithin (0, n, q.sqrt_p, radius + std::sqrt (2.0) * max_radius_, visit);
    return sum;
  }
  for (std::size_t i = 0; i < n; ++i)
    sum += bound (i);
  return sum;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
