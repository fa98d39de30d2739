#pragma once
// The shape-motif classifier as a method of shape_motif_eval, and the shared
// front end (segmentation + segment descriptions) whose per-segment
// descriptions also feed the fpfh_nn and vocabulary_tree baselines, so that
// all three compare on the very same segments and descriptors.

#include "common/model_io.h"

#include <pcl_shape_motif/evaluation/baselines.h>
#include <pcl_shape_motif/evaluation/method.h>
#include <pcl_shape_motif/evaluation/report.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace shape_motif_apps
{
namespace ev = pcl::shape_motif::evaluation;

/// The front end run once over every object of the evaluation (main dataset
/// then extra-test dataset): refined segments and their descriptions kappa.
struct FrontEnd
{
  std::vector<pcl::shape_motif::ObjectDescription> objects;
  std::vector<char> ok;
  /// Per object: kappa of every described segment (for fpfh_nn and vocabulary_tree).
  std::shared_ptr<ev::DescriptionPool> descriptions;
  double seconds_per_object = 0.0;

  void
  run (const pcl::shape_motif::Dataset& main, const pcl::shape_motif::Dataset* extra, unsigned threads)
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
};

/// shape_motif: dictionary + ensemble trained per repetition on the training
/// objects' front-end output; the score of a test object is its soft
/// response vector r (paper Eq. 5), the stimuli-response space. A test object
/// that activates nothing has no result (counted as an error).
/// Besides the scores it accumulates the paper's Fig. 8 table: per
/// description level x motif level the error of argmax beta and the mean
/// beta of the true category, and the error of every single hierarchy.
class ShapeMotifMethod : public ev::Method
{
public:
  ShapeMotifMethod (std::shared_ptr<const FrontEnd> front, std::vector<std::size_t> truth,
                    std::vector<std::string> categories, unsigned threads,
                    const pcl::shape_motif::ShapeMotifParameters& params)
      : front_ (std::move (front)), truth_ (std::move (truth)), categories_ (std::move (categories)),
        threads_ (threads), params_ (params)
  {}

  std::string
  getName () const override
  {
    return "shape_motif";
  }
  /// The calibrated confidence and the familiarity of the object just
  /// scored, and the threshold the model learned from its training objects.
  Evidence
  evidence (std::size_t object) override
  {
    Evidence e;
    if (!model_ || object != last_object_)
      return e;
    e.confidence = last_confidence_;
    e.familiarity = last_familiarity_;
    e.threshold = model_->getFamiliarityModel ().threshold ();
    return e;
  }

  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override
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
    if (!model_->setParameters (params_) || train.empty () ||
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
  score (std::size_t object, Eigen::VectorXd& scores) override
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

  /// Fig. 8 table over all repetitions so far (NaN = no result).
  ev::LevelTable
  levelTable () const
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

  /// Error of each single hierarchy (argmax gamma; no activation = error).
  std::vector<std::pair<unsigned, double>>
  hierarchyErrors () const
  {
    std::vector<std::pair<unsigned, double>> out;
    for (std::size_t h = 0; h < single_.size () && h < params_.description_levels.size (); ++h)
      out.emplace_back (params_.description_levels[h],
                        single_[h].n ? static_cast<double> (single_[h].wrong) / static_cast<double> (single_[h].n)
                                     : 1.0);
    return out;
  }

  const std::vector<ev::WordDistribution>&
  wordDistributions () const
  {
    return word_distributions_;
  }

private:
  struct Cell
  {
    std::size_t n = 0, wrong = 0;
    double confidence = 0.0;
  };

  static int
  argmax (const std::vector<double>& v)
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
  accumulate (const pcl::shape_motif::ShapeMotifResult& r, std::size_t truth)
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

  std::shared_ptr<const FrontEnd> front_;
  std::vector<std::size_t> truth_;
  std::vector<std::string> categories_;
  unsigned threads_;
  pcl::shape_motif::ShapeMotifParameters params_;
  std::unique_ptr<Classifier> model_;
  std::size_t last_object_ = static_cast<std::size_t> (-1);
  double last_familiarity_ = 0.0, last_confidence_ = 0.0;
  std::vector<std::vector<Cell>> cells_;
  std::vector<Cell> single_;
  std::vector<ev::WordDistribution> word_distributions_;
};
} // namespace shape_motif_apps
