// Python bindings (pybind11): numpy arrays in, the library's results out.
// The module mirrors the apps: Model.load / save, train (a dataset folder or
// arrays, the flags of shape_motif_train as keyword arguments), classify (one
// candidate), classify_batch (many, the GIL released, the library's threads),
// learn, merge, read_pcd and synthetic.generate.
#include "common/model_io.h"

#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/shape_motif_hierarchy.h>
#include <pcl_shape_motif/synthetic_dataset.h>

#include <pcl/console/print.h>
#include <pcl/search/kdtree.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace py = pybind11;
namespace sm = pcl::shape_motif;
using Classifier = shape_motif_apps::Classifier;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
/// Raises OSError with \a message (the GIL held).
[[noreturn]] void
throwOSError (const std::string& message)
{
  PyErr_SetString (PyExc_OSError, message.c_str ());
  throw py::error_already_set ();
}

/// Raises OSError for \a path with errno's reason, as open () would.
[[noreturn]] void
throwFileError (const std::string& path)
{
  PyErr_SetFromErrnoWithFilename (PyExc_OSError, path.c_str ());
  throw py::error_already_set ();
}

/// A candidate as the library takes it: the array's first three columns, the
/// sensor pose (origin x y z; orientation w x y z) in its header.
Cloud::Ptr
toCloud (const py::handle& points, const py::object& origin, const py::object& orientation, const std::string& what)
{
  if (!py::isinstance<py::array> (points))
    throw py::value_error (what + " must be a numpy array of shape (N, 3) or (N, >=3), float32 or float64");
  auto array = py::reinterpret_borrow<py::array> (points);
  const bool f32 = py::isinstance<py::array_t<float>> (array) || array.dtype ().is (py::dtype::of<float> ());
  const bool f64 = array.dtype ().is (py::dtype::of<double> ());
  if (!f32 && !f64)
    throw py::value_error (what + " must be float32 or float64 (got " + std::string (py::str (array.dtype ())) + ")");
  if (array.ndim () != 2 || array.shape (1) < 3)
    throw py::value_error (what + " must have shape (N, 3) or (N, >=3) with x y z first (got " +
                           std::string (py::str (py::tuple (
                               py::cast (std::vector<py::ssize_t> (array.shape (), array.shape () + array.ndim ()))))) +
                           ")");
  const auto n = static_cast<std::size_t> (array.shape (0));
  auto cloud = std::make_shared<Cloud> ();
  cloud->resize (n);
  const char* base = static_cast<const char*> (array.data ());
  const auto row = array.strides (0), col = array.strides (1);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
    {
      const char* at = base + static_cast<py::ssize_t> (i) * row + c * col;
      cloud->points[i].data[c] =
          f32 ? *reinterpret_cast<const float*> (at) : static_cast<float> (*reinterpret_cast<const double*> (at));
    }
  cloud->width = static_cast<std::uint32_t> (n);
  cloud->height = 1;
  cloud->is_dense = false;
  if (!origin.is_none ())
  {
    const auto o = origin.cast<std::vector<double>> ();
    if (o.size () != 3)
      throw py::value_error ("sensor_origin must be 3 numbers (x, y, z)");
    cloud->sensor_origin_ =
        Eigen::Vector4f (static_cast<float> (o[0]), static_cast<float> (o[1]), static_cast<float> (o[2]), 0.0f);
  }
  if (!orientation.is_none ())
  {
    const auto q = orientation.cast<std::vector<double>> ();
    if (q.size () != 4)
      throw py::value_error ("sensor_orientation must be a quaternion of 4 numbers (w, x, y, z)");
    Eigen::Quaternionf quaternion (static_cast<float> (q[0]), static_cast<float> (q[1]), static_cast<float> (q[2]),
                                   static_cast<float> (q[3]));
    if (!(quaternion.norm () > 0.0f))
      throw py::value_error ("sensor_orientation must not be zero");
    cloud->sensor_orientation_ = quaternion.normalized ();
  }
  return cloud;
}

/// One classification, as the apps report it.
struct Result
{
  std::string label, best;
  double confidence = 0.0, familiarity = 0.0;
  bool rejected = false;
  std::size_t segments = 0;
  py::dict responses;
  py::object segment_ids = py::none ();
};

/// What classify computes without the GIL.
struct Outcome
{
  bool ok = false;
  std::string error;
  sm::ShapeMotifResult result;
  std::vector<int> segment_ids; ///< per input point, with want_ids
};

/// The path of shape_motif_classify (describe, then the ensemble), plus the
/// segment of every input point (that of its nearest described point) when
/// \a want_ids.
Outcome
classifyOne (const Classifier& model, const Cloud::Ptr& cloud, bool want_ids)
{
  Outcome o;
  sm::ObjectDescription object;
  if (!model.describe (cloud, object, nullptr, nullptr, &o.error))
    return o;
  if (!model.sm::ShapeMotifModel::classify (object, o.result))
  {
    o.error = "The motif hierarchies could not classify the object candidate (" +
              std::to_string (object.graph.size ()) + " described segments).";
    return o;
  }
  o.ok = true;
  if (want_ids && object.cloud && !object.cloud->empty ())
  {
    const std::vector<int> labels = object.segments.labels (object.cloud->size ());
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setInputCloud (object.cloud);
    pcl::Indices nearest (1);
    std::vector<float> distance (1);
    o.segment_ids.assign (cloud->size (), -1);
    for (std::size_t i = 0; i < cloud->size (); ++i)
    {
      const auto& p = (*cloud)[i];
      if (std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z) &&
          tree.nearestKSearch (p, 1, nearest, distance) == 1)
        o.segment_ids[i] = labels[static_cast<std::size_t> (nearest[0])];
    }
  }
  return o;
}

Result
toResult (const Classifier& model, Outcome& o, bool want_ids)
{
  Result r;
  r.label = o.result.name;
  r.best = o.result.rejected ? o.result.rejected_name : o.result.name;
  r.confidence = o.result.confidence;
  r.familiarity = o.result.familiarity;
  r.rejected = o.result.rejected;
  r.segments = o.result.segments;
  const auto& categories = model.getCategoryNames ();
  for (std::size_t y = 0; y < categories.size (); ++y)
    r.responses[py::str (categories[y])] = y < o.result.responses.size () ? o.result.responses[y] : 0.0;
  if (want_ids)
  {
    py::array_t<int> ids (static_cast<py::ssize_t> (o.segment_ids.size ()));
    std::copy (o.segment_ids.begin (), o.segment_ids.end (), ids.mutable_data ());
    r.segment_ids = ids;
  }
  return r;
}

/// A model: the classifier with the GIL released where it works.
struct Model
{
  std::shared_ptr<Classifier> classifier = std::make_shared<Classifier> ();
};

bool
fileReadable (const std::string& path)
{
  struct stat st;
  return ::stat (path.c_str (), &st) == 0 && S_ISREG (st.st_mode) && std::ifstream (path).good ();
}

Model
loadModel (const std::string& path)
{
  if (!fileReadable (path))
    throwFileError (path);
  Model m;
  std::string error;
  bool ok = false;
  {
    py::gil_scoped_release release;
    ok = m.classifier->load (path, &error);
  }
  if (!ok)
    throw py::value_error (error);
  return m;
}

/// The parameters of shape_motif_train's flags, from keyword arguments named
/// as the flags are (dashes as underscores), checked with the library's
/// messages. Returns the threads and the rejection quantile beside them.
sm::ShapeMotifParameters
parametersFrom (const py::kwargs& kwargs, int& threads, double& rejection_quantile)
{
  sm::ShapeMotifParameters params;
  shape_motif_apps::ModelFlags flags;
  threads = 0;
  rejection_quantile = sm::ShapeMotifModel::kDefaultRejectionQuantile;
  // The keywords, in the order the unknown-parameter message lists them.
  using Setter = std::function<void (const py::handle&)>;
  const std::vector<std::pair<std::string, Setter>> known{
      {"sigma", [&] (const py::handle& v) { flags.sigma = v.cast<double> (); }},
      {"description_levels",
       [&] (const py::handle& v) { params.description_levels = v.cast<std::vector<unsigned>> (); }},
      {"dictionary_levels", [&] (const py::handle& v) { params.dictionary_levels = v.cast<unsigned> (); }},
      {"seed", [&] (const py::handle& v) { params.seed = v.cast<std::uint64_t> (); }},
      {"fpfh_radius", [&] (const py::handle& v) { params.fpfh_radius = v.cast<double> (); }},
      {"whole_object_levels", [&] (const py::handle& v) { flags.whole_object_levels = v.cast<unsigned> (); }},
      {"max_prototypes", [&] (const py::handle& v) { flags.max_prototypes = v.cast<unsigned> (); }},
      {"condense_radius", [&] (const py::handle& v) { flags.condense_radius = v.cast<double> (); }},
      {"scatter_weight", [&] (const py::handle& v) { flags.scatter_weight = v.cast<double> (); }},
      {"point_budget", [&] (const py::handle& v) { flags.point_budget = v.cast<unsigned> (); }},
      {"shape_distribution_weight", [&] (const py::handle& v) { flags.shape_distribution_weight = v.cast<double> (); }},
      {"rejection_quantile", [&] (const py::handle& v) { rejection_quantile = v.cast<double> (); }},
      {"threads", [&] (const py::handle& v) { threads = v.cast<int> (); }}};
  for (const auto& [key, value] : kwargs)
  {
    const std::string k = py::str (key);
    const auto it = std::find_if (known.begin (), known.end (), [&k] (const auto& e) { return e.first == k; });
    if (it == known.end ())
    {
      std::string names;
      for (const auto& e : known)
        names += (names.empty () ? "" : ", ") + e.first;
      throw py::type_error ("unknown parameter '" + k + "' (known: " + names + ")");
    }
    it->second (value);
  }
  if (threads < 0)
    throw py::value_error ("threads must be >= 0 (0: all cores)");
  // The apps' own setting and check (a parameter named in the message is the keyword).
  std::string why;
  if (!shape_motif_apps::setModelFlags (flags, params, why))
    throw py::value_error (why);
  if (!sm::ShapeMotifModel::isValidRejectionQuantile (rejection_quantile))
    throw py::value_error ("rejection_quantile must be in " + shape_motif_apps::rejectionQuantileRange ());
  return params;
}

Model
freshModel (const py::kwargs& kwargs, int& threads)
{
  double quantile = 0.0;
  const sm::ShapeMotifParameters params = parametersFrom (kwargs, threads, quantile);
  Model m;
  m.classifier->setNumberOfThreads (static_cast<unsigned> (threads));
  if (!m.classifier->setParameters (params))
    throw py::value_error ("invalid parameters");
  m.classifier->setRejectionQuantile (quantile);
  return m;
}

/// train(dataset_dir, **parameters): what shape_motif_train does.
Model
trainDirectory (const std::string& dir, const py::kwargs& kwargs)
{
  int threads = 0;
  Model m = freshModel (kwargs, threads);
  sm::Dataset dataset;
  sm::DatasetLoadOptions load;
  load.min_points = 3;
  load.load_clouds = false;
  std::string error;
  bool trained = false;
  {
    py::gil_scoped_release release;
    if (sm::loadDataset (dir, dataset, load, &error))
    {
      std::vector<char> ok;
      std::vector<std::string> problems, reasons;
      auto described = shape_motif_apps::describeDataset (*m.classifier, dataset, static_cast<unsigned> (threads), ok,
                                                          "describing", &problems, load.min_points, false, &reasons);
      std::vector<sm::ObjectDescription> objects;
      std::vector<int> labels;
      for (std::size_t i = 0; i < described.size () && error.empty (); ++i)
      {
        if (!problems[i].empty ())
          error = problems[i];
        else if (ok[i])
        {
          objects.push_back (std::move (described[i]));
          labels.push_back (static_cast<int> (dataset.objects[i].category));
        }
      }
      if (error.empty () && objects.empty ())
        error = "'" + dir + "': no object could be described";
      if (error.empty ())
      {
        trained = m.classifier->train (objects, labels, dataset.categories);
        if (!trained)
          error = "training failed on '" + dir + "'";
      }
    }
  }
  if (!trained)
  {
    if (error.find ("does not exist") != std::string::npos || error.find ("not a folder") != std::string::npos)
      throwOSError (error);
    throw py::value_error (error);
  }
  return m;
}

/// Category labels (ints into \a categories, or names) as ints; the names of
/// the categories when only names are given (sorted, as the apps sort folders).
std::vector<int>
labelIndices (const py::sequence& labels, std::vector<std::string>& categories)
{
  std::vector<int> out;
  bool names = false;
  for (const auto& l : labels)
    names = names || py::isinstance<py::str> (l);
  if (names)
  {
    std::vector<std::string> all;
    for (const auto& l : labels)
      all.push_back (py::str (l));
    if (categories.empty ())
    {
      categories = all;
      std::sort (categories.begin (), categories.end ());
      categories.erase (std::unique (categories.begin (), categories.end ()), categories.end ());
    }
    for (const auto& name : all)
    {
      const auto it = std::find (categories.begin (), categories.end (), name);
      if (it == categories.end ())
        throw py::value_error ("label '" + name + "' is not one of the categories");
      out.push_back (static_cast<int> (it - categories.begin ()));
    }
    return out;
  }
  for (const auto& l : labels)
    out.push_back (l.cast<int> ());
  if (categories.empty ())
  {
    int top = -1;
    for (const int y : out)
      top = std::max (top, y);
    for (int c = 0; c <= top; ++c)
      categories.push_back ("category_" + std::to_string (c));
  }
  for (const int y : out)
    if (y < 0 || static_cast<std::size_t> (y) >= categories.size ())
      throw py::value_error ("label " + std::to_string (y) + " is not below the " +
                             std::to_string (categories.size ()) + " categories");
  return out;
}

std::vector<Cloud::Ptr>
cloudsOf (const py::sequence& clouds)
{
  std::vector<Cloud::Ptr> out;
  std::size_t k = 0;
  for (const auto& c : clouds)
    out.push_back (toCloud (c, py::none (), py::none (), "cloud " + std::to_string (k++)));
  return out;
}

/// Describes \a clouds in parallel (results by index: the thread count changes nothing).
std::vector<sm::ObjectDescription>
describeAll (const Classifier& model, const std::vector<Cloud::Ptr>& clouds, int threads)
{
  std::vector<sm::ObjectDescription> objects (clouds.size ());
  std::vector<std::string> errors (clouds.size ());
  std::vector<char> ok (clouds.size (), 0);
  {
    py::gil_scoped_release release;
    const int n = static_cast<int> (clouds.size ());
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (int i = 0; i < n; ++i)
      ok[static_cast<std::size_t> (i)] =
          model.describe (clouds[static_cast<std::size_t> (i)], objects[static_cast<std::size_t> (i)], nullptr, nullptr,
                          &errors[static_cast<std::size_t> (i)]);
  }
  for (std::size_t i = 0; i < clouds.size (); ++i)
    if (!ok[i])
      throw py::value_error ("cloud " + std::to_string (i) + " could not be described: " + errors[i]);
  return objects;
}

Model
trainArrays (const py::sequence& clouds, const py::sequence& labels, const py::object& categories_arg,
             const py::kwargs& kwargs)
{
  if (py::len (clouds) != py::len (labels))
    throw py::value_error ("need one label per cloud (got " + std::to_string (py::len (clouds)) + " clouds and " +
                           std::to_string (py::len (labels)) + " labels)");
  if (py::len (clouds) == 0)
    throw py::value_error ("need at least one cloud to train on");
  std::vector<std::string> categories;
  if (!categories_arg.is_none ())
    categories = categories_arg.cast<std::vector<std::string>> ();
  const std::vector<int> y = labelIndices (labels, categories);
  int threads = 0;
  Model m = freshModel (kwargs, threads);
  auto objects = describeAll (*m.classifier, cloudsOf (clouds), threads);
  bool trained = false;
  {
    py::gil_scoped_release release;
    trained = m.classifier->train (objects, y, categories);
  }
  if (!trained)
    throw py::value_error ("training failed (every category needs a described object)");
  return m;
}
} // namespace

PYBIND11_MODULE (_core, module)
{
  module.doc () = "pcl_shape_motif: shape categories of object point clouds (Mueller & Birk's hierarchical shape "
                  "motifs), from numpy arrays";
  pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS); // our exceptions carry the library's messages

  py::class_<Result> (module, "Result", "The classification of one candidate.")
      .def_readonly ("label", &Result::label, "category, or 'unknown' when rejected")
      .def_readonly ("best", &Result::best, "the category the responses favour (also when rejected)")
      .def_readonly ("confidence", &Result::confidence, "calibrated confidence in the label, in [0, 1]")
      .def_readonly ("familiarity", &Result::familiarity, "resemblance to the training objects, in [0, 1]")
      .def_readonly ("rejected", &Result::rejected, "familiarity under the model's threshold")
      .def_readonly ("responses", &Result::responses, "dict category -> response r_y")
      .def_readonly ("segments", &Result::segments, "number of segments the candidate was refined into")
      .def_readonly ("segment_ids", &Result::segment_ids,
                     "with classify(..., segment_ids=True): int32 array, the segment of every input point "
                     "(-1 for none); else None")
      .def ("__repr__", [] (const Result& r) {
        return "<Result label='" + r.label + "' confidence=" + std::to_string (r.confidence) +
               " familiarity=" + std::to_string (r.familiarity) + ">";
      });

  py::class_<Model> (module, "Model", "A trained shape motif model (the model files of shape_motif_train).")
      .def_static ("load", &loadModel, py::arg ("path"),
                   "Load a model file. OSError when it cannot be read, ValueError when it is not a valid model.")
      .def (
          "save",
          [] (const Model& m, const std::string& path) {
            std::string error;
            bool ok = false;
            {
              py::gil_scoped_release release;
              ok = m.classifier->save (path, &error);
            }
            if (!ok)
              throwOSError (error);
          },
          py::arg ("path"),
          "Write the model atomically (a failed save leaves an old file as it was). OSError on failure.")
      .def_property_readonly (
          "categories", [] (const Model& m) { return m.classifier->getCategoryNames (); }, "category names")
      .def_property_readonly (
          "parameters",
          [] (const Model& m) {
            const auto& p = m.classifier->getParameters ();
            py::dict d;
            d["sigma"] = p.sigma;
            d["description_levels"] = p.description_levels;
            d["dictionary_levels"] = p.dictionary_levels;
            d["seed"] = p.seed;
            d["fpfh_radius"] = p.fpfh_radius;
            d["whole_object_levels"] = p.whole_object_levels;
            d["max_prototypes"] = p.max_prototypes;
            d["condense_radius"] = p.condense_radius;
            d["scatter_weight"] = p.scatter_weight;
            d["point_budget"] = p.point_budget;
            d["shape_distribution_weight"] = p.shape_distribution_weight;
            d["rejection_quantile"] = m.classifier->getRejectionQuantile ();
            return d;
          },
          "the training parameters, named as shape_motif_train's flags (a copy)")
      .def_property_readonly (
          "familiarity_threshold", [] (const Model& m) { return m.classifier->getFamiliarityThreshold (); },
          "familiarity below which a candidate is 'unknown'")
      .def (
          "classify",
          [] (const Model& m, const py::object& points, const py::object& sensor_origin,
              const py::object& sensor_orientation, bool segment_ids) {
            auto cloud = toCloud (points, sensor_origin, sensor_orientation, "points");
            Outcome o;
            {
              py::gil_scoped_release release;
              o = classifyOne (*m.classifier, cloud, segment_ids);
            }
            if (!o.ok)
              throw py::value_error (o.error);
            return toResult (*m.classifier, o, segment_ids);
          },
          py::arg ("points"), py::arg ("sensor_origin") = py::none (), py::arg ("sensor_orientation") = py::none (),
          py::arg ("segment_ids") = false,
          "Classify one candidate: points (N, 3) or (N, >=3), float32 or float64, x y z first, in metres; the "
          "sensor pose (origin x y z, orientation quaternion w x y z; default: the origin, identity) as a PCD's "
          "VIEWPOINT. ValueError for a bad array or a candidate that cannot be classified (empty, NaN only).")
      .def (
          "classify_batch",
          [] (const Model& m, const py::sequence& clouds, int threads) {
            const auto converted = cloudsOf (clouds);
            std::vector<Outcome> outcomes (converted.size ());
            {
              py::gil_scoped_release release;
              const int n = static_cast<int> (converted.size ());
#pragma omp parallel for schedule(dynamic) num_threads(threads > 0 ? threads : omp_get_max_threads())
              for (int i = 0; i < n; ++i)
                outcomes[static_cast<std::size_t> (i)] =
                    classifyOne (*m.classifier, converted[static_cast<std::size_t> (i)], false);
            }
            std::vector<Result> results;
            for (std::size_t i = 0; i < outcomes.size (); ++i)
            {
              if (!outcomes[i].ok)
                throw py::value_error ("cloud " + std::to_string (i) + ": " + outcomes[i].error);
              results.push_back (toResult (*m.classifier, outcomes[i], false));
            }
            return results;
          },
          py::arg ("clouds"), py::arg ("threads") = 0,
          "Classify a list of (N, 3) arrays in parallel with the GIL released (threads 0: all cores); the "
          "results do not depend on the thread count. ValueError naming the first candidate that fails.");

  module.def ("train", &trainDirectory, py::arg ("dataset_dir"),
              "train(dataset_dir, **parameters) -> Model: what shape_motif_train does on DIR/<category>/*.pcd "
              "(the same model bytes for the same parameters). Parameters are named as its flags: sigma, "
              "description_levels, dictionary_levels, seed, fpfh_radius, whole_object_levels, max_prototypes, "
              "condense_radius, scatter_weight, point_budget, shape_distribution_weight, rejection_quantile, "
              "threads.");
  module.def ("train", &trainArrays, py::arg ("clouds"), py::arg ("labels"), py::arg ("categories") = py::none (),
              "train(clouds, labels, categories=None, **parameters) -> Model: clouds a list of (N, 3) arrays "
              "(sensor at the origin), labels category names or indices into categories.");
  module.def (
      "learn",
      [] (Model& m, const py::sequence& clouds, const py::sequence& labels) {
        if (py::len (clouds) != py::len (labels))
          throw py::value_error ("need one label per cloud");
        std::vector<std::string> categories = m.classifier->getCategoryNames ();
        const std::vector<int> y = labelIndices (labels, categories);
        if (categories != m.classifier->getCategoryNames ())
          throw py::value_error ("labels must be categories of the model");
        auto objects = describeAll (*m.classifier, cloudsOf (clouds), 0);
        std::size_t failed = objects.size ();
        {
          py::gil_scoped_release release;
          for (std::size_t i = 0; i < objects.size () && failed == objects.size (); ++i)
            if (!m.classifier->addTrainingInstance (objects[i], y[i]))
              failed = i;
        }
        if (failed != objects.size ())
          throw py::value_error ("cloud " + std::to_string (failed) + " could not be learned");
      },
      py::arg ("model"), py::arg ("clouds"), py::arg ("labels"),
      "Incremental learning (the paper's): each cloud joins the model as a training object of its label.");
  module.def (
      "merge",
      [] (const std::vector<Model>& models) {
        if (models.empty ())
          throw py::value_error ("need at least one model to merge");
        Model out;
        *out.classifier = *models.front ().classifier;
        for (std::size_t k = 1; k < models.size (); ++k)
        {
          std::string error;
          if (!out.classifier->merge (*models[k].classifier, &error))
            throw py::value_error ("model " + std::to_string (k) + ": " + error);
        }
        return out;
      },
      py::arg ("models"), "Merge models trained with one dictionary (shape_motif_merge), in the given order.");
  module.def (
      "read_pcd",
      [] (const std::string& path) {
        if (!fileReadable (path))
          throwFileError (path);
        Cloud cloud;
        std::vector<std::uint32_t> labels;
        std::string error;
        if (!sm::loadObjectCloud (path, cloud, labels, &error))
          throw py::value_error (error);
        py::array_t<float> points ({static_cast<py::ssize_t> (cloud.size ()), static_cast<py::ssize_t> (3)});
        auto view = points.mutable_unchecked<2> ();
        for (std::size_t i = 0; i < cloud.size (); ++i)
          for (int c = 0; c < 3; ++c)
            view (static_cast<py::ssize_t> (i), c) = cloud[i].data[c];
        const auto& o = cloud.sensor_origin_;
        const auto& q = cloud.sensor_orientation_;
        py::dict viewpoint;
        viewpoint["origin"] = py::make_tuple (o.x (), o.y (), o.z ());
        viewpoint["orientation"] = py::make_tuple (q.w (), q.x (), q.y (), q.z ());
        return py::make_tuple (points, viewpoint);
      },
      py::arg ("path"),
      "read_pcd(path) -> (points, viewpoint): the finite points (N, 3) float32 of any PCD the apps read and "
      "{'origin': (x, y, z), 'orientation': (w, x, y, z)}. OSError when it cannot be read, ValueError when it "
      "is not a usable PCD.");

  auto synthetic = module.def_submodule ("synthetic", "The synthetic training data (shape_motif_synth).");
  synthetic.def (
      "generate",
      [] (const std::string& out_dir, std::uint64_t seed, int scans_per_category, int instances_per_category,
          double occlusion, int threads) {
        sm::SyntheticDatasetOptions o;
        o.output_dir = out_dir;
        o.seed = seed;
        o.scans_per_category = scans_per_category;
        o.instances_per_category = instances_per_category;
        o.occlusion = occlusion;
        o.threads = threads;
        std::string error;
        sm::SyntheticDatasetStatus status;
        {
          py::gil_scoped_release release;
          status = sm::writeSyntheticDataset (o, error);
        }
        if (status == sm::SyntheticDatasetStatus::BAD_INPUT)
          throw py::value_error (error);
        if (status != sm::SyntheticDatasetStatus::OK)
          throwOSError (error);
      },
      py::arg ("out_dir"), py::arg ("seed") = 1, py::arg ("scans_per_category") = 264,
      py::arg ("instances_per_category") = 40, py::arg ("occlusion") = 0.3, py::arg ("threads") = 0,
      "Write the seven-category synthetic dataset (shape_motif_synth's defaults: the same bytes).");
}
