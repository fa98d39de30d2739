// shape_motif_synth: writes a synthetic OSCD-like dataset of Kinect v1 scans
// of the paper's seven shape categories. Exit codes: 0 ok, 2 bad usage or
// input, 1 other failure.

#include "common/app_util.h"

#include <pcl_shape_motif/synthetic_dataset.h>

#include <pcl/console/print.h>

#include <boost/program_options.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace po = boost::program_options;
using namespace pcl::shape_motif;

namespace
{
std::atomic<bool> g_interrupted (false);

void
onSignal (int)
{
  g_interrupted.store (true);
}

std::string
allNames ()
{
  std::string s;
  for (const ShapeCategory c : allShapeCategories ())
    s += (s.empty () ? "" : ",") + shapeCategoryName (c);
  return s;
}

constexpr const char* kApp = "shape_motif_synth";

/// "A,B" with two finite numbers.
bool
parsePair (const std::string& text, double out[2])
{
  std::istringstream in (text);
  char comma = 0;
  if (!(in >> out[0] >> comma >> out[1]) || comma != ',' || !std::isfinite (out[0]) || !std::isfinite (out[1]))
    return false;
  in >> std::ws;
  return in.eof ();
}

int
fail (int code, const std::string& message)
{
  return shape_motif_apps::fail (kApp, message, code);
}
} // namespace

int
main (int argc, char** argv)
{
  SyntheticDatasetOptions opt;
  std::string categories = allNames ();
  std::string distance = "0.6,1.5", elevation = "10,70", sensors = "kinect_v1";
  po::options_description desc (
      "Usage: shape_motif_synth --out DIR [options]\n\n"
      "Writes synthetic single-view 2.5D scans of the seven shape categories of Mueller & Birk's OSCD\n"
      "(sack, can, box, teddy, ball, amphora, plate), rendered by exact ray casting through a Kinect v1\n"
      "camera (640x480, f = 525 px) with the Nguyen-Izadi-Lovell 2012 noise model, from viewpoints on\n"
      "the upper hemisphere at 0.6-1.5 m; the supporting plane is removed.\n\n"
      "Output: DIR/<category>/<category>_<instance>_<view>.pcd (binary PCD, pcl::PointXYZ, camera frame),\n"
      "DIR/index.csv (file, category, instance, view, camera-to-world pose cam_tx..cam_qz, visible points,\n"
      "occluded fraction, sensor, the instance's shape parameters in quotes) and DIR/synth_manifest.txt.\n"
      "Scan s of a category shows instance "
      "s % instances-per-category from view s / instances-per-category.\n\n"
      "The dataset is written into a hidden temporary folder beside DIR and renamed onto DIR when complete.\n"
      "DIR may be missing, empty, or a previous shape_motif_synth dataset (it has synth_manifest.txt),\n"
      "which is then replaced; any other non-empty DIR is refused (exit 2). Same arguments give\n"
      "byte-identical files whatever --threads.\n\n"
      "Exit codes: 0 ok, 2 bad usage or input, 1 other failure.\n\nOptions");
  // clang-format off
  desc.add_options ()
    ("help,h", "print this help and exit")
    ("out,o", po::value<std::string> (&opt.output_dir), "output dataset folder (required)")
    ("scans-per-category", po::value<int> (&opt.scans_per_category)->default_value (opt.scans_per_category), "scans per category (>= 1)")
    ("instances-per-category", po::value<int> (&opt.instances_per_category)->default_value (opt.instances_per_category), "object instances per category (>= 1)")
    ("seed", po::value<std::uint64_t> (&opt.seed)->default_value (opt.seed), "random seed")
    ("categories", po::value<std::string> (&categories)->default_value (categories), "comma-separated categories")
    ("occlusion", po::value<double> (&opt.occlusion)->default_value (opt.occlusion), "max fraction of the object an occluder hides in [0, 0.9]; half of the views get one; 0 disables")
    ("border-cut", po::value<double> (&opt.border_cut)->default_value (opt.border_cut), "max share of the object's image box an image border cuts away in [0, 0.9]; half of the views are cut at one side; 0 disables")
    ("distance", po::value<std::string> (&distance)->default_value (distance), "camera distance range MIN,MAX to the object centre (m)")
    ("elevation", po::value<std::string> (&elevation)->default_value (elevation), "camera elevation range MIN,MAX above the table (deg)")
    ("noise-correlation", po::value<double> (&opt.noise.correlation_pixels)->default_value (opt.noise.correlation_pixels), "std (px) over which neighbouring pixels share their depth and lateral noise, in [0, 20] (fitted to real Kinect planes); 0: independent per pixel")
    ("sensors", po::value<std::string> (&sensors)->default_value (sensors), "depth sensors, comma-separated: kinect_v1 (structured light), active_stereo (RealSense D435-like); with several, each scan's is drawn at random (index.csv column sensor)")
    ("noise-white", po::value<double> (&opt.noise.white_fraction)->default_value (opt.noise.white_fraction), "share of the noise variance left independent per pixel, in [0, 1]")
    ("unknown", po::value<int> (&opt.unknown_per_kind)->default_value (0), "instead of the categories, write this many candidates of every kind a scene pipeline hands a classifier besides objects (wall, table_edge, room_corner, rod, dome, noise_blob, clutter) into DIR/<kind>/, for rejection tests")
    ("threads", po::value<int> (&opt.threads)->default_value (0), "worker threads (0: all cores)")
    ("preview", po::value<std::string> (&opt.preview_png), "also write a PNG contact sheet (rows: categories, columns: scans)");
  // clang-format on
  po::variables_map vm;
  if (const int code = shape_motif_apps::parseCommandLine (argc, argv, kApp, desc, vm); code >= 0)
    return code;
  if (opt.output_dir.empty ())
    return fail (2, "--out DIR is required (see --help)");
  if (const int code = shape_motif_apps::checkOutputFolder (kApp, "--out", opt.output_dir); code >= 0)
    return code;
  if (const int code = shape_motif_apps::checkOutputFile (kApp, "--preview", opt.preview_png); code >= 0)
    return code;

  double range[2];
  if (!parsePair (distance, range))
    return fail (2, "--distance must be MIN,MAX in metres (got '" + distance + "')");
  opt.min_distance = range[0];
  opt.max_distance = range[1];
  if (!parsePair (elevation, range))
    return fail (2, "--elevation must be MIN,MAX in degrees (got '" + elevation + "')");
  opt.min_elevation = range[0] * M_PI / 180.0;
  opt.max_elevation = range[1] * M_PI / 180.0;

  opt.sensors = shape_motif_apps::splitList (sensors, true);

  opt.categories.clear ();
  for (std::string name : shape_motif_apps::splitList (categories))
  {
    name.erase (std::remove_if (name.begin (), name.end (), ::isspace), name.end ());
    if (name.empty ())
      continue;
    ShapeCategory c;
    if (!parseShapeCategory (name, c))
      return fail (2, "unknown category '" + name + "' (expected some of " + allNames () + ")");
    opt.categories.push_back (c);
  }

  std::signal (SIGINT, onSignal);
  std::signal (SIGTERM, onSignal);
  const bool tty = ::isatty (STDERR_FILENO) != 0;
  const auto start = std::chrono::steady_clock::now ();
  bool drew = false;
  auto progress = [&] (std::size_t done, std::size_t total) {
    if (g_interrupted.load ())
      return false;
    if (!tty)
      return true;
    const double elapsed = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
    // Only work that takes more than a second gets a bar.
    if (elapsed < 1.0 && done < total)
      return true;
    if (elapsed < 1.0 && !drew)
      return true;
    const int width = 40, filled = static_cast<int> (width * done / std::max<std::size_t> (1, total));
    std::fprintf (stderr, "\r[%s%s] %zu/%zu scans %.0f s", std::string (filled, '#').c_str (),
                  std::string (width - filled, ' ').c_str (), done, total, elapsed);
    if (done == total)
      std::fprintf (stderr, "\n");
    std::fflush (stderr);
    drew = true;
    return true;
  };

  // The library's per-scan diagnostics are not for the console of a batch tool.
  pcl::console::setVerbosityLevel (pcl::console::L_ERROR);
  std::string error;
  SyntheticDatasetSummary summary;
  const SyntheticDatasetStatus status = writeSyntheticDataset (opt, error, &summary, progress);
  if (drew && tty && status != SyntheticDatasetStatus::OK)
    std::fprintf (stderr, "\n");
  if (status == SyntheticDatasetStatus::BAD_INPUT)
    return fail (2, error);
  if (status != SyntheticDatasetStatus::OK)
    return fail (1, g_interrupted.load () ? std::string ("interrupted; nothing was written") : error);

  const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
  std::printf ("wrote %zu scans to %s in %.1f s\n", summary.scans, opt.output_dir.c_str (), seconds);
  std::printf ("%-11s %8s %8s %8s   visible points per scan\n", opt.unknown_per_kind > 0 ? "kind" : "category", "min",
               "median", "max");
  for (std::size_t c = 0; c < summary.names.size (); ++c)
  {
    std::vector<std::size_t> p = summary.points[c];
    std::sort (p.begin (), p.end ());
    const std::size_t m = p.size ();
    const double median = m % 2 ? static_cast<double> (p[m / 2]) : 0.5 * static_cast<double> (p[m / 2 - 1] + p[m / 2]);
    std::printf ("%-11s %8zu %8.0f %8zu\n", summary.names[c].c_str (), p.front (), median, p.back ());
  }
  if (!opt.preview_png.empty ())
    std::printf ("preview: %s\n", opt.preview_png.c_str ());
  return 0;
}
