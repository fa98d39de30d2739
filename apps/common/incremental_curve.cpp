#include "common/incremental_curve.h"

#include <algorithm>
#include <limits>
#include <random>

namespace shape_motif_apps
{
namespace ev = pcl::shape_motif::evaluation;

bool
incrementalHalves (const IncrementalSetup& setup, std::size_t runs, std::vector<ev::Split>& halves, std::string* error)
{
  if (setup.labels.size () != setup.objects.size () || setup.scenes.size () != setup.objects.size ())
  {
    if (error)
      *error = "objects, labels and scenes differ in size";
    return false;
  }
  return ev::makeGroupedStratifiedSplits (setup.labels, setup.scenes, setup.num_categories, 0.5, runs, setup.seed,
                                          halves, error);
}

void
learningOrder (const IncrementalSetup& setup, const ev::Split& half, std::size_t run, std::vector<std::size_t>& order,
               std::vector<std::size_t>& round_of)
{
  std::vector<std::vector<std::size_t>> members (setup.num_categories);
  for (const auto i : half.train)
    members[setup.labels[i]].push_back (i);
  // Own Fisher-Yates on mt19937_64 (a fixed sequence), as the splits do:
  // the same order with every standard library.
  std::mt19937_64 rng (setup.seed ^ (0x9E3779B97F4A7C15ull * (run + 1)));
  std::size_t rounds = 0;
  for (auto& m : members)
  {
    std::sort (m.begin (), m.end ());
    for (std::size_t i = m.size (); i > 1; --i)
      std::swap (m[i - 1], m[static_cast<std::size_t> (rng () % i)]);
    rounds = std::max (rounds, m.size ());
  }
  order.clear ();
  round_of.clear ();
  for (std::size_t r = 0; r < rounds; ++r)
    for (const auto& m : members)
      if (r < m.size ())
      {
        order.push_back (m[r]);
        round_of.push_back (r);
      }
}

bool
incrementalCurve (const std::vector<std::string>& models, const FrontEnd& front, const IncrementalSetup& setup,
                  const std::vector<std::string>& category_names, ev::IncrementalCurve& curve, std::string* error)
{
  auto fail = [&] (const std::string& why) {
    if (error)
      *error = why;
    return false;
  };
  if (models.empty ())
    return fail ("no trained model to learn into");
  if (category_names.size () < setup.num_categories)
    return fail ("fewer category names than categories");
  for (const auto id : setup.objects)
    if (id >= front.objects.size () || !front.ok[id])
      return fail ("an object of the curve has no description");
  std::vector<ev::Split> halves;
  if (!incrementalHalves (setup, models.size (), halves, error))
    return false;

  const double nan = std::numeric_limits<double>::quiet_NaN ();
  const std::size_t runs = halves.size ();
  curve = ev::IncrementalCurve ();
  curve.objects_per_category.push_back (0);
  for (const auto k : setup.objects_per_category)
    if (k > curve.objects_per_category.back ())
      curve.objects_per_category.push_back (k);
  const std::size_t points = curve.objects_per_category.size ();
  // One curve per training category held out in some run, in category order.
  std::vector<char> held_out (setup.num_categories, 0);
  for (const auto& h : halves)
    for (const auto i : h.test)
      held_out[setup.labels[i]] = 1;
  std::vector<int> curve_of (setup.num_categories, -1);
  for (std::size_t c = 0; c < setup.num_categories; ++c)
    if (held_out[c])
    {
      curve_of[c] = static_cast<int> (curve.categories.size ());
      curve.categories.push_back (category_names[c]);
    }
  const std::size_t curves = curve.categories.size ();
  curve.accuracy.assign (curves, std::vector<std::vector<double>> (points, std::vector<double> (runs, nan)));
  curve.overall.assign (points, std::vector<double> (runs, nan));
  curve.labels_changed.assign (points, 0);
  curve.learn_objects.assign (curves, std::numeric_limits<std::size_t>::max ());

  for (std::size_t r = 0; r < runs; ++r)
  {
    Classifier model;
    std::string why;
    if (!model.fromBytes (models[r], &why))
      return fail ("the model of repetition " + std::to_string (r + 1) + " cannot be read: " + why);
    model.setFamiliarityThreshold (0.0);
    const ev::Split& half = halves[r];
    std::vector<std::size_t> order, round_of;
    learningOrder (setup, half, r, order, round_of);
    std::vector<std::size_t> learnable (curves, 0);
    for (const auto i : half.train)
      if (curve_of[setup.labels[i]] >= 0)
        ++learnable[static_cast<std::size_t> (curve_of[setup.labels[i]])];
    for (std::size_t c = 0; c < curves; ++c)
      curve.learn_objects[c] = std::min (curve.learn_objects[c], learnable[c]);

    std::vector<int> first_labels (half.test.size (), -1);
    std::size_t next = 0;
    for (std::size_t p = 0; p < points; ++p)
    {
      for (; next < order.size () && round_of[next] < curve.objects_per_category[p]; ++next)
      {
        const std::size_t i = order[next];
        pcl::shape_motif::ObjectDescription d = front.objects[setup.objects[i]];
        if (!model.addTrainingInstance (d, static_cast<int> (setup.labels[i])))
          return fail ("incremental learning of an extra-test object failed in run " + std::to_string (r + 1));
      }
      std::vector<std::size_t> right (curves, 0), total (curves, 0);
      for (std::size_t t = 0; t < half.test.size (); ++t)
      {
        const std::size_t i = half.test[t];
        pcl::shape_motif::ShapeMotifResult res;
        const int label = model.classify (front.objects[setup.objects[i]], res) ? res.label : -1;
        if (p == 0)
          first_labels[t] = label;
        else if (label != first_labels[t])
          ++curve.labels_changed[p];
        const auto c = static_cast<std::size_t> (curve_of[setup.labels[i]]);
        ++total[c];
        right[c] += label == static_cast<int> (setup.labels[i]) ? 1 : 0;
      }
      std::size_t all_right = 0, all = 0;
      for (std::size_t c = 0; c < curves; ++c)
      {
        if (total[c] > 0)
          curve.accuracy[c][p][r] = static_cast<double> (right[c]) / static_cast<double> (total[c]);
        all_right += right[c];
        all += total[c];
      }
      if (all > 0)
        curve.overall[p][r] = static_cast<double> (all_right) / static_cast<double> (all);
    }
    curve.held_out_objects += half.test.size ();
  }
  return true;
}
} // namespace shape_motif_apps
