// shape_motif_segment_demo: over-segmentation + segment graph + SegmentRefinement
// (paper Alg. 1) on one object candidate, printing the segments before and
// after refinement and the timing.
//   shape_motif_segment_demo                 a generated synthetic box scan (embedded)
//   shape_motif_segment_demo object.pcd      an object candidate from a PCD file
//   shape_motif_segment_demo --mosd DIR      segment-count distributions over the
//                                            mOSD learn boxes (0-24) and cans (33-44)
// Exit codes: 0 ok, 2 bad usage or bad input, 1 other failure.

#include "common/app_util.h"
#include "common/stats.h"
#include "segmentation/segment_refinement.h"

#include <pcl_shape_motif/labeled_scene.h>
#include <pcl_shape_motif/object_segmentation.h>
#include <pcl_shape_motif/over_segmentation.h>
#include <pcl_shape_motif/segment_refinement.h>

#include <pcl_shape_motif/synthetic_scan.h>
#include <pcl_shape_motif/voxel_grid.h>

#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <boost/program_options.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace po = boost::program_options;
using namespace pcl::shape_motif;
using shape_motif_apps::median;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

namespace
{
Cloud::Ptr
downsample (const Cloud::ConstPtr& in, float leaf)
{
  if (!(leaf > 0.f))
    return Cloud::Ptr (new Cloud (*in));
  // The classifier's own voxel grid (finite points only), so that the
  // segments printed here are the ones a model's front end makes.
  Cloud finite;
  for (const auto& p : *in)
    if (std::isfinite (p.x) && std::isfinite (p.y) && std::isfinite (p.z))
      finite.push_back (p);
  Cloud::Ptr out (new Cloud);
  if (!finite.empty ())
    pcl::shape_motif::voxelGrid (finite, nullptr, nullptr, leaf, *out);
  return out;
}

std::string
sizes (const SegmentGraph& g)
{
  std::vector<std::size_t> s;
  for (std::uint32_t i = 0; i < g.size (); ++i)
    s.push_back (g.segment (i).size ());
  std::sort (s.rbegin (), s.rend ());
  std::ostringstream os;
  for (std::size_t i = 0; i < s.size () && i < 12; ++i)
    os << (i ? " " : "") << s[i];
  if (s.size () > 12)
    os << " ...";
  return os.str ();
}

bool
parseMode (const std::string& s, RefinementMode& m)
{
  if (s == "border")
    m = RefinementMode::BORDER_NORMALS;
  else if (s == "segment")
    m = RefinementMode::SEGMENT_NORMALS;
  else if (s == "guarded")
    m = RefinementMode::GUARDED_BORDER_NORMALS;
  else
    return false;
  return true;
}

std::string
histogram (const std::vector<std::size_t>& counts)
{
  std::map<std::size_t, int> h;
  for (auto c : counts)
    ++h[std::min<std::size_t> (c, 9)];
  std::ostringstream os;
  for (auto& kv : h)
    os << (kv.first == 9 ? ">=9" : std::to_string (kv.first)) << ":" << kv.second << " ";
  return os.str ();
}

const char*
methodName (OverSegmentationMethod m)
{
  switch (m)
  {
  case OverSegmentationMethod::SUPERVOXELS:
    return "supervoxels";
  case OverSegmentationMethod::REGION_GROWING:
    return "region growing";
  case OverSegmentationMethod::SEEDED_GROWING:
    return "seeded growing";
  }
  return "?";
}

struct MosdObject
{
  Cloud::Ptr cloud;
  bool box = true;
  SegmentGraph patches;
  pcl::PointCloud<pcl::Normal>::Ptr normals;
};

int
runMosd (const std::string& dir, const ObjectSegmentationParameters& params, float leaf, bool sweep)
{
  using Clock = std::chrono::steady_clock;
  std::vector<MosdObject> objects;
  std::vector<double> over_ms;
  std::vector<std::size_t> patch_box, patch_can;
  for (int scene = 0; scene <= 44; ++scene)
  {
    if (scene > 24 && scene < 33)
      continue; // mixed/occluded scenes: no category label
    pcl::PointCloud<pcl::PointXYZRGBL> labeled;
    std::string error;
    if (!loadLabeledScene (dir + "/learn" + std::to_string (scene) + ".pcd", labeled, &error))
    {
      std::cerr << "cannot read scene " << scene << ": " << error << "\n";
      return 2;
    }
    for (const auto& obj : extractLabeledObjects (labeled))
    {
      Cloud::Ptr raw (new Cloud);
      for (const auto idx : obj.indices)
        raw->push_back (pcl::PointXYZ (labeled[idx].x, labeled[idx].y, labeled[idx].z));
      MosdObject o;
      o.cloud = downsample (raw, leaf);
      o.box = scene <= 24;
      SupervoxelOverSegmentation<pcl::PointXYZ> sv;
      RegionGrowingOverSegmentation<pcl::PointXYZ> rg;
      SeededGrowingOverSegmentation<pcl::PointXYZ> sg;
      OverSegmentation<pcl::PointXYZ>& over = params.method == OverSegmentationMethod::SUPERVOXELS
                                                  ? static_cast<OverSegmentation<pcl::PointXYZ>&> (sv)
                                                  : (params.method == OverSegmentationMethod::REGION_GROWING
                                                         ? static_cast<OverSegmentation<pcl::PointXYZ>&> (rg)
                                                         : static_cast<OverSegmentation<pcl::PointXYZ>&> (sg));
      over.setInputCloud (o.cloud);
      over.setNormalRadius (params.normal_radius);
      over.setContactRadius (params.contact_radius);
      over.setParameters (params.over_segmentation);
      const auto t0 = Clock::now ();
      if (!over.segment (o.patches))
        continue;
      over_ms.push_back (std::chrono::duration<double, std::milli> (Clock::now () - t0).count ());
      o.normals.reset (new pcl::PointCloud<pcl::Normal> (over.getUsedNormals ()));
      (o.box ? patch_box : patch_can).push_back (o.patches.size ());
      objects.push_back (std::move (o));
    }
  }
  std::printf ("mOSD learn: %zu box objects, %zu can objects (voxel %.1f mm, normals r %.1f cm, %s)\n",
               patch_box.size (), patch_can.size (), leaf * 1000.f, params.normal_radius * 100.f,
               methodName (params.method));
  std::printf ("patches  box: median %zu  can: median %zu   over-segmentation (normals+patches+graph) median %.1f ms\n",
               patch_box.empty () ? 0 : [&] { auto v = patch_box; std::sort (v.begin (), v.end ()); return v[v.size () / 2]; }(),
               patch_can.empty () ? 0 : [&] { auto v = patch_can; std::sort (v.begin (), v.end ()); return v[v.size () / 2]; }(),
               median (over_ms));

  std::vector<std::pair<RefinementMode, double>> configs;
  if (sweep)
  {
    for (auto m :
         {RefinementMode::BORDER_NORMALS, RefinementMode::SEGMENT_NORMALS, RefinementMode::GUARDED_BORDER_NORMALS})
      for (double t : {0.05, 0.1, 0.2, 0.3})
        configs.emplace_back (m, t);
  }
  else
    configs.emplace_back (params.refinement.mode, params.refinement.merge_threshold);

  for (const auto& [mode, theta] : configs)
  {
    std::vector<std::size_t> box, can;
    std::vector<double> ms;
    for (const auto& o : objects)
    {
      SegmentRefinement<pcl::PointXYZ> ref;
      ref.setInputCloud (o.cloud);
      ref.setInputNormals (o.normals);
      ref.setParameters (params.refinement);
      ref.setMode (mode);
      ref.setMergeThreshold (theta);
      SegmentGraph out;
      const auto t0 = Clock::now ();
      if (!ref.refine (o.patches, out))
        return 1;
      ms.push_back (std::chrono::duration<double, std::milli> (Clock::now () - t0).count ());
      (o.box ? box : can).push_back (out.size ());
    }
    const auto box_ok = std::count_if (box.begin (), box.end (), [] (std::size_t c) { return c >= 2 && c <= 4; });
    const auto can_ok = std::count_if (can.begin (), can.end (), [] (std::size_t c) { return c >= 1 && c <= 3; });
    std::printf ("%-8s theta %.2f | boxes 2-4: %3ld/%zu [%s] | cans 1-3: %3ld/%zu [%s] | refine median %.2f ms\n",
                 refinementModeName (mode), theta, static_cast<long> (box_ok), box.size (), histogram (box).c_str (),
                 static_cast<long> (can_ok), can.size (), histogram (can).c_str (), median (ms));
  }
  return 0;
}
} // namespace

int
main (int argc, char** argv)
{
  ObjectSegmentationParameters params;
  std::string input, method = "sv", mode = "guarded", mosd;
  float leaf = 0.005f;
  po::options_description desc ("shape_motif_segment_demo [cloud.pcd] [options]\n"
                                "Segments one object candidate (default: a generated synthetic box scan) and prints\n"
                                "the segments before and after SegmentRefinement (paper Alg. 1).\nOptions");
  desc.add_options () ("help,h", "print this help")                        //
      ("input", po::value (&input), "object candidate PCD (x y z fields)") //
      ("method", po::value (&method)->default_value ("sv"),
       "over-segmentation: sv (supervoxels) | rg (region growing) | sg (seeded growing)")                 //
      ("mode", po::value (&mode)->default_value ("guarded"), "refinement mu: guarded | border | segment") //
      ("theta", po::value (&params.refinement.merge_threshold)->default_value (params.refinement.merge_threshold),
       "merge threshold theta, sigma = (1 - cos)/2") //
      ("curvature",
       po::value (&params.refinement.curvature_threshold)->default_value (params.refinement.curvature_threshold),
       "crease guard: max flat curvature") //
      ("min-flat-points",
       po::value (&params.refinement.min_flat_border_points)->default_value (params.refinement.min_flat_border_points),
       "crease guard: fewest flat points a border needs for its mean normal (else the segment's)") //
      ("min-flat-share",
       po::value (&params.refinement.min_flat_border_share)->default_value (params.refinement.min_flat_border_share),
       "crease guard: least flat share of a border's points, in [0, 1] (1 point, share 0: as older models read)") //
      ("face-alignment",
       po::value (&params.refinement.min_face_alignment)->default_value (params.refinement.min_face_alignment),
       "face guard: least mean (f . n)^2 of a face's normal f and its neighbour's flat normals (0: off)") //
      ("face-points", po::value (&params.refinement.min_face_points)->default_value (params.refinement.min_face_points),
       "face guard: fewest flat points of a plane face") //
      ("face-planarity",
       po::value (&params.refinement.face_planarity)->default_value (params.refinement.face_planarity),
       "face guard: least |sum n| / n of a plane face's flat normals, in [0, 1]") //
      ("curvature-noise-factor",
       po::value (&params.refinement.curvature_noise_factor)->default_value (params.refinement.curvature_noise_factor),
       "flat relative to the noise: a point is flat up to this times the quantile below of the candidate's "
       "curvatures (or --curvature, the larger; 0: --curvature alone)") //
      ("curvature-noise-quantile",
       po::value (&params.refinement.curvature_noise_quantile)
           ->default_value (params.refinement.curvature_noise_quantile),
       "flat relative to the noise: the quantile of the candidate's curvatures, in [0, 1]")                           //
      ("leaf", po::value (&leaf)->default_value (leaf), "voxel grid leaf [m] applied first (0: none)")                //
      ("normal-radius", po::value (&params.normal_radius)->default_value (params.normal_radius), "normal radius [m]") //
      ("contact-radius", po::value (&params.contact_radius)->default_value (params.contact_radius),
       "contact radius [m]") //
      ("seed-resolution",
       po::value (&params.over_segmentation.sv_seed_resolution)
           ->default_value (params.over_segmentation.sv_seed_resolution),
       "supervoxel / seeded growing seed [m]") //
      ("normal-importance",
       po::value (&params.over_segmentation.sv_normal_importance)
           ->default_value (params.over_segmentation.sv_normal_importance),
       "supervoxel / seeded growing normal weight") //
      ("rg-angle",
       po::value (&params.over_segmentation.rg_smoothness_angle)
           ->default_value (params.over_segmentation.rg_smoothness_angle),
       "region growing angle [rad]")                                                      //
      ("mosd", po::value (&mosd), "mOSD learn folder: print segment-count distributions") //
      ("sweep", "with --mosd: every mode x theta in {0.05, 0.1, 0.2, 0.3}");
  po::positional_options_description pos;
  pos.add ("input", 1);
  po::variables_map vm;
  if (const int code =
          shape_motif_apps::parseCommandLine (argc, argv, "shape_motif_segment_demo", desc, vm, nullptr, &pos);
      code >= 0)
    return code;
  if (method == "sv")
    params.method = OverSegmentationMethod::SUPERVOXELS;
  else if (method == "rg")
    params.method = OverSegmentationMethod::REGION_GROWING;
  else if (method == "sg")
    params.method = OverSegmentationMethod::SEEDED_GROWING;
  else
  {
    std::cerr << "error: --method must be sv, rg or sg\n";
    return 2;
  }
  if (!parseMode (mode, params.refinement.mode))
  {
    std::cerr << "error: --mode must be guarded, border or segment\n";
    return 2;
  }
  std::string why;
  if (!pcl::shape_motif::validateRefinementParameters (params.refinement, &why))
  {
    const auto names = [&why] (const char* member) { return why.rfind (member, 0) == 0; };
    const char* flag = names ("merge_threshold")            ? "--theta"
                       : names ("curvature_threshold")      ? "--curvature"
                       : names ("min_flat_border_share")    ? "--min-flat-share"
                       : names ("min_face_alignment")       ? "--face-alignment"
                       : names ("face_planarity")           ? "--face-planarity"
                       : names ("curvature_noise_factor")   ? "--curvature-noise-factor"
                       : names ("curvature_noise_quantile") ? "--curvature-noise-quantile"
                                                            : "--mode";
    std::cerr << "error: " << flag << ": " << why << "\n";
    return 2;
  }
  if (!mosd.empty ())
    return runMosd (mosd, params, leaf, vm.count ("sweep") > 0);

  Cloud::Ptr raw (new Cloud);
  if (input.empty ())
  {
    // A Kinect-like scan of a box from the package's generator (the training
    // data a user gets), view 2 of the first instance at seed 1 (three faces visible).
    pcl::shape_motif::SyntheticScanGenerator generator;
    pcl::shape_motif::SyntheticScan scan;
    if (!generator.generate ({pcl::shape_motif::ShapeCategory::BOX, 0, 2}, scan) || !scan.cloud)
    {
      std::cerr << "error: the synthetic scan generator failed\n";
      return 1;
    }
    *raw = *scan.cloud;
    std::printf ("generated synthetic box scan: %zu points\n", raw->size ());
  }
  else
  {
    pcl::console::setVerbosityLevel (pcl::console::L_ALWAYS);
    const int rc = pcl::io::loadPCDFile (input, *raw);
    pcl::console::setVerbosityLevel (pcl::console::L_INFO);
    if (rc < 0 || raw->empty ())
    {
      std::cerr << "error: cannot read a non-empty point cloud from '" << input << "'\n";
      return 2;
    }
    std::printf ("%s: %zu points\n", input.c_str (), raw->size ());
  }
  const Cloud::Ptr cloud = downsample (raw, leaf);
  std::printf ("after %.1f mm voxel grid: %zu points\n", leaf * 1000.f, cloud->size ());
  ObjectSegmentation result;
  if (!segmentObjectCandidate<pcl::PointXYZ> (cloud, params, result))
  {
    std::cerr << "error: segmentation failed (see messages above)\n";
    return input.empty () ? 1 : 2;
  }
  std::printf ("before refinement: %zu segments, %zu edges; sizes %s\n", result.patches.size (),
               result.patches.numEdges (), sizes (result.patches).c_str ());
  std::printf ("after refinement (%s, theta %.2f, flat up to curvature %.4f): %zu segments, %zu edges, %zu merges; "
               "sizes %s\n",
               refinementModeName (params.refinement.mode), params.refinement.merge_threshold,
               static_cast<double> (pcl::shape_motif::internal::flatCurvatureThreshold (result.normals, result.patches,
                                                                                        params.refinement)),
               result.segments.size (), result.segments.numEdges (), result.merges, sizes (result.segments).c_str ());
  std::printf ("timing: over-segmentation (normals + patches + graph) %.1f ms, refinement %.2f ms\n",
               result.over_segmentation_ms, result.refinement_ms);
  return 0;
}
