#include <pcl_shape_motif/evaluation/method.h>

#include <chrono>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
Method::~Method () = default;

bool
Method::prepare (const std::vector<std::size_t>&, std::string*)
{
  return true;
}

Method::Evidence
Method::evidence (std::size_t)
{
  return Evidence ();
}

namespace
{
double
secondsSince (std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count ();
}
} // namespace

bool
runEvaluation (Method& method, const EvaluationSetup& setup, MethodResult& result, std::string* error)
{
  result = MethodResult ();
  result.name = method.getName ();
  const std::size_t nc = setup.num_categories;
  result.confusion = ConfusionMatrix (nc);
  result.extra_confusion = ConfusionMatrix (nc);
  auto fail = [&] (const std::string& m) {
    if (error)
      *error = result.name + ": " + m;
    return false;
  };
  if (setup.splits.empty ())
    return fail ("no splits");
  if (setup.extra_objects.size () != setup.extra_labels.size ())
    return fail ("extra_objects and extra_labels differ in size");
  for (const auto& s : setup.splits)
    for (const auto* v : {&s.train, &s.test})
      for (std::size_t i : *v)
        if (i >= setup.labels.size ())
          return fail ("split refers to object " + std::to_string (i) + " beyond the " +
                       std::to_string (setup.labels.size ()) + " labels");

  std::vector<std::size_t> all (setup.labels.size ());
  for (std::size_t i = 0; i < all.size (); ++i)
    all[i] = i;
  all.insert (all.end (), setup.extra_objects.begin (), setup.extra_objects.end ());
  const auto t_prep = std::chrono::steady_clock::now ();
  std::string problem;
  if (!method.prepare (all, &problem))
    return fail ("prepare failed: " + problem);
  const double prepare_seconds = secondsSince (t_prep);

  std::size_t total_work = 0;
  for (const auto& s : setup.splits)
    total_work += s.test.size () + setup.extra_objects.size ();
  std::size_t done = 0;

  double score_seconds = 0.0, train_seconds = 0.0;
  std::size_t scored = 0, rank1 = 0, rank2 = 0, ranked = 0;
  for (std::size_t r = 0; r < setup.splits.size (); ++r)
  {
    const Split& split = setup.splits[r];
    std::vector<std::size_t> train_labels;
    train_labels.reserve (split.train.size ());
    for (std::size_t i : split.train)
      train_labels.push_back (setup.labels[i]);
    const auto t_train = std::chrono::steady_clock::now ();
    if (!method.train (split.train, train_labels, nc, &problem))
      return fail ("training of repetition " + std::to_string (r) + " failed: " + problem);
    train_seconds += secondsSince (t_train);

    auto classify = [&] (std::size_t object, int truth) {
      TestRecord rec;
      rec.repetition = r;
      rec.object = object;
      rec.truth = truth < 0 ? nc : static_cast<std::size_t> (truth);
      const auto t0 = std::chrono::steady_clock::now ();
      Eigen::VectorXd scores;
      const bool ok = method.score (object, scores) && scores.size () == static_cast<Eigen::Index> (nc);
      score_seconds += secondsSince (t0);
      ++scored;
      if (ok)
      {
        rec.scores = scores;
        rec.predicted = argmaxScore (scores);
        const Method::Evidence e = method.evidence (object);
        rec.confidence = e.confidence;
        rec.familiarity = e.familiarity;
        rec.threshold = e.threshold;
      }
      if (setup.progress)
        setup.progress (++done, total_work);
      return rec;
    };

    ConfusionMatrix conf (nc);
    for (std::size_t object : split.test)
    {
      TestRecord rec = classify (object, static_cast<int> (setup.labels[object]));
      conf.add (rec.truth, rec.predicted);
      ++ranked;
      if (rec.predicted >= 0)
      {
        const std::size_t rank = rankOf (rec.scores, rec.truth);
        rank1 += rank <= 1 ? 1 : 0;
        rank2 += rank <= 2 ? 1 : 0;
      }
      result.records.push_back (std::move (rec));
    }
    result.errors.push_back (conf.getError ());
    result.confusion.add (conf);

    if (!setup.extra_objects.empty ())
    {
      ConfusionMatrix extra (nc);
      for (std::size_t j = 0; j < setup.extra_objects.size (); ++j)
      {
        TestRecord rec = classify (setup.extra_objects[j], setup.extra_labels[j]);
        rec.unknown = j < setup.extra_unknown.size () && setup.extra_unknown[j] != 0;
        if (setup.extra_labels[j] >= 0)
          extra.add (rec.truth, rec.predicted);
        result.extra_records.push_back (std::move (rec));
      }
      result.extra_errors.push_back (extra.getError ());
      result.extra_confusion.add (extra);
    }
  }
  meanStd (result.errors, result.error_mean, result.error_std);
  if (!result.extra_errors.empty ())
    meanStd (result.extra_errors, result.extra_error_mean, result.extra_error_std);
  result.rank1_rate = ranked ? static_cast<double> (rank1) / ranked : 0.0;
  result.rank2_rate = ranked ? static_cast<double> (rank2) / ranked : 0.0;
  result.train_seconds = train_seconds / static_cast<double> (setup.splits.size ());
  result.seconds_per_object = (all.empty () ? 0.0 : prepare_seconds / static_cast<double> (all.size ())) +
                              (scored ? score_seconds / static_cast<double> (scored) : 0.0);
  return true;
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
