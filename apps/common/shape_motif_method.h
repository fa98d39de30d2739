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
  run (const pcl::shape_motif::Dataset& main, const pcl::shape_motif::Dataset* extra, unsigned threads);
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
                    const pcl::shape_motif::ShapeMotifParameters& params, double rejection_quantile)
      : front_ (std::move (front)), truth_ (std::move (truth)), categories_ (std::move (categories)),
        threads_ (threads), params_ (params), rejection_quantile_ (rejection_quantile)
  {}

  std::string
  getName () const override
  {
    return "shape_motif";
  }
  /// The calibrated confidence and the familiarity of the object just
  /// scored, and the threshold the model learned from its training objects.
  Evidence
  evidence (std::size_t object) override;

  bool
  train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels, std::size_t num_categories,
         std::string* error) override;

  bool
  score (std::size_t object, Eigen::VectorXd& scores) override;

  /// Fig. 8 table over all repetitions so far (NaN = no result).
  ev::LevelTable
  levelTable () const;

  /// Error of each single hierarchy (argmax gamma; no activation = error).
  std::vector<std::pair<unsigned, double>>
  hierarchyErrors () const;

  /// Keep the bytes of every repetition's trained model (for the
  /// incremental-learning curve); off by default.
  void
  setKeepModels (bool keep)
  {
    keep_models_ = keep;
  }

  /// The model of each repetition so far (toBytes), when kept.
  const std::vector<std::string>&
  repetitionModels () const
  {
    return repetition_models_;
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
  argmax (const std::vector<double>& v);

  void
  accumulate (const pcl::shape_motif::ShapeMotifResult& r, std::size_t truth);

  std::shared_ptr<const FrontEnd> front_;
  std::vector<std::size_t> truth_;
  std::vector<std::string> categories_;
  unsigned threads_;
  pcl::shape_motif::ShapeMotifParameters params_;
  double rejection_quantile_;
  std::unique_ptr<Classifier> model_;
  std::size_t last_object_ = static_cast<std::size_t> (-1);
  double last_familiarity_ = 0.0, last_confidence_ = 0.0;
  std::vector<std::vector<Cell>> cells_;
  std::vector<Cell> single_;
  std::vector<ev::WordDistribution> word_distributions_;
  bool keep_models_ = false;
  std::vector<std::string> repetition_models_;
};
} // namespace shape_motif_apps
