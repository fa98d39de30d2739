#pragma once
// Internal: portable, order-independent randomness for the synthetic scans.
// Every scan owns a generator seeded by hashing its identity, and the normal
// sampler is written here (std::normal_distribution is implementation-defined),
// so a dataset is the same bytes on any thread count and standard library.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
inline std::uint64_t
splitMix64 (std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Hash of a sequence of integers (order matters).
inline std::uint64_t
hashIds (std::initializer_list<std::uint64_t> ids)
{
  std::uint64_t h = 0x6a09e667f3bcc909ULL;
  for (const std::uint64_t v : ids)
    h = splitMix64 (h ^ splitMix64 (v));
  return h;
}

class Random
{
public:
  explicit Random (std::uint64_t seed) : engine_ (seed) {}

  /// Uniform in [0, 1) from the top 53 bits.
  double
  uniform ()
  {
    return static_cast<double> (engine_ () >> 11) * (1.0 / 9007199254740992.0);
  }
  double
  uniform (double a, double b)
  {
    return a + (b - a) * uniform ();
  }
  double
  logUniform (double a, double b)
  {
    return a * std::exp (std::log (b / a) * uniform ());
  }
  bool
  chance (double p)
  {
    return uniform () < p;
  }
  /// Integer in [0, n).
  int
  index (int n)
  {
    return static_cast<int> (uniform () * n) % n;
  }
  /// Standard normal (Box-Muller, both values used).
  double
  normal ()
  {
    if (has_spare_)
    {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform ();
    while (u1 <= 0.0)
      u1 = uniform ();
    const double u2 = uniform ();
    const double r = std::sqrt (-2.0 * std::log (u1));
    spare_ = r * std::sin (6.283185307179586 * u2);
    has_spare_ = true;
    return r * std::cos (6.283185307179586 * u2);
  }

private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

} // namespace internal
} // namespace shape_motif
} // namespace pcl
