// shape_motif_scene: the paper's Fig. 1 on one scene. Remove the dominant
// plane, cluster the rest into object candidates, classify each candidate with
// a trained model, reject candidates under a confidence threshold (the paper
// rejects background candidates, walls and floor, under 30 %), and write the
// scene colored and labeled by category.

#include "common/app_util.h"
#include "common/model_io.h"

#include "common/atomic_file.h"
#include <pcl_shape_motif/candidate_extraction.h>
#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/evaluation/scene_score.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <boost/program_options.hpp>

#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace shape_motif_apps
{
/// A point of the --out scene: category label and colour as PointXYZRGBL,
/// plus the index of its candidate (-1 for none).
struct EIGEN_ALIGN16 ScenePoint
{
  PCL_ADD_POINT4D;
  PCL_ADD_RGB;
  std::uint32_t label;
  std::int32_t candidate;
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};
} // namespace shape_motif_apps

POINT_CLOUD_REGISTER_POINT_STRUCT (shape_motif_apps::ScenePoint,
                                   (float, x, x) (float, y, y) (float, z, z) (float, rgb, rgb) (
                                       std::uint32_t, label, label) (std::int32_t, candidate, candidate))

namespace po = boost::program_options;
using namespace shape_motif_apps;

namespace
{
const char* kApp = "shape_motif_scene";

/// Fixed colors per category index (wraps after 12); grey shades are reserved
/// for points that are not an accepted candidate.
const std::array<std::array<std::uint8_t, 3>, 12> kPalette{{{230, 25, 75},
                                                            {60, 180, 75},
                                                            {0, 130, 200},
                                                            {245, 130, 48},
                                                            {145, 30, 180},
                                                            {70, 240, 240},
                                                            {240, 50, 230},
                                                            {210, 245, 60},
                                                            {250, 190, 212},
                                                            {0, 128, 128},
                                                            {170, 110, 40},
                                                            {128, 0, 0}}};
const std::array<std::uint8_t, 3> kPlaneGrey{90, 90, 90};       ///< plane and points below it
const std::array<std::uint8_t, 3> kRejectedGrey{170, 170, 170}; ///< rejected candidates
const std::array<std::uint8_t, 3> kOtherGrey{50, 50, 50};       ///< not in any candidate

/// What happens to one point of the scene.
enum class PointRole : std::uint8_t
{
  OTHER,
  PLANE,
  CANDIDATE
};

struct Candidate
{
  pcl::Indices indices; ///< into the finite scene points
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  bool classified = false;
  bool accepted = false;
  pcl::shape_motif::ShapeMotifResult result;
};

/// Writes \a cloud as binary PCD to a temporary next to \a path and renames it
/// over \a path, so that a failed write never leaves a partial file.
bool
writePcdAtomic (const std::string& path, const pcl::PointCloud<ScenePoint>& cloud, std::string& problem)
{
  const std::string tmp = path + ".tmp" + std::to_string (::getpid ());
  pcl::PCDWriter writer;
  if (writer.writeBinary (tmp, cloud) != 0)
  {
    std::remove (tmp.c_str ());
    problem = "cannot write '" + tmp + "'";
    return false;
  }
  if (std::rename (tmp.c_str (), path.c_str ()) != 0)
  {
    problem = "cannot rename '" + tmp + "' to '" + path + "': " + std::strerror (errno);
    std::remove (tmp.c_str ());
    return false;
  }
  return true;
}

std::string
formatVector (const Eigen::Vector3d& v)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision (3) << "(" << v.x () << ", " << v.y () << ", " << v.z () << ")";
  return s.str ();
}

double
round6 (double v)
{
  return std::round (v * 1e6) / 1e6;
}

/// The command line.
struct Options
{
  std::string model_path, scene_path, scenes_dir, kinds_path, out_path, candidates = "convexity", report_path;
  double min_confidence = 0.3, plane_distance = 0.015, cluster_tolerance = 0.015, min_plane_fraction = 0.1;
  int plane_iterations = 1000;
  std::size_t min_points = 500, max_points = 200000, min_object_points = 1500;
  unsigned threads = 0;
  bool json = false, keep_below = false, no_plane = false, verbose = false, ground_truth = false,
       no_merge_interiors = false, no_merge_occluded = false;
  pcl::shape_motif::CandidateExtractionParameters extraction; ///< from the flags above
};

/// Parses and checks the command line into \a o. Returns -1 to go on, or the
/// exit code to return at once (0 after --help, 2 on bad usage).
int
parseOptions (int argc, char** argv, Options& o)
{
  // clang-format off
  po::options_description opts (
    "Usage: shape_motif_scene --model FILE --scene FILE.pcd --out FILE.pcd [options]\n"
    "Categorizes the objects of one scene (paper Fig. 1): removes the dominant plane\n"
    "(RANSAC, pcl::SACSegmentation) and the points below it (the side away from the\n"
    "PCD's VIEWPOINT), splits the rest into object candidates (pcl::shape_motif::\n"
    "CandidateExtraction: Euclidean clusters cut where surfaces meet concavely, so that\n"
    "touching objects are candidates of their own; --candidates euclidean: the clusters\n"
    "alone; then a container's inside joins its outside and the pieces of a box hidden\n"
    "in between by a nearer object join), classifies every candidate and rejects as\n"
    "background those the model finds unfamiliar (familiarity under its learned\n"
    "threshold) and those with a confidence under --min-confidence.\n"
    "\n"
    "Input: any PCD with x/y/z fields, organized or not; non-finite points are dropped.\n"
    "Output (--out, binary PCD, written atomically): the scene's finite points in input\n"
    "order (unorganized, so as many points as the input has finite points) as\n"
    "PointXYZRGBL plus a field `candidate`:\n"
    "  label = category index + 1 (index in the model's category list) for points of an\n"
    "          accepted candidate; 0 for everything else (plane and below, rejected\n"
    "          candidates, points in no candidate);\n"
    "  rgb   = a fixed color per category index (12 colors, repeating); grey 90 for the\n"
    "          plane and below, grey 170 for rejected candidates, grey 50 for the rest;\n"
    "  candidate = the index of the point's candidate (as on stdout), -1 for none.\n"
    "--ground-truth: the scene's `label` field is its ground truth (mOSD: object id =\n"
    "label / 10 for labels >= 20); every object gets a line: found (one candidate\n"
    "overlaps it with IoU >= 0.5), split over candidates, merged with another object,\n"
    "and the label of its candidate; --report FILE writes it as JSON.\n"
    "stdout: one line per candidate (largest first); with --json one JSON object:\n"
    "  {\"candidate\": i, \"centroid\": [x, y, z], \"points\": n, \"label\": category or\n"
    "   \"background\", \"best\": best category, \"confidence\": c, \"responses\":\n"
    "   {category: r, ...}, \"segments\": n, \"familiarity\": f, \"unfamiliar\": bool,\n"
    "   \"accepted\": bool, \"point_label\": value}\n"
    "\n"
    "Exit codes: 0 ok (also with no candidates), 2 bad usage or input (missing or corrupt\n"
    "model, scene not a PCD, no x/y/z, no finite points, --out folder missing or not\n"
    "writable: checked before any work), 1 other failures (e.g. the output cannot be\n"
    "written later). No partial --out file is ever left behind.\n"
    "Options");
  opts.add_options ()
    ("help,h", "show this help")
    ("model", po::value (&o.model_path), "trained model file (shape_motif_train)")
    ("scene", po::value (&o.scene_path), "scene PCD file")
    ("scenes", po::value (&o.scenes_dir), "instead of --scene: every *.pcd of this folder, in name order; --out is then a folder (one output PCD per scene, same names)")
    ("kinds", po::value (&o.kinds_path), "with --scenes --ground-truth: a CSV of lines `scene,kind,category` (scene = file name without .pcd; category empty when the scene's objects mix categories) for a summary per kind, with how many objects were labelled their kind's category")
    ("out", po::value (&o.out_path), "output PCD file (PointXYZRGBL)")
    ("min-confidence", po::value (&o.min_confidence)->default_value (0.3, "0.3"), "reject candidates with a lower confidence, in [0, 1]")
    ("json", po::bool_switch (&o.json), "one JSON object per candidate on stdout")
    ("plane-distance", po::value (&o.plane_distance)->default_value (0.015, "0.015"), "RANSAC inlier distance of the plane [m]")
    ("plane-iterations", po::value (&o.plane_iterations)->default_value (1000), "RANSAC iterations")
    ("min-plane-fraction", po::value (&o.min_plane_fraction)->default_value (0.1, "0.1"), "a plane needs this fraction of the points as inliers")
    ("keep-below-plane", po::bool_switch (&o.keep_below), "remove only the plane's inliers, keep the points below it")
    ("no-plane", po::bool_switch (&o.no_plane), "do not remove a plane")
    ("candidates", po::value (&o.candidates)->default_value ("convexity"), "how candidates are made: convexity (Euclidean clusters cut at concave joints, LCCP on supervoxels) | euclidean (the clusters alone)")
    ("cluster-tolerance", po::value (&o.cluster_tolerance)->default_value (0.015, "0.015"), "Euclidean clustering distance [m]")
    ("concavity-tolerance", po::value (&o.extraction.concavity_tolerance)->default_value (o.extraction.concavity_tolerance), "convexity: a joint between supervoxels concave by more than this (degrees) cuts")
    ("k-factor", po::value (&o.extraction.k_factor)->default_value (o.extraction.k_factor), "convexity: LCCP's extended convexity (0: the plain criterion)")
    ("voxel-resolution", po::value (&o.extraction.voxel_resolution)->default_value (o.extraction.voxel_resolution), "convexity: voxel leaf of the supervoxels [m]")
    ("seed-resolution", po::value (&o.extraction.seed_resolution)->default_value (o.extraction.seed_resolution), "convexity: seed spacing of the supervoxels [m]")
    ("interior-max-gap", po::value (&o.extraction.interior_max_gap)->default_value (o.extraction.interior_max_gap), "a candidate hollow toward the sensor (a container's inside seen over its rim) joins the nearest candidate in front of it within this distance [m]")
    ("interior-min-hollowness", po::value (&o.extraction.interior_min_hollowness)->default_value (o.extraction.interior_min_hollowness), "hollowness from which a candidate is an interior, in (0, 1]")
    ("no-merge-interiors", po::bool_switch (&o.no_merge_interiors), "keep interiors as candidates of their own")
    ("occlusion-max-gap", po::value (&o.extraction.occlusion_max_gap)->default_value (o.extraction.occlusion_max_gap), "two candidates with faces on one plane join when the plane between them, up to this wide, is hidden by something nearer [m]")
    ("no-merge-occluded", po::bool_switch (&o.no_merge_occluded), "keep the pieces of an occluded surface apart")
    ("min-points", po::value (&o.min_points)->default_value (500), "smallest candidate (points)")
    ("max-points", po::value (&o.max_points)->default_value (200000), "largest candidate (points); larger clusters are ignored")
    ("ground-truth", po::bool_switch (&o.ground_truth), "score the candidates against the scene's `label` field (mOSD scheme)")
    ("min-object-points", po::value (&o.min_object_points)->default_value (1500), "with --ground-truth: objects of fewer points are listed but not counted in the summary")
    ("report", po::value (&o.report_path), "with --ground-truth: write the scores as JSON here (atomically)")
    ("threads", po::value (&o.threads)->default_value (0), "threads (0 = all cores); results do not depend on it")
    ("verbose", po::bool_switch (&o.verbose), "show PCL's warnings");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, opts, vm); code >= 0)
    return code;
  if (o.model_path.empty () || o.scene_path.empty () == o.scenes_dir.empty () || o.out_path.empty ())
    return fail (kApp, "--model, one of --scene or --scenes, and --out are required (see --help)", kExitBadInput);
  if (!o.kinds_path.empty () && (o.scenes_dir.empty () || !o.ground_truth))
    return fail (kApp, "--kinds needs --scenes and --ground-truth", kExitBadInput);
  if (!(o.min_confidence >= 0.0 && o.min_confidence <= 1.0))
    return fail (kApp, "--min-confidence must be in [0, 1]", kExitBadInput);
  if (!(o.plane_distance > 0.0) || !(o.cluster_tolerance > 0.0) || o.plane_iterations < 1 ||
      !(o.min_plane_fraction >= 0.0 && o.min_plane_fraction <= 1.0))
    return fail (kApp,
                 "--plane-distance and --cluster-tolerance must be > 0, --plane-iterations >= 1, "
                 "--min-plane-fraction in [0, 1]",
                 kExitBadInput);
  if (o.threads > 1024)
    return fail (kApp, "--threads must be in [0, 1024]", kExitBadInput);
  if (o.min_points < 1 || o.max_points < o.min_points)
    return fail (kApp, "need 1 <= --min-points <= --max-points", kExitBadInput);
  if (o.candidates != "convexity" && o.candidates != "euclidean")
    return fail (kApp, "--candidates must be convexity or euclidean (got '" + o.candidates + "')", kExitBadInput);
  if (!o.report_path.empty () && !o.ground_truth)
    return fail (kApp, "--report needs --ground-truth", kExitBadInput);
  o.extraction.method = o.candidates == "euclidean" ? pcl::shape_motif::CandidateMethod::EUCLIDEAN
                                                    : pcl::shape_motif::CandidateMethod::CONVEXITY;
  o.extraction.cluster_tolerance = static_cast<float> (o.cluster_tolerance);
  o.extraction.min_points = o.min_points;
  o.extraction.max_points = o.max_points;
  o.extraction.merge_interiors = !o.no_merge_interiors;
  o.extraction.merge_occluded = !o.no_merge_occluded;
  std::string why;
  if (!pcl::shape_motif::validateCandidateParameters (o.extraction, &why))
    return fail (kApp, asFlagMessage (why), kExitBadInput);
  if (const int code = checkOutputFile (kApp, "--report", o.report_path); code >= 0)
    return code;
  // --out is checked before any work.
  return o.scenes_dir.empty () ? checkOutputFile (kApp, "--out", o.out_path)
                               : checkOutputFolder (kApp, "--out", o.out_path);
}

/// The scene's finite points and the viewpoint of its PCD header.
struct Scene
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  std::vector<std::uint32_t> labels; ///< the `label` field of every point, empty without one
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero ();
};

/// Loads the model. Returns -1 to go on, or the exit code (2) after a
/// one-line message.
int
loadModel (const Options& o, Classifier& model)
{
  // The loader returns its own one-line reason; PCL's messages would only repeat it.
  const auto level = pcl::console::getVerbosityLevel ();
  if (!o.verbose)
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  std::string err;
  const bool loaded = model.load (o.model_path, &err);
  pcl::console::setVerbosityLevel (level);
  return loaded ? -1 : fail (kApp, err, kExitBadInput);
}

/// Loads the scene. Returns -1 to go on, or the exit code (2) after a
/// one-line message.
int
loadScene (const Options& o, Scene& scene)
{
  // The loader returns its own one-line reason; PCDReader's messages would only repeat it.
  const auto level = pcl::console::getVerbosityLevel ();
  if (!o.verbose)
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
  std::string err;

  // Finite points only (loadObjectCloud drops the others and checks the file
  // first; PCDReader crashes on some non-PCD text files).
  if (!pcl::shape_motif::loadObjectCloud (o.scene_path, *scene.cloud, scene.labels, &err))
    return fail (kApp, err, kExitBadInput);
  if (scene.cloud->empty ())
    return fail (kApp, "'" + o.scene_path + "': no finite points", kExitBadInput);
  if (o.ground_truth && scene.labels.size () != scene.cloud->size ())
    return fail (kApp, "'" + o.scene_path + "': --ground-truth needs a `label` field", kExitBadInput);
  scene.viewpoint = scene.cloud->sensor_origin_.head<3> ().cast<double> ();
  pcl::console::setVerbosityLevel (level);
  return -1;
}

/// Marks the points below the plane (\a normal, \a offset) as PLANE. "Above"
/// is the viewpoint's side; the plane is flipped so that its normal points
/// there.
void
markBelowPlane (const Scene& scene, double plane_distance, Eigen::Vector3d& normal, double& offset,
                std::vector<PointRole>& role)
{
  const auto& cloud = *scene.cloud;
  const std::size_t n = cloud.size ();
  // A viewpoint on the plane leaves the decision to the majority of the other
  // points.
  double side = normal.dot (scene.viewpoint) + offset;
  if (std::abs (side) < plane_distance)
  {
    std::size_t above = 0, below = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (role[i] != PointRole::PLANE)
        (normal.dot (cloud[i].getVector3fMap ().cast<double> ()) + offset > 0.0 ? above : below)++;
    side = above >= below ? 1.0 : -1.0;
  }
  if (side < 0.0)
  {
    normal = -normal;
    offset = -offset;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (normal.dot (cloud[i].getVector3fMap ().cast<double> ()) + offset < plane_distance)
      role[i] = PointRole::PLANE;
}

/// Finds the dominant plane (RANSAC) and marks its inliers, and unless
/// --keep-below-plane the points below it, as PLANE. Reports the plane, or
/// that none was found, on stderr.
void
removePlane (const Options& o, const Scene& scene, std::vector<PointRole>& role)
{
  const std::size_t n = scene.cloud->size ();
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients (true);
  seg.setModelType (pcl::SACMODEL_PLANE);
  seg.setMethodType (pcl::SAC_RANSAC);
  seg.setDistanceThreshold (o.plane_distance);
  seg.setMaxIterations (o.plane_iterations);
  seg.setInputCloud (scene.cloud);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  if (n >= 3)
    seg.segment (inliers, coefficients);
  const std::size_t needed = std::max<std::size_t> (3, static_cast<std::size_t> (std::ceil (o.min_plane_fraction * n)));
  if (inliers.indices.size () < needed || coefficients.values.size () != 4)
  {
    std::cerr << kApp << ": no plane found (" << inliers.indices.size () << " inliers, " << needed
              << " needed); clustering all " << n << " points\n";
    return;
  }
  Eigen::Vector3d normal (coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double offset = coefficients.values[3];
  const double norm = normal.norm ();
  normal /= norm;
  offset /= norm;
  for (const auto i : inliers.indices)
    role[static_cast<std::size_t> (i)] = PointRole::PLANE;
  if (!o.keep_below)
    markBelowPlane (scene, o.plane_distance, normal, offset, role);
  const auto plane_points = static_cast<std::size_t> (std::count (role.begin (), role.end (), PointRole::PLANE));
  const auto precision = std::cerr.precision ();
  std::cerr << kApp << ": plane " << std::fixed << std::setprecision (4) << normal.x () << " " << normal.y () << " "
            << normal.z () << " " << offset << ": " << inliers.indices.size () << " inliers, " << plane_points
            << " points removed" << (o.keep_below ? "" : " (plane and below)") << "\n"
            << std::defaultfloat << std::setprecision (static_cast<int> (precision));
}

/// The object candidates of the points off the plane (CandidateExtraction),
/// largest first, their points marked CANDIDATE. \a remaining_points gets the
/// number of points off the plane.
std::vector<Candidate>
extractSceneCandidates (const Options& o, const Scene& scene, std::vector<PointRole>& role,
                        std::size_t& remaining_points)
{
  const auto& cloud = *scene.cloud;
  auto remaining = std::make_shared<pcl::Indices> ();
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (role[i] != PointRole::PLANE)
      remaining->push_back (static_cast<pcl::index_t> (i));
  remaining_points = remaining->size ();
  std::vector<Candidate> candidates;
  pcl::shape_motif::CandidateExtraction<pcl::PointXYZ> extraction;
  extraction.setParameters (o.extraction);
  extraction.setInputCloud (scene.cloud);
  extraction.setIndices (remaining);
  std::vector<pcl::PointIndices> parts;
  extraction.extract (parts); // the parameters were checked with the flags
  for (auto& part : parts)
  {
    Candidate cand;
    cand.indices = std::move (part.indices);
    for (const auto i : cand.indices)
    {
      cand.centroid += cloud[static_cast<std::size_t> (i)].getVector3fMap ().cast<double> ();
      role[static_cast<std::size_t> (i)] = PointRole::CANDIDATE;
    }
    cand.centroid /= static_cast<double> (cand.indices.size ());
    candidates.push_back (std::move (cand));
  }
  return candidates;
}

/// Classifies every candidate and accepts those with a label and at least
/// \a min_confidence. One candidate per thread, results by index, so they do
/// not depend on the thread count.
void
classifyCandidates (const Classifier& model, const pcl::PointCloud<pcl::PointXYZ>& cloud, double min_confidence,
                    unsigned threads, std::vector<Candidate>& candidates)
{
  ProgressBar bar ("classifying candidates");
  std::size_t done = 0;
  const int count = static_cast<int> (candidates.size ());
  const int nthreads = threads > 0 ? static_cast<int> (threads) : omp_get_max_threads ();
#pragma omp parallel for schedule(dynamic) num_threads(nthreads)
  for (int k = 0; k < count; ++k)
  {
    auto& cand = candidates[static_cast<std::size_t> (k)];
    auto part = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    part->sensor_origin_ = cloud.sensor_origin_; // its normals face the scene's sensor
    part->sensor_orientation_ = cloud.sensor_orientation_;
    part->reserve (cand.indices.size ());
    for (const auto i : cand.indices)
      part->push_back (cloud[static_cast<std::size_t> (i)]);
    cand.classified = model.classify (part, cand.result);
    cand.accepted = cand.classified && cand.result.label >= 0 && cand.result.confidence >= min_confidence;
#pragma omp critical
    bar.update (++done, candidates.size ());
  }
  bar.finish ();
}

/// Sets the color (opaque) and label of one output point.
void
paint (ScenePoint& p, const std::array<std::uint8_t, 3>& c, std::uint32_t label)
{
  p.r = c[0];
  p.g = c[1];
  p.b = c[2];
  p.a = 255;
  p.label = label;
}

/// The scene's points labeled and colored by what became of them (see --help).
pcl::PointCloud<ScenePoint>
labeledScene (const Scene& scene, const std::vector<PointRole>& role, const std::vector<Candidate>& candidates)
{
  const auto& cloud = *scene.cloud;
  const std::size_t n = cloud.size ();
  pcl::PointCloud<ScenePoint> out;
  out.resize (n);
  out.width = static_cast<std::uint32_t> (n);
  out.height = 1;
  out.is_dense = true;
  out.sensor_origin_ =
      Eigen::Vector4f (static_cast<float> (scene.viewpoint.x ()), static_cast<float> (scene.viewpoint.y ()),
                       static_cast<float> (scene.viewpoint.z ()), 0.0f);
  for (std::size_t i = 0; i < n; ++i)
  {
    out[i].x = cloud[i].x;
    out[i].y = cloud[i].y;
    out[i].z = cloud[i].z;
    out[i].candidate = -1;
    paint (out[i], role[i] == PointRole::PLANE ? kPlaneGrey : kOtherGrey, 0);
  }
  for (std::size_t k = 0; k < candidates.size (); ++k)
  {
    const auto& cand = candidates[k];
    for (const auto i : cand.indices)
    {
      out[static_cast<std::size_t> (i)].candidate = static_cast<std::int32_t> (k);
      if (cand.accepted)
        paint (out[static_cast<std::size_t> (i)],
               kPalette[static_cast<std::size_t> (cand.result.label) % kPalette.size ()],
               static_cast<std::uint32_t> (cand.result.label) + 1);
      else
        paint (out[static_cast<std::size_t> (i)], kRejectedGrey, 0);
    }
  }
  return out;
}

/// The category the candidate's responses favour, also when it was rejected
/// as unfamiliar; "unknown" when it could not be classified.
std::string
bestCategory (const Candidate& cand)
{
  return !cand.classified ? "unknown" : (cand.result.rejected ? cand.result.rejected_name : cand.result.name);
}

/// The --json object of candidate \a k (format in --help).
nlohmann::json
candidateJson (std::size_t k, const Candidate& cand, const std::vector<std::string>& categories)
{
  nlohmann::json j;
  j["candidate"] = k;
  j["centroid"] = {round6 (cand.centroid.x ()), round6 (cand.centroid.y ()), round6 (cand.centroid.z ())};
  j["points"] = cand.indices.size ();
  j["label"] = cand.accepted ? cand.result.name : "background";
  j["best"] = bestCategory (cand);
  j["confidence"] = cand.classified ? cand.result.confidence : 0.0;
  j["responses"] = responsesJson (categories, cand.result.responses);
  j["segments"] = cand.result.segments;
  j["familiarity"] = cand.result.familiarity;
  j["unfamiliar"] = cand.classified && cand.result.rejected;
  j["accepted"] = cand.accepted;
  j["point_label"] = cand.accepted ? cand.result.label + 1 : 0;
  return j;
}

/// Wall time of the scene's stages [ms].
struct StageTimes
{
  double plane_ms = 0.0, candidates_ms = 0.0, classification_ms = 0.0;
};

/// Laps of wall time.
class Stopwatch
{
public:
  /// Milliseconds since the last lap (or since construction).
  double
  lap ()
  {
    const auto now = std::chrono::steady_clock::now ();
    const double ms = std::chrono::duration<double, std::milli> (now - last_).count ();
    last_ = now;
    return ms;
  }

private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now ();
};

/// --ground-truth: every object of the scene's `label` field (mOSD scheme)
/// scored against the candidates, with the label its candidate got.
nlohmann::json
groundTruthReport (const Options& o, const Scene& scene, const std::vector<Candidate>& candidates,
                   const StageTimes& times)
{
  std::vector<pcl::PointIndices> parts (candidates.size ());
  for (std::size_t k = 0; k < candidates.size (); ++k)
    parts[k].indices = candidates[k].indices;
  const auto score = pcl::shape_motif::evaluation::scoreSceneCandidates (scene.labels, parts);
  nlohmann::json objects = nlohmann::json::array ();
  std::size_t counted = 0, found = 0, split = 0, merged = 0;
  std::map<std::string, std::size_t> labels;
  for (const auto& obj : score.objects)
  {
    const bool counts = obj.points >= o.min_object_points;
    std::string label = "none";
    if (obj.candidate >= 0)
    {
      const Candidate& c = candidates[static_cast<std::size_t> (obj.candidate)];
      label = c.accepted ? c.result.name : "background";
    }
    if (counts)
    {
      ++counted;
      found += obj.candidate >= 0;
      split += obj.over_segmented;
      merged += obj.under_segmented;
      ++labels[label];
    }
    objects.push_back ({{"object", obj.object},
                        {"points", obj.points},
                        {"counted", counts},
                        {"found", obj.candidate >= 0},
                        {"candidate", obj.candidate},
                        {"iou", round6 (obj.iou)},
                        {"over_segmented", obj.over_segmented},
                        {"under_segmented", obj.under_segmented},
                        {"label", label}});
  }
  return {{"scene", o.scene_path},
          {"candidates", score.candidates},
          {"merged_candidates", score.merged_candidates},
          {"min_object_points", o.min_object_points},
          {"objects", objects},
          {"summary",
           {{"objects", counted},
            {"found", found},
            {"over_segmented", split},
            {"under_segmented", merged},
            {"labels", labels}}},
          {"timings_ms",
           {{"plane", round6 (times.plane_ms)},
            {"candidates", round6 (times.candidates_ms)},
            {"classification", round6 (times.classification_ms)}}}};
}

/// The ground-truth report as text on stdout: a line per object, then the summary.
void
printGroundTruth (const nlohmann::json& report)
{
  for (const auto& obj : report["objects"])
  {
    std::cout << "object " << obj["object"] << ": " << obj["points"] << " points, ";
    if (obj["found"].get<bool> ())
      std::cout << "found as candidate " << obj["candidate"] << " (IoU " << std::fixed << std::setprecision (2)
                << obj["iou"].get<double> () << ") -> " << obj["label"].get<std::string> ();
    else
      std::cout << "not found (best IoU " << std::fixed << std::setprecision (2) << obj["iou"].get<double> () << ")";
    if (obj["over_segmented"].get<bool> ())
      std::cout << ", split over candidates";
    if (obj["under_segmented"].get<bool> ())
      std::cout << ", merged with another object";
    if (!obj["counted"].get<bool> ())
      std::cout << " (under " << report["min_object_points"] << " points: not counted)";
    std::cout << "\n";
  }
  const auto& s = report["summary"];
  std::cout << "ground truth: " << s["found"] << " of " << s["objects"]
            << " objects of >= " << report["min_object_points"] << " points found as their own candidate, "
            << s["over_segmented"] << " split, " << s["under_segmented"] << " merged; labels:";
  for (const auto& [label, n] : s["labels"].items ())
    std::cout << " " << label << " " << n;
  std::cout << "\n";
}

/// One line per candidate on stdout, text or JSON.
void
printCandidates (const std::vector<Candidate>& candidates, const std::vector<std::string>& categories, bool json)
{
  for (std::size_t k = 0; k < candidates.size (); ++k)
  {
    const auto& cand = candidates[k];
    if (json)
    {
      std::cout << candidateJson (k, cand, categories).dump () << "\n";
      continue;
    }
    const std::string label = cand.accepted ? cand.result.name : "background";
    const double confidence = cand.classified ? cand.result.confidence : 0.0;
    std::cout << "candidate " << k << ": " << cand.indices.size () << " points at " << formatVector (cand.centroid)
              << " -> " << label << " (best " << bestCategory (cand) << ", confidence " << std::fixed
              << std::setprecision (3) << confidence << ", familiarity " << cand.result.familiarity << ", segments "
              << cand.result.segments << ")\n";
  }
}

/// The closing line on stderr: how many candidates were accepted and why the
/// others were not, or why there were none.
void
printSummary (const Options& o, const std::vector<Candidate>& candidates, std::size_t remaining_points,
              std::size_t scene_points, const StageTimes& times)
{
  if (candidates.empty ())
  {
    std::cerr << kApp << ": no object candidates found (" << remaining_points
              << " points left after the plane; clusters need " << o.min_points << "-" << o.max_points << " points)\n";
    return;
  }
  const auto accepted = static_cast<std::size_t> (
      std::count_if (candidates.begin (), candidates.end (), [] (const Candidate& c) { return c.accepted; }));
  const auto unfamiliar = static_cast<std::size_t> (std::count_if (
      candidates.begin (), candidates.end (), [] (const Candidate& c) { return c.classified && c.result.rejected; }));
  std::cerr << kApp << ": " << candidates.size () << " candidates, " << accepted << " accepted, "
            << candidates.size () - accepted << " rejected as background (" << unfamiliar
            << " unfamiliar to the model, the rest with confidence < " << o.min_confidence << "); wrote '" << o.out_path
            << "' (" << scene_points << " points); " << std::fixed << std::setprecision (0) << times.plane_ms
            << " ms plane, " << times.candidates_ms << " ms candidates, " << times.classification_ms
            << " ms classification\n";
}
/// One scene (o.scene_path) through the pipeline: o.out_path written, the
/// candidates printed and, with --ground-truth, \a report filled and printed.
/// Returns -1 when done, or the exit code.
int
runScene (const Options& o, const Classifier& model, nlohmann::json& report)
{
  Scene scene;
  if (const int code = loadScene (o, scene); code >= 0)
    return code;
  std::vector<PointRole> role (scene.cloud->size (), PointRole::OTHER);
  StageTimes times;
  Stopwatch watch;
  if (!o.no_plane)
    removePlane (o, scene, role);
  times.plane_ms = watch.lap ();
  std::size_t remaining_points = 0;
  std::vector<Candidate> candidates = extractSceneCandidates (o, scene, role, remaining_points);
  times.candidates_ms = watch.lap ();
  classifyCandidates (model, *scene.cloud, o.min_confidence, o.threads, candidates);
  times.classification_ms = watch.lap ();

  std::string problem;
  if (!writePcdAtomic (o.out_path, labeledScene (scene, role, candidates), problem))
    return fail (kApp, problem, kExitFailure);
  printCandidates (candidates, model.getCategoryNames (), o.json);
  if (o.ground_truth)
  {
    report = groundTruthReport (o, scene, candidates, times);
    printGroundTruth (report);
  }
  printSummary (o, candidates, remaining_points, scene.cloud->size (), times);
  return -1;
}

/// --kinds: scene name -> (kind, category; empty when the scene mixes categories).
int
readKinds (const std::string& path, std::map<std::string, std::pair<std::string, std::string>>& kinds)
{
  std::ifstream in (path);
  if (!in)
    return fail (kApp, "--kinds '" + path + "' cannot be read", kExitBadInput);
  std::string line;
  for (std::size_t n = 1; std::getline (in, line); ++n)
  {
    if (line.empty () || line[0] == '#')
      continue;
    auto items = splitList (line);
    if (line.back () == ',')
      items.emplace_back (); // getline drops a trailing empty item

    if (items.size () != 3 || items[0].empty () || items[1].empty ())
      return fail (kApp, "--kinds '" + path + "' line " + std::to_string (n) + ": not `scene,kind,category`",
                   kExitBadInput);
    kinds[items[0]] = {items[1], items[2]};
  }
  return -1;
}

/// --scenes: every scene of the folder, then (with --ground-truth) the summary
/// per kind in text and, with --report, as JSON.
int
runFolder (const Options& o, const Classifier& model)
{
  std::map<std::string, std::pair<std::string, std::string>> kinds;
  if (!o.kinds_path.empty ())
    if (const int code = readKinds (o.kinds_path, kinds); code >= 0)
      return code;
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator (o.scenes_dir, ec))
    if (entry.is_regular_file () && entry.path ().extension () == ".pcd")
      names.push_back (entry.path ().stem ().string ());
  if (ec)
    return fail (kApp, "--scenes '" + o.scenes_dir + "' cannot be read: " + ec.message (), kExitBadInput);
  if (names.empty ())
    return fail (kApp, "--scenes '" + o.scenes_dir + "' holds no .pcd file", kExitBadInput);
  std::sort (names.begin (), names.end ());
  std::filesystem::create_directories (o.out_path, ec);
  if (ec)
    return fail (kApp, "cannot create --out '" + o.out_path + "': " + ec.message (), kExitFailure);

  struct KindSummary
  {
    std::string category;
    std::size_t scenes = 0, objects = 0, found = 0, split = 0, merged = 0, right = 0;
    std::vector<double> ms;
  };
  std::map<std::string, KindSummary> summary;
  nlohmann::json scenes = nlohmann::json::array ();
  for (const auto& name : names)
  {
    Options one = o;
    one.scene_path = o.scenes_dir + "/" + name + ".pcd";
    one.out_path = o.out_path + "/" + name + ".pcd";
    std::cout << "scene " << name << "\n";
    nlohmann::json report;
    if (const int code = runScene (one, model, report); code >= 0)
      return code;
    if (!o.ground_truth)
      continue;
    const auto it = kinds.find (name);
    KindSummary& k = summary[it == kinds.end () ? std::string ("all") : it->second.first];
    k.category = it == kinds.end () ? std::string () : it->second.second;
    ++k.scenes;
    const auto& t = report["timings_ms"];
    k.ms.push_back (t["plane"].get<double> () + t["candidates"].get<double> () + t["classification"].get<double> ());
    for (const auto& obj : report["objects"])
      if (obj["counted"].get<bool> ())
      {
        ++k.objects;
        k.found += obj["found"].get<bool> ();
        k.split += obj["over_segmented"].get<bool> ();
        k.merged += obj["under_segmented"].get<bool> ();
        k.right += !k.category.empty () && obj["found"].get<bool> () && obj["label"] == k.category;
      }
    report["kind"] = it == kinds.end () ? nlohmann::json () : nlohmann::json (it->second.first);
    scenes.push_back (std::move (report));
  }
  if (!o.ground_truth)
    return kExitOk;
  nlohmann::json by_kind = nlohmann::json::object ();
  std::cout << "per kind (objects of >= " << o.min_object_points << " points):\n";
  for (auto& [kind, k] : summary)
  {
    std::sort (k.ms.begin (), k.ms.end ());
    const double median = k.ms.empty () ? 0.0 : k.ms[k.ms.size () / 2];
    auto share = [&] (std::size_t n) { return k.objects ? 100.0 * static_cast<double> (n) / k.objects : 0.0; };
    std::cout << "  " << kind << ": " << k.scenes << " scenes, " << k.objects << " objects, found " << k.found << " ("
              << std::fixed << std::setprecision (1) << share (k.found) << " %)";
    if (!k.category.empty ())
      std::cout << ", labelled " << k.category << " " << k.right << " (" << share (k.right) << " %)";
    std::cout << ", split " << k.split << ", merged " << k.merged << ", median " << std::setprecision (0) << median
              << " ms a scene\n";
    by_kind[kind] = {{"scenes", k.scenes},
                     {"objects", k.objects},
                     {"found", k.found},
                     {"over_segmented", k.split},
                     {"under_segmented", k.merged},
                     {"category", k.category.empty () ? nlohmann::json () : nlohmann::json (k.category)},
                     {"labelled_right", k.category.empty () ? nlohmann::json () : nlohmann::json (k.right)},
                     {"median_ms", round6 (median)}};
  }
  std::string problem;
  if (!o.report_path.empty () &&
      !pcl::shape_motif::writeFileAtomic (
          o.report_path, nlohmann::json ({{"scenes", scenes}, {"kinds", by_kind}}).dump (2) + "\n", &problem))
    return fail (kApp, problem, kExitFailure);
  return kExitOk;
}
} // namespace

int
main (int argc, char** argv)
{
  Options opt;
  if (const int code = parseOptions (argc, argv, opt); code >= 0)
    return code;
  // Our messages name the scene and the problem; PCL's (RANSAC's degenerate
  // samples, supervoxels' warnings) only with --verbose.
  pcl::console::setVerbosityLevel (opt.verbose ? pcl::console::L_WARN : pcl::console::L_ALWAYS);

  Classifier model;
  if (const int code = loadModel (opt, model); code >= 0)
    return code;
  if (opt.scenes_dir.empty ())
  {
    nlohmann::json report;
    if (const int code = runScene (opt, model, report); code >= 0)
      return code;
    std::string problem;
    if (!opt.report_path.empty () &&
        !pcl::shape_motif::writeFileAtomic (opt.report_path, report.dump (2) + "\n", &problem))
      return fail (kApp, problem, kExitFailure);
    return kExitOk;
  }
  return runFolder (opt, model);
}
