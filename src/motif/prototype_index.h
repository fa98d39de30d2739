#pragma once
// Internal: the prototypes P_y of one motif vertex and label, and the exact
// (up to a stated tolerance) range index used to evaluate Eq. 1.
//
// Bound: with H^2(p,q) = 1/2 ||sqrt(p) - sqrt(q)||^2 (squared Hellinger),
// JS_2(p,q) >= H^2(p,q) for any non-negative vectors (bin-wise, the JS
// generator f(t) = 1/2 [t ln t - (1+t) ln((1+t)/2)] satisfies
// ln2 * 1/2 (sqrt t - 1)^2 <= f(t) <= 1/2 (sqrt t - 1)^2, the minimum ratio
// ln 2 being reached for t -> 0 and t -> inf). So a prototype at Euclidean
// distance d > R = sqrt(2 J_cut) from the query in sqrt space has JS > J_cut
// and a kernel value exp(-JS^2 / 2 sigma^2) < tol, where
// J_cut = sigma sqrt(-2 ln tol). Skipping those changes alpha (a mean of
// kernel values) by less than tol. A vantage-point tree over the sqrt-space
// vectors (a metric space, so the triangle inequality prunes exactly) finds
// all prototypes within R.

#include <pcl_shape_motif/common.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
constexpr int kBins = static_cast<int> (kDescriptionSize);

/// A query description prepared once for many kernel evaluations.
struct KernelQuery
{
  double p[kBins];
  double sqrt_p[kBins];
  double half_plogp = 0.0; ///< 1/2 sum p log2 p

  explicit KernelQuery (const Description& d);
};

class PrototypeSet
{
public:
  /// Prototypes stored as float sqrt(p) (33 per prototype); p = s^2. Float
  /// keeps ~7 significant digits of each bin; that relative rounding
  /// moves JS by ~1e-7 times |log2(p/q)|, far below the kernel width
  /// (default sigma 0.005).
  std::vector<float> sqrt_values;

  std::size_t
  size () const
  {
    return sqrt_values.size () / kBins;
  }

  void
  add (const Description& d);

  void
  append (const PrototypeSet& other);

  /// (Re)builds the vantage-point tree and cached entropies; call after changes.
  void
  buildIndex ();

  bool
  indexed () const
  {
    return plogp_.size () == size ();
  }

  /// Sum over prototypes of exp(-JS^2 / (2 sigma^2)); with \a radius > 0 and a
  /// built index, only prototypes within radius (sqrt space) are visited.
  double
  kernelSum (const KernelQuery& q, double sigma, double radius, bool use_index,
             std::uint64_t* evaluations = nullptr) const;

  /// JS divergence (log base 2, in [0,1]) between prototype i and q.
  double
  js (std::size_t i, const KernelQuery& q) const;

private:
  double
  distance (std::size_t i, const double* sqrt_q) const;

  double
  halfPlogp (std::size_t i) const;

  void
  build (std::size_t lo, std::size_t hi);

  void
  search (std::size_t lo, std::size_t hi, const KernelQuery& q, double inv_two_sigma2, double radius, double& sum,
          std::uint64_t& evaluations) const;

  std::vector<std::uint32_t> order_; ///< tree layout (positions -> prototype ids)
  std::vector<double> mu_;           ///< median radius of the node at each position
  std::vector<double> plogp_;        ///< 1/2 sum p log2 p per prototype
};

/// Radius in sqrt space beyond which kernel values are < tol (see above).
double
kernelRadius (double sigma, double tolerance);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
