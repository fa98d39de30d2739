#include "common/shape_motif_method.h"

#include <chrono>
#include <cmath>
#include <limits>

namespace shape_motif_apps
{
void
FrontEnd::run (const pcl::shape_motif::Dataset& main, const pcl::shape_motif::Dataset* extra, unsigned threads)
{
  Classifier model;
  pcl::shape_motif::Dataset all = main;
  if (extra)
    all.objects.insert (all.objects.end (), extra->objects.begin (), extra->objects.end ());
  const auto t0 = std::chrono::steady_clock::now ();
  objects = describeDataset (model, all, threads, ok, "segmenting and describing");
  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - t0).count ();
  seconds_per_object = all.objects.empty () ? 0.0 : seconds / static_cast<double> (all.objects.size ());
  // The baselines' descriptor: the mean FPFH alone (the sums hold no
  // normal scatter), whatever the model's scatter weight.
  descriptions = std::make_shared<ev::DescriptionPool> (objects.size ());
  for (std::size_t i = 0; i < objects.size (); ++i)
    if (ok[i])
      for (std::size_t s = 0; s < objects[i].graph.size (); ++s)
        if (objects[i].graph.point_counts[s] > 0)
          (*descriptions)[i].push_back (objects[i].graph.description_sums[s] /
                                        static_cast<double> (objects[i].graph.point_counts[s]));
}

ShapeMotifMethod::Evidence
ShapeMotifMethod::evidence (std::size_t object)
{
  Evidence e;
  if (!model_ || object != last_object_)
    return e;
  e.confidence = last_confidence_;
  e.familiarity = last_familiarity_;
  e.threshold = model_->getLearnedFamiliarityThreshold ();
  return e;
}

bool
ShapeMotifMethod::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
                         std::size_t num_categories, std::string* error)
{
  std::vector<pcl::shape_motif::ObjectDescription> train;
  std::vector<int> y;
  for (std::size_t i = 0; i < objects.size (); ++i)
    if (front_->ok[objects[i]])
    {
      train.push_back (front_->objects[objects[i]]);
      y.push_back (static_cast<int> (labels[i]));
    }
  model_ = std::make_unique<Classifier> ();
  model_->setNumberOfThreads (threads_);
  if (!model_->setParameters (params_) || !model_->setRejectionQuantile (rejection_quantile_) || train.empty () ||
      !model_->train (
          train, y,
          std::vector<std::string> (categories_.begin (), categories_.begin () + static_cast<long> (num_categories))))
  {
    if (error)
      *error = "shape_motif training failed";
    return false;
  }
  // The accuracy is that of the labels; rejection is measured on its own.
  model_->setFamiliarityThreshold (0.0);
  if (keep_models_)
    repetition_models_.push_back (model_->toBytes ());
  if (word_distributions_.empty ())
  {
    const nlohmann::json summary = trainingSummary (*model_, train, y);
    for (const auto& level : summary["description_levels"])
    {
      if (level["level"].get<int> () > 3)
        break;
      ev::WordDistribution wd;
      wd.level = level["level"].get<int> ();
      wd.counts = level["category_distribution"].get<std::vector<std::vector<std::size_t>>> ();
      word_distributions_.push_back (std::move (wd));
    }
  }
  return true;
}

bool
ShapeMotifMethod::score (std::size_t object, Eigen::VectorXd& scores)
{
  if (!model_ || object >= front_->objects.size () || !front_->ok[object])
    return false;
  // const: the model assigns its words on a copy of the graph only.
  const pcl::shape_motif::ObjectDescription& d = front_->objects[object];
  pcl::shape_motif::ShapeMotifResult r;
  if (!model_->classify (d, r) || r.label < 0)
    return false;
  scores = Eigen::Map<const Eigen::VectorXd> (r.responses.data (), static_cast<Eigen::Index> (r.responses.size ()));
  last_object_ = object;
  last_familiarity_ = r.familiarity;
  last_confidence_ = r.confidence;
  if (object < truth_.size ())
    accumulate (r, truth_[object]);
  return true;
}

ev::LevelTable
ShapeMotifMethod::levelTable () const
{
  ev::LevelTable t;
  std::size_t max_l = 0;
  for (const auto& h : cells_)
    max_l = std::max (max_l, h.size ());
  for (const auto f : params_.description_levels)
    t.description_levels.push_back (static_cast<int> (f));
  for (std::size_t l = 1; l <= max_l; ++l)
    t.motif_levels.push_back (static_cast<int> (l));
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  t.error =
      Eigen::MatrixXd::Constant (static_cast<Eigen::Index> (cells_.size ()), static_cast<Eigen::Index> (max_l), nan);
  t.confidence = t.error;
  for (std::size_t h = 0; h < cells_.size (); ++h)
    for (std::size_t l = 0; l < cells_[h].size (); ++l)
      if (cells_[h][l].n > 0)
      {
        t.error (static_cast<Eigen::Index> (h), static_cast<Eigen::Index> (l)) =
            static_cast<double> (cells_[h][l].wrong) / static_cast<double> (cells_[h][l].n);
        t.confidence (static_cast<Eigen::Index> (h), static_cast<Eigen::Index> (l)) =
            cells_[h][l].confidence / static_cast<double> (cells_[h][l].n);
      }
  for (const auto& he : hierarchyErrors ())
    t.hierarchy_error.push_back (he.second);
  return t;
}

std::vector<std::pair<unsigned, double>>
ShapeMotifMethod::hierarchyErrors () const
{
  std::vector<std::pair<unsigned, double>> out;
  for (std::size_t h = 0; h < single_.size () && h < params_.description_levels.size (); ++h)
    out.emplace_back (params_.description_levels[h],
                      single_[h].n ? static_cast<double> (single_[h].wrong) / static_cast<double> (single_[h].n) : 1.0);
  return out;
}

int
ShapeMotifMethod::argmax (const std::vector<double>& v)
{
  int best = -1;
  double best_value = 0.0;
  for (std::size_t i = 0; i < v.size (); ++i)
    if (v[i] > best_value)
    {
      best_value = v[i];
      best = static_cast<int> (i);
    }
  return best;
}

void
ShapeMotifMethod::accumulate (const pcl::shape_motif::ShapeMotifResult& r, std::size_t truth)
{
  cells_.resize (std::max (cells_.size (), r.hierarchies.size ()));
  single_.resize (std::max (single_.size (), r.hierarchies.size ()));
  for (std::size_t h = 0; h < r.hierarchies.size (); ++h)
  {
    const auto& H = r.hierarchies[h];
    single_[h].n++;
    single_[h].wrong += argmax (H.gamma) != static_cast<int> (truth);
    if (cells_[h].size () < H.beta.size ())
      cells_[h].resize (H.beta.size ());
    for (std::size_t l = 0; l < H.beta.size (); ++l)
    {
      const int pred = argmax (H.beta[l]);
      if (pred < 0)
        continue; // no activation at this level: no result (grey cell)
      auto& c = cells_[h][l];
      c.n++;
      c.wrong += pred != static_cast<int> (truth);
      c.confidence += truth < H.beta[l].size () ? H.beta[l][truth] : 0.0;
    }
  }
}
} // namespace shape_motif_apps
