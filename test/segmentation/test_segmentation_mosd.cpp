// Real data: the box (learn0-24) and cylinder (learn33-44) objects of the mOSD
// learn scenes, segmented with the defaults at the working point (5 mm voxel
// grid, normals r = 1.5 cm). Skipped with a message when the data is absent.
#include <gtest/gtest.h>

#include <pcl_shape_motif/labeled_scene.h>
#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/point_neighbourhoods.h>
#include <pcl_shape_motif/segment_refinement.h>
#include <pcl_shape_motif/voxel_grid.h>

#include <test_utils.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

using namespace pcl::shape_motif;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
std::string
histogram (const std::vector<std::size_t>& counts)
{
  std::map<std::size_t, int> h;
  for (auto c : counts)
    ++h[c];
  std::string s;
  for (const auto& kv : h)
    s += std::to_string (kv.first) + ":" + std::to_string (kv.second) + " ";
  return s;
}

template <typename T>
T
median (std::vector<T> v)
{
  std::sort (v.begin (), v.end ());
  return v.empty () ? T (0) : v[v.size () / 2];
}

/// One categorized mOSD learn object, downsampled to the working point.
struct MosdObject
{
  int scene = 0;
  std::uint32_t id = 0;
  bool is_box = false;
  Cloud::Ptr cloud;
};

/// The box (learn0-24) and cylinder (learn33-44) objects; the mixed scenes
/// learn25-32 carry no category. False (message in \a error) on a bad file.
bool
loadMosdObjects (std::vector<MosdObject>& objects, std::string& error,
                 const Eigen::Vector3f& offset = Eigen::Vector3f::Zero ())
{
  objects.clear ();
  for (int scene = 0; scene <= 44; ++scene)
  {
    if (scene > 24 && scene < 33)
      continue;
    pcl::PointCloud<pcl::PointXYZRGBL> labeled;
    const std::string path = test::mosdDir () + "/learn" + std::to_string (scene) + ".pcd";
    if (!loadLabeledScene (path, labeled, &error))
      return false;
    for (const auto& obj : extractLabeledObjects (labeled))
    {
      Cloud::Ptr raw (new Cloud);
      for (const auto idx : obj.indices)
        raw->push_back (
            pcl::PointXYZ (labeled[idx].x + offset.x (), labeled[idx].y + offset.y (), labeled[idx].z + offset.z ()));
      MosdObject o;
      o.scene = scene;
      o.id = obj.id;
      o.is_box = scene <= 24;
      o.cloud.reset (new Cloud);
      voxelGrid (*raw, nullptr, nullptr, 0.005f, *o.cloud); // the classifier's grid
      objects.push_back (std::move (o));
    }
  }
  return true;
}
} // namespace

TEST (SegmentationMosd, BoxesKeepFacesCansKeepLidAndSide)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  const ObjectSegmentationParameters params; // the defaults under test
  std::vector<std::size_t> box_before, box_after, can_before, can_after, box_literal, can_literal;
  std::vector<double> over_ms, refine_ms;
  std::vector<MosdObject> objects;
  std::string error;
  ASSERT_TRUE (loadMosdObjects (objects, error)) << error;
  for (const auto& obj : objects)
  {
    const auto& cloud = obj.cloud;
    const bool is_box = obj.is_box;
    ObjectSegmentation result;
    ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (cloud, params, result))
        << "scene " << obj.scene << " object " << obj.id;
    over_ms.push_back (result.over_segmentation_ms);
    refine_ms.push_back (result.refinement_ms);
    (is_box ? box_before : can_before).push_back (result.patches.size ());
    (is_box ? box_after : can_after).push_back (result.segments.size ());

    // The paper-literal reading on the same patches, for the record.
    SegmentRefinement<pcl::PointXYZ> literal;
    literal.setInputCloud (cloud);
    literal.setInputNormals (
        pcl::PointCloud<pcl::Normal>::ConstPtr (new pcl::PointCloud<pcl::Normal> (result.normals)));
    literal.setMode (RefinementMode::BORDER_NORMALS);
    SegmentGraph out;
    ASSERT_TRUE (literal.refine (result.patches, out));
    (is_box ? box_literal : can_literal).push_back (out.size ());
  }
  ASSERT_FALSE (box_after.empty ());
  ASSERT_FALSE (can_after.empty ());
  const auto box_ok =
      std::count_if (box_after.begin (), box_after.end (), [] (std::size_t c) { return c >= 2 && c <= 4; });
  const auto can_ok =
      std::count_if (can_after.begin (), can_after.end (), [] (std::size_t c) { return c >= 1 && c <= 3; });
  std::printf (
      "boxes: %zu objects, patches median %zu; segments after refinement (%s, theta %.2f) [count:objects] %s-> "
      "%ld in 2-4\n",
      box_after.size (), median (box_before), refinementModeName (params.refinement.mode),
      params.refinement.merge_threshold, histogram (box_after).c_str (), static_cast<long> (box_ok));
  std::printf ("cans:  %zu objects, patches median %zu; segments after refinement %s-> %ld in 1-3\n", can_after.size (),
               median (can_before), histogram (can_after).c_str (), static_cast<long> (can_ok));
  std::printf ("paper-literal border normals: boxes %s| cans %s\n", histogram (box_literal).c_str (),
               histogram (can_literal).c_str ());
  std::printf ("median over-segmentation %.1f ms, median refinement %.2f ms per object\n", median (over_ms),
               median (refine_ms));
  EXPECT_GE (static_cast<double> (box_ok), 0.8 * static_cast<double> (box_after.size ()));
  EXPECT_GE (static_cast<double> (can_ok), 0.8 * static_cast<double> (can_after.size ()));
}

// The same objects moved by a few millimetres, so that the voxel grid falls
// differently on them: a can should keep its lid and side apart wherever it
// falls. With the crease guard trusting any single flat border point (the
// rule of format-10 and older models), a rim fragment halfway between lid and
// side merges them into one segment for some offsets (and the can goes to
// sack); three flat points merge fewer, the face guard stops some of the
// chains that remain, and flatness relative to the noise (the default) loses
// none of that.
TEST (SegmentationMosd, CansKeepLidAndSideWhereverTheVoxelGridFalls)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  // The default: three flat border points, the face guard and flatness
  // relative to the candidate's noise.
  const ObjectSegmentationParameters params;
  ASSERT_EQ (params.refinement.min_flat_border_points, 3u);
  ASSERT_GT (params.refinement.min_face_alignment, 0.0);
  ASSERT_GT (params.refinement.curvature_noise_factor, 0.0);
  ObjectSegmentationParameters absolute = params; // the rule of format-12 models
  absolute.refinement.curvature_noise_factor = 0.0;
  ObjectSegmentationParameters no_face = absolute; // the rule of format-11 models
  no_face.refinement.min_face_alignment = 0.0;
  ObjectSegmentationParameters any_flat = no_face; // the rule of format-10 and older models
  any_flat.refinement.min_flat_border_points = 1;
  std::size_t cans = 0, one = 0, one_absolute = 0, one_no_face = 0, one_before = 0, boxes_one = 0;
  for (const Eigen::Vector3f offset :
       {Eigen::Vector3f (0.f, 0.f, 0.f), Eigen::Vector3f (0.0017f, 0.0031f, 0.0009f),
        Eigen::Vector3f (0.0041f, 0.0012f, 0.0026f), Eigen::Vector3f (0.0024f, 0.0046f, 0.0038f)})
  {
    std::vector<MosdObject> objects;
    std::string error;
    ASSERT_TRUE (loadMosdObjects (objects, error, offset)) << error;
    for (const auto& obj : objects)
    {
      ObjectSegmentation now, flat_absolute, without_face, before;
      ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (obj.cloud, params, now));
      if (obj.is_box)
      {
        boxes_one += now.segments.size () == 1;
        continue;
      }
      ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (obj.cloud, absolute, flat_absolute));
      ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (obj.cloud, no_face, without_face));
      ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (obj.cloud, any_flat, before));
      ++cans;
      one += now.segments.size () == 1;
      one_absolute += flat_absolute.segments.size () == 1;
      one_no_face += without_face.segments.size () == 1;
      one_before += before.segments.size () == 1;
    }
  }
  std::printf ("cans refined into one segment over 4 voxel-grid offsets: %zu of %zu by default, %zu with the absolute "
               "flatness, %zu with 3 flat border points alone, %zu with any flat point; boxes: %zu\n",
               one, cans, one_absolute, one_no_face, one_before, boxes_one);
  ASSERT_GT (cans, 0u);
  // Measured: 15 of 152 by default and with the absolute flatness, against 19
  // and 23 (side views without a lid are one segment either way); boxes 0.
  EXPECT_LE (one_no_face, one_before - 3);
  EXPECT_LE (one_absolute, one_no_face - 2);
  EXPECT_LE (one, one_absolute);
  EXPECT_LE (static_cast<double> (one), 0.13 * static_cast<double> (cans));
  EXPECT_LE (boxes_one, 2u);
}

// The seeded-growing over-segmentation as the pipeline runs it (neighbourhoods
// of the FPFH radius searched once and shared), on the same objects.
TEST (SegmentationMosd, SeededGrowingOnSharedNeighbourhoods)
{
  SHAPE_MOTIF_REQUIRE_MOSD ();
  ObjectSegmentationParameters params;
  params.method = OverSegmentationMethod::SEEDED_GROWING;
  std::vector<std::size_t> box_before, box_after, can_before, can_after;
  std::vector<double> over_ms;
  std::vector<MosdObject> objects;
  std::string error;
  ASSERT_TRUE (loadMosdObjects (objects, error)) << error;
  for (const auto& obj : objects)
  {
    const auto& cloud = obj.cloud;
    const bool is_box = obj.is_box;
    auto nbh = std::make_shared<PointNeighbourhoods> ();
    ASSERT_TRUE (computePointNeighbourhoods (cloud, 0.03, *nbh));
    const auto t0 = std::chrono::steady_clock::now ();
    auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
    ASSERT_TRUE (computeNormalsFromNeighbourhoods (*cloud, *nbh, params.normal_radius, *normals));
    ObjectSegmentation result;
    ASSERT_TRUE (segmentObjectCandidate<pcl::PointXYZ> (cloud, nullptr, normals, nbh, params, result))
        << "scene " << obj.scene << " object " << obj.id;
    over_ms.push_back (std::chrono::duration<double, std::milli> (std::chrono::steady_clock::now () - t0).count ());
    (is_box ? box_before : can_before).push_back (result.patches.size ());
    (is_box ? box_after : can_after).push_back (result.segments.size ());
  }
  ASSERT_FALSE (box_after.empty ());
  ASSERT_FALSE (can_after.empty ());
  const auto box_ok =
      std::count_if (box_after.begin (), box_after.end (), [] (std::size_t c) { return c >= 2 && c <= 4; });
  const auto can_ok =
      std::count_if (can_after.begin (), can_after.end (), [] (std::size_t c) { return c >= 1 && c <= 3; });
  std::printf ("seeded growing: boxes %zu, patches median %zu, segments %s-> %ld in 2-4; cans %zu, patches median %zu, "
               "segments %s-> %ld in 1-3\n",
               box_after.size (), median (box_before), histogram (box_after).c_str (), static_cast<long> (box_ok),
               can_after.size (), median (can_before), histogram (can_after).c_str (), static_cast<long> (can_ok));
  std::printf ("median normals + seeded growing + graph + refinement (shared lists) %.1f ms per object\n",
               median (over_ms));
  EXPECT_GE (static_cast<double> (box_ok), 0.8 * static_cast<double> (box_after.size ()));
  EXPECT_GE (static_cast<double> (can_ok), 0.8 * static_cast<double> (can_after.size ()));
}
