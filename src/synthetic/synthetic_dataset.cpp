#include "common/atomic_file.h"
#include <pcl_shape_motif/synthetic_dataset.h>

#include "synthetic/png_writer.h"
#include "synthetic/synthetic_random.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <fcntl.h>
#include <omp.h>
#include <stdio.h>
#include <unistd.h>

namespace pcl
{
namespace shape_motif
{
namespace fs = std::filesystem;

namespace
{
constexpr const char* kManifestFirstLine = "pcl_shape_motif synthetic dataset v1";

/// A depth-shaded thumbnail of one scan, cropped to the object.
internal::RgbImage
thumbnail (const SyntheticScan& scan, int size)
{
  internal::RgbImage img (size, size, 24, 28, 40);
  const auto& px = scan.pixels;
  if (px.empty ())
    return img;
  int u0 = 1 << 30, u1 = -1, v0 = 1 << 30, v1 = -1;
  float z0 = std::numeric_limits<float>::max (), z1 = -z0;
  for (std::size_t i = 0; i < px.size (); ++i)
  {
    u0 = std::min<int> (u0, px[i].first);
    u1 = std::max<int> (u1, px[i].first);
    v0 = std::min<int> (v0, px[i].second);
    v1 = std::max<int> (v1, px[i].second);
    z0 = std::min (z0, (*scan.cloud)[i].z);
    z1 = std::max (z1, (*scan.cloud)[i].z);
  }
  const double side = std::max (u1 - u0 + 1, v1 - v0 + 1) * 1.08 + 2.0;
  const double scale = size / side;
  const double cu = 0.5 * (u0 + u1), cv = 0.5 * (v0 + v1);
  // Nearest depth per thumbnail pixel.
  std::vector<float> zbuf (static_cast<std::size_t> (size) * size, std::numeric_limits<float>::infinity ());
  for (std::size_t i = 0; i < px.size (); ++i)
  {
    // Splat the point over its footprint (it covers 1/scale source pixels).
    const double x0 = (px[i].first - 0.5 - cu) * scale + 0.5 * size, x1 = x0 + scale;
    const double y0 = (px[i].second - 0.5 - cv) * scale + 0.5 * size, y1 = y0 + scale;
    for (int y = std::max (0, static_cast<int> (std::floor (y0)));
         y < std::min (size, static_cast<int> (std::ceil (y1))); ++y)
      for (int x = std::max (0, static_cast<int> (std::floor (x0)));
           x < std::min (size, static_cast<int> (std::ceil (x1))); ++x)
      {
        float& z = zbuf[static_cast<std::size_t> (y) * size + x];
        z = std::min (z, (*scan.cloud)[i].z);
      }
  }
  const double range = std::max (1e-3, static_cast<double> (z1 - z0));
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
    {
      const float z = zbuf[static_cast<std::size_t> (y) * size + x];
      if (!std::isfinite (z))
        continue;
      // Near is bright; a little relief shading from the depth gradient.
      double g = 1.0 - 0.75 * (z - z0) / range;
      if (x + 1 < size && y + 1 < size)
      {
        const float zx = zbuf[static_cast<std::size_t> (y) * size + x + 1];
        const float zy = zbuf[static_cast<std::size_t> (y + 1) * size + x];
        if (std::isfinite (zx) && std::isfinite (zy))
          g += std::clamp (((zx - z) + (zy - z)) / range * 4.0, -0.2, 0.2);
      }
      g = std::clamp (g, 0.05, 1.0);
      img.set (x, y, static_cast<std::uint8_t> (255 * g), static_cast<std::uint8_t> (235 * g),
               static_cast<std::uint8_t> (200 * g));
    }
  return img;
}

std::string
formatRow (const std::string& file, const SyntheticScan& s, const std::string& sensor)
{
  const Eigen::Vector3d t = s.camera_pose.translation ();
  Eigen::Quaterniond q (s.camera_pose.linear ());
  q.normalize ();
  if (q.w () < 0.0)
    q.coeffs () *= -1.0;
  char buf[512];
  std::snprintf (buf, sizeof buf, "%s,%s,%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%zu,%.4f,%s,", file.c_str (),
                 shapeCategoryName (s.id.category).c_str (), s.id.instance, s.id.view, t.x (), t.y (), t.z (), q.w (),
                 q.x (), q.y (), q.z (), s.cloud->size (), s.occluded_fraction, sensor.c_str ());
  return buf + ("\"" + s.instance.description + "\"\n");
}

bool
writePlain (const fs::path& path, const std::string& bytes, std::string& error)
{
  std::ofstream out (path, std::ios::binary | std::ios::trunc);
  out.write (bytes.data (), static_cast<std::streamsize> (bytes.size ()));
  out.close ();
  if (!out)
  {
    error = "cannot write '" + path.string () + "': " + std::strerror (errno);
    return false;
  }
  return true;
}

bool
folderIsEmpty (const fs::path& dir)
{
  std::error_code ec;
  return fs::directory_iterator (dir, ec) == fs::directory_iterator ();
}

void
syncFolder (const fs::path& dir)
{
  const int fd = ::open (dir.c_str (), O_RDONLY | O_DIRECTORY);
  if (fd >= 0)
  {
    ::syncfs (fd); // flushes every file written into the temporary folder at once
    ::fsync (fd);
    ::close (fd);
  }
}

/// Removes the temporary folder on every early return.
struct TempFolder
{
  fs::path path;
  bool keep = false;
  ~TempFolder ()
  {
    if (!path.empty () && !keep)
    {
      std::error_code ec;
      fs::remove_all (path, ec);
    }
  }
};
} // namespace

SyntheticScanId
syntheticScanId (ShapeCategory category, int scan, int instances_per_category)
{
  SyntheticScanId id;
  id.category = category;
  const int n = std::max (1, instances_per_category);
  id.instance = scan % n;
  id.view = scan / n;
  return id;
}

std::string
syntheticScanPath (const SyntheticScanId& id)
{
  const std::string name = shapeCategoryName (id.category);
  return name + "/" + name + "_" + std::to_string (id.instance) + "_" + std::to_string (id.view) + ".pcd";
}

bool
isSyntheticDataset (const std::string& dir)
{
  std::ifstream in (fs::path (dir) / kSyntheticManifestName);
  std::string first;
  return in && std::getline (in, first) && first == kManifestFirstLine;
}

std::string
pcdBinaryBytes (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\n"
    << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
    << "WIDTH " << cloud.size () << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
    << "POINTS " << cloud.size () << "\nDATA binary\n";
  std::string out = h.str ();
  const std::size_t header = out.size ();
  out.resize (header + cloud.size () * 12);
  char* p = &out[header];
  for (const auto& pt : cloud)
  {
    std::memcpy (p, &pt.x, 4);
    std::memcpy (p + 4, &pt.y, 4);
    std::memcpy (p + 8, &pt.z, 4);
    p += 12;
  }
  return out;
}

namespace
{
/// Checks the output folder's name, the counts and the categories (the first checks, in this order).
bool
checkCounts (const SyntheticDatasetOptions& opt, std::string& error)
{
  if (opt.output_dir.empty ())
  {
    error = "no output folder given";
    return false;
  }
  if (opt.unknown_per_kind < 0 || opt.unknown_per_kind > 100000)
  {
    error = "the number of unknown candidates per kind must be in [0, 100000] (got " +
            std::to_string (opt.unknown_per_kind) + ")";
    return false;
  }
  if (opt.unknown_per_kind > 0 && !opt.preview_png.empty ())
  {
    error = "no preview is drawn for unknown candidates";
    return false;
  }
  if (opt.scans_per_category < 1)
  {
    error = "the number of scans per category must be at least 1 (got " + std::to_string (opt.scans_per_category) + ")";
    return false;
  }
  if (opt.instances_per_category < 1)
  {
    error = "the number of instances per category must be at least 1 (got " +
            std::to_string (opt.instances_per_category) + ")";
    return false;
  }
  if (opt.categories.empty ())
  {
    error = "no categories given";
    return false;
  }
  for (std::size_t i = 0; i < opt.categories.size (); ++i)
  {
    if (static_cast<std::size_t> (opt.categories[i]) >= kNumShapeCategories)
    {
      error = "invalid category";
      return false;
    }
    for (std::size_t j = 0; j < i; ++j)
      if (opt.categories[j] == opt.categories[i])
      {
        error = "category '" + shapeCategoryName (opt.categories[i]) + "' is given twice";
        return false;
      }
  }
  return true;
}

/// Checks the occlusion, border cut, camera ranges and noise settings (after the counts).
bool
checkRanges (const SyntheticDatasetOptions& opt, std::string& error)
{
  if (!(opt.occlusion >= 0.0 && opt.occlusion <= 0.9))
  {
    error = "the occlusion must be in [0, 0.9] (got " + std::to_string (opt.occlusion) + ")";
    return false;
  }
  if (!(opt.border_cut >= 0.0 && opt.border_cut <= 0.9))
  {
    error = "the border cut must be in [0, 0.9] (got " + std::to_string (opt.border_cut) + ")";
    return false;
  }
  if (!(opt.min_distance > 0.0 && opt.max_distance >= opt.min_distance && opt.max_distance <= 20.0))
  {
    error = "the camera distance range must satisfy 0 < min <= max <= 20 m";
    return false;
  }
  if (!(opt.min_elevation > 0.0 && opt.max_elevation >= opt.min_elevation && opt.max_elevation < 1.5707963267948966))
  {
    error = "the camera elevation range must satisfy 0 < min <= max < 90 deg";
    return false;
  }
  if (!(opt.noise.correlation_pixels >= 0.0 && opt.noise.correlation_pixels <= 20.0) ||
      !(opt.noise.white_fraction >= 0.0 && opt.noise.white_fraction <= 1.0))
  {
    error = "the noise correlation must be in [0, 20] px and its white fraction in [0, 1]";
    return false;
  }
  return true;
}

/// The depth sensors named by the options ("kinect_v1" with the options' noise model).
bool
resolveSensors (const SyntheticDatasetOptions& opt, std::vector<DepthSensor>& sensors, std::string& error)
{
  if (opt.sensors.empty ())
  {
    error = "no depth sensor given";
    return false;
  }
  for (const std::string& name : opt.sensors)
  {
    DepthSensor s;
    if (!depthSensorByName (name, s))
    {
      error = "unknown depth sensor '" + name + "' (known:";
      for (const DepthSensor& known : allDepthSensors ())
        error += " " + known.name;
      error += ")";
      return false;
    }
    if (name == "kinect_v1")
      s.noise = opt.noise;
    sensors.push_back (s);
  }
  return true;
}

/// Every check of the options that needs no disk, in the order their errors are reported.
bool
checkOptions (const SyntheticDatasetOptions& opt, std::vector<DepthSensor>& sensors, std::string& error)
{
  if (!checkCounts (opt, error) || !checkRanges (opt, error) || !resolveSensors (opt, sensors, error))
    return false;
  if (opt.threads < 0)
  {
    error = "the number of threads must not be negative";
    return false;
  }
  return true;
}

/// The output folder, absolute and normalized (no trailing slash); false if it names no folder.
bool
resolveOutputFolder (const std::string& dir, fs::path& out, std::string& error)
{
  std::error_code ec;
  out = fs::absolute (fs::path (dir), ec).lexically_normal ();
  if (out.filename ().empty ())
    out = out.parent_path ();
  if (ec || out.filename ().empty () || out == out.root_path ())
  {
    error = "invalid output folder '" + dir + "'";
    return false;
  }
  return true;
}

/// The preview's folder exists and may be written (no preview: nothing to check).
bool
checkPreviewFolder (const std::string& preview_png, std::string& error)
{
  if (preview_png.empty ())
    return true;
  std::error_code ec;
  const fs::path pp = fs::absolute (fs::path (preview_png), ec).parent_path ();
  if (ec || !fs::is_directory (pp, ec))
  {
    error = "the folder of the preview file '" + preview_png + "' does not exist";
    return false;
  }
  if (::access (pp.c_str (), W_OK) != 0)
  {
    error = "cannot write the preview file into '" + pp.string () + "': " + std::strerror (errno);
    return false;
  }
  return true;
}

/// The output folder may be replaced (missing, empty or a dataset) and its parent exists (created if need be).
bool
prepareOutputFolder (const fs::path& out, std::string& error)
{
  std::error_code ec;
  const bool exists = fs::exists (fs::symlink_status (out, ec));
  if (exists)
  {
    if (!fs::is_directory (out, ec))
    {
      error = "'" + out.string () + "' exists and is not a folder";
      return false;
    }
    if (!folderIsEmpty (out) && !isSyntheticDataset (out.string ()))
    {
      error = "refusing to overwrite '" + out.string () + "': it is not empty and not a synthetic dataset (no " +
              kSyntheticManifestName + ")";
      return false;
    }
  }
  const fs::path parent = out.parent_path ();
  if (!fs::is_directory (parent, ec))
  {
    fs::create_directories (parent, ec);
    if (ec)
    {
      error = "cannot create the folder '" + parent.string () + "': " + ec.message ();
      return false;
    }
  }
  return true;
}

/// The folders of a dataset, its scan counts, and what each scan leaves for the index, summary and preview.
struct DatasetPlan
{
  /// The folders and scan counts the options ask for (no scan made yet).
  explicit DatasetPlan (const SyntheticDatasetOptions& opt);
  bool unknowns;                          // unknown candidates instead of category scans
  std::vector<std::string> names;         // one folder per category (or unknown kind)
  std::size_t per, total;                 // scans per folder, scans in all
  bool want_preview;                      // a contact sheet is drawn
  int thumb;                              // side of a thumbnail (px)
  std::vector<std::string> rows;          // the index row of every scan
  std::vector<std::size_t> counts;        // the points of every scan
  std::vector<internal::RgbImage> thumbs; // every scan's thumbnail, with a preview
};

DatasetPlan::DatasetPlan (const SyntheticDatasetOptions& opt) : unknowns (opt.unknown_per_kind > 0)
{
  if (unknowns)
    for (const UnknownKind k : allUnknownKinds ())
      names.push_back (unknownKindName (k));
  else
    for (const ShapeCategory c : opt.categories)
      names.push_back (shapeCategoryName (c));
  per = static_cast<std::size_t> (unknowns ? opt.unknown_per_kind : opt.scans_per_category);
  total = names.size () * per;
  rows.resize (total);
  counts.assign (total, 0);
  want_preview = !opt.preview_png.empty ();
  thumb = per > 20 ? 64 : 96;
  if (want_preview)
    thumbs.assign (total, internal::RgbImage (0, 0));
}

/// The hidden temporary folder beside \a out, with one empty folder per name in it.
SyntheticDatasetStatus
makeTempFolder (const fs::path& out, const std::vector<std::string>& names, TempFolder& tmp, std::string& error)
{
  const fs::path parent = out.parent_path ();
  std::string tmpl = (parent / ("." + out.filename ().string () + ".synth-tmp-XXXXXX")).string ();
  if (!::mkdtemp (&tmpl[0]))
  {
    error = "cannot write into '" + parent.string () + "': " + std::strerror (errno);
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  tmp.path = tmpl;
  std::error_code ec;
  for (const std::string& name : names)
  {
    fs::create_directory (tmp.path / name, ec);
    if (ec)
    {
      error = "cannot create a folder in '" + tmp.path.string () + "': " + ec.message ();
      return SyntheticDatasetStatus::FAILURE;
    }
  }
  return SyntheticDatasetStatus::OK;
}

/// Generates the scans and writes them into the temporary folder, in parallel over scans.
struct ScanWriter
{
  /// One generator per sensor, all with the options' seed, occlusion, border cut and camera ranges.
  ScanWriter (const SyntheticDatasetOptions& opt, const std::vector<DepthSensor>& sensors, const fs::path& dir,
              DatasetPlan& plan);
  /// Every scan; on a failure or cancellation the error and FAILURE.
  SyntheticDatasetStatus
  run (const std::function<bool (std::size_t, std::size_t)>& progress, std::string& error);
  /// The sensor of a scan: with several, drawn from the scan's own stream, so its other draws do not depend on it.
  std::size_t
  sensorOf (const SyntheticScanId& id) const;
  /// Unknown candidate k (kind k / per, instance k % per); \a err set on a failure.
  void
  writeUnknown (std::size_t k, std::string& err);
  /// Category scan k (category k / per, scan k % per); \a err set on a failure.
  void
  writeScan (std::size_t k, std::string& err);

  const SyntheticDatasetOptions& opt;
  const std::vector<DepthSensor>& sensors;
  const fs::path& dir;
  DatasetPlan& plan;
  std::vector<SyntheticScanGenerator> gens; // one per sensor
};

ScanWriter::ScanWriter (const SyntheticDatasetOptions& opt, const std::vector<DepthSensor>& sensors,
                        const fs::path& dir, DatasetPlan& plan)
    : opt (opt), sensors (sensors), dir (dir), plan (plan), gens (sensors.size ())
{
  for (std::size_t i = 0; i < sensors.size (); ++i)
  {
    gens[i].setSeed (opt.seed);
    gens[i].setMaxOcclusion (opt.occlusion);
    gens[i].setMaxBorderCut (opt.border_cut);
    gens[i].setDistanceRange (opt.min_distance, opt.max_distance);
    gens[i].setElevationRange (opt.min_elevation, opt.max_elevation);
    gens[i].setIntrinsics (sensors[i].intrinsics);
    gens[i].setNoiseModel (sensors[i].noise);
  }
}

std::size_t
ScanWriter::sensorOf (const SyntheticScanId& id) const
{
  if (sensors.size () == 1)
    return 0;
  constexpr std::uint64_t kSensorStream = 5;
  internal::Random rng (
      internal::hashIds ({opt.seed, kSensorStream, static_cast<std::uint64_t> (id.category),
                          static_cast<std::uint64_t> (id.instance), static_cast<std::uint64_t> (id.view)}));
  return static_cast<std::size_t> (rng.index (static_cast<int> (sensors.size ())));
}

void
ScanWriter::writeUnknown (std::size_t k, std::string& err)
{
  const std::size_t per = plan.per;
  const UnknownKind kind = allUnknownKinds ()[k / per];
  const int inst = static_cast<int> (k % per);
  char file[96];
  std::snprintf (file, sizeof (file), "%s/%s_%03d.pcd", plan.names[k / per].c_str (), plan.names[k / per].c_str (),
                 inst);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string what;
  if (!gens[0].generateUnknown (kind, inst, cloud, &what))
    err = std::string ("cannot generate ") + file;
  else if (writePlain (dir / file, pcdBinaryBytes (cloud), err))
  {
    plan.rows[k] = std::string (file) + "," + unknownKindName (kind) + "," + std::to_string (inst) + "," +
                   std::to_string (cloud.size ()) + "," + sensors[0].name + ",\"" + what + "\"\n";
    plan.counts[k] = cloud.size ();
  }
}

void
ScanWriter::writeScan (std::size_t k, std::string& err)
{
  const ShapeCategory cat = opt.categories[k / plan.per];
  const SyntheticScanId id = syntheticScanId (cat, static_cast<int> (k % plan.per), opt.instances_per_category);
  SyntheticScan scan;
  const std::size_t sensor = sensorOf (id);
  if (!gens[sensor].generate (id, scan))
  {
    err = "cannot generate " + syntheticScanPath (id);
    return;
  }
  const std::string rel = syntheticScanPath (id);
  if (writePlain (dir / rel, pcdBinaryBytes (*scan.cloud), err))
  {
    plan.rows[k] = formatRow (rel, scan, sensors[sensor].name);
    plan.counts[k] = scan.cloud->size ();
    if (plan.want_preview)
      plan.thumbs[k] = thumbnail (scan, plan.thumb);
  }
}

SyntheticDatasetStatus
ScanWriter::run (const std::function<bool (std::size_t, std::size_t)>& progress, std::string& error)
{
  const std::size_t total = plan.total;
  std::atomic<bool> failed (false), cancelled (false);
  std::string first_error;
  std::size_t done = 0;
  const int threads = opt.threads > 0 ? opt.threads : omp_get_max_threads ();

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long k = 0; k < static_cast<long> (total); ++k)
  {
    if (failed.load () || cancelled.load ())
      continue;
    std::string err;
    try
    {
      if (plan.unknowns)
        writeUnknown (static_cast<std::size_t> (k), err);
      else
        writeScan (static_cast<std::size_t> (k), err);
    }
    catch (const std::exception& e)
    {
      err = std::string ("unexpected error: ") + e.what ();
    }
#pragma omp critical(shape_motif_synth_progress)
    {
      if (!err.empty () && !failed.load ())
      {
        first_error = err;
        failed.store (true);
      }
      ++done;
      if (progress && !failed.load () && !progress (done, total))
        cancelled.store (true);
    }
  }
  if (failed.load ())
  {
    error = first_error;
    return SyntheticDatasetStatus::FAILURE;
  }
  if (cancelled.load ())
  {
    error = "cancelled";
    return SyntheticDatasetStatus::FAILURE;
  }
  return SyntheticDatasetStatus::OK;
}

/// index.csv: the header, then the scans' rows in scan order.
std::string
indexText (const DatasetPlan& plan)
{
  std::string index = plan.unknowns ? std::string ("file,kind,instance,points,sensor,description\n")
                                    : std::string (kSyntheticIndexHeader) + "\n";
  for (const std::string& r : plan.rows)
    index += r;
  return index;
}

/// The manifest: what was generated, with which settings, cameras and noise models.
std::string
manifestText (const SyntheticDatasetOptions& opt, const DatasetPlan& plan, const std::vector<DepthSensor>& sensors)
{
  std::ostringstream manifest;
  manifest << kManifestFirstLine << "\n"
           << "generator=shape_motif_synth\n"
           << "seed=" << opt.seed << "\n"
           << "scans_per_category=" << opt.scans_per_category << "\n"
           << "instances_per_category=" << opt.instances_per_category << "\n"
           << "occlusion=" << opt.occlusion << "\n"
           << (opt.border_cut > 0.0 ? "border_cut=" + std::to_string (opt.border_cut) + "\n" : std::string ())
           << (plan.unknowns ? "unknown_per_kind=" + std::to_string (opt.unknown_per_kind) + "\nunknown_kinds="
                             : "categories=");
  for (std::size_t i = 0; i < plan.names.size (); ++i)
    manifest << (i ? "," : "") << plan.names[i];
  manifest << "\n";
  for (const DepthSensor& sensor : sensors)
  {
    const KinectIntrinsics& K = sensor.intrinsics;
    const KinectNoiseModel& N = sensor.noise;
    manifest << "camera=" << sensor.name << " width=" << K.width << " height=" << K.height << " fx=" << K.fx
             << " fy=" << K.fy << " cx=" << K.cx << " cy=" << K.cy << "\n"
             << "noise=" << (N.stereo_disparity_sigma > 0.0 ? "stereo" : "nguyen_izadi_lovell_2012")
             << " baseline=" << N.baseline << " disparity_step=" << N.disparity_step
             << " disparity_sigma=" << N.stereo_disparity_sigma << " correlation_pixels=" << N.correlation_pixels
             << " white_fraction=" << N.white_fraction << "\n";
  }
  manifest << "distance=" << opt.min_distance << "," << opt.max_distance << " elevation_rad=" << opt.min_elevation
           << "," << opt.max_elevation << "\n"
           << "scan_naming=scan s shows instance s % instances_per_category from view s / instances_per_category\n";
  return manifest.str ();
}

/// Renames the finished temporary folder onto \a out, swapping out a previous dataset there.
SyntheticDatasetStatus
commitDataset (TempFolder& tmp, const fs::path& out, std::string& error)
{
  const fs::path parent = out.parent_path ();
  std::error_code ec;
  if (fs::exists (fs::symlink_status (out, ec)) && !folderIsEmpty (out))
  {
    if (!isSyntheticDataset (out.string ()))
    {
      error = "refusing to overwrite '" + out.string () + "': it changed while the dataset was generated";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    // Swap the new dataset in atomically; the old one ends up in the temporary and is removed.
    if (::renameat2 (AT_FDCWD, tmp.path.c_str (), AT_FDCWD, out.c_str (), RENAME_EXCHANGE) != 0)
    {
      // Filesystems without RENAME_EXCHANGE: move the old one aside first.
      std::string aside = (parent / ("." + out.filename ().string () + ".synth-old-XXXXXX")).string ();
      if (!::mkdtemp (&aside[0]) || std::rename (out.c_str (), aside.c_str ()) != 0 ||
          std::rename (tmp.path.c_str (), out.c_str ()) != 0)
      {
        error = "cannot replace '" + out.string () + "': " + std::strerror (errno);
        return SyntheticDatasetStatus::FAILURE;
      }
      fs::remove_all (aside, ec);
      tmp.keep = true;
    }
  }
  else if (std::rename (tmp.path.c_str (), out.c_str ()) != 0)
  {
    error = "cannot rename the finished dataset onto '" + out.string () + "': " + std::strerror (errno);
    return SyntheticDatasetStatus::FAILURE;
  }
  else
  {
    tmp.keep = true;
  }
  return SyntheticDatasetStatus::OK;
}

/// The visible-point counts per folder, for the caller.
void
fillSummary (const SyntheticDatasetOptions& opt, const DatasetPlan& plan, SyntheticDatasetSummary& summary)
{
  summary.categories = plan.unknowns ? std::vector<ShapeCategory> () : opt.categories;
  summary.names = plan.names;
  summary.points.assign (plan.names.size (), {});
  for (std::size_t k = 0; k < plan.total; ++k)
    summary.points[k / plan.per].push_back (plan.counts[k]);
  summary.scans = plan.total;
}

/// The preview contact sheet: rows = categories, columns = scans.
internal::RgbImage
contactSheet (const std::vector<ShapeCategory>& categories, const DatasetPlan& plan)
{
  const int thumb = plan.thumb;
  const std::size_t per = plan.per, n_cat = plan.names.size ();
  const int gap = 2, label = 8 * 6 * 2 + 8;
  internal::RgbImage sheet (label + static_cast<int> (per) * (thumb + gap) + gap,
                            static_cast<int> (n_cat) * (thumb + gap) + gap, 10, 10, 14);
  for (std::size_t c = 0; c < n_cat; ++c)
  {
    const int y0 = gap + static_cast<int> (c) * (thumb + gap);
    sheet.drawText (6, y0 + thumb / 2 - 7, shapeCategoryName (categories[c]), 2, 230, 230, 230);
    for (std::size_t s = 0; s < per; ++s)
    {
      const internal::RgbImage& t = plan.thumbs[c * per + s];
      const int x0 = label + gap + static_cast<int> (s) * (thumb + gap);
      for (int y = 0; y < t.height; ++y)
        std::memcpy (&sheet.data[(static_cast<std::size_t> (y0 + y) * sheet.width + x0) * 3],
                     &t.data[static_cast<std::size_t> (y) * t.width * 3], static_cast<std::size_t> (t.width) * 3);
    }
  }
  return sheet;
}

/// Encodes and writes the contact sheet (the dataset is already in place).
SyntheticDatasetStatus
writePreview (const SyntheticDatasetOptions& opt, const DatasetPlan& plan, std::string& error)
{
  std::string werr;
  const std::string png = internal::encodePng (contactSheet (opt.categories, plan));
  if (png.empty () || !writeFileAtomic (opt.preview_png, png, &werr))
  {
    error =
        "the dataset was written, but not the preview: " + (png.empty () ? std::string ("PNG encoding failed") : werr);
    return SyntheticDatasetStatus::FAILURE;
  }
  return SyntheticDatasetStatus::OK;
}
} // namespace

SyntheticDatasetStatus
writeSyntheticDataset (const SyntheticDatasetOptions& opt, std::string& error, SyntheticDatasetSummary* summary,
                       const std::function<bool (std::size_t, std::size_t)>& progress)
{
  error.clear ();
  if (summary)
    *summary = SyntheticDatasetSummary ();
  // ---- validate everything before touching the disk ----
  std::vector<DepthSensor> sensors;
  fs::path out;
  if (!checkOptions (opt, sensors, error) || !resolveOutputFolder (opt.output_dir, out, error) ||
      !checkPreviewFolder (opt.preview_png, error) || !prepareOutputFolder (out, error))
    return SyntheticDatasetStatus::BAD_INPUT;
  DatasetPlan plan (opt);
  TempFolder tmp;
  SyntheticDatasetStatus status = makeTempFolder (out, plan.names, tmp, error);
  if (status != SyntheticDatasetStatus::OK)
    return status;

  // ---- generate, in parallel over scans ----
  // One generator per sensor; with several, each scan's sensor is drawn from
  // its own stream, so the other draws of a scan do not depend on it.
  status = ScanWriter (opt, sensors, tmp.path, plan).run (progress, error);
  if (status != SyntheticDatasetStatus::OK)
    return status;

  // ---- index, manifest, then commit by rename ----
  std::string werr;
  if (!writeFileAtomic ((tmp.path / "index.csv").string (), indexText (plan), &werr) ||
      !writeFileAtomic ((tmp.path / kSyntheticManifestName).string (), manifestText (opt, plan, sensors), &werr))
  {
    error = werr;
    return SyntheticDatasetStatus::FAILURE;
  }
  syncFolder (tmp.path);
  status = commitDataset (tmp, out, error);
  if (status != SyntheticDatasetStatus::OK)
    return status;
  syncFolder (out.parent_path ());
  if (summary)
    fillSummary (opt, plan, *summary);
  return plan.want_preview ? writePreview (opt, plan, error) : SyntheticDatasetStatus::OK;
}

} // namespace shape_motif
} // namespace pcl
