#include <pcl_shape_motif/evaluation/calibration.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
double
recordConfidence (const TestRecord& record)
{
  if (record.predicted < 0 || record.scores.size () == 0)
    return std::numeric_limits<double>::quiet_NaN ();
  if (!std::isnan (record.confidence))
    return record.confidence;
  // Scores that are not a distribution (distances, negative values) have no confidence.
  if (record.scores.minCoeff () < 0.0 || !(record.scores.sum () > 0.0))
    return std::numeric_limits<double>::quiet_NaN ();
  return record.scores.maxCoeff () / record.scores.sum ();
}

CalibrationSummary
calibration (const std::vector<TestRecord>& records, std::size_t bins)
{
  CalibrationSummary c;
  bins = std::max<std::size_t> (1, bins);
  c.count.assign (bins, 0);
  std::vector<double> conf (bins, 0.0), right (bins, 0.0);
  for (const auto& r : records)
  {
    if (r.predicted < 0 || r.truth >= static_cast<std::size_t> (r.scores.size ()))
      continue;
    const double p = recordConfidence (r);
    if (std::isnan (p))
      continue;
    const std::size_t b = std::min (bins - 1, static_cast<std::size_t> (p * static_cast<double> (bins)));
    ++c.count[b];
    conf[b] += p;
    right[b] += static_cast<std::size_t> (r.predicted) == r.truth ? 1.0 : 0.0;
    ++c.records;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  c.mean_confidence.assign (bins, nan);
  c.accuracy.assign (bins, nan);
  for (std::size_t b = 0; b < bins; ++b)
    if (c.count[b] > 0)
    {
      const double n = static_cast<double> (c.count[b]);
      c.mean_confidence[b] = conf[b] / n;
      c.accuracy[b] = right[b] / n;
      c.ece += n / static_cast<double> (c.records) * std::abs (c.accuracy[b] - c.mean_confidence[b]);
    }
  if (c.records == 0)
    c.ece = std::numeric_limits<double>::quiet_NaN ();
  return c;
}

RejectionSummary
rejection (const MethodResult& result)
{
  RejectionSummary s;
  std::vector<double> positives, negatives;
  std::size_t kept_test = 0, kept_extra = 0, rejected_unknown = 0, rejected_other = 0;
  auto correct = [] (const TestRecord& r) {
    return r.predicted >= 0 && static_cast<std::size_t> (r.predicted) == r.truth;
  };
  for (const auto& r : result.records)
    if (!std::isnan (r.familiarity) && correct (r))
    {
      s.available = true;
      ++s.correct_test;
      kept_test += isRejected (r) ? 0 : 1;
      positives.push_back (r.familiarity);
    }
  for (const auto& r : result.extra_records)
  {
    if (std::isnan (r.familiarity))
      continue;
    s.available = true;
    if (r.unknown)
    {
      ++s.unknown;
      rejected_unknown += isRejected (r) ? 1 : 0;
      negatives.push_back (r.familiarity);
    }
    else if (r.truth >= static_cast<std::size_t> (r.scores.size ()))
    {
      ++s.other;
      rejected_other += isRejected (r) ? 1 : 0;
    }
    else if (correct (r))
    {
      ++s.correct_extra;
      kept_extra += isRejected (r) ? 0 : 1;
      positives.push_back (r.familiarity);
    }
  }
  auto share = [] (std::size_t a, std::size_t n) {
    return n ? static_cast<double> (a) / static_cast<double> (n) : 0.0;
  };
  s.accepted_correct_test = share (kept_test, s.correct_test);
  s.accepted_correct_extra = share (kept_extra, s.correct_extra);
  s.rejected_unknown = share (rejected_unknown, s.unknown);
  s.rejected_other = share (rejected_other, s.other);
  if (positives.empty () || negatives.empty ())
    return s;
  // ROC over every distinct familiarity, from "accept only the most familiar" to "accept all".
  std::vector<double> cuts (positives);
  cuts.insert (cuts.end (), negatives.begin (), negatives.end ());
  std::sort (cuts.begin (), cuts.end (), std::greater<double> ());
  cuts.erase (std::unique (cuts.begin (), cuts.end ()), cuts.end ());
  std::sort (positives.begin (), positives.end ());
  std::sort (negatives.begin (), negatives.end ());
  auto atLeast = [] (const std::vector<double>& v, double t) {
    return static_cast<double> (v.end () - std::lower_bound (v.begin (), v.end (), t)) /
           static_cast<double> (v.size ());
  };
  s.roc.emplace_back (0.0, 0.0);
  for (const double t : cuts)
    s.roc.emplace_back (atLeast (negatives, t), atLeast (positives, t));
  for (std::size_t i = 1; i < s.roc.size (); ++i)
    s.auc += (s.roc[i].first - s.roc[i - 1].first) * 0.5 * (s.roc[i].second + s.roc[i - 1].second);
  return s;
}
} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
