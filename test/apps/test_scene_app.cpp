// shape_motif_scene end to end: a tiny model (shape_motif_synth +
// shape_motif_train, built once into the build folder), a composed synthetic
// scene (plane + two training objects), mOSD learn scenes, bad usage.

#include "common/run_app.h"
#include "common/temp_dir.h"
#include "test_utils.h"

#include <pcl_shape_motif/dataset.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using pcl::shape_motif::test::fileExists;
using pcl::shape_motif::test::removeTree;
using pcl::shape_motif::test::runForExitCode;

const std::string kWork = SHAPE_MOTIF_SCENE_WORK_DIR;
const std::string kScene = PCL_SHAPE_MOTIF_APP_SCENE;
const std::string kSynth = PCL_SHAPE_MOTIF_APP_SYNTH;
const std::string kTrain = PCL_SHAPE_MOTIF_APP_TRAIN;

double
mtime (const std::string& path)
{
  struct stat st;
  if (::stat (path.c_str (), &st) != 0)
    return -1.0;
  return static_cast<double> (st.st_mtim.tv_sec) + 1e-9 * static_cast<double> (st.st_mtim.tv_nsec);
}

std::vector<nlohmann::json>
parseLines (const std::string& text)
{
  std::vector<nlohmann::json> lines;
  std::stringstream ss (text);
  std::string line;
  while (std::getline (ss, line))
    if (!line.empty ())
      lines.push_back (nlohmann::json::parse (line));
  return lines;
}

/// The tiny model of all tests: box, can, ball, 6 scans each. Built once per
/// build folder (under a file lock, in a private folder, then renamed into
/// place) and rebuilt when the synth or train app changes.
class SceneApp : public ::testing::Test
{
protected:
  static std::string
  datasetDir ()
  {
    return kWork + "/dataset";
  }
  static std::string
  modelPath ()
  {
    return kWork + "/tiny.smh";
  }

  static void
  SetUpTestSuite ()
  {
    ::mkdir (kWork.c_str (), 0755);
    // One builder at a time (ctest -j runs the tests as parallel processes);
    // the others wait and then find the model in place.
    const int lock = ::open ((kWork + "/.lock").c_str (), O_CREAT | O_RDWR, 0644);
    if (lock >= 0)
      ::flock (lock, LOCK_EX);
    buildModel ();
    if (lock >= 0)
      ::close (lock); // releases the lock
  }

  static void
  buildModel ()
  {
    const double apps = std::max (mtime (kSynth), mtime (kTrain));
    if (mtime (modelPath ()) > apps && mtime (datasetDir () + "/index.csv") > apps)
      return;
    const std::string mine = kWork + "/build." + std::to_string (::getpid ());
    removeTree (mine);
    ::mkdir (mine.c_str (), 0755);
    std::string err;
    setup_error_.clear ();
    if (runForExitCode (kSynth,
                        {"--out", mine + "/dataset", "--scans-per-category", "6", "--instances-per-category", "3",
                         "--categories", "box,can,ball", "--threads", "2"},
                        nullptr, &err) != 0)
    {
      setup_error_ = "shape_motif_synth failed: " + err;
      return;
    }
    if (runForExitCode (kTrain, {"--dataset", mine + "/dataset", "--model", mine + "/tiny.smh", "--threads", "2"},
                        nullptr, &err) != 0)
    {
      setup_error_ = "shape_motif_train failed: " + err;
      return;
    }
    // Dataset first, model last: a model newer than the apps implies a dataset.
    removeTree (datasetDir ());
    std::rename ((mine + "/dataset").c_str (), datasetDir ().c_str ());
    std::rename ((mine + "/tiny.smh").c_str (), modelPath ().c_str ());
    removeTree (mine);
  }

  void
  SetUp () override
  {
    ASSERT_TRUE (setup_error_.empty ()) << setup_error_;
    ASSERT_TRUE (fileExists (modelPath ()));
  }

  /// Arguments of shape_motif_scene (an empty path: that option left out).
  static std::vector<std::string>
  scene (const std::string& model, const std::string& scene_path, const std::string& out,
         const std::vector<std::string>& extra = {})
  {
    std::vector<std::string> args;
    if (!model.empty ())
      args.insert (args.end (), {"--model", model});
    if (!scene_path.empty ())
      args.insert (args.end (), {"--scene", scene_path});
    if (!out.empty ())
      args.insert (args.end (), {"--out", out});
    args.insert (args.end (), extra.begin (), extra.end ());
    return args;
  }

  static std::string setup_error_;
};
std::string SceneApp::setup_error_;

/// Row of index.csv: scan file, category, camera-to-world pose, point count.
struct IndexRow
{
  std::string file, category;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  std::size_t points = 0;
  double occluded = 0.0;
};

std::vector<IndexRow>
readIndex (const std::string& dataset)
{
  std::vector<IndexRow> rows;
  std::ifstream in (dataset + "/index.csv");
  std::string line;
  std::getline (in, line); // header
  while (std::getline (in, line))
  {
    std::vector<std::string> f;
    std::stringstream ss (line);
    std::string item;
    while (std::getline (ss, item, ','))
      f.push_back (item);
    if (f.size () < 13)
      continue;
    IndexRow r;
    r.file = f[0];
    r.category = f[1];
    const Eigen::Quaterniond q (std::stod (f[7]), std::stod (f[8]), std::stod (f[9]), std::stod (f[10]));
    r.pose.linear () = q.normalized ().toRotationMatrix ();
    r.pose.translation () = Eigen::Vector3d (std::stod (f[4]), std::stod (f[5]), std::stod (f[6]));
    r.points = std::stoul (f[11]);
    r.occluded = std::stod (f[12]);
    rows.push_back (r);
  }
  return rows;
}

/// Largest unoccluded scan of \a category.
const IndexRow*
pickScan (const std::vector<IndexRow>& rows, const std::string& category)
{
  const IndexRow* best = nullptr;
  for (const auto& r : rows)
    if (r.category == category && r.occluded == 0.0 && (!best || r.points > best->points))
      best = &r;
  return best;
}

/// Composes a scene in the camera frame of the first object's scan: a sampled
/// table plane z = 0 (world) with two training objects moved apart on it,
/// plus some NaN points. Returns the number of finite points.
std::size_t
composeScene (const std::string& dataset, const std::string& cat_a, const std::string& cat_b, const std::string& path,
              std::vector<Eigen::Vector3d>& centroids_cam)
{
  const auto rows = readIndex (dataset);
  const IndexRow* a = pickScan (rows, cat_a);
  const IndexRow* b = pickScan (rows, cat_b);
  if (!a || !b)
    return 0;
  std::vector<std::vector<Eigen::Vector3d>> objects;
  for (const IndexRow* r : {a, b})
  {
    pcl::PointCloud<pcl::PointXYZ> c;
    std::vector<std::uint32_t> labels;
    if (!pcl::shape_motif::loadObjectCloud (dataset + "/" + r->file, c, labels))
      return 0;
    std::vector<Eigen::Vector3d> w;
    for (const auto& p : c)
      w.push_back (r->pose * p.getVector3fMap ().cast<double> ());
    objects.push_back (w);
  }
  // Turn B about the vertical through its centre so that the side its own
  // camera saw faces A's camera: a scan seen from behind would have its
  // normals flipped towards the new viewpoint, which no real scene shows.
  auto azimuth = [] (const IndexRow* r, const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero ();
    for (const auto& p : pts)
      c += p;
    c /= static_cast<double> (pts.size ());
    const Eigen::Vector3d to_cam = r->pose.translation () - c;
    return std::make_pair (std::atan2 (to_cam.y (), to_cam.x ()), c);
  };
  const auto [az_a, centre_a] = azimuth (a, objects[0]);
  const auto [az_b, centre_b] = azimuth (b, objects[1]);
  (void)centre_a;
  const Eigen::AngleAxisd turn (az_a - az_b, Eigen::Vector3d::UnitZ ());
  for (auto& p : objects[1])
    p = centre_b + turn * (p - centre_b);
  // Move A to x <= -0.1 and B to x >= +0.1 (a 20 cm gap), both centred in y.
  Eigen::Vector3d lo (1e9, 1e9, 0), hi (-1e9, -1e9, 0);
  for (std::size_t o = 0; o < 2; ++o)
  {
    double min_x = 1e9, max_x = -1e9, mean_y = 0.0;
    for (const auto& p : objects[o])
    {
      min_x = std::min (min_x, p.x ());
      max_x = std::max (max_x, p.x ());
      mean_y += p.y () / static_cast<double> (objects[o].size ());
    }
    const Eigen::Vector3d shift (o == 0 ? -0.1 - max_x : 0.1 - min_x, -mean_y, 0.0);
    for (auto& p : objects[o])
    {
      p += shift;
      lo = lo.cwiseMin (p);
      hi = hi.cwiseMax (p);
    }
  }
  const Eigen::Isometry3d world_to_cam = a->pose.inverse ();
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::mt19937 rng (7);
  std::uniform_real_distribution<double> jitter (-0.002, 0.002);
  for (double x = lo.x () - 0.3; x <= hi.x () + 0.3; x += 0.005)
    for (double y = lo.y () - 0.3; y <= hi.y () + 0.3; y += 0.005)
    {
      const Eigen::Vector3d p = world_to_cam * Eigen::Vector3d (x, y, jitter (rng));
      cloud.push_back (
          pcl::PointXYZ (static_cast<float> (p.x ()), static_cast<float> (p.y ()), static_cast<float> (p.z ())));
    }
  centroids_cam.clear ();
  for (const auto& o : objects)
  {
    Eigen::Vector3d c = Eigen::Vector3d::Zero ();
    for (const auto& pw : o)
    {
      const Eigen::Vector3d p = world_to_cam * pw;
      c += p;
      cloud.push_back (
          pcl::PointXYZ (static_cast<float> (p.x ()), static_cast<float> (p.y ()), static_cast<float> (p.z ())));
    }
    centroids_cam.push_back (c / static_cast<double> (o.size ()));
  }
  const std::size_t finite = cloud.size ();
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  for (int i = 0; i < 50; ++i)
    cloud.push_back (pcl::PointXYZ (nan, nan, nan));
  cloud.width = static_cast<std::uint32_t> (cloud.size ());
  cloud.height = 1;
  cloud.is_dense = false;
  if (pcl::io::savePCDFileBinary (path, cloud) != 0)
    return 0;
  return finite;
}

/// Loads the app's output: checks the label and rgb fields, returns the cloud.
bool
loadOutput (const std::string& path, pcl::PointCloud<pcl::PointXYZRGBL>& cloud, std::string& problem)
{
  pcl::PCLPointCloud2 blob;
  if (!pcl::shape_motif::checkPcdFile (path, &problem))
    return false;
  if (pcl::io::loadPCDFile (path, blob) != 0)
  {
    problem = "cannot read";
    return false;
  }
  std::set<std::string> fields;
  for (const auto& f : blob.fields)
    fields.insert (f.name);
  for (const char* f : {"x", "y", "z", "rgba", "label"})
    if (!fields.count (f) && !(std::string (f) == "rgba" && fields.count ("rgb")))
    {
      problem = std::string ("no field ") + f;
      return false;
    }
  pcl::fromPCLPointCloud2 (blob, cloud);
  return true;
}

/// Checks every JSON line against the schema and the output cloud's labels.
void
checkCandidates (const std::vector<nlohmann::json>& lines, const pcl::PointCloud<pcl::PointXYZRGBL>& out,
                 const std::vector<std::string>& categories)
{
  std::map<std::uint32_t, std::size_t> expected;
  for (const auto& j : lines)
  {
    ASSERT_TRUE (j.contains ("centroid") && j["centroid"].is_array () && j["centroid"].size () == 3) << j.dump ();
    ASSERT_TRUE (j["points"].is_number_unsigned ()) << j.dump ();
    ASSERT_TRUE (j["label"].is_string ()) << j.dump ();
    ASSERT_TRUE (j["confidence"].is_number ()) << j.dump ();
    ASSERT_TRUE (j["responses"].is_object ()) << j.dump ();
    ASSERT_TRUE (j["accepted"].is_boolean ()) << j.dump ();
    EXPECT_EQ (j["responses"].size (), categories.size ()) << j.dump ();
    for (const auto& c : categories)
      EXPECT_TRUE (j["responses"].contains (c)) << j.dump ();
    EXPECT_GE (j["points"].get<std::size_t> (), 500u);
    const double conf = j["confidence"].get<double> ();
    if (j["accepted"].get<bool> ())
    {
      EXPECT_GE (conf, 0.3) << j.dump ();
      const auto it = std::find (categories.begin (), categories.end (), j["label"].get<std::string> ());
      ASSERT_NE (it, categories.end ()) << j.dump ();
      const auto value = static_cast<std::uint32_t> (it - categories.begin ()) + 1;
      EXPECT_EQ (j["point_label"].get<std::uint32_t> (), value);
      expected[value] += j["points"].get<std::size_t> ();
    }
    else
    {
      EXPECT_EQ (j["label"].get<std::string> (), "background") << j.dump ();
      EXPECT_EQ (j["point_label"].get<std::uint32_t> (), 0u);
      if (j["best"].get<std::string> () != "unknown")
      {
        EXPECT_LT (conf, 0.3) << j.dump ();
      }
    }
  }
  std::map<std::uint32_t, std::size_t> seen;
  for (const auto& p : out)
    if (p.label != 0)
      ++seen[p.label];
  EXPECT_EQ (seen, expected);
}

const std::vector<std::string> kTinyCategories{"ball", "box", "can"}; // sorted folder names

/// \a n points drawn at random on a sphere of \a radius round \a centre.
void
addSphereShell (pcl::PointCloud<pcl::PointXYZ>& cloud, int n, const Eigen::Vector3f& centre, float radius,
                std::mt19937& rng)
{
  std::normal_distribution<float> g (0.0f, 1.0f);
  for (int i = 0; i < n; ++i)
  {
    Eigen::Vector3f d (g (rng), g (rng), g (rng));
    d = centre + d.normalized () * radius;
    cloud.push_back (pcl::PointXYZ (d.x (), d.y (), d.z ()));
  }
}

/// The --out file's `candidate` field: every candidate's points carry its
/// index (as many as its JSON line says), every other point -1 and label 0.
void
expectCandidateField (const std::string& path, const std::vector<nlohmann::json>& lines,
                      const pcl::PointCloud<pcl::PointXYZRGBL>& cloud)
{
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ (pcl::io::loadPCDFile (path, blob), 0);
  const auto field = std::find_if (blob.fields.begin (), blob.fields.end (),
                                   [] (const pcl::PCLPointField& f) { return f.name == "candidate"; });
  ASSERT_NE (field, blob.fields.end ()) << "no candidate field in " << path;
  ASSERT_EQ (field->datatype, pcl::PCLPointField::INT32);
  ASSERT_EQ (blob.width * blob.height, cloud.size ());
  std::map<int, std::size_t> points;
  for (std::size_t i = 0; i < cloud.size (); ++i)
  {
    std::int32_t c = 0;
    std::memcpy (&c, &blob.data[i * blob.point_step + field->offset], sizeof (c));
    ++points[c];
    if (c < 0)
      EXPECT_EQ (cloud[i].label, 0u) << "point " << i;
  }
  for (std::size_t k = 0; k < lines.size (); ++k)
    EXPECT_EQ (points[static_cast<int> (k)], lines[k]["points"].get<std::size_t> ()) << "candidate " << k;
  EXPECT_EQ (points.size (), lines.size () + (points.count (-1) ? 1u : 0u)) << "indices beyond the candidates";
}

TEST_F (SceneApp, Help)
{
  std::string out;
  EXPECT_EQ (runForExitCode (kScene, {"--help"}, &out), 0);
  EXPECT_NE (out.find ("label = category index + 1"), std::string::npos) << out;
}

TEST_F (SceneApp, ComposedSceneTwoObjects)
{
  const std::string scene_path = kWork + "/composed.pcd", out_path = kWork + "/composed_out.pcd";
  std::vector<Eigen::Vector3d> centroids;
  const std::size_t finite = composeScene (datasetDir (), "box", "ball", scene_path, centroids);
  ASSERT_GT (finite, 0u) << "could not compose the scene";
  std::remove (out_path.c_str ());
  std::string out, err;
  ASSERT_EQ (
      runForExitCode (kScene, scene (modelPath (), scene_path, out_path, {"--json", "--threads", "2"}), &out, &err), 0)
      << err;
  const auto lines = parseLines (out);
  ASSERT_GE (lines.size (), 2u) << out << err;

  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  std::string problem;
  ASSERT_TRUE (loadOutput (out_path, cloud, problem)) << problem;
  EXPECT_EQ (cloud.size (), finite); // NaN points dropped, everything else kept
  checkCandidates (lines, cloud, kTinyCategories);
  expectCandidateField (out_path, lines, cloud);

  // Each object is one candidate near its centroid, labeled with its category
  // (both are training scans, so a working pipeline must recognize them).
  const std::vector<std::string> truth{"box", "ball"};
  for (std::size_t o = 0; o < 2; ++o)
  {
    const nlohmann::json* hit = nullptr;
    for (const auto& j : lines)
    {
      const Eigen::Vector3d c (j["centroid"][0].get<double> (), j["centroid"][1].get<double> (),
                               j["centroid"][2].get<double> ());
      if ((c - centroids[o]).norm () < 0.05)
        hit = &j;
    }
    ASSERT_NE (hit, nullptr) << "no candidate at object " << o << "\n" << out;
    EXPECT_EQ ((*hit)["label"].get<std::string> (), truth[o]) << hit->dump ();
    EXPECT_TRUE ((*hit)["accepted"].get<bool> ()) << hit->dump ();
  }

  // Deterministic whatever the thread count.
  std::string out1;
  ASSERT_EQ (
      runForExitCode (
          kScene, scene (modelPath (), scene_path, kWork + "/composed_out1.pcd", {"--json", "--threads", "1"}), &out1),
      0);
  EXPECT_EQ (out1, out);

  // Human-readable mode: one line per candidate.
  std::string text;
  ASSERT_EQ (runForExitCode (kScene, scene (modelPath (), scene_path, kWork + "/composed_out1.pcd", {"--threads", "2"}),
                             &text),
             0);
  EXPECT_EQ (static_cast<std::size_t> (std::count (text.begin (), text.end (), '\n')), lines.size ()) << text;
  EXPECT_NE (text.find ("candidate 0:"), std::string::npos) << text;
}

TEST_F (SceneApp, PlaneOnlySceneHasNoCandidates)
{
  const std::string scene_path = kWork + "/plane_only.pcd", out_path = kWork + "/plane_only_out.pcd";
  pcl::PointCloud<pcl::PointXYZ> plane;
  for (int i = 0; i < 100; ++i)
    for (int k = 0; k < 100; ++k)
      plane.push_back (
          pcl::PointXYZ (0.01f * static_cast<float> (i) - 0.5f, 0.01f * static_cast<float> (k) - 0.5f, 1.0f));
  ASSERT_EQ (pcl::io::savePCDFileBinary (scene_path, plane), 0);
  std::remove (out_path.c_str ());
  std::string out, err;
  EXPECT_EQ (runForExitCode (kScene, scene (modelPath (), scene_path, out_path, {"--json"}), &out, &err), 0) << err;
  EXPECT_TRUE (out.empty ()) << out;
  EXPECT_NE (err.find ("no object candidates"), std::string::npos) << err;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  std::string problem;
  ASSERT_TRUE (loadOutput (out_path, cloud, problem)) << problem;
  EXPECT_EQ (cloud.size (), plane.size ());
}

TEST_F (SceneApp, NoPlaneFoundContinues)
{
  // Two separated balls of points, no plane of 10 % of the points.
  const std::string scene_path = kWork + "/no_plane.pcd", out_path = kWork + "/no_plane_out.pcd";
  pcl::PointCloud<pcl::PointXYZ> blobs;
  std::mt19937 rng (3);
  for (int o = 0; o < 2; ++o)
    addSphereShell (blobs, 1500, Eigen::Vector3f (o ? 0.3f : -0.3f, 0.f, 1.f), 0.08f, rng);
  ASSERT_EQ (pcl::io::savePCDFileBinary (scene_path, blobs), 0);
  std::string out, err;
  ASSERT_EQ (runForExitCode (kScene,
                             scene (modelPath (), scene_path, out_path, {"--json", "--min-plane-fraction", "0.6"}),
                             &out, &err),
             0)
      << err;
  EXPECT_NE (err.find ("no plane found"), std::string::npos) << err;
  const auto lines = parseLines (out);
  EXPECT_EQ (lines.size (), 2u) << out;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  std::string problem;
  ASSERT_TRUE (loadOutput (out_path, cloud, problem)) << problem;
  EXPECT_EQ (cloud.size (), blobs.size ());
  checkCandidates (lines, cloud, kTinyCategories);
}

TEST_F (SceneApp, AClusterOverThePointBudgetIsNoCandidate)
{
  // One blob of 6 000 points with a budget of 5 000: dropped (a wall, a heap),
  // the scene still written, every point in no candidate.
  const std::string scene_path = kWork + "/over_budget.pcd", out_path = kWork + "/over_budget_out.pcd";
  pcl::PointCloud<pcl::PointXYZ> blob;
  std::mt19937 rng (5);
  addSphereShell (blob, 6000, Eigen::Vector3f (0.f, 0.f, 1.f), 0.1f, rng);
  ASSERT_EQ (pcl::io::savePCDFileBinary (scene_path, blob), 0);
  std::string out, err;
  ASSERT_EQ (runForExitCode (
                 kScene, scene (modelPath (), scene_path, out_path, {"--json", "--no-plane", "--max-points", "5000"}),
                 &out, &err),
             0)
      << err;
  EXPECT_TRUE (out.empty ()) << out;
  EXPECT_NE (err.find ("no object candidates"), std::string::npos) << err;
  pcl::PointCloud<pcl::PointXYZRGBL> cloud;
  std::string problem;
  ASSERT_TRUE (loadOutput (out_path, cloud, problem)) << problem;
  EXPECT_EQ (cloud.size (), blob.size ());
  expectCandidateField (out_path, {}, cloud);
}

TEST_F (SceneApp, MosdLearnScenes)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  for (const char* name : {"learn0", "learn35"})
  {
    const std::string scene_path = pcl::shape_motif::test::mosdDir () + "/" + name + ".pcd";
    const std::string out_path = kWork + "/" + name + "_out.pcd";
    std::remove (out_path.c_str ());
    std::string out, err;
    ASSERT_EQ (
        runForExitCode (kScene, scene (modelPath (), scene_path, out_path, {"--json", "--threads", "2"}), &out, &err),
        0)
        << name << err;
    const auto lines = parseLines (out);
    EXPECT_GE (lines.size (), 1u) << name << "\n" << err;
    pcl::PointCloud<pcl::PointXYZ> input;
    std::vector<std::uint32_t> labels;
    ASSERT_TRUE (pcl::shape_motif::loadObjectCloud (scene_path, input, labels));
    pcl::PointCloud<pcl::PointXYZRGBL> cloud;
    std::string problem;
    ASSERT_TRUE (loadOutput (out_path, cloud, problem)) << problem;
    EXPECT_EQ (cloud.size (), input.size ()) << name;
    checkCandidates (lines, cloud, kTinyCategories);
    // The table is removed: most of the scene is grey plane, label 0.
    std::size_t labeled = 0;
    for (const auto& p : cloud)
      labeled += p.label != 0 ? 1 : 0;
    EXPECT_LT (labeled, cloud.size () / 2) << name;
    expectCandidateField (out_path, lines, cloud);

    // --ground-truth: every object of the label field scored; learn0's and
    // learn35's objects of 1 500 points or more are found as their own candidates.
    const std::string report = kWork + "/" + name + "_gt.json";
    std::string gt_out, gt_err;
    ASSERT_EQ (runForExitCode (kScene,
                               scene (modelPath (), scene_path, out_path, {"--ground-truth", "--report", report}),
                               &gt_out, &gt_err),
               0)
        << gt_err;
    EXPECT_NE (gt_out.find ("ground truth: "), std::string::npos) << gt_out;
    std::ifstream in (report);
    const auto j = nlohmann::json::parse (in);
    EXPECT_GE (j.at ("summary").at ("objects").get<int> (), 2) << j.dump ();
    EXPECT_EQ (j.at ("summary").at ("found"), j.at ("summary").at ("objects")) << j.dump ();
    EXPECT_EQ (j.at ("summary").at ("under_segmented").get<int> (), 0) << j.dump ();
    for (const char* stage : {"plane", "candidates", "classification"})
      EXPECT_GE (j.at ("timings_ms").at (stage).get<double> (), 0.0);
  }
}

TEST_F (SceneApp, MosdFolderPerKind)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  // Two scenes of the learn set in a folder of their own, summarized per kind.
  const std::string dir = kWork + "/mosd_folder", out = kWork + "/mosd_folder_out", report = kWork + "/mosd_kinds.json";
  ::mkdir (dir.c_str (), 0755);
  for (const char* name : {"learn5", "learn21"})
  {
    const std::string link = dir + "/" + name + ".pcd";
    std::remove (link.c_str ());
    ASSERT_EQ (::symlink ((pcl::shape_motif::test::mosdDir () + "/" + name + ".pcd").c_str (), link.c_str ()), 0);
  }
  const std::string kinds = std::string (PCL_SHAPE_MOTIF_TEST_DATA_DIR) + "/mosd_learn_kinds.csv";
  std::string text, err;
  ASSERT_EQ (runForExitCode (kScene,
                             {"--model", modelPath (), "--scenes", dir, "--kinds", kinds, "--ground-truth", "--out",
                              out, "--report", report, "--threads", "2"},
                             &text, &err),
             0)
      << err;
  EXPECT_NE (text.find ("per kind"), std::string::npos) << text;
  std::ifstream in (report);
  const auto j = nlohmann::json::parse (in);
  ASSERT_EQ (j.at ("scenes").size (), 2u);
  const auto& box = j.at ("kinds").at ("box");
  EXPECT_EQ (box.at ("scenes"), 1);
  EXPECT_EQ (box.at ("found"), box.at ("objects")) << box.dump ();
  // learn21's three stacked boxes touch: convexity cuts them apart.
  const auto& stacked = j.at ("kinds").at ("stacked_boxes");
  EXPECT_EQ (stacked.at ("under_segmented"), 0) << stacked.dump ();
  EXPECT_EQ (stacked.at ("found"), stacked.at ("objects")) << stacked.dump ();
  struct stat st;
  EXPECT_EQ (::stat ((out + "/learn21.pcd").c_str (), &st), 0);
}

TEST_F (SceneApp, CommittedMosdScenes)
{
  // The four real scenes committed as a fixture (no ../shared needed): every
  // object of 1 500 points or more is found as its own candidate, none split
  // or merged: the pot's and the mug's insides join their outsides, the
  // stacked box seen on both sides of the box on it is one candidate.
  const std::string data = PCL_SHAPE_MOTIF_TEST_DATA_DIR;
  const std::string out = kWork + "/committed_scenes_out", report = kWork + "/committed_scenes.json";
  std::string text, err;
  ASSERT_EQ (runForExitCode (kScene,
                             {"--model", modelPath (), "--scenes", data + "/mosd_scenes", "--kinds",
                              data + "/mosd_learn_kinds.csv", "--ground-truth", "--out", out, "--report", report,
                              "--threads", "2"},
                             &text, &err),
             0)
      << err;
  std::ifstream in (report);
  const auto j = nlohmann::json::parse (in);
  ASSERT_EQ (j.at ("scenes").size (), 4u);
  int objects = 0;
  for (const char* kind : {"box", "stacked_boxes", "cylinder"})
  {
    const auto& k = j.at ("kinds").at (kind);
    objects += k.at ("objects").get<int> ();
    EXPECT_EQ (k.at ("found"), k.at ("objects")) << kind << " " << k.dump ();
    EXPECT_EQ (k.at ("over_segmented"), 0) << kind << " " << k.dump ();
    EXPECT_EQ (k.at ("under_segmented"), 0) << kind << " " << k.dump ();
  }
  EXPECT_EQ (objects, 11) << j.at ("kinds").dump ();
}

TEST_F (SceneApp, GroundTruthNeedsALabelField)
{
  const std::string scene_path = kWork + "/gt_no_labels.pcd";
  pcl::PointCloud<pcl::PointXYZ> blob;
  for (int i = 0; i < 2000; ++i)
    blob.push_back (pcl::PointXYZ (0.001f * static_cast<float> (i % 50), 0.001f * static_cast<float> (i / 50), 1.f));
  ASSERT_EQ (pcl::io::savePCDFileBinary (scene_path, blob), 0);
  std::string out, err;
  EXPECT_EQ (
      runForExitCode (kScene, scene (modelPath (), scene_path, kWork + "/gt_out.pcd", {"--ground-truth"}), &out, &err),
      2);
  EXPECT_NE (err.find ("label"), std::string::npos) << err;
  EXPECT_EQ (runForExitCode (kScene, scene (modelPath (), scene_path, kWork + "/gt_out.pcd", {"--report", "r.json"}),
                             &out, &err),
             2)
      << "--report without --ground-truth";
  EXPECT_EQ (runForExitCode (kScene, scene (modelPath (), scene_path, kWork + "/gt_out.pcd", {"--candidates", "lccp"}),
                             &out, &err),
             2);
  EXPECT_NE (err.find ("--candidates"), std::string::npos) << err;
}

TEST_F (SceneApp, BadUsageExitsTwoWithoutOutput)
{
  const std::string out_path = kWork + "/bad_out.pcd";
  std::vector<Eigen::Vector3d> centroids;
  const std::string good_scene = kWork + "/bad_good_scene.pcd";
  ASSERT_GT (composeScene (datasetDir (), "box", "can", good_scene, centroids), 0u);
  const std::string corrupt_model = kWork + "/corrupt.smh";
  {
    std::ofstream f (corrupt_model);
    f << "this is not a model\n";
  }
  const std::string truncated_model = kWork + "/truncated.smh";
  {
    std::ifstream in (modelPath (), std::ios::binary);
    std::string bytes ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char> ());
    std::ofstream f (truncated_model, std::ios::binary);
    f.write (bytes.data (), static_cast<std::streamsize> (bytes.size () / 2));
  }
  const std::string text_scene = kWork + "/not_a_scene.pcd";
  {
    std::ofstream f (text_scene);
    f << "hello\nFIELDS are green\nthis is not a point cloud\n";
  }
  const std::string no_xyz = kWork + "/no_xyz.pcd";
  {
    std::ofstream f (no_xyz);
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 2\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2\n3 4\n";
  }
  const std::string all_nan = kWork + "/all_nan.pcd";
  {
    std::ofstream f (all_nan);
    f << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\nnan nan nan\nnan nan nan\n";
  }
  struct Case
  {
    std::string what;
    std::vector<std::string> args;
  };
  const std::vector<Case> cases{
      {"missing --model", scene ("", good_scene, out_path)},
      {"missing --scene", scene (modelPath (), "", out_path)},
      {"missing --out", scene (modelPath (), good_scene, "")},
      {"model file missing", scene (kWork + "/no_such_model.smh", good_scene, out_path)},
      {"corrupt model", scene (corrupt_model, good_scene, out_path)},
      {"truncated model", scene (truncated_model, good_scene, out_path)},
      {"scene missing", scene (modelPath (), kWork + "/no_such_scene.pcd", out_path)},
      {"scene not a PCD", scene (modelPath (), text_scene, out_path)},
      {"scene without x/y/z", scene (modelPath (), no_xyz, out_path)},
      {"scene without finite points", scene (modelPath (), all_nan, out_path)},
      {"bad --min-confidence", scene (modelPath (), good_scene, out_path, {"--min-confidence", "1.5"})},
      {"unknown option", scene (modelPath (), good_scene, out_path, {"--frobnicate"})},
  };
  for (const auto& c : cases)
  {
    std::remove (out_path.c_str ());
    std::string err;
    EXPECT_EQ (runForExitCode (kScene, c.args, nullptr, &err), 2) << c.what << ": " << err;
    EXPECT_FALSE (fileExists (out_path)) << c.what;
    // One line naming the problem.
    EXPECT_EQ (std::count (err.begin (), err.end (), '\n'), 1) << c.what << ": " << err;
  }
  // --out in a missing folder: 2, checked before any work, nothing created.
  std::string err;
  EXPECT_EQ (runForExitCode (kScene, scene (modelPath (), good_scene, kWork + "/no_such_dir/out.pcd"), nullptr, &err),
             2)
      << err;
  EXPECT_FALSE (fileExists (kWork + "/no_such_dir"));
  EXPECT_NE (err.find ("no_such_dir"), std::string::npos) << err;
}
} // namespace
