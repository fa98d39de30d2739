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

#include <algorithm>
#include <cmath>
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

  /// Stored prototypes.
  std::size_t
  size () const
  {
    return sqrt_values.size () / kBins;
  }

  /// Training descriptions the set stands for: size () for an exact set, the
  /// sum of the weights for a condensed one (|P_y(v)| of Eq. 1).
  std::uint64_t
  count () const
  {
    return weights_.empty () ? size () : count_;
  }

  /// Weight of each stored prototype (empty: every weight is 1).
  const std::vector<std::uint32_t>&
  weights () const
  {
    return weights_;
  }

  /// Covering radius of each stored prototype (empty for an exact set):
  /// every training description it stands for lies within this
  /// Jensen-Shannon distance (sqrt of the divergence, a metric) of it.
  const std::vector<float>&
  radii () const
  {
    return radii_;
  }

  /// Spread of each stored prototype (empty for an exact set): the
  /// weighted mean squared Jensen-Shannon distance of the descriptions it
  /// stands for from it (<= radius^2).
  const std::vector<float>&
  spreads () const
  {
    return spreads_;
  }

  /// Bound on |alpha - alpha_exact| for any query: the weight-averaged
  /// kernelModulus of twice the covering radii (see kernelSum); 0 when exact.
  double
  kernelErrorBound (double sigma) const;

  void
  add (const Description& d);

  /// Appends the prototypes (weights, radii) of \a other.
  void
  append (const PrototypeSet& other);

  /// Replaces the contents (deserialization). \a weights, \a radii and
  /// \a spreads all empty (exact) or one per prototype, weights >= 1, radii
  /// finite and >= 0, spreads in [0, radius^2]. False (unchanged) otherwise.
  bool
  assign (std::vector<float> sqrt_values, std::vector<std::uint32_t> weights, std::vector<float> radii,
          std::vector<float> spreads);

  /// Condensation, in the Jensen-Shannon distance (a metric):
  /// 1. \a max_radius > 0: leader clustering in storage order -- each
  ///    prototype joins the nearest earlier leader within \a max_radius, or
  ///    becomes a leader.
  /// 2. \a max_size > 0 and more left: greedy k-centre (Gonzalez) -- the first
  ///    centre is the first prototype, each next one the prototype farthest
  ///    from the centres so far (ties: the lowest index), until there are
  ///    \a max_size.
  /// Each group becomes its weighted mean (in p), weighing the sum of its
  /// members' weights, with the covering radius the largest distance plus
  /// covering radius of a member (triangle inequality). Deterministic; returns true if the set changed. The index
  /// must be rebuilt afterwards.
  bool
  condense (std::size_t max_size, double max_radius);

  /// Prototypes appended since the last condense () (all, for a set never
  /// condensed).
  std::size_t
  unsettled () const
  {
    return size () - std::min (settled_, size ());
  }

  /// (Re)builds the vantage-point tree and cached entropies; call after changes.
  void
  buildIndex ();

  bool
  indexed () const
  {
    return plogp_.size () == size ();
  }

  /// Sum over prototypes of weight * exp(-(JS + spread)^2 / (2 sigma^2)) (Eq. 1;
  /// spread 0 for exact sets); with \a radius > 0 and a built index, only
  /// prototypes within radius (sqrt space) are visited.
  ///
  /// A representative stands for descriptions p_i around it; sqrt(JS) is a
  /// Hilbertian metric, and in high dimension their distances to a query at
  /// JS distance D are close to sqrt(D^2 + d_i^2), so the group's kernel sum
  /// is approximated by W exp(-(D^2 + s)^2 / (2 sigma^2)) with s the mean d_i^2
  /// (the spread): the group keeps its extent instead of collapsing onto one
  /// point. Both sqrt(D^2 + s) and every d(p_i, q) lie in [D - r, D + r] (r its
  /// covering radius), so each term is off by at most kernelModulus (2 r).
  double
  kernelSum (const KernelQuery& q, double sigma, double radius, bool use_index,
             std::uint64_t* evaluations = nullptr) const;

  /// Upper bound of the exact kernel sum (every training description the
  /// set stands for, spread 0) for any query: a member lies at least
  /// max(0, D - r) from q in Jensen-Shannon distance (D to its
  /// representative, r the covering radius), so weight * kernel there bounds
  /// its group. Equal to the exact sum for an exact set. The description
  /// familiarity uses it: condensing never makes a training description's
  /// neighbourhood look emptier than it can be. With \a radius > 0 and a
  /// built index, groups whose bound is below the tolerance \a radius stands
  /// for are skipped, as in kernelSum: a member's JS distance is at least
  /// e / sqrt 2 (e the sqrt-space distance), so a group beyond
  /// radius + sqrt 2 r in sqrt space has max(0, D - r) beyond the cut.
  double
  supportBound (const KernelQuery& q, double sigma, double radius = 0.0, bool use_index = false) const;

  /// JS divergence (log base 2, in [0,1]) between prototype i and q.
  double
  js (std::size_t i, const KernelQuery& q) const;

private:
  double
  distance (std::size_t i, const double* sqrt_q) const;

  double
  halfPlogp (std::size_t i) const;

  double
  weight (std::size_t i) const
  {
    return weights_.empty () ? 1.0 : static_cast<double> (weights_[i]);
  }

  double
  spread (std::size_t i) const
  {
    return spreads_.empty () ? 0.0 : static_cast<double> (spreads_[i]);
  }

  double
  coveringRadius (std::size_t i) const
  {
    return radii_.empty () ? 0.0 : static_cast<double> (radii_[i]);
  }

  /// weight * exp(-j^2 / (2 sigma^2)): prototype i's term of a kernel sum at divergence j.
  double
  term (std::size_t i, double j, double inv_two_sigma2) const
  {
    return weight (i) * std::exp (-j * j * inv_two_sigma2);
  }

  bool
  condenseByRadius (double max_radius);

  bool
  condenseToSize (std::size_t max_size);

  /// Replaces the set by one representative per group (the weighted mean of
  /// its members); nearest[i] < groups is prototype i's group.
  void
  regroup (std::size_t groups, const std::vector<std::uint32_t>& nearest);

  void
  build (std::size_t lo, std::size_t hi);

  /// Calls visit (i, e) for every prototype i within \a radius (sqrt space,
  /// e its distance) of the tree range [lo, hi), in tree order.
  template <typename Visit>
  void
  visitWithin (std::size_t lo, std::size_t hi, const double* sqrt_q, double radius, Visit& visit) const;

  std::vector<std::uint32_t> weights_;
  std::vector<float> radii_;
  std::vector<float> spreads_;
  std::uint64_t count_ = 0;          ///< sum of weights_ (when not empty)
  std::size_t settled_ = 0;          ///< size () after the last condensation
  std::vector<std::uint32_t> order_; ///< tree layout (positions -> prototype ids)
  std::vector<double> mu_;           ///< median radius of the node at each position
  std::vector<double> plogp_;        ///< 1/2 sum p log2 p per prototype
  double max_radius_ = 0.0;          ///< largest covering radius (when indexed)
};

/// Modulus of continuity of the kernel exp(-JS^2 / (2 sigma^2)) in the
/// Jensen-Shannon distance d = sqrt(JS): an upper bound of
/// sup_d |f(d) - f(d + r)| with f(d) = exp(-d^4 / (2 sigma^2)), so moving a
/// training description by at most r changes its kernel value, for any query,
/// by at most this. It is min(1, L r) at worst, L = 2^(7/4) (3/4)^(3/4) e^(-3/4)
/// / sqrt(sigma) = 1.2805 / sqrt(sigma) the largest slope of f, and much less
/// once r is comparable to the kernel's width (f is flat at 0 and far out);
/// computed from a table of sup_u [g(u) - g(u + t)], g(u) = exp(-u^4 / 2),
/// t = r / sqrt(sigma), rounded up in t and padded by the table's
/// discretization error.
double
kernelModulus (double r, double sigma);

/// Radius in sqrt space beyond which kernel values are < tol (see above).
double
kernelRadius (double sigma, double tolerance);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
