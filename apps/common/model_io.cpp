#include "common/model_io.h"

#include <algorithm>
#include <memory>

namespace shape_motif_apps
{
bool
setModelFlags (const ModelFlags& flags, pcl::shape_motif::ShapeMotifParameters& params, std::string& why)
{
  params.sigma = flags.sigma;
  params.whole_object_levels = flags.whole_object_levels;
  params.max_prototypes = flags.max_prototypes;
  params.condense_radius = flags.condense_radius;
  params.scatter_weight = flags.scatter_weight;
  params.point_budget = flags.point_budget;
  params.shape_distribution_weight = flags.shape_distribution_weight;
  params.shape_distribution_samples = flags.shape_distribution_samples;
  params.shape_distribution_floor = flags.shape_distribution_floor;
  params.shape_distribution_bound = flags.shape_distribution_bound;
  params.shape_distribution_single_segment_weight = flags.shape_distribution_single_segment_weight;
  params.segmentation.refinement.min_flat_border_points = flags.min_flat_border_points;
  params.segmentation.refinement.min_face_alignment = flags.min_face_alignment;
  params.segmentation.refinement.curvature_noise_factor = flags.curvature_noise_factor;
  return pcl::shape_motif::validateParameters (params, &why);
}

int
applyModelFlags (const char* app, const ModelFlags& flags, pcl::shape_motif::ShapeMotifParameters& params)
{
  std::string why;
  return setModelFlags (flags, params, why) ? -1 : fail (app, asFlagMessage (why), kExitBadInput);
}

nlohmann::json
responsesJson (const std::vector<std::string>& categories, const std::vector<double>& responses)
{
  nlohmann::json r = nlohmann::json::object ();
  for (std::size_t y = 0; y < categories.size (); ++y)
    r[categories[y]] = y < responses.size () ? responses[y] : 0.0;
  return r;
}

bool
parseLevels (const std::string& text, std::vector<unsigned>& levels)
{
  levels.clear ();
  for (const std::string& item : splitList (text))
  {
    if (item.empty () || item.find_first_not_of ("0123456789") != std::string::npos || item.size () > 3)
      return false;
    levels.push_back (static_cast<unsigned> (std::stoul (item)));
  }
  std::vector<unsigned> sorted = levels;
  std::sort (sorted.begin (), sorted.end ());
  return !levels.empty () && std::adjacent_find (sorted.begin (), sorted.end ()) == sorted.end ();
}

std::vector<pcl::shape_motif::ObjectDescription>
describeDataset (const Classifier& model, const pcl::shape_motif::Dataset& dataset, unsigned threads,
                 std::vector<char>& ok, const char* label, std::vector<std::string>* problems, std::size_t min_points,
                 bool segments_from_label, std::vector<std::string>* reasons)
{
  const int n = static_cast<int> (dataset.objects.size ());
  std::vector<pcl::shape_motif::ObjectDescription> out (dataset.objects.size ());
  ok.assign (dataset.objects.size (), 0);
  if (problems)
    problems->assign (dataset.objects.size (), std::string ());
  if (reasons)
    reasons->assign (dataset.objects.size (), std::string ());
  ProgressBar bar (label);
  std::size_t done = 0;
  const int nthreads = threads > 0 ? static_cast<int> (threads) : 0;
#pragma omp parallel for schedule(dynamic) num_threads(nthreads > 0 ? nthreads : 2) if (nthreads != 1)
  for (int i = 0; i < n; ++i)
  {
    const auto k = static_cast<std::size_t> (i);
    const auto& obj = dataset.objects[k];
    pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud = obj.cloud;
    std::vector<std::uint32_t> loaded_labels;
    const std::vector<std::uint32_t>* point_labels = &obj.labels;
    const bool streamed = !cloud;
    if (streamed)
    {
      pcl::PointCloud<pcl::PointXYZ>::Ptr c (new pcl::PointCloud<pcl::PointXYZ>);
      std::string problem;
      if (!pcl::shape_motif::loadObjectCloud (obj.path, *c, loaded_labels, &problem))
        cloud = nullptr;
      else if (c->size () < std::max<std::size_t> (min_points, 1))
      {
        problem = "'" + obj.path + "': " + std::to_string (c->size ()) + " finite points, fewer than the minimum of " +
                  std::to_string (std::max<std::size_t> (min_points, 1));
        cloud = nullptr;
      }
      else
        cloud = c;
      if (!segments_from_label)
        loaded_labels.clear ();
      point_labels = &loaded_labels;
      if (!cloud && problems)
        (*problems)[k] = problem;
    }
    if (cloud)
    {
      std::shared_ptr<const std::vector<std::uint32_t>> labels;
      if (!point_labels->empty ())
        labels = std::make_shared<const std::vector<std::uint32_t>> (*point_labels);
      ok[k] = model.describe (cloud, out[k], nullptr, labels, reasons ? &(*reasons)[k] : nullptr);
      if (streamed)
      {
        out[k].cloud.reset ();
        out[k].segments = pcl::shape_motif::SegmentGraph ();
      }
    }
#pragma omp critical
    bar.update (++done, dataset.objects.size ());
  }
  bar.finish ();
  return out;
}

nlohmann::json
trainingSummary (const Classifier& model, const std::vector<pcl::shape_motif::ObjectDescription>& objects,
                 const std::vector<int>& labels)
{
  nlohmann::json j;
  const auto& categories = model.getCategoryNames ();
  j["categories"] = categories;
  j["training_objects"] = objects.size ();
  std::vector<pcl::shape_motif::Description> descriptions;
  std::vector<std::uint32_t> description_labels;
  pcl::shape_motif::Description d;
  for (std::size_t i = 0; i < objects.size (); ++i)
    for (std::uint32_t s = 0; s < objects[i].graph.size (); ++s)
      if (objects[i].graph.point_counts[s] > 0 && objects[i].graph.describe ({s}, d))
      {
        descriptions.push_back (d);
        description_labels.push_back (static_cast<std::uint32_t> (labels[i]));
      }
  j["training_segments"] = descriptions.size ();
  const auto& dict = model.getDictionary ();
  const unsigned levels = dict.getNumberOfLevels ();
  // The words the model trained on, when every object carries them (objects
  // passed to train() do); otherwise the dictionary assigns them here.
  bool have_words = true;
  for (const auto& o : objects)
    have_words = have_words && o.words_dictionary != 0 && o.graph.words.size () >= levels;
  std::vector<std::vector<std::vector<std::size_t>>> dist;
  if (have_words)
  {
    dist.resize (levels);
    for (unsigned f = 1; f <= levels; ++f)
      dist[f - 1].assign (dict.getWords (f).size (), std::vector<std::size_t> (categories.size (), 0));
    for (std::size_t i = 0; i < objects.size (); ++i)
      for (std::size_t s = 0; s < objects[i].graph.size (); ++s)
        if (objects[i].graph.point_counts[s] > 0 && static_cast<std::size_t> (labels[i]) < categories.size ())
          for (unsigned f = 1; f <= levels; ++f)
          {
            const auto w = objects[i].graph.words[f - 1][s];
            if (w < dist[f - 1].size ())
              ++dist[f - 1][w][static_cast<std::size_t> (labels[i])];
          }
  }
  else
    dist = dict.categoryDistribution (descriptions, description_labels, categories.size (), levels);
  nlohmann::json dl = nlohmann::json::array ();
  for (unsigned f = 1; f <= levels; ++f)
  {
    nlohmann::json e;
    e["level"] = f;
    e["words"] = dict.getWords (f).size ();
    e["category_distribution"] = f - 1 < dist.size () ? nlohmann::json (dist[f - 1]) : nlohmann::json::array ();
    dl.push_back (e);
  }
  j["description_levels"] = dl;
  nlohmann::json hs = nlohmann::json::array ();
  const auto& ens = model.getEnsemble ();
  for (std::size_t h = 0; h < ens.getNumberOfHierarchies (); ++h)
  {
    const auto& H = ens.getHierarchy (h);
    nlohmann::json e;
    e["description_level"] = H.getDescriptionLevel ();
    nlohmann::json ml = nlohmann::json::array ();
    for (std::size_t l = 1; l <= H.getNumberOfLevels (); ++l)
    {
      const auto size = H.getLevelSize (l);
      ml.push_back ({{"level", l},
                     {"vertices", size.vertices},
                     {"edges", size.edges},
                     {"prototypes", size.prototypes},
                     {"descriptions", size.descriptions}});
    }
    e["motif_levels"] = ml;
    e["kernel_error_bound"] = H.getKernelErrorBound ();
    hs.push_back (e);
  }
  j["hierarchies"] = hs;
  j["distinct_prototypes"] = ens.getNumberOfDistinctPrototypes ();
  j["max_prototypes"] = ens.getMaxPrototypes ();
  j["kernel_error_bound"] = ens.getKernelErrorBound ();
  return j;
}
} // namespace shape_motif_apps
