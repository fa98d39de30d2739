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

SyntheticDatasetStatus
writeSyntheticDataset (const SyntheticDatasetOptions& opt, std::string& error, SyntheticDatasetSummary* summary,
                       const std::function<bool (std::size_t, std::size_t)>& progress)
{
  error.clear ();
  if (summary)
    *summary = SyntheticDatasetSummary ();
  // ---- validate everything before touching the disk ----
  if (opt.output_dir.empty ())
  {
    error = "no output folder given";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.unknown_per_kind < 0 || opt.unknown_per_kind > 100000)
  {
    error = "the number of unknown candidates per kind must be in [0, 100000] (got " +
            std::to_string (opt.unknown_per_kind) + ")";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.unknown_per_kind > 0 && !opt.preview_png.empty ())
  {
    error = "no preview is drawn for unknown candidates";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.scans_per_category < 1)
  {
    error = "the number of scans per category must be at least 1 (got " + std::to_string (opt.scans_per_category) + ")";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.instances_per_category < 1)
  {
    error = "the number of instances per category must be at least 1 (got " +
            std::to_string (opt.instances_per_category) + ")";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.categories.empty ())
  {
    error = "no categories given";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  for (std::size_t i = 0; i < opt.categories.size (); ++i)
  {
    if (static_cast<std::size_t> (opt.categories[i]) >= kNumShapeCategories)
    {
      error = "invalid category";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    for (std::size_t j = 0; j < i; ++j)
      if (opt.categories[j] == opt.categories[i])
      {
        error = "category '" + shapeCategoryName (opt.categories[i]) + "' is given twice";
        return SyntheticDatasetStatus::BAD_INPUT;
      }
  }
  if (!(opt.occlusion >= 0.0 && opt.occlusion <= 0.9))
  {
    error = "the occlusion must be in [0, 0.9] (got " + std::to_string (opt.occlusion) + ")";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (!(opt.border_cut >= 0.0 && opt.border_cut <= 0.9))
  {
    error = "the border cut must be in [0, 0.9] (got " + std::to_string (opt.border_cut) + ")";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (!(opt.min_distance > 0.0 && opt.max_distance >= opt.min_distance && opt.max_distance <= 20.0))
  {
    error = "the camera distance range must satisfy 0 < min <= max <= 20 m";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (!(opt.min_elevation > 0.0 && opt.max_elevation >= opt.min_elevation && opt.max_elevation < 1.5707963267948966))
  {
    error = "the camera elevation range must satisfy 0 < min <= max < 90 deg";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (!(opt.noise.correlation_pixels >= 0.0 && opt.noise.correlation_pixels <= 20.0) ||
      !(opt.noise.white_fraction >= 0.0 && opt.noise.white_fraction <= 1.0))
  {
    error = "the noise correlation must be in [0, 20] px and its white fraction in [0, 1]";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (opt.sensors.empty ())
  {
    error = "no depth sensor given";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  std::vector<DepthSensor> sensors;
  for (const std::string& name : opt.sensors)
  {
    DepthSensor s;
    if (!depthSensorByName (name, s))
    {
      error = "unknown depth sensor '" + name + "' (known:";
      for (const DepthSensor& known : allDepthSensors ())
        error += " " + known.name;
      error += ")";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    if (name == "kinect_v1")
      s.noise = opt.noise;
    sensors.push_back (s);
  }
  if (opt.threads < 0)
  {
    error = "the number of threads must not be negative";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  std::error_code ec;
  fs::path out = fs::absolute (fs::path (opt.output_dir), ec).lexically_normal ();
  if (out.filename ().empty ())
    out = out.parent_path ();
  if (ec || out.filename ().empty () || out == out.root_path ())
  {
    error = "invalid output folder '" + opt.output_dir + "'";
    return SyntheticDatasetStatus::BAD_INPUT;
  }
  if (!opt.preview_png.empty ())
  {
    const fs::path pp = fs::absolute (fs::path (opt.preview_png), ec).parent_path ();
    if (ec || !fs::is_directory (pp, ec))
    {
      error = "the folder of the preview file '" + opt.preview_png + "' does not exist";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    if (::access (pp.c_str (), W_OK) != 0)
    {
      error = "cannot write the preview file into '" + pp.string () + "': " + std::strerror (errno);
      return SyntheticDatasetStatus::BAD_INPUT;
    }
  }
  const bool exists = fs::exists (fs::symlink_status (out, ec));
  if (exists)
  {
    if (!fs::is_directory (out, ec))
    {
      error = "'" + out.string () + "' exists and is not a folder";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    if (!folderIsEmpty (out) && !isSyntheticDataset (out.string ()))
    {
      error = "refusing to overwrite '" + out.string () + "': it is not empty and not a synthetic dataset (no " +
              kSyntheticManifestName + ")";
      return SyntheticDatasetStatus::BAD_INPUT;
    }
  }
  const fs::path parent = out.parent_path ();
  if (!fs::is_directory (parent, ec))
  {
    fs::create_directories (parent, ec);
    if (ec)
    {
      error = "cannot create the folder '" + parent.string () + "': " + ec.message ();
      return SyntheticDatasetStatus::BAD_INPUT;
    }
  }
  TempFolder tmp;
  {
    std::string tmpl = (parent / ("." + out.filename ().string () + ".synth-tmp-XXXXXX")).string ();
    if (!::mkdtemp (&tmpl[0]))
    {
      error = "cannot write into '" + parent.string () + "': " + std::strerror (errno);
      return SyntheticDatasetStatus::BAD_INPUT;
    }
    tmp.path = tmpl;
  }
  const bool unknowns = opt.unknown_per_kind > 0;
  std::vector<std::string> names;
  if (unknowns)
    for (const UnknownKind k : allUnknownKinds ())
      names.push_back (unknownKindName (k));
  else
    for (const ShapeCategory c : opt.categories)
      names.push_back (shapeCategoryName (c));
  for (const std::string& name : names)
  {
    fs::create_directory (tmp.path / name, ec);
    if (ec)
    {
      error = "cannot create a folder in '" + tmp.path.string () + "': " + ec.message ();
      return SyntheticDatasetStatus::FAILURE;
    }
  }

  // ---- generate, in parallel over scans ----
  // One generator per sensor; with several, each scan's sensor is drawn from
  // its own stream, so the other draws of a scan do not depend on it.
  std::vector<SyntheticScanGenerator> gens (sensors.size ());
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
  auto sensorOf = [&] (const SyntheticScanId& id) -> std::size_t {
    if (sensors.size () == 1)
      return 0;
    constexpr std::uint64_t kSensorStream = 5;
    internal::Random rng (
        internal::hashIds ({opt.seed, kSensorStream, static_cast<std::uint64_t> (id.category),
                            static_cast<std::uint64_t> (id.instance), static_cast<std::uint64_t> (id.view)}));
    return static_cast<std::size_t> (rng.index (static_cast<int> (sensors.size ())));
  };
  const std::size_t n_cat = names.size (),
                    per = static_cast<std::size_t> (unknowns ? opt.unknown_per_kind : opt.scans_per_category);
  const std::size_t total = n_cat * per;
  std::vector<std::string> rows (total);
  std::vector<std::size_t> counts (total, 0);
  const bool want_preview = !opt.preview_png.empty ();
  const int thumb = per > 20 ? 64 : 96;
  std::vector<internal::RgbImage> thumbs;
  if (want_preview)
    thumbs.assign (total, internal::RgbImage (0, 0));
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
      if (unknowns)
      {
        const UnknownKind kind = allUnknownKinds ()[static_cast<std::size_t> (k) / per];
        const int inst = static_cast<int> (static_cast<std::size_t> (k) % per);
        char file[96];
        std::snprintf (file, sizeof (file), "%s/%s_%03d.pcd", names[static_cast<std::size_t> (k) / per].c_str (),
                       names[static_cast<std::size_t> (k) / per].c_str (), inst);
        pcl::PointCloud<pcl::PointXYZ> cloud;
        std::string what;
        if (!gens[0].generateUnknown (kind, inst, cloud, &what))
          err = std::string ("cannot generate ") + file;
        else if (writePlain (tmp.path / file, pcdBinaryBytes (cloud), err))
        {
          rows[k] = std::string (file) + "," + unknownKindName (kind) + "," + std::to_string (inst) + "," +
                    std::to_string (cloud.size ()) + "," + sensors[0].name + ",\"" + what + "\"\n";
          counts[k] = cloud.size ();
        }
      }
      else
      {
        const ShapeCategory cat = opt.categories[static_cast<std::size_t> (k) / per];
        const SyntheticScanId id =
            syntheticScanId (cat, static_cast<int> (static_cast<std::size_t> (k) % per), opt.instances_per_category);
        SyntheticScan scan;
        const std::size_t sensor = sensorOf (id);
        if (!gens[sensor].generate (id, scan))
          err = "cannot generate " + syntheticScanPath (id);
        else
        {
          const std::string rel = syntheticScanPath (id);
          if (writePlain (tmp.path / rel, pcdBinaryBytes (*scan.cloud), err))
          {
            rows[k] = formatRow (rel, scan, sensors[sensor].name);
            counts[k] = scan.cloud->size ();
            if (want_preview)
              thumbs[k] = thumbnail (scan, thumb);
          }
        }
      }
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

  // ---- index, manifest, then commit by rename ----
  std::string index = unknowns ? std::string ("file,kind,instance,points,sensor,description\n")
                               : std::string (kSyntheticIndexHeader) + "\n";
  for (const std::string& r : rows)
    index += r;
  std::ostringstream manifest;
  manifest << kManifestFirstLine << "\n"
           << "generator=shape_motif_synth\n"
           << "seed=" << opt.seed << "\n"
           << "scans_per_category=" << opt.scans_per_category << "\n"
           << "instances_per_category=" << opt.instances_per_category << "\n"
           << "occlusion=" << opt.occlusion << "\n"
           << (opt.border_cut > 0.0 ? "border_cut=" + std::to_string (opt.border_cut) + "\n" : std::string ())
           << (unknowns ? "unknown_per_kind=" + std::to_string (opt.unknown_per_kind) + "\nunknown_kinds="
                        : "categories=");
  for (std::size_t i = 0; i < n_cat; ++i)
    manifest << (i ? "," : "") << names[i];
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
  std::string werr;
  if (!writeFileAtomic ((tmp.path / "index.csv").string (), index, &werr) ||
      !writeFileAtomic ((tmp.path / kSyntheticManifestName).string (), manifest.str (), &werr))
  {
    error = werr;
    return SyntheticDatasetStatus::FAILURE;
  }
  syncFolder (tmp.path);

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
  syncFolder (parent);

  if (summary)
  {
    summary->categories = unknowns ? std::vector<ShapeCategory> () : opt.categories;
    summary->names = names;
    summary->points.assign (n_cat, {});
    for (std::size_t k = 0; k < total; ++k)
      summary->points[k / per].push_back (counts[k]);
    summary->scans = total;
  }

  // ---- preview contact sheet: rows = categories, columns = scans ----
  if (want_preview)
  {
    const int gap = 2, label = 8 * 6 * 2 + 8;
    internal::RgbImage sheet (label + static_cast<int> (per) * (thumb + gap) + gap,
                              static_cast<int> (n_cat) * (thumb + gap) + gap, 10, 10, 14);
    for (std::size_t c = 0; c < n_cat; ++c)
    {
      const int y0 = gap + static_cast<int> (c) * (thumb + gap);
      sheet.drawText (6, y0 + thumb / 2 - 7, shapeCategoryName (opt.categories[c]), 2, 230, 230, 230);
      for (std::size_t s = 0; s < per; ++s)
      {
        const internal::RgbImage& t = thumbs[c * per + s];
        const int x0 = label + gap + static_cast<int> (s) * (thumb + gap);
        for (int y = 0; y < t.height; ++y)
          std::memcpy (&sheet.data[(static_cast<std::size_t> (y0 + y) * sheet.width + x0) * 3],
                       &t.data[static_cast<std::size_t> (y) * t.width * 3], static_cast<std::size_t> (t.width) * 3);
      }
    }
    const std::string png = internal::encodePng (sheet);
    if (png.empty () || !writeFileAtomic (opt.preview_png, png, &werr))
    {
      error = "the dataset was written, but not the preview: " +
              (png.empty () ? std::string ("PNG encoding failed") : werr);
      return SyntheticDatasetStatus::FAILURE;
    }
  }
  return SyntheticDatasetStatus::OK;
}

} // namespace shape_motif
} // namespace pcl
