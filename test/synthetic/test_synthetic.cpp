#include <gtest/gtest.h>

#include "common/run_app.h"
#include "common/temp_dir.h"

#include <pcl_shape_motif/synthetic_dataset.h>
#include <pcl_shape_motif/synthetic_scan.h>

#include <pcl/features/normal_3d.h>
#include <pcl/io/pcd_io.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl::shape_motif;
namespace fs = std::filesystem;

namespace
{
constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// A fresh scratch folder per test, removed at the end.
struct Scratch
{
  pcl::shape_motif::test::ScopedTempDir dir{"shape_motif_synth_test_"};
  fs::path path{dir.path};
};

std::string
readBytes (const fs::path& p)
{
  std::ifstream in (p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf ();
  return ss.str ();
}

/// Relative path -> bytes of every regular file below \a dir.
std::map<std::string, std::string>
folderBytes (const fs::path& dir)
{
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator (dir))
    if (e.is_regular_file ())
      out[fs::relative (e.path (), dir).string ()] = readBytes (e.path ());
  return out;
}

std::vector<std::string>
split (const std::string& line, char sep)
{
  std::vector<std::string> parts;
  std::stringstream ss (line);
  std::string p;
  while (std::getline (ss, p, sep))
    parts.push_back (p);
  return parts;
}

bool
allFinite (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  for (const auto& p : cloud)
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      return false;
  return true;
}

/// First instance of \a category whose parameters satisfy \a pred.
template <typename Pred>
int
findInstance (const SyntheticScanGenerator& gen, ShapeCategory category, Pred pred)
{
  for (int i = 0; i < 200; ++i)
    if (pred (gen.getInstance (category, i)))
      return i;
  return -1;
}

/// Exit code of shape_motif_synth run with \a args (output discarded).
int
runSynth (const std::vector<std::string>& args)
{
  return pcl::shape_motif::test::runApp (PCL_SHAPE_MOTIF_APP_SYNTH, args).code;
}

/// Hidden temporaries a run may have left beside its output folder.
int
leftovers (const fs::path& parent)
{
  int n = 0;
  for (const auto& e : fs::directory_iterator (parent))
    if (e.path ().filename ().string ().find (".synth-") != std::string::npos)
      ++n;
  return n;
}
} // namespace

TEST (SyntheticScan, CategoryNames)
{
  ASSERT_EQ (allShapeCategories ().size (), kNumShapeCategories);
  const char* expected[] = {"sack", "can", "box", "teddy", "ball", "amphora", "plate"};
  for (std::size_t i = 0; i < kNumShapeCategories; ++i)
  {
    EXPECT_EQ (shapeCategoryName (allShapeCategories ()[i]), expected[i]);
    ShapeCategory c;
    ASSERT_TRUE (parseShapeCategory (expected[i], c));
    EXPECT_EQ (c, allShapeCategories ()[i]);
  }
  ShapeCategory c;
  EXPECT_FALSE (parseShapeCategory ("mug", c));
  EXPECT_FALSE (parseShapeCategory ("Ball", c));
}

TEST (SyntheticScan, EveryCategoryAtOneMetre)
{
  SyntheticScanGenerator gen;
  gen.setDistanceRange (1.0, 1.0);
  gen.setMaxOcclusion (0.0);
  for (const ShapeCategory c : allShapeCategories ())
    for (int inst = 0; inst < 3; ++inst)
    {
      SyntheticScan scan;
      ASSERT_TRUE (gen.generate ({c, inst, 0}, scan));
      SCOPED_TRACE (scan.instance.description);
      ASSERT_TRUE (scan.cloud);
      EXPECT_GE (scan.cloud->size (), 300u);
      EXPECT_TRUE (allFinite (*scan.cloud));
      EXPECT_EQ (scan.pixels.size (), scan.cloud->size ());
      EXPECT_EQ (scan.occluded_fraction, 0.0);
      EXPECT_GT (scan.instance.extent.minCoeff (), 0.005);
      EXPECT_LT (scan.instance.extent.maxCoeff (), 0.6);
      // Camera frame: everything in front of the camera, within the object's reach of 1 m.
      for (const auto& p : *scan.cloud)
      {
        ASSERT_GT (p.z, 0.5f);
        ASSERT_LT (p.z, 1.5f);
      }
      // The camera is 1 m from the object's centre, above the plane.
      EXPECT_GT (scan.camera_pose.translation ().z (), 0.0);
    }
}

TEST (SyntheticScan, InstancesAndViewsDiffer)
{
  SyntheticScanGenerator gen;
  for (const ShapeCategory c : allShapeCategories ())
  {
    EXPECT_NE (gen.getInstance (c, 0).description, gen.getInstance (c, 1).description);
    EXPECT_EQ (gen.getInstance (c, 3).description, gen.getInstance (c, 3).description);
  }
  SyntheticScan a, b, a2;
  ASSERT_TRUE (gen.generate ({ShapeCategory::BOX, 2, 0}, a));
  ASSERT_TRUE (gen.generate ({ShapeCategory::BOX, 2, 1}, b));
  ASSERT_TRUE (gen.generate ({ShapeCategory::BOX, 2, 0}, a2));
  EXPECT_FALSE (a.camera_pose.isApprox (b.camera_pose));
  ASSERT_EQ (a.cloud->size (), a2.cloud->size ());
  for (std::size_t i = 0; i < a.cloud->size (); ++i)
    ASSERT_EQ ((*a.cloud)[i].getVector3fMap (), (*a2.cloud)[i].getVector3fMap ());
  // Another seed, other instances.
  SyntheticScanGenerator other;
  other.setSeed (2);
  EXPECT_NE (other.getInstance (ShapeCategory::CAN, 0).description,
             gen.getInstance (ShapeCategory::CAN, 0).description);
}

TEST (SyntheticScan, PlaneNoiseFollowsTheModel)
{
  SyntheticScanGenerator gen;
  for (const double d : {1.0, 2.0})
  {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_TRUE (gen.generatePlane (d, 0.0, 7, cloud));
    ASSERT_GT (cloud.size (), 200000u);
    double mean = 0.0;
    for (const auto& p : cloud)
      mean += p.z;
    mean /= cloud.size ();
    double var = 0.0;
    for (const auto& p : cloud)
      var += (p.z - mean) * (p.z - mean);
    const double sd = std::sqrt (var / (cloud.size () - 1));
    const double model = KinectNoiseModel::axialSigma (d, 0.0);
    std::printf ("plane at %.1f m: %zu points, residual std %.5f m, model %.5f m (ratio %.3f)\n", d, cloud.size (), sd,
                 model, sd / model);
    SCOPED_TRACE ("distance " + std::to_string (d) + " std " + std::to_string (sd) + " model " +
                  std::to_string (model));
    EXPECT_NEAR (sd / model, 1.0, 0.2);
    EXPECT_NEAR (mean, d, 0.2 * model);
  }
  // Quantization alone: noise-free depth is exact.
  KinectNoiseModel off;
  off.enabled = false;
  gen.setNoiseModel (off);
  pcl::PointCloud<pcl::PointXYZ> clean;
  ASSERT_TRUE (gen.generatePlane (1.5, 0.0, 7, clean));
  ASSERT_EQ (clean.size (), 640u * 480u);
  for (const auto& p : clean)
    ASSERT_NEAR (p.z, 1.5f, 1e-5f);
}

TEST (SyntheticScan, NoiseModelFormulas)
{
  EXPECT_NEAR (KinectNoiseModel::axialSigma (1.0, 0.0), 0.0012 + 0.0019 * 0.36, 1e-12);
  EXPECT_NEAR (KinectNoiseModel::axialSigma (2.0, 0.0), 0.0012 + 0.0019 * 2.56, 1e-12);
  const double t = 60 * kDeg, g = t / (90 * kDeg - t);
  EXPECT_NEAR (KinectNoiseModel::axialSigma (1.0, t), 0.0012 + 0.0019 * 0.36 + 0.0001 * g * g, 1e-12);
  EXPECT_NEAR (KinectNoiseModel::lateralSigmaPixels (0.0), 0.8, 1e-12);
  EXPECT_NEAR (KinectNoiseModel::lateralSigmaPixels (t), 0.8 + 0.035 * g, 1e-12);
  KinectNoiseModel m;
  // d = f b / z quantized to 1/8 px: at 1 m the depth quantum is 1 / (525 * 0.075) / 8 m.
  EXPECT_NEAR (m.depthStep (1.0, 525.0), 1.0 / (525.0 * 0.075) / 8.0, 1e-12);
}

TEST (SyntheticScan, CorrelatedNoiseIsSmoothBetweenNeighbours)
{
  // A plane at 0.7 m: the per-pixel noise follows the model in both modes, but
  // with correlation neighbouring pixels move together (real Kinect planes are
  // smooth locally), so the depth difference of horizontal neighbours shrinks.
  auto neighbourStats = [] (double correlation, double& sd, double& step_rms) {
    SyntheticScanGenerator gen;
    KinectNoiseModel noise;
    noise.correlation_pixels = correlation;
    noise.disparity_step = 0.0; // no quantization: the noise field alone
    gen.setNoiseModel (noise);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_TRUE (gen.generatePlane (0.7, 0.0, 11, cloud));
    ASSERT_GT (cloud.size (), 300000u);
    // Points come in pixel order, each on its pixel's ray: a horizontal
    // neighbour is the next point when it projects one pixel to the right.
    double mean = 0.0, var = 0.0, d2 = 0.0;
    for (const auto& p : cloud)
      mean += p.z;
    mean /= cloud.size ();
    std::size_t pairs = 0;
    for (std::size_t i = 0; i < cloud.size (); ++i)
    {
      var += (cloud[i].z - mean) * (cloud[i].z - mean);
      auto pixel = [&cloud] (std::size_t k) {
        return std::make_pair (std::lround (525.0 * cloud[k].x / cloud[k].z + 319.5),
                               std::lround (525.0 * cloud[k].y / cloud[k].z + 239.5));
      };
      if (i + 1 < cloud.size () && pixel (i + 1).second == pixel (i).second &&
          pixel (i + 1).first == pixel (i).first + 1)
      {
        d2 += (cloud[i + 1].z - cloud[i].z) * (cloud[i + 1].z - cloud[i].z);
        ++pairs;
      }
    }
    sd = std::sqrt (var / cloud.size ());
    step_rms = std::sqrt (d2 / pairs);
  };
  double sd_white, step_white, sd_corr, step_corr;
  neighbourStats (0.0, sd_white, step_white);
  neighbourStats (KinectNoiseModel ().correlation_pixels, sd_corr, step_corr);
  const double model = KinectNoiseModel::axialSigma (0.7, 0.0);
  std::printf (
      "plane at 0.7 m: std %.5f / %.5f m (model %.5f), neighbour step rms %.5f / %.5f m (white / correlated)\n",
      sd_white, sd_corr, model, step_white, step_corr);
  EXPECT_NEAR (sd_white / model, 1.0, 0.1);
  EXPECT_NEAR (sd_corr / model, 1.0, 0.2);
  EXPECT_NEAR (step_white / (std::sqrt (2.0) * model), 1.0, 0.1);
  EXPECT_LT (step_corr, 0.35 * step_white);
}

TEST (SyntheticScan, ActiveStereoNoiseGrowsWithTheSquareOfTheDepth)
{
  const DepthSensor stereo = activeStereoSensor ();
  SyntheticScanGenerator gen;
  gen.setIntrinsics (stereo.intrinsics);
  KinectNoiseModel noise = stereo.noise;
  noise.disparity_step = 0.0; // the Gaussian part alone
  gen.setNoiseModel (noise);
  double sd[2];
  const double d[2] = {1.0, 2.0};
  for (int k = 0; k < 2; ++k)
  {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_TRUE (gen.generatePlane (d[k], 0.0, 5, cloud));
    ASSERT_GT (cloud.size (), 848u * 470u);
    double mean = 0.0, var = 0.0;
    for (const auto& p : cloud)
      mean += p.z;
    mean /= cloud.size ();
    for (const auto& p : cloud)
      var += (p.z - mean) * (p.z - mean);
    sd[k] = std::sqrt (var / cloud.size ());
    const double model = d[k] * d[k] / (427.0 * 0.05) * 0.08;
    EXPECT_NEAR (noise.sigmaAt (d[k], 0.0, 427.0), model, 1e-12);
    EXPECT_NEAR (sd[k] / model, 1.0, 0.2) << "plane at " << d[k] << " m";
  }
  EXPECT_NEAR (sd[1] / sd[0], 4.0, 0.8);
  DepthSensor s;
  EXPECT_TRUE (depthSensorByName ("active_stereo", s));
  EXPECT_EQ (s.intrinsics.width, 848);
  EXPECT_TRUE (depthSensorByName ("kinect_v1", s));
  EXPECT_EQ (s.intrinsics.width, 640);
  EXPECT_FALSE (depthSensorByName ("lidar", s));
}

TEST (SyntheticScan, SizeAndShapePriorsCoverHouseholdObjects)
{
  SyntheticScanGenerator gen;
  int small_balls = 0, large_balls = 0, open_cans = 0, lying_cans = 0, pails = 0, at_height_limit = 0, wide_squat = 0;
  int lidded_cans = 0;
  for (int inst = 0; inst < 100; ++inst)
  {
    const SyntheticInstance ball = gen.getInstance (ShapeCategory::BALL, inst);
    EXPECT_GE (ball.radius, 0.02);
    EXPECT_LE (ball.radius, 0.15);
    small_balls += ball.radius < 0.045;
    large_balls += ball.radius > 0.09;
    const SyntheticInstance can = gen.getInstance (ShapeCategory::CAN, inst);
    EXPECT_GE (can.radius, 0.03 - 1e-9);
    pails += can.radius > 0.1;
    const bool open = can.description.find (" open") != std::string::npos;
    const bool lying = can.description.find (" lying") != std::string::npos;
    EXPECT_FALSE (open && lying) << can.description;
    open_cans += open;
    // Slip-over lids (tins, pots, pails) on closed cans only, wider than the body.
    const double lid = std::stod (can.description.substr (can.description.find ("lid=") + 4));
    if (lid > 0.0)
    {
      ++lidded_cans;
      EXPECT_FALSE (open) << can.description;
      EXPECT_GE (lid, 0.008) << can.description;
      EXPECT_LE (lid, 0.3 * 0.40 + 1e-9) << can.description;
      // x is radial whether the can stands or lies (it is laid about x).
      const double body_radius = std::stod (can.description.substr (can.description.find ("r=") + 2));
      EXPECT_GE (can.extent.x (), 2.0 * (body_radius + 0.002) - 1e-6) << can.description;
    }
    if (lying)
    {
      ++lying_cans;
      // On its side: its height over the table is its diameter.
      EXPECT_NEAR (can.extent.z (), 2.0 * can.radius, 0.15 * can.radius + 0.006) << can.description;
    }
    else
    {
      // Upright: at most 40 cm tall, the aspect drawn below that limit (no
      // pile-up of wide cans at 40 cm); wide ones are mostly pots and tins.
      EXPECT_LE (can.extent.z (), 0.40 + 1e-9) << can.description;
      at_height_limit += can.extent.z () > 0.395;
      wide_squat += can.radius > 0.08 && can.extent.z () < 2.0 * can.radius;
    }
  }
  std::printf ("of 100 instances: balls r < 4.5 cm %d, r > 9 cm %d; cans open %d, lying %d, lidded %d, r > 10 cm %d, "
               "upright at 40 cm %d, upright r > 8 cm and squat %d\n",
               small_balls, large_balls, open_cans, lying_cans, lidded_cans, pails, at_height_limit, wide_squat);
  EXPECT_GE (small_balls, 35);
  EXPECT_GE (large_balls, 15);
  EXPECT_GE (open_cans, 15);
  EXPECT_GE (lying_cans, 5);
  EXPECT_GE (lidded_cans, 12);
  EXPECT_GE (pails, 10);
  EXPECT_LE (at_height_limit, 2);
  EXPECT_GE (wide_squat, 24); // 27 (20 with the clamp, which left 9 at 40 cm)
}

TEST (SyntheticScan, OpenCanShowsItsInside)
{
  // Seen from high above, an open container shows its floor: points well
  // below the rim inside the wall. A closed can shows only its lid up there.
  SyntheticScanGenerator gen;
  gen.setMaxOcclusion (0.0);
  gen.setElevationRange (80 * kDeg, 85 * kDeg);
  int checked = 0;
  for (int inst = 0; inst < 40 && checked < 2; ++inst)
  {
    const SyntheticInstance info = gen.getInstance (ShapeCategory::CAN, inst);
    if (info.description.find (" open") == std::string::npos || info.extent.z () < 0.06)
      continue;
    SyntheticScan scan;
    ASSERT_TRUE (gen.generate ({ShapeCategory::CAN, inst, 0}, scan));
    std::size_t deep = 0;
    for (const auto& p : *scan.cloud)
    {
      const Eigen::Vector3d w = scan.camera_pose * p.getVector3fMap ().cast<double> ();
      deep += w.z () < 0.5 * info.extent.z ();
    }
    EXPECT_GT (deep, scan.cloud->size () / 10) << info.description;
    ++checked;
  }
  EXPECT_EQ (checked, 2);
}

/// Independent per-pixel noise: the radius fits check the geometry; a
/// correlated field bends a small surface as a whole (its own tests above).
KinectNoiseModel
whiteNoise ()
{
  KinectNoiseModel noise;
  noise.correlation_pixels = 0.0;
  return noise;
}

TEST (SyntheticScan, BallRadiusBySphereFit)
{
  SyntheticScanGenerator gen;
  gen.setNoiseModel (whiteNoise ());
  gen.setMaxOcclusion (0.0);
  gen.setDistanceRange (0.8, 1.2);
  for (int inst = 0; inst < 3; ++inst)
  {
    SyntheticScan scan;
    ASSERT_TRUE (gen.generate ({ShapeCategory::BALL, inst, 0}, scan));
    const double r = scan.instance.radius;
    pcl::SACSegmentation<pcl::PointXYZ> seg;
    seg.setModelType (pcl::SACMODEL_SPHERE);
    seg.setMethodType (pcl::SAC_RANSAC);
    seg.setDistanceThreshold (0.004);
    seg.setMaxIterations (2000);
    seg.setRadiusLimits (0.02, 0.3);
    seg.setInputCloud (scan.cloud);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeff;
    seg.segment (inliers, coeff);
    ASSERT_EQ (coeff.values.size (), 4u);
    std::printf ("%s: %zu points, fitted sphere radius %.4f (ratio %.3f)\n", scan.instance.description.c_str (),
                 scan.cloud->size (), coeff.values[3], coeff.values[3] / r);
    SCOPED_TRACE (scan.instance.description + " fitted " + std::to_string (coeff.values[3]));
    EXPECT_GT (inliers.indices.size (), scan.cloud->size () / 2);
    // A few percent, plus the ~2 mm depth noise relative to the radius (small balls).
    EXPECT_NEAR (coeff.values[3] / r, 1.0, 0.03 + 0.002 / r);
  }
}

TEST (SyntheticScan, CanRadiusByCylinderFit)
{
  SyntheticScanGenerator gen;
  gen.setNoiseModel (whiteNoise ());
  gen.setMaxOcclusion (0.0);
  gen.setDistanceRange (0.7, 0.9);
  gen.setElevationRange (15 * kDeg, 35 * kDeg);
  int tested = 0;
  for (int inst = 0; inst < 60 && tested < 2; ++inst)
  {
    const SyntheticInstance info = gen.getInstance (ShapeCategory::CAN, inst);
    // Cans with a side tall enough to fit a cylinder to.
    // Closed upright cans with a side tall enough to fit a cylinder to (an
    // open pot shows two walls, a lying can no upright side).
    if (info.extent.z () < 2.0 * info.radius || info.description.find (" open") != std::string::npos ||
        info.description.find (" lying") != std::string::npos)
      continue;
    ++tested;
    SyntheticScan scan;
    ASSERT_TRUE (gen.generate ({ShapeCategory::CAN, inst, 0}, scan));
    pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal>);
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud (scan.cloud);
    ne.setSearchMethod (pcl::search::KdTree<pcl::PointXYZ>::Ptr (new pcl::search::KdTree<pcl::PointXYZ>));
    ne.setKSearch (30);
    ne.compute (*normals);
    pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
    seg.setModelType (pcl::SACMODEL_CYLINDER);
    seg.setMethodType (pcl::SAC_RANSAC);
    seg.setNormalDistanceWeight (0.1);
    seg.setDistanceThreshold (0.005);
    seg.setMaxIterations (3000);
    seg.setRadiusLimits (0.01, 0.2);
    seg.setInputCloud (scan.cloud);
    seg.setInputNormals (normals);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeff;
    seg.segment (inliers, coeff);
    ASSERT_EQ (coeff.values.size (), 7u);
    std::printf ("%s (mean radius %.4f): %zu points, fitted cylinder radius %.4f (ratio %.3f)\n",
                 info.description.c_str (), info.radius, scan.cloud->size (), coeff.values[6],
                 coeff.values[6] / info.radius);
    SCOPED_TRACE (info.description + " fitted " + std::to_string (coeff.values[6]));
    EXPECT_NEAR (coeff.values[6] / info.radius, 1.0, 0.03 + 0.002 / info.radius);
  }
  EXPECT_EQ (tested, 2);
}

TEST (SyntheticScan, AViewThatShowsNothingIsDrawnAgain)
{
  // Seed 2, teddy 12, view 2: the first draw put the teddy behind its
  // occluder and in its projector shadow (0 points), which failed training.
  SyntheticScanGenerator gen;
  gen.setSeed (2);
  SyntheticScan scan;
  ASSERT_TRUE (gen.generate ({ShapeCategory::TEDDY, 12, 2}, scan));
  EXPECT_GE (scan.cloud->size (), 50u);
  SyntheticScan again;
  ASSERT_TRUE (gen.generate ({ShapeCategory::TEDDY, 12, 2}, again));
  EXPECT_EQ (again.cloud->size (), scan.cloud->size ());
  EXPECT_TRUE (again.camera_pose.isApprox (scan.camera_pose));
}

TEST (SyntheticScan, OccluderHidesUpToTheLimit)
{
  SyntheticScanGenerator free_view, occluded;
  free_view.setMaxOcclusion (0.0);
  occluded.setMaxOcclusion (0.6);
  int seen = 0;
  for (int view = 0; view < 12; ++view)
  {
    SyntheticScan a, b;
    ASSERT_TRUE (free_view.generate ({ShapeCategory::BOX, 1, view}, a));
    ASSERT_TRUE (occluded.generate ({ShapeCategory::BOX, 1, view}, b));
    // The occluder setting never moves the camera.
    EXPECT_TRUE (a.camera_pose.isApprox (b.camera_pose));
    EXPECT_LE (b.occluded_fraction, 0.6 + 0.02);
    if (b.occluded_fraction > 0.05)
    {
      ++seen;
      EXPECT_LT (b.cloud->size (), a.cloud->size ());
    }
  }
  EXPECT_GT (seen, 0);
}

TEST (SyntheticScan, ImageBorderCutsOneSideOfTheObject)
{
  SyntheticScanGenerator whole, cut;
  cut.setMaxBorderCut (0.5);
  int cut_views = 0;
  for (int view = 0; view < 16; ++view)
  {
    SyntheticScan a, b;
    ASSERT_TRUE (whole.generate ({ShapeCategory::CAN, 2, view}, a));
    ASSERT_TRUE (cut.generate ({ShapeCategory::CAN, 2, view}, b));
    EXPECT_EQ (a.border_cut, 0.0);
    // The border never moves the camera, and a view it does not cut is the
    // view of before, point for point.
    EXPECT_TRUE (a.camera_pose.isApprox (b.camera_pose));
    EXPECT_LE (b.border_cut, 0.5);
    if (b.border_cut == 0.0)
    {
      EXPECT_EQ (a.pixels, b.pixels);
      continue;
    }
    ++cut_views;
    EXPECT_LT (b.cloud->size (), a.cloud->size ());
    // The kept points are the uncut view's, in order: pixels outside the
    // image, not a new rendering. One side of the pixel box moves in by the
    // cut share; the opposite side stays.
    std::size_t j = 0;
    for (std::size_t i = 0; i < a.pixels.size () && j < b.pixels.size (); ++i)
      if (a.pixels[i] == b.pixels[j])
      {
        EXPECT_EQ (a.cloud->points[i].z, b.cloud->points[j].z);
        ++j;
      }
    EXPECT_EQ (j, b.pixels.size ()) << "view " << view;
    auto box = [] (const SyntheticScan& s) {
      int u0 = 1 << 20, u1 = -1, v0 = 1 << 20, v1 = -1;
      for (const auto& p : s.pixels)
      {
        u0 = std::min (u0, int (p.first));
        u1 = std::max (u1, int (p.first));
        v0 = std::min (v0, int (p.second));
        v1 = std::max (v1, int (p.second));
      }
      return std::array<int, 4>{u0, u1, v0, v1};
    };
    const auto wa = box (a), wb = box (b);
    int cut_sides = 0;
    for (int k = 0; k < 4; ++k)
    {
      const int span = k < 2 ? wa[1] - wa[0] : wa[3] - wa[2];
      const int opposite = k ^ 1;
      if (std::abs (std::abs (wb[k] - wa[k]) - b.border_cut * span) <= 2.0 && wb[opposite] == wa[opposite])
        ++cut_sides;
    }
    EXPECT_GE (cut_sides, 1) << "view " << view;
  }
  EXPECT_GE (cut_views, 4);
  EXPECT_LE (cut_views, 12);
  SyntheticScan scan;
  cut.setMaxBorderCut (0.95);
  EXPECT_FALSE (cut.generate ({ShapeCategory::CAN, 2, 0}, scan));
  cut.setMaxBorderCut (-0.1);
  EXPECT_FALSE (cut.generate ({ShapeCategory::CAN, 2, 0}, scan));
}

TEST (SyntheticScan, RejectsBadSettings)
{
  SyntheticScanGenerator gen;
  SyntheticScan scan;
  EXPECT_FALSE (gen.generate ({ShapeCategory::BALL, -1, 0}, scan));
  ASSERT_TRUE (scan.cloud);
  EXPECT_TRUE (scan.cloud->empty ());
  gen.setDistanceRange (1.0, 0.5);
  EXPECT_FALSE (gen.generate ({ShapeCategory::BALL, 0, 0}, scan));
  EXPECT_TRUE (scan.cloud->empty ());
  gen.setDistanceRange (0.6, 1.5);
  gen.setMaxOcclusion (1.0);
  EXPECT_FALSE (gen.generate ({ShapeCategory::BALL, 0, 0}, scan));
  pcl::PointCloud<pcl::PointXYZ> plane;
  gen.setMaxOcclusion (0.3);
  EXPECT_FALSE (gen.generatePlane (-1.0, 0.0, 1, plane));
  EXPECT_TRUE (plane.empty ());
}

TEST (SyntheticScan, UnknownCandidatesOfEveryKind)
{
  SyntheticScanGenerator gen;
  std::map<std::string, int> names;
  for (const UnknownKind kind : allUnknownKinds ())
  {
    const std::string name = unknownKindName (kind);
    ++names[name];
    for (int instance = 0; instance < 2; ++instance)
    {
      pcl::PointCloud<pcl::PointXYZ> a, b;
      std::string what;
      ASSERT_TRUE (gen.generateUnknown (kind, instance, a, &what)) << name;
      EXPECT_GT (a.size (), 100u) << name << " " << what;
      EXPECT_FALSE (what.empty ());
      Eigen::Vector3f lo = Eigen::Vector3f::Constant (1e9f), hi = -lo;
      for (const auto& p : a)
      {
        ASSERT_TRUE (std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z)) << name;
        EXPECT_GT (p.z, 0.3f) << name << ": in front of the camera";
        lo = lo.cwiseMin (p.getVector3fMap ());
        hi = hi.cwiseMax (p.getVector3fMap ());
      }
      const float size = (hi - lo).maxCoeff ();
      // Walls start at 10 cm, noise blobs at 2 cm std; the rest are larger than any object.
      if (kind == UnknownKind::ROOM_CORNER || kind == UnknownKind::DOME || kind == UnknownKind::TABLE_EDGE)
        EXPECT_GT (size, 0.5f) << name << " " << what;
      if (kind == UnknownKind::ROD)
        EXPECT_GT (size, 0.2f) << name << " " << what;
      ASSERT_TRUE (gen.generateUnknown (kind, instance, b));
      ASSERT_EQ (a.size (), b.size ()) << name << ": same (seed, kind, instance), same candidate";
      for (std::size_t i = 0; i < a.size (); ++i)
        ASSERT_EQ (a[i].getVector3fMap (), b[i].getVector3fMap ());
    }
  }
  EXPECT_EQ (names.size (), allUnknownKinds ().size ());
  EXPECT_EQ (names.count ("invalid"), 0u);
  pcl::PointCloud<pcl::PointXYZ> c;
  EXPECT_FALSE (gen.generateUnknown (UnknownKind::WALL, -1, c));
  EXPECT_TRUE (c.empty ());
}

TEST (SyntheticDataset, WritesUnknownCandidates)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.unknown_per_kind = 2;
  opt.output_dir = (s.path / "unknown").string ();
  std::string error;
  SyntheticDatasetSummary summary;
  ASSERT_EQ (writeSyntheticDataset (opt, error, &summary), SyntheticDatasetStatus::OK) << error;
  EXPECT_EQ (summary.scans, 2 * allUnknownKinds ().size ());
  EXPECT_TRUE (summary.categories.empty ());
  ASSERT_EQ (summary.names.size (), allUnknownKinds ().size ());
  for (const UnknownKind kind : allUnknownKinds ())
    for (int i = 0; i < 2; ++i)
    {
      char file[64];
      std::snprintf (file, sizeof (file), "%s_%03d.pcd", unknownKindName (kind).c_str (), i);
      EXPECT_TRUE (fs::exists (s.path / "unknown" / unknownKindName (kind) / file)) << file;
    }
  std::ifstream in (s.path / "unknown" / "index.csv");
  std::string line;
  std::getline (in, line);
  EXPECT_EQ (line, "file,kind,instance,points,sensor,description");
  int rows = 0;
  while (std::getline (in, line))
    ++rows;
  EXPECT_EQ (rows, static_cast<int> (2 * allUnknownKinds ().size ()));
  // Replaceable like a dataset; bad counts and a preview are refused.
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  opt.unknown_per_kind = -1;
  EXPECT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::BAD_INPUT);
  opt.unknown_per_kind = 1;
  opt.preview_png = (s.path / "p.png").string ();
  EXPECT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::BAD_INPUT);
}

TEST (SyntheticDataset, RejectsBadViewingAndNoiseOptions)
{
  Scratch s;
  std::string error;
  auto attempt = [&] (const std::function<void (SyntheticDatasetOptions&)>& change) {
    SyntheticDatasetOptions opt;
    opt.scans_per_category = 1;
    opt.output_dir = (s.path / "bad").string ();
    change (opt);
    return writeSyntheticDataset (opt, error);
  };
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.min_distance = 0.0; }), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.max_distance = 0.5; }), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.max_elevation = 1.6; }), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.noise.correlation_pixels = -1.0; }),
             SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.noise.white_fraction = 1.5; }),
             SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_EQ (attempt ([] (SyntheticDatasetOptions& o) { o.border_cut = 0.95; }), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_FALSE (fs::exists (s.path / "bad"));
  // A good run records the viewing and noise settings in the manifest.
  ASSERT_EQ (attempt ([] (SyntheticDatasetOptions& o) {
               o.categories = {ShapeCategory::BALL};
               o.min_distance = 0.5;
               o.noise.correlation_pixels = 3.0;
               o.border_cut = 0.25;
             }),
             SyntheticDatasetStatus::OK)
      << error;
  std::ifstream in (s.path / "bad" / kSyntheticManifestName);
  const std::string manifest ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char> ());
  EXPECT_NE (manifest.find ("correlation_pixels=3"), std::string::npos) << manifest;
  EXPECT_NE (manifest.find ("distance=0.5,1.5"), std::string::npos) << manifest;
  EXPECT_NE (manifest.find ("border_cut=0.25"), std::string::npos) << manifest;
}

TEST (SyntheticDataset, SensorsMixedPerScanAndRecorded)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.scans_per_category = 6;
  opt.instances_per_category = 3;
  opt.categories = {ShapeCategory::BOX, ShapeCategory::CAN};
  opt.sensors = {"kinect_v1", "active_stereo"};
  std::string error;
  opt.threads = 1;
  opt.output_dir = (s.path / "one").string ();
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  opt.threads = 2;
  opt.output_dir = (s.path / "two").string ();
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  EXPECT_TRUE (folderBytes (s.path / "one") == folderBytes (s.path / "two"));
  std::ifstream in (s.path / "one" / "index.csv");
  std::string line;
  std::getline (in, line);
  std::map<std::string, int> used;
  while (std::getline (in, line))
  {
    // Column 14 (sensor) precedes the quoted description.
    const std::string before = line.substr (0, line.find (",\""));
    ++used[before.substr (before.find_last_of (',') + 1)];
  }
  EXPECT_GT (used["kinect_v1"], 0);
  EXPECT_GT (used["active_stereo"], 0);
  EXPECT_EQ (used["kinect_v1"] + used["active_stereo"], 12);
  opt.sensors = {"kinect_v1", "sonar"};
  opt.output_dir = (s.path / "bad").string ();
  EXPECT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_NE (error.find ("sonar"), std::string::npos) << error;
  EXPECT_FALSE (fs::exists (s.path / "bad"));
}

TEST (SyntheticDataset, DeterministicWhateverTheThreads)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.scans_per_category = 3;
  opt.instances_per_category = 2;
  std::string error;
  opt.threads = 1;
  opt.output_dir = (s.path / "one").string ();
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  opt.threads = 2;
  opt.output_dir = (s.path / "two").string ();
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  const auto one = folderBytes (s.path / "one"), two = folderBytes (s.path / "two");
  EXPECT_EQ (one.size (), 7u * 3u + 2u);
  EXPECT_TRUE (one == two);
  opt.seed = 2;
  opt.output_dir = (s.path / "three").string ();
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  EXPECT_NE (folderBytes (s.path / "three").at ("index.csv"), one.at ("index.csv"));
  EXPECT_EQ (leftovers (s.path), 0);
}

TEST (SyntheticDataset, IndexColumnsMatchTheFiles)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.scans_per_category = 5;
  opt.instances_per_category = 2;
  opt.categories = {ShapeCategory::PLATE, ShapeCategory::CAN};
  opt.occlusion = 0.5;
  opt.output_dir = (s.path / "data").string ();
  opt.preview_png = (s.path / "preview.png").string ();
  std::string error;
  SyntheticDatasetSummary summary;
  ASSERT_EQ (writeSyntheticDataset (opt, error, &summary), SyntheticDatasetStatus::OK) << error;
  EXPECT_EQ (summary.scans, 10u);
  EXPECT_TRUE (isSyntheticDataset (opt.output_dir));

  std::ifstream in (s.path / "data" / "index.csv");
  std::string line;
  ASSERT_TRUE (std::getline (in, line));
  EXPECT_EQ (line, kSyntheticIndexHeader);
  const std::vector<std::string> header = split (line, ',');
  ASSERT_EQ (header.size (), 15u);
  EXPECT_EQ (header[0], "file");
  EXPECT_EQ (header[1], "category");
  EXPECT_EQ (header[2], "instance");
  EXPECT_EQ (header[3], "view");
  EXPECT_EQ (header[11], "visible_points");
  EXPECT_EQ (header[12], "occluded_fraction");
  EXPECT_EQ (header[13], "sensor");
  EXPECT_EQ (header[14], "description");
  SyntheticScanGenerator gen;
  gen.setSeed (opt.seed);
  int rows = 0;
  while (std::getline (in, line))
  {
    const std::vector<std::string> f = split (line, ',');
    ASSERT_EQ (f.size (), 15u) << line;
    EXPECT_EQ (f[13], "kinect_v1");
    const int scan_in_category = rows % 5;
    const SyntheticScanId id = syntheticScanId (opt.categories[rows / 5], scan_in_category, 2);
    EXPECT_EQ (f[0], syntheticScanPath (id));
    EXPECT_EQ (f[1], shapeCategoryName (id.category));
    EXPECT_EQ (std::stoi (f[2]), id.instance);
    EXPECT_EQ (std::stoi (f[3]), id.view);
    EXPECT_EQ (f[0], f[1] + "/" + f[1] + "_" + f[2] + "_" + f[3] + ".pcd");
    // The instance's shape parameters, quoted.
    EXPECT_EQ (f[14], "\"" + gen.getInstance (id.category, id.instance).description + "\"");
    const double qn =
        std::hypot (std::hypot (std::stod (f[7]), std::stod (f[8])), std::hypot (std::stod (f[9]), std::stod (f[10])));
    EXPECT_NEAR (qn, 1.0, 1e-5);
    EXPECT_GE (std::stod (f[7]), 0.0);
    const double dist = std::sqrt (std::pow (std::stod (f[4]), 2) + std::pow (std::stod (f[5]), 2));
    EXPECT_GT (std::stod (f[6]), 0.0); // above the plane
    EXPECT_LT (dist, 3.0);
    const double occ = std::stod (f[12]);
    EXPECT_GE (occ, 0.0);
    EXPECT_LE (occ, 0.5 + 0.02);
    pcl::PointCloud<pcl::PointXYZ> cloud;
    ASSERT_EQ (pcl::io::loadPCDFile ((s.path / "data" / f[0]).string (), cloud), 0);
    EXPECT_EQ (cloud.size (), static_cast<std::size_t> (std::stoul (f[11])));
    EXPECT_EQ (summary.points[rows / 5][scan_in_category], cloud.size ());
    EXPECT_TRUE (allFinite (cloud));
    ++rows;
  }
  EXPECT_EQ (rows, 10);

  // Preview: a valid PNG of 2 rows x 5 thumbnails (96 px, 2 px gaps, 104 px labels).
  const std::string png = readBytes (opt.preview_png);
  ASSERT_GT (png.size (), 33u);
  EXPECT_EQ (png.substr (0, 8), std::string ("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&png] (std::size_t at) {
    return (static_cast<std::uint32_t> (static_cast<unsigned char> (png[at])) << 24) |
           (static_cast<std::uint32_t> (static_cast<unsigned char> (png[at + 1])) << 16) |
           (static_cast<std::uint32_t> (static_cast<unsigned char> (png[at + 2])) << 8) |
           static_cast<std::uint32_t> (static_cast<unsigned char> (png[at + 3]));
  };
  EXPECT_EQ (png.substr (12, 4), "IHDR");
  const std::uint32_t w = be32 (16), h = be32 (20);
  EXPECT_EQ (w, 104u + 5u * 98u + 2u);
  EXPECT_EQ (h, 2u * 98u + 2u);
  // IDAT inflates to one filter byte plus RGB per row.
  const std::size_t idat = 8 + 25;
  ASSERT_EQ (png.substr (idat + 4, 4), "IDAT");
  const std::uint32_t len = be32 (idat);
  std::vector<Bytef> raw ((w * 3 + 1) * h + 16);
  uLongf raw_len = raw.size ();
  ASSERT_EQ (::uncompress (raw.data (), &raw_len, reinterpret_cast<const Bytef*> (png.data () + idat + 8), len), Z_OK);
  EXPECT_EQ (raw_len, (w * 3 + 1) * h);
}

TEST (SyntheticDataset, ReplacesOnlyItsOwnDatasets)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.scans_per_category = 1;
  opt.instances_per_category = 1;
  opt.categories = {ShapeCategory::BOX};
  opt.output_dir = (s.path / "data").string ();
  std::string error;
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  // A second run over its own dataset replaces it.
  opt.categories = {ShapeCategory::BALL};
  ASSERT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  EXPECT_TRUE (fs::exists (s.path / "data" / "ball" / "ball_0_0.pcd"));
  EXPECT_FALSE (fs::exists (s.path / "data" / "box"));
  EXPECT_EQ (leftovers (s.path), 0);
  // A folder with other files is never touched.
  fs::create_directory (s.path / "mine");
  std::ofstream (s.path / "mine" / "notes.txt") << "keep me";
  opt.output_dir = (s.path / "mine").string ();
  EXPECT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::BAD_INPUT);
  EXPECT_NE (error.find ("refusing"), std::string::npos) << error;
  EXPECT_EQ (readBytes (s.path / "mine" / "notes.txt"), "keep me");
  EXPECT_EQ (fs::directory_iterator (s.path / "mine") == fs::directory_iterator (), false);
  EXPECT_EQ (leftovers (s.path), 0);
  // An empty folder is fine.
  fs::create_directory (s.path / "empty");
  opt.output_dir = (s.path / "empty").string ();
  EXPECT_EQ (writeSyntheticDataset (opt, error), SyntheticDatasetStatus::OK) << error;
  EXPECT_TRUE (isSyntheticDataset (opt.output_dir));
}

TEST (SyntheticDataset, CancelLeavesNothing)
{
  Scratch s;
  SyntheticDatasetOptions opt;
  opt.scans_per_category = 4;
  opt.instances_per_category = 2;
  opt.categories = {ShapeCategory::CAN};
  opt.threads = 1;
  opt.output_dir = (s.path / "data").string ();
  std::string error;
  const auto status =
      writeSyntheticDataset (opt, error, nullptr, [] (std::size_t done, std::size_t) { return done < 2; });
  EXPECT_EQ (status, SyntheticDatasetStatus::FAILURE);
  EXPECT_FALSE (fs::exists (s.path / "data"));
  EXPECT_EQ (leftovers (s.path), 0);
}

TEST (SyntheticApp, ExitCodesAndNothingHalfWritten)
{
  if (std::string (PCL_SHAPE_MOTIF_APP_SYNTH).empty ())
    GTEST_SKIP () << "shape_motif_synth is not built (PCL_SHAPE_MOTIF_BUILD_APPS=OFF)";
  Scratch s;
  const fs::path out = s.path / "data";
  const std::string o = out.string ();
  EXPECT_EQ (runSynth ({"--help"}), 0);
  EXPECT_EQ (runSynth ({}), 2); // no --out
  EXPECT_EQ (runSynth ({"--out", o, "--categories", "ball,mug"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--scans-per-category", "0"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--instances-per-category", "0"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--occlusion", "1.5"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--border-cut", "1"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--bogus"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--scans-per-category", "many"}), 2);
  EXPECT_EQ (runSynth ({"--out", o, "--categories", "ball,ball"}), 2);
  EXPECT_FALSE (fs::exists (out));
  // Unwritable: the "parent folder" is a regular file.
  std::ofstream (s.path / "file") << "x";
  EXPECT_EQ (runSynth ({"--out", (s.path / "file" / "data").string (), "--scans-per-category", "1"}), 2);
  EXPECT_EQ (readBytes (s.path / "file"), "x");
  EXPECT_EQ (runSynth ({"--out", (s.path / "file").string (), "--scans-per-category", "1"}), 2);
  EXPECT_EQ (
      runSynth ({"--out", o, "--scans-per-category", "1", "--preview", (s.path / "nofolder" / "p.png").string ()}), 2);
  EXPECT_FALSE (fs::exists (out));
  EXPECT_EQ (leftovers (s.path), 0);
  // A good run, and a rerun over its own output.
  const std::vector<std::string> good{
      "--out",     o,  "--scans-per-category", "2", "--instances-per-category", "1", "--categories", "can,plate",
      "--threads", "2"};
  EXPECT_EQ (runSynth (good), 0);
  EXPECT_TRUE (fs::exists (out / "index.csv"));
  EXPECT_TRUE (fs::exists (out / "can" / "can_0_1.pcd"));
  EXPECT_TRUE (fs::exists (out / "plate" / "plate_0_0.pcd"));
  const auto first = folderBytes (out);
  EXPECT_EQ (runSynth (good), 0);
  EXPECT_TRUE (first == folderBytes (out));
  EXPECT_EQ (leftovers (s.path), 0);
}
