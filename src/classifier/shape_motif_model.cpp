#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/shape_motif_model.h>

#include "classifier/front_end.h"
#include "classifier/learned_state.h"
#include "classifier/model_format.h"
#include "description/shape_distribution.h"

#include <pcl/console/print.h>

#include <Eigen/Eigenvalues>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

namespace pcl
{
namespace shape_motif
{
namespace
{
/// Gives \a graph the scatter weight \a w of the model that uses it: its
/// descriptions are formed from the sums when asked for, so any weight works
/// on a graph that has the normal scatter sums (every graph the front end
/// makes). False (PCL_ERROR) for a graph without them and w > 0.
bool
useScatterWeight (ObjectGraph& graph, double w, const char* cls)
{
  if (w > 0.0 && graph.normal_scatter_sums.size () != graph.size ())
  {
    PCL_ERROR ("%s The object graph has no normal scatter sums; this model's descriptions need them "
               "(describe the object with the model).\n",
               cls);
    return false;
  }
  graph.scatter_weight = w;
  return true;
}

// Seed of every shape distribution's sampling: a signature depends on the
// object's points alone.
constexpr std::uint32_t kShapeDistributionSeed = 42;

// The weight of the shape distribution evidence for an object of that many segments.
double
shapeDistributionWeight (const ShapeMotifParameters& p, std::size_t segments)
{
  return segments == 1 && internal::usesSingleSegmentWeight (p) ? p.shape_distribution_single_segment_weight
                                                                : p.shape_distribution_weight;
}

/// Extents of \a cloud along its principal axes, largest first; \a central
/// gets the 5-95 % spans (robust to stray points), largest first.
Eigen::Vector3f
pcaExtents (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::Vector3f& central)
{
  central = Eigen::Vector3f::Zero ();
  if (cloud.size () < 2)
    return Eigen::Vector3f::Zero ();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero ();
  for (const auto& p : cloud)
    mean += p.getVector3fMap ().cast<double> ();
  mean /= static_cast<double> (cloud.size ());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero ();
  for (const auto& p : cloud)
  {
    const Eigen::Vector3d d = p.getVector3fMap ().cast<double> () - mean;
    cov += d * d.transpose ();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig (cov);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant (std::numeric_limits<double>::max ()), hi = -lo;
  std::vector<double> along[3];
  for (auto& a : along)
    a.reserve (cloud.size ());
  for (const auto& p : cloud)
  {
    const Eigen::Vector3d q = eig.eigenvectors ().transpose () * (p.getVector3fMap ().cast<double> () - mean);
    lo = lo.cwiseMin (q);
    hi = hi.cwiseMax (q);
    for (int k = 0; k < 3; ++k)
      along[k].push_back (q[k]);
  }
  // Nearest ranks of the 5 % and 95 % quantiles.
  const std::size_t n = cloud.size (), r5 = (n - 1) / 20, r95 = n - 1 - r5;
  for (int k = 0; k < 3; ++k)
  {
    auto& a = along[k];
    std::nth_element (a.begin (), a.begin () + static_cast<long> (r5), a.end ());
    const double q5 = a[r5];
    std::nth_element (a.begin (), a.begin () + static_cast<long> (r95), a.end ());
    central[k] = static_cast<float> (a[r95] - q5);
  }
  std::sort (central.data (), central.data () + 3, std::greater<float> ());
  Eigen::Vector3f e = (hi - lo).cast<float> ();
  std::sort (e.data (), e.data () + 3, std::greater<float> ());
  return e;
}

} // namespace

ShapeMotifModel::ShapeMotifModel () : learned_ (std::make_unique<LearnedState> ()) {}

ShapeMotifModel::ShapeMotifModel (const ShapeMotifModel& other)
    : params_ (other.params_), threads_ (other.threads_), dictionary_ (other.dictionary_),
      dictionary_id_ (other.dictionary_id_), ensemble_ (other.ensemble_),
      learned_ (std::make_unique<LearnedState> (*other.learned_)), threshold_override_ (other.threshold_override_)
{}

ShapeMotifModel::ShapeMotifModel (ShapeMotifModel&& other)
    : params_ (std::move (other.params_)), threads_ (other.threads_), dictionary_ (std::move (other.dictionary_)),
      dictionary_id_ (other.dictionary_id_), ensemble_ (std::move (other.ensemble_)),
      learned_ (std::make_unique<LearnedState> (std::move (*other.learned_))),
      threshold_override_ (other.threshold_override_)
{}

ShapeMotifModel&
ShapeMotifModel::operator= (const ShapeMotifModel& other)
{
  if (this != &other)
  {
    params_ = other.params_;
    threads_ = other.threads_;
    dictionary_ = other.dictionary_;
    dictionary_id_ = other.dictionary_id_;
    ensemble_ = other.ensemble_;
    *learned_ = *other.learned_;
    threshold_override_ = other.threshold_override_;
  }
  return *this;
}

ShapeMotifModel&
ShapeMotifModel::operator= (ShapeMotifModel&& other)
{
  if (this != &other)
  {
    params_ = std::move (other.params_);
    threads_ = other.threads_;
    dictionary_ = std::move (other.dictionary_);
    dictionary_id_ = other.dictionary_id_;
    ensemble_ = std::move (other.ensemble_);
    *learned_ = std::move (*other.learned_);
    threshold_override_ = other.threshold_override_;
  }
  return *this;
}

ShapeMotifModel::~ShapeMotifModel () = default;

const ShapeMotifModel::LearnedState&
ShapeMotifModel::getLearnedState () const
{
  return *learned_;
}

double
ShapeMotifModel::getFamiliarityThreshold () const
{
  return threshold_override_ >= 0.0 ? threshold_override_ : getLearnedFamiliarityThreshold ();
}

double
ShapeMotifModel::getLearnedFamiliarityThreshold () const
{
  return learned_->familiarity.threshold ();
}

double
ShapeMotifModel::getRejectionQuantile () const
{
  return learned_->familiarity.rejection_quantile;
}

std::uint64_t
ShapeMotifModel::getTrainingObjectCount () const
{
  return learned_->familiarity.count ();
}

double
ShapeMotifModel::getConfidenceTemperature () const
{
  return learned_->calibration.temperature;
}

bool
ShapeMotifModel::setRejectionQuantile (double quantile)
{
  if (!ShapeMotifModel::isValidRejectionQuantile (quantile))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setRejectionQuantile] %g is not in [0, %g].\n", quantile,
               ShapeMotifModel::kMaxRejectionQuantile);
    return false;
  }
  learned_->familiarity.rejection_quantile = quantile;
  return true;
}

void
ShapeMotifModel::learnFromTrainingObjects (const std::vector<ObjectDescription>& objects,
                                           const std::vector<int>& labels)
{
  const double quantile = learned_->familiarity.rejection_quantile;
  learned_->familiarity = FamiliarityModel ();
  learned_->familiarity.rejection_quantile = quantile;
  const long n = static_cast<long> (objects.size ());
  // The shape distributions first: the calibration sees the scores the
  // model will give, each training object's own signature left out.
  learned_->shape_distribution = ShapeDistributionModel ();
  std::vector<std::size_t> row (objects.size (), 0);
  const bool weigh = params_.shape_distribution_weight > 0.0;
  if (weigh)
  {
    learned_->shape_distribution.signatures.resize (ensemble_.getCategoryNames ().size ());
    for (std::size_t i = 0; i < objects.size (); ++i)
    {
      row[i] = learned_->shape_distribution.signatures[static_cast<std::size_t> (labels[i])].size () /
               internal::kShapeDistributionBins;
      if (!learned_->shape_distribution.add (objects[i].shape_distribution, labels[i]))
        row[i] = std::numeric_limits<std::size_t>::max ();
    }
  }
  std::vector<std::vector<double>> distances (objects.size ());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_ > 0 ? threads_ : omp_get_max_threads())
  for (long i = 0; i < n; ++i)
    if (weigh && row[i] != std::numeric_limits<std::size_t>::max ())
      distances[i] = learned_->shape_distribution.nearestDistances (objects[i].shape_distribution, labels[i], row[i]);
  if (weigh)
  {
    std::vector<double> own;
    for (std::size_t i = 0; i < objects.size (); ++i)
      if (!distances[i].empty () && std::isfinite (distances[i][static_cast<std::size_t> (labels[i])]))
        own.push_back (distances[i][static_cast<std::size_t> (labels[i])]);
    if (!own.empty ())
    {
      std::nth_element (own.begin (), own.begin () + own.size () / 2, own.end ());
      learned_->shape_distribution.scale = own[own.size () / 2];
      learned_->shape_distribution.scale_objects = own.size ();
    }
  }
  std::vector<double> f (objects.size (), 0.0);
  std::vector<std::vector<double>> scores (objects.size ());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_ > 0 ? threads_ : omp_get_max_threads())
  for (long i = 0; i < n; ++i)
  {
    MotifEnsembleResult r;
    if (ensemble_.classify (objects[i].graph, r, labels[i]))
    {
      f[i] = r.description_familiarity;
      scores[i] = r.scores;
      if (!distances[i].empty () && r.label >= 0)
        learned_->shape_distribution.weigh (scores[i], distances[i],
                                            shapeDistributionWeight (params_, objects[i].graph.size ()),
                                            params_.shape_distribution_floor);
    }
  }
  for (std::size_t i = 0; i < objects.size (); ++i)
    learned_->familiarity.add (f[i], objects[i].extents, labels[i], objects[i].central_extents);
  learned_->calibration.fit (scores, labels);
}

bool
ShapeMotifModel::setParameters (const ShapeMotifParameters& params)
{
  std::string why;
  if (!internal::checkModelParameters (params, why))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setParameters] %s.\n", why.c_str ());
    return false;
  }
  if (dictionary_.isTrained () && internal::modelParameterBytes (params) != internal::modelParameterBytes (params_))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::setParameters] The model is trained; its pipeline "
               "parameters are fixed (clear it by training anew).\n");
    return false;
  }
  params_ = params;
  return true;
}

bool
ShapeMotifModel::describe (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                           const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
                           const std::vector<std::uint32_t>* segment_labels, ObjectDescription& out,
                           std::string* error) const
{
  out = ObjectDescription ();
  const char* cls = "[pcl::shape_motif::ShapeMotifModel::describe]";
  if (!cloud)
    return internal::reportFailure (cls, "No object candidate given (a null cloud).", error);
  if (cloud->empty ())
    return internal::reportFailure (cls, "The object candidate is empty (0 points).", error);
  // The extent first: a cloud in other units than metres fails here, with
  // its size, instead of somewhere in the pipeline.
  if (!checkCandidateExtent (*cloud, error))
    return false;
  if (normals && normals->size () != cloud->size ())
    return internal::reportFailure (
        cls, internal::formatMessage ("%zu normals given for %zu points.", normals->size (), cloud->size ()), error);
  if (segment_labels && segment_labels->size () != cloud->size ())
    return internal::reportFailure (
        cls,
        internal::formatMessage ("%zu segment labels given for %zu points.", segment_labels->size (), cloud->size ()),
        error);
  internal::SampledCandidate sampled;
  {
    internal::ScopedTimer timer (out.timings.downsample_ms);
    if (!internal::sampleCandidate (*cloud, normals.get (), segment_labels, params_.voxel_leaf, params_.point_budget,
                                    sampled, error))
      return false;
  }

  // One radius search per point at the largest radius of the front end (the
  // FPFH radius), shared: the normals, the patch graphs and the
  // over-segmentation read the sub-radius parts of the lists, the FPFH pass
  // all of it. Timed as part of the FPFH pass, which would otherwise search.
  double search_ms = 0.0;
  auto neighbourhoods = std::make_shared<PointNeighbourhoods> ();
  {
    internal::ScopedTimer timer (search_ms);
    const double radius = std::max ({params_.fpfh_radius, static_cast<double> (params_.segmentation.normal_radius),
                                     static_cast<double> (params_.segmentation.contact_radius)});
    if (!computePointNeighbourhoods (sampled.cloud, radius, *neighbourhoods))
      return internal::reportFailure (cls, "The point neighbourhoods of the object candidate could not be computed.",
                                      error);
  }

  pcl::PointCloud<pcl::Normal>::Ptr used_normals;
  const bool segmented =
      segment_labels
          ? internal::segmentFromLabels (sampled, neighbourhoods, params_.segmentation, params_.refine_given_segments,
                                         out, used_normals, error)
          : internal::segmentCandidate (sampled, neighbourhoods, params_.segmentation, out, used_normals, error);
  if (!segmented || !internal::describeSegments (sampled.cloud, used_normals, neighbourhoods, params_, out, error))
    return false;
  neighbourhoods.reset ();
  out.timings.description_ms += search_ms;
  out.timings.fpfh_ms += search_ms;
  out.cloud = sampled.cloud;
  out.extents = pcaExtents (*out.cloud, out.central_extents);
  if (params_.shape_distribution_weight > 0.0)
  {
    // A degenerate cloud gets none and is classified by the ensemble alone.
    internal::ScopedTimer timer (out.timings.shape_distribution_ms);
    internal::computeShapeDistribution (out.cloud, params_.shape_distribution_samples, kShapeDistributionSeed,
                                        out.shape_distribution);
  }
  if (!sampled.sensor_pose.matrix ().isIdentity (0.f))
  {
    // Described in the sensor's frame; handed back in the caller's.
    for (auto& p : *out.cloud)
      p.getVector3fMap () = sampled.sensor_pose * p.getVector3fMap ();
    out.cloud->sensor_origin_ = cloud->sensor_origin_;
    out.cloud->sensor_orientation_ = cloud->sensor_orientation_;
  }

  if (dictionary_.isTrained ())
  {
    internal::ScopedTimer timer (out.timings.words_ms);
    if (!dictionary_.assign (out.graph))
      return internal::reportFailure (
          cls,
          internal::formatMessage ("The words of the object candidate's %zu segments could not be assigned.",
                                   out.graph.size ()),
          error);
    out.words_dictionary = dictionary_id_;
  }
  return true;
}

bool
ShapeMotifModel::checkCandidateExtent (const pcl::PointCloud<pcl::PointXYZ>& cloud, std::string* error)
{
  Eigen::Vector3f lo = Eigen::Vector3f::Constant (std::numeric_limits<float>::max ()), hi = -lo;
  bool any = false;
  for (const auto& p : cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      continue;
    lo = lo.cwiseMin (p.getVector3fMap ());
    hi = hi.cwiseMax (p.getVector3fMap ());
    any = true;
  }
  if (!any)
    return true; // nothing to measure; the front end says what is wrong
  const float side = (hi - lo).maxCoeff ();
  if (!(side > kMaxCandidateExtent))
    return true;
  return internal::reportFailure (
      "[pcl::shape_motif::ShapeMotifModel::describe]",
      internal::formatMessage ("The object candidate is %.1f m across (its bounding box's largest side); "
                               "pcl_shape_motif works in metres and object candidates are at most %g m across -- is "
                               "the cloud in millimetres?",
                               static_cast<double> (side), static_cast<double> (kMaxCandidateExtent)),
      error);
}

void
ShapeMotifModel::configureEnsemble (MotifEnsemble& ensemble) const
{
  ensemble.setDescriptionLevels (params_.description_levels);
  ensemble.setMaxLevel (params_.max_motif_level);
  ensemble.setWholeObjectLevels (params_.whole_object_levels);
  ensemble.setMaxPrototypes (params_.max_prototypes);
  ensemble.setCondenseRadius (params_.condense_radius);
  ensemble.setMaxOccurrencesPerLevel (params_.max_occurrences_per_level);
  ensemble.setIdentity (params_.identity);
  ensemble.setSigma (params_.sigma);
  ensemble.setPooling (params_.pooling);
  ensemble.setVoting (params_.voting);
  ensemble.setSupportUnit (internal::modelSupportUnit (params_));
  ensemble.setNumberOfThreads (threads_);
}

bool
ShapeMotifModel::trainEnsemble (std::vector<ObjectDescription>& objects, const std::vector<int>& given_labels,
                                const std::vector<std::string>& given_categories)
{
  // The categories are stored sorted by name, the labels remapped to them:
  // the model does not depend on the order a caller lists its categories in
  // (the apps list a dataset's category folders by name too).
  std::vector<std::size_t> order (given_categories.size ());
  std::iota (order.begin (), order.end (), std::size_t{0});
  std::stable_sort (order.begin (), order.end (),
                    [&] (std::size_t a, std::size_t b) { return given_categories[a] < given_categories[b]; });
  std::vector<std::string> categories;
  std::vector<int> rank (given_categories.size (), 0);
  for (std::size_t k = 0; k < order.size (); ++k)
  {
    categories.push_back (given_categories[order[k]]);
    rank[order[k]] = static_cast<int> (k);
  }
  std::vector<int> labels = given_labels;
  for (auto& y : labels)
    if (y >= 0 && static_cast<std::size_t> (y) < rank.size ())
      y = rank[static_cast<std::size_t> (y)];

  std::vector<ObjectGraph> graphs;
  graphs.reserve (objects.size ());
  for (auto& o : objects)
  {
    if (!useScatterWeight (o.graph, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::train]") ||
        !dictionary_.assign (o.graph))
      return false;
    o.words_dictionary = dictionary_id_;
    graphs.push_back (o.graph);
  }
  MotifEnsemble ensemble;
  configureEnsemble (ensemble);
  if (!ensemble.setCategoryNames (categories) || !ensemble.train (graphs, labels))
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::train] Training the motif hierarchies failed.\n");
    return false;
  }
  ensemble_ = std::move (ensemble);
  learnFromTrainingObjects (objects, labels);
  return true;
}

bool
ShapeMotifModel::train (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                        const std::vector<std::string>& categories)
{
  const char* cls = "[pcl::shape_motif::ShapeMotifModel::train]";
  std::string why;
  if (!internal::checkModelParameters (params_, why))
  {
    PCL_ERROR ("%s %s.\n", cls, why.c_str ());
    return false;
  }
  if (objects.empty () || objects.size () != labels.size ())
  {
    PCL_ERROR ("%s %zu objects and %zu labels given.\n", cls, objects.size (), labels.size ());
    return false;
  }
  if (categories.empty ())
  {
    PCL_ERROR ("%s No category names given.\n", cls);
    return false;
  }
  for (const int y : labels)
    if (y < 0 || static_cast<std::size_t> (y) >= categories.size ())
    {
      PCL_ERROR ("%s Label %d is not an index into the %zu categories.\n", cls, y, categories.size ());
      return false;
    }
  // The dictionary is trained on every training segment's description kappa.
  std::vector<Description> descriptions;
  for (auto& o : objects)
  {
    if (!useScatterWeight (o.graph, params_.scatter_weight, cls))
      return false;
    Description d;
    for (std::uint32_t s = 0; s < o.graph.size (); ++s)
      if (o.graph.point_counts[s] > 0 && o.graph.describe ({s}, d))
        descriptions.push_back (d);
  }
  HierarchicalDictionary dictionary;
  dictionary.setNumberOfLevels (params_.dictionary_levels);
  dictionary.setSeed (params_.seed);
  dictionary.setWordAssignment (params_.word_assignment);
  if (!dictionary.train (descriptions))
  {
    PCL_ERROR ("%s Training the dictionary on %zu segment descriptions failed.\n", cls, descriptions.size ());
    return false;
  }
  HierarchicalDictionary previous = dictionary_;
  dictionary_ = std::move (dictionary);
  updateDictionaryId ();
  if (!trainEnsemble (objects, labels, categories))
  {
    dictionary_ = std::move (previous);
    updateDictionaryId ();
    return false;
  }
  return true;
}

bool
ShapeMotifModel::trainWithCurrentDictionary (std::vector<ObjectDescription>& objects, const std::vector<int>& labels,
                                             const std::vector<std::string>& categories)
{
  if (!dictionary_.isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::trainWithCurrentDictionary] No dictionary to keep.\n");
    return false;
  }
  if (objects.empty () || objects.size () != labels.size ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::trainWithCurrentDictionary] %zu objects and %zu labels.\n",
               objects.size (), labels.size ());
    return false;
  }
  return trainEnsemble (objects, labels, categories);
}

bool
ShapeMotifModel::addTrainingInstance (ObjectDescription& object, int label)
{
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::addTrainingInstance] The model is not trained.\n");
    return false;
  }
  if (!useScatterWeight (object.graph, params_.scatter_weight,
                         "[pcl::shape_motif::ShapeMotifModel::addTrainingInstance]") ||
      !dictionary_.assign (object.graph))
    return false;
  object.words_dictionary = dictionary_id_;
  // Its familiarity before it is added is its leave-one-out familiarity.
  MotifEnsembleResult before;
  const bool known = label >= 0 && ensemble_.classify (object.graph, before);
  if (!ensemble_.addTrainingInstance (object.graph, label))
    return false;
  if (params_.shape_distribution_weight > 0.0)
    learned_->shape_distribution.add (object.shape_distribution, label);
  learned_->familiarity.add (known ? before.description_familiarity : 0.0, object.extents, label,
                             object.central_extents);
  return true;
}

bool
ShapeMotifModel::merge (const ShapeMotifModel& other, std::string* error)
{
  auto fail = [&] (const std::string& why) {
    if (error)
      *error = why;
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::merge] %s.\n", why.c_str ());
    return false;
  };
  if (!isTrained () || !other.isTrained ())
    return fail ("both models must be trained");
  if (internal::modelParameterBytes (params_) != internal::modelParameterBytes (other.params_))
  {
    const std::string which = internal::modelParameterDifference (params_, other.params_);
    return fail ("the models were trained with different pipeline parameters" +
                 (which.empty () ? "" : " (" + which + ")"));
  }
  if (dictionary_.toBytes () != other.dictionary_.toBytes ())
    return fail ("the models have different dictionaries (train shards with --dictionary-from one model)");
  std::string why;
  if (!ensemble_.merge (other.ensemble_, &why))
    return fail (why);
  learned_->familiarity.merge (other.learned_->familiarity);
  learned_->calibration.merge (other.learned_->calibration);
  learned_->shape_distribution.merge (other.learned_->shape_distribution);
  return true;
}

bool
ShapeMotifModel::adoptDictionary (const ShapeMotifModel& other)
{
  if (!other.dictionary_.isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::adoptDictionary] The other model has no dictionary.\n");
    return false;
  }
  params_ = other.params_;
  dictionary_ = other.dictionary_;
  dictionary_id_ = other.dictionary_id_;
  ensemble_.clear ();
  learned_->calibration = ConfidenceCalibration ();
  learned_->shape_distribution = ShapeDistributionModel ();
  const double quantile = learned_->familiarity.rejection_quantile;
  learned_->familiarity = FamiliarityModel ();
  learned_->familiarity.rejection_quantile = quantile;
  return true;
}

bool
ShapeMotifModel::classify (ObjectDescription& object, ShapeMotifResult& result) const
{
  result = ShapeMotifResult ();
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::classify] The model is not trained (train or load one).\n");
    return false;
  }
  // Our words go into the object itself (kept for later calls); the rest is
  // the const overload, whose timings the object keeps too.
  if (!hasOurWords (object))
  {
    object.timings.words_ms = 0.0;
    internal::ScopedTimer timer (object.timings.words_ms);
    if (!useScatterWeight (object.graph, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::classify]") ||
        !dictionary_.assign (object.graph))
      return false;
    object.words_dictionary = dictionary_id_;
  }
  const bool ok = classify (static_cast<const ObjectDescription&> (object), result);
  object.timings = result.timings;
  return ok;
}

bool
ShapeMotifModel::classify (const ObjectDescription& object, ShapeMotifResult& result, int leave_out_label) const
{
  result = ShapeMotifResult ();
  if (!isTrained ())
  {
    PCL_ERROR ("[pcl::shape_motif::ShapeMotifModel::classify] The model is not trained (train or load one).\n");
    return false;
  }
  ShapeMotifTimings timings = object.timings;
  // Only the symbolic graph is copied, and only when its words are not ours.
  ObjectGraph own;
  const ObjectGraph* graph = &object.graph;
  if (!hasOurWords (object))
  {
    timings.words_ms = 0.0;
    internal::ScopedTimer timer (timings.words_ms);
    own = object.graph;
    if (!useScatterWeight (own, params_.scatter_weight, "[pcl::shape_motif::ShapeMotifModel::classify]") ||
        !dictionary_.assign (own))
      return false;
    graph = &own;
  }
  timings.motif_ms = 0.0;
  bool ok = false;
  {
    internal::ScopedTimer timer (timings.motif_ms);
    ok = ensemble_.classify (*graph, result, leave_out_label);
  }
  timings.propagation_ms = result.propagation_ms;
  timings.stimulus_ms = result.stimulus_ms;
  timings.fusion_ms = result.fusion_ms;
  if (ok && result.label >= 0 && params_.shape_distribution_weight > 0.0 && !object.shape_distribution.empty () &&
      learned_->shape_distribution.count () > 0)
  {
    internal::ScopedTimer timer (timings.shape_distribution_ms);
    const std::vector<double> distances = learned_->shape_distribution.nearestDistances (object.shape_distribution);
    learned_->shape_distribution.weigh (result.scores, distances, shapeDistributionWeight (params_, graph->size ()),
                                        params_.shape_distribution_floor);
    const auto best = std::max_element (result.scores.begin (), result.scores.end ());
    result.label = static_cast<int> (best - result.scores.begin ());
    if (static_cast<std::size_t> (result.label) < distances.size ())
      result.shape_distribution_familiarity = learned_->shape_distribution.familiarity (
          distances[static_cast<std::size_t> (result.label)], params_.shape_distribution_bound);
    result.name = ensemble_.getCategoryNames ()[static_cast<std::size_t> (result.label)];
    result.confidence = *best;
    result.responses = result.scores; // the soft response vector is the final evidence
  }
  result.segments = graph->size ();
  result.timings = timings;
  result.uncalibrated_confidence = result.confidence;
  if (result.label >= 0)
    result.confidence = learned_->calibration.probability (result.scores, static_cast<std::size_t> (result.label));
  result.size_familiarity = learned_->familiarity.sizeFamiliarity (
      object.extents, params_.category_size_familiarity ? result.label : -1, object.central_extents);
  result.familiarity = result.description_familiarity * result.size_familiarity * result.shape_distribution_familiarity;
  if (ok && leave_out_label < 0 && result.familiarity < getFamiliarityThreshold ())
  {
    result.rejected = true;
    if (result.label >= 0)
      result.rejected_name = result.name;
    result.label = -1;
    result.name = "unknown";
    result.confidence = 0.0;
  }
  return ok;
}

bool
ShapeMotifModel::hasOurWords (const ObjectDescription& object) const
{
  return dictionary_id_ != 0 && object.words_dictionary == dictionary_id_ &&
         object.graph.words.size () >= params_.dictionary_levels &&
         object.graph.scatter_weight == params_.scatter_weight;
}

void
ShapeMotifModel::updateDictionaryId ()
{
  dictionary_id_ = 0;
  if (!dictionary_.isTrained ())
    return;
  std::uint64_t h = 1469598103934665603ull; // FNV-1a 64
  for (const char c : dictionary_.toBytes ())
  {
    h ^= static_cast<unsigned char> (c);
    h *= 1099511628211ull;
  }
  dictionary_id_ = h == 0 ? 1 : h;
}

} // namespace shape_motif
} // namespace pcl
