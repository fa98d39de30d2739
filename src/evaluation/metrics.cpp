#include <pcl_shape_motif/evaluation/metrics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
bool
makeStratifiedSplits (const std::vector<std::size_t>& labels, std::size_t num_categories, double test_fraction,
                      std::size_t repetitions, std::uint64_t seed, std::vector<Split>& splits, std::string* error,
                      std::vector<std::string>* warnings)
{
  splits.clear ();
  auto fail = [&] (const std::string& m) {
    if (error)
      *error = "makeStratifiedSplits: " + m;
    return false;
  };
  if (!(test_fraction > 0.0 && test_fraction < 1.0))
    return fail ("test fraction must be in (0, 1), got " + std::to_string (test_fraction));
  if (repetitions == 0)
    return fail ("repetitions must be at least 1");
  std::vector<std::vector<std::size_t>> members (num_categories);
  for (std::size_t i = 0; i < labels.size (); ++i)
  {
    if (labels[i] >= num_categories)
      return fail ("label " + std::to_string (labels[i]) + " of object " + std::to_string (i) +
                   " is not below the number of categories " + std::to_string (num_categories));
    members[labels[i]].push_back (i);
  }
  std::size_t used = 0;
  for (const auto& m : members)
    used += m.empty () ? 0 : 1;
  if (used < 2)
    return fail ("at least 2 categories with objects are needed, got " + std::to_string (used));
  if (warnings)
    for (std::size_t c = 0; c < num_categories; ++c)
      if (members[c].size () == 1)
        warnings->push_back ("category " + std::to_string (c) + " has a single object: it is used for training only");

  // mt19937_64's output sequence is fixed by the standard; the shuffle below
  // uses it directly (std::shuffle/distributions are library-specific).
  std::mt19937_64 rng (seed);
  for (std::size_t r = 0; r < repetitions; ++r)
  {
    Split split;
    for (std::size_t c = 0; c < num_categories; ++c)
    {
      std::vector<std::size_t> m = members[c];
      const std::size_t n = m.size ();
      if (n == 0)
        continue;
      for (std::size_t i = n - 1; i > 0; --i)
        std::swap (m[i], m[static_cast<std::size_t> (rng () % (i + 1))]);
      std::size_t n_test = 0;
      if (n >= 2)
        n_test =
            std::min (n - 1, std::max<std::size_t> (1, static_cast<std::size_t> (std::lround (test_fraction * n))));
      split.test.insert (split.test.end (), m.begin (), m.begin () + n_test);
      split.train.insert (split.train.end (), m.begin () + n_test, m.end ());
    }
    std::sort (split.train.begin (), split.train.end ());
    std::sort (split.test.begin (), split.test.end ());
    splits.push_back (std::move (split));
  }
  return true;
}

bool
makeGroupedStratifiedSplits (const std::vector<std::size_t>& labels, const std::vector<std::size_t>& groups,
                             std::size_t num_categories, double test_fraction, std::size_t repetitions,
                             std::uint64_t seed, std::vector<Split>& splits, std::string* error,
                             std::vector<std::string>* warnings)
{
  splits.clear ();
  auto fail = [&] (const std::string& m) {
    if (error)
      *error = "makeGroupedStratifiedSplits: " + m;
    return false;
  };
  if (groups.size () != labels.size ())
    return fail ("one group id per object needed");
  if (!(test_fraction > 0.0 && test_fraction < 1.0))
    return fail ("test fraction must be in (0, 1), got " + std::to_string (test_fraction));
  if (repetitions == 0)
    return fail ("repetitions must be at least 1");
  // Group members in first-appearance order; category of the first object.
  std::vector<std::vector<std::size_t>> members;
  std::vector<std::size_t> ids;
  for (std::size_t i = 0; i < labels.size (); ++i)
  {
    if (labels[i] >= num_categories)
      return fail ("label " + std::to_string (labels[i]) + " of object " + std::to_string (i) + " out of range");
    auto it = std::find (ids.begin (), ids.end (), groups[i]);
    if (it == ids.end ())
    {
      ids.push_back (groups[i]);
      members.emplace_back ();
      it = ids.end () - 1;
    }
    members[static_cast<std::size_t> (it - ids.begin ())].push_back (i);
  }
  std::vector<std::vector<std::size_t>> cat_groups (num_categories);
  std::vector<std::size_t> cat_objects (num_categories, 0);
  for (std::size_t g = 0; g < members.size (); ++g)
  {
    const std::size_t c = labels[members[g][0]];
    cat_groups[c].push_back (g);
    cat_objects[c] += members[g].size ();
  }
  std::size_t usable = 0;
  for (std::size_t c = 0; c < num_categories; ++c)
  {
    if (cat_groups[c].size () >= 2)
      ++usable;
    else if (cat_groups[c].size () == 1 && warnings)
      warnings->push_back ("category " + std::to_string (c) + " has a single group: it is used for training only");
  }
  if (usable < 2)
    return fail ("at least 2 categories with 2 or more groups are needed, got " + std::to_string (usable));
  std::mt19937_64 rng (seed);
  for (std::size_t r = 0; r < repetitions; ++r)
  {
    Split split;
    for (std::size_t c = 0; c < num_categories; ++c)
    {
      std::vector<std::size_t> g = cat_groups[c];
      if (g.empty ())
        continue;
      for (std::size_t i = g.size () - 1; i > 0; --i)
        std::swap (g[i], g[static_cast<std::size_t> (rng () % (i + 1))]);
      const std::size_t want =
          std::max<std::size_t> (1, static_cast<std::size_t> (std::lround (test_fraction * cat_objects[c])));
      std::size_t taken = 0, k = 0;
      for (; g.size () >= 2 && k + 1 < g.size () && taken < want; ++k)
      {
        split.test.insert (split.test.end (), members[g[k]].begin (), members[g[k]].end ());
        taken += members[g[k]].size ();
      }
      for (; k < g.size (); ++k)
        split.train.insert (split.train.end (), members[g[k]].begin (), members[g[k]].end ());
    }
    std::sort (split.train.begin (), split.train.end ());
    std::sort (split.test.begin (), split.test.end ());
    splits.push_back (std::move (split));
  }
  return true;
}

int
argmaxScore (const Eigen::VectorXd& scores)
{
  int best = -1;
  for (int i = 0; i < scores.size (); ++i)
    if (std::isfinite (scores[i]) && (best < 0 || scores[i] > scores[best]))
      best = i;
  return best;
}

std::size_t
rankOf (const Eigen::VectorXd& scores, std::size_t truth)
{
  if (truth >= static_cast<std::size_t> (scores.size ()))
    return static_cast<std::size_t> (scores.size ()) + 1;
  const double t = scores[truth];
  const bool t_finite = std::isfinite (t);
  std::size_t better = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t> (scores.size ()); ++i)
  {
    if (i == truth)
      continue;
    const double s = scores[i];
    if (!std::isfinite (s))
    {
      if (!t_finite && i < truth)
        ++better;
      continue;
    }
    if (!t_finite || s > t || (s == t && i < truth))
      ++better;
  }
  return better + 1;
}

ConfusionMatrix::ConfusionMatrix (std::size_t num_categories)
    : counts (Eigen::Matrix<std::size_t, Eigen::Dynamic, Eigen::Dynamic>::Zero (num_categories, num_categories)),
      rejected (num_categories, 0)
{}

void
ConfusionMatrix::add (std::size_t truth, int predicted)
{
  if (truth >= getNumCategories ())
    return;
  if (predicted < 0 || static_cast<std::size_t> (predicted) >= getNumCategories ())
    ++rejected[truth];
  else
    ++counts (truth, predicted);
}

void
ConfusionMatrix::add (const ConfusionMatrix& other)
{
  if (other.getNumCategories () != getNumCategories ())
    return;
  counts += other.counts;
  for (std::size_t i = 0; i < rejected.size (); ++i)
    rejected[i] += other.rejected[i];
}

std::size_t
ConfusionMatrix::getTotal () const
{
  std::size_t total = counts.sum ();
  for (auto r : rejected)
    total += r;
  return total;
}

double
ConfusionMatrix::getError () const
{
  const std::size_t total = getTotal ();
  if (total == 0)
    return std::numeric_limits<double>::quiet_NaN ();
  return 1.0 - static_cast<double> (counts.diagonal ().sum ()) / static_cast<double> (total);
}

std::vector<double>
ConfusionMatrix::getPerCategoryRates () const
{
  std::vector<double> rates (getNumCategories (), std::numeric_limits<double>::quiet_NaN ());
  for (std::size_t c = 0; c < getNumCategories (); ++c)
  {
    const std::size_t row = counts.row (c).sum () + rejected[c];
    if (row > 0)
      rates[c] = static_cast<double> (counts (c, c)) / static_cast<double> (row);
  }
  return rates;
}

Eigen::MatrixXd
ConfusionMatrix::getRates () const
{
  const auto n = static_cast<Eigen::Index> (getNumCategories ());
  Eigen::MatrixXd rates = Eigen::MatrixXd::Constant (n, n, std::numeric_limits<double>::quiet_NaN ());
  for (Eigen::Index c = 0; c < n; ++c)
  {
    const std::size_t row = counts.row (c).sum () + rejected[c];
    if (row > 0)
      rates.row (c) = counts.row (c).cast<double> () / static_cast<double> (row);
  }
  return rates;
}

void
meanStd (const std::vector<double>& values, double& mean, double& std_dev)
{
  mean = 0.0;
  std_dev = 0.0;
  if (values.empty ())
  {
    mean = std_dev = std::numeric_limits<double>::quiet_NaN ();
    return;
  }
  for (double v : values)
    mean += v;
  mean /= static_cast<double> (values.size ());
  if (values.size () < 2)
    return;
  double ss = 0.0;
  for (double v : values)
    ss += (v - mean) * (v - mean);
  std_dev = std::sqrt (ss / static_cast<double> (values.size () - 1));
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
