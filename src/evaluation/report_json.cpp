#include <pcl_shape_motif/evaluation/report.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
using nlohmann::json;

/// NaN and infinities become null (JSON has no NaN).
json
number (double v)
{
  return std::isfinite (v) ? json (v) : json (nullptr);
}

json
matrix (const Eigen::MatrixXd& m)
{
  json rows = json::array ();
  for (Eigen::Index r = 0; r < m.rows (); ++r)
  {
    json row = json::array ();
    for (Eigen::Index c = 0; c < m.cols (); ++c)
      row.push_back (number (m (r, c)));
    rows.push_back (row);
  }
  return rows;
}

json
counts (const ConfusionMatrix& cm)
{
  json rows = json::array ();
  for (Eigen::Index r = 0; r < cm.counts.rows (); ++r)
  {
    json row = json::array ();
    for (Eigen::Index c = 0; c < cm.counts.cols (); ++c)
      row.push_back (cm.counts (r, c));
    rows.push_back (row);
  }
  return rows;
}

json
errors (const std::vector<double>& e)
{
  json a = json::array ();
  for (double v : e)
    a.push_back (number (v));
  return a;
}

json
calibrationJson (const CalibrationSummary& c)
{
  json bins = json::array ();
  for (std::size_t b = 0; b < c.count.size (); ++b)
    bins.push_back ({{"count", c.count[b]},
                     {"mean_confidence", number (c.mean_confidence[b])},
                     {"accuracy", number (c.accuracy[b])}});
  return {{"ece", number (c.ece)}, {"records", c.records}, {"bins", bins}};
}

json
rejectionJson (const RejectionSummary& r)
{
  json roc = json::array ();
  for (const auto& p : r.roc)
    roc.push_back ({number (p.first), number (p.second)});
  return {{"correct_test", r.correct_test},
          {"correct_extra", r.correct_extra},
          {"unknown", r.unknown},
          {"other", r.other},
          {"accepted_correct_test", number (r.accepted_correct_test)},
          {"accepted_correct_extra", number (r.accepted_correct_extra)},
          {"rejected_unknown", number (r.rejected_unknown)},
          {"rejected_other", number (r.rejected_other)},
          {"auc", number (r.auc)},
          {"roc", roc}};
}

json
spreadJson (const std::vector<std::vector<double>>& points)
{
  json mean = json::array (), lo = json::array (), hi = json::array ();
  for (const auto& runs : points)
  {
    const Spread s = spreadOverRuns (runs);
    mean.push_back (number (s.mean));
    lo.push_back (number (s.min));
    hi.push_back (number (s.max));
  }
  return {{"mean", mean}, {"min", lo}, {"max", hi}};
}

json
incrementalJson (const IncrementalCurve& curve)
{
  if (curve.objects_per_category.empty ())
    return json::object ();
  json accuracy = json::object (), learn = json::object ();
  for (std::size_t c = 0; c < curve.categories.size (); ++c)
  {
    if (c < curve.accuracy.size ())
      accuracy[curve.categories[c]] = spreadJson (curve.accuracy[c]);
    if (c < curve.learn_objects.size ())
      learn[curve.categories[c]] = curve.learn_objects[c];
  }
  return {{"objects_per_category", curve.objects_per_category},
          {"runs", curve.overall.empty () ? 0 : curve.overall.front ().size ()},
          {"categories", curve.categories},
          {"accuracy", accuracy},
          {"overall", spreadJson (curve.overall)},
          {"labels_changed", curve.labels_changed},
          {"learn_objects", learn},
          {"held_out_objects", curve.held_out_objects}};
}

std::size_t
sum (const std::vector<std::size_t>& v)
{
  std::size_t s = 0;
  for (auto x : v)
    s += x;
  return s;
}
} // namespace

Spread
spreadOverRuns (const std::vector<double>& runs)
{
  Spread s;
  double total = 0.0;
  std::size_t n = 0;
  for (const double v : runs)
  {
    if (!std::isfinite (v))
      continue;
    total += v;
    s.min = n == 0 ? v : std::min (s.min, v);
    s.max = n == 0 ? v : std::max (s.max, v);
    ++n;
  }
  if (n > 0)
    s.mean = total / static_cast<double> (n);
  return s;
}

/// The records answered wrongly (or not at all), in record order; extra-test
/// objects of no training category are left out.
json
mistakes (const std::vector<TestRecord>& records, const EvaluationReport& report)
{
  json out = json::array ();
  for (const TestRecord& t : records)
  {
    if (t.truth >= report.categories.size () || t.predicted == static_cast<int> (t.truth))
      continue;
    json o = {{"repetition", t.repetition},
              {"truth", report.categories[t.truth]},
              {"predicted", t.predicted >= 0 && static_cast<std::size_t> (t.predicted) < report.categories.size ()
                                ? json (report.categories[static_cast<std::size_t> (t.predicted)])
                                : json ()},
              {"confidence", number (t.confidence)}};
    if (t.object < report.object_names.size ())
      o["object"] = report.object_names[t.object];
    else
      o["object"] = t.object;
    out.push_back (std::move (o));
  }
  return out;
}

std::string
toJson (const EvaluationReport& report)
{
  json j;
  j["categories"] = report.categories;
  j["protocol"] = {{"dataset", report.dataset},
                   {"repetitions", report.repetitions},
                   {"test_fraction", report.test_fraction},
                   {"seed", report.seed},
                   {"notes", report.notes}};
  json methods = json::object ();
  for (const MethodResult& m : report.methods)
  {
    json o;
    o["error_mean"] = number (m.error_mean);
    o["error_std"] = number (m.error_std);
    o["errors"] = errors (m.errors);
    json per = json::object ();
    const auto rates = m.confusion.getPerCategoryRates ();
    for (std::size_t c = 0; c < report.categories.size () && c < rates.size (); ++c)
      per[report.categories[c]] = number (rates[c]);
    o["per_category"] = per;
    o["confusion"] = matrix (m.confusion.getRates ());
    o["confusion_counts"] = counts (m.confusion);
    o["rejected"] = sum (m.confusion.rejected);
    o["rank1_rate"] = number (m.rank1_rate);
    o["rank2_rate"] = number (m.rank2_rate);
    o["seconds_per_object"] = number (m.seconds_per_object);
    o["train_seconds"] = number (m.train_seconds);
    o["mistakes"] = mistakes (m.records, report);
    o["calibration"] = calibrationJson (calibration (m.records));
    if (!m.extra_records.empty ())
      o["extra_calibration"] = calibrationJson (calibration (m.extra_records));
    const RejectionSummary rej = rejection (m);
    if (rej.available)
      o["rejection"] = rejectionJson (rej);
    methods[m.name] = o;
  }
  j["methods"] = methods;

  json levels = json::object ();
  for (const auto& kv : report.levels)
    levels[kv.first] = {{"description_levels", kv.second.description_levels},
                        {"motif_levels", kv.second.motif_levels},
                        {"error", matrix (kv.second.error)},
                        {"confidence", matrix (kv.second.confidence)},
                        {"hierarchy_error", kv.second.hierarchy_error}};
  j["levels"] = levels;

  json extra = json::object ();
  if (!report.extra_dataset.empty ())
  {
    extra["dataset"] = report.extra_dataset;
    extra["categories"] = report.extra_categories;
    json em = json::object ();
    for (const MethodResult& m : report.methods)
      em[m.name] = {{"error_mean", number (m.extra_error_mean)},
                    {"error_std", number (m.extra_error_std)},
                    {"errors", errors (m.extra_errors)},
                    {"confusion", matrix (m.extra_confusion.getRates ())},
                    {"confusion_counts", counts (m.extra_confusion)},
                    {"objects", m.extra_errors.empty () ? 0 : m.extra_records.size () / m.extra_errors.size ()},
                    {"mistakes", mistakes (m.extra_records, report)}};
    extra["methods"] = em;
  }
  j["extra_test"] = extra;
  j["incremental"] = incrementalJson (report.incremental);
  return j.dump (2) + "\n";
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
