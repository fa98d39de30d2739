// shape_motif_extract: split labeled scenes (mOSD label scheme) into one PCD
// per object, in the dataset layout DIR/<category>/<scene>_<object>.pcd.

#include "common/app_util.h"

#include "common/atomic_file.h"
#include <pcl_shape_motif/dataset.h>
#include <pcl_shape_motif/labeled_scene.h>
#include <pcl_shape_motif/voxel_grid.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <boost/program_options.hpp>

#include <algorithm>
#include <cstdint>
#include <cerrno>
#include <cstring>
#include <dirent.h>
#include <iostream>
#include <regex>
#include <sys/stat.h>

namespace po = boost::program_options;
using namespace shape_motif_apps;

namespace
{
const char* kApp = "shape_motif_extract";

bool
exists (const std::string& p)
{
  struct stat st;
  return ::stat (p.c_str (), &st) == 0;
}

bool
isDir (const std::string& p)
{
  struct stat st;
  return ::stat (p.c_str (), &st) == 0 && S_ISDIR (st.st_mode);
}

/// mkdir -p; false with a message on failure.
bool
makeDirs (const std::string& path, std::string& error)
{
  std::string cur;
  for (std::size_t i = 0; i <= path.size (); ++i)
  {
    if (i == path.size () || path[i] == '/')
    {
      if (!cur.empty () && !isDir (cur) && ::mkdir (cur.c_str (), 0777) != 0 && errno != EEXIST)
      {
        error = "cannot create folder '" + cur + "': " + std::strerror (errno);
        return false;
      }
    }
    if (i < path.size ())
      cur += path[i];
  }
  return true;
}

std::string
stem (const std::string& path)
{
  std::string name = path.substr (path.find_last_of ('/') + 1);
  const auto dot = name.rfind ('.');
  return dot == std::string::npos ? name : name.substr (0, dot);
}

bool
validCategory (const std::string& c)
{
  return !c.empty () && c != "." && c != ".." && c.find ('/') == std::string::npos && c[0] != '.';
}

/// The category of an mOSD learn scene per the dataset README (learn0-24
/// boxes, learn33-44 cylindric objects); empty for learn25-32 (mixed,
/// unlabeled) and for names that are not learn scenes.
std::string
mosdLearnCategory (const std::string& scene)
{
  static const std::regex re ("learn([0-9]+)");
  std::smatch m;
  if (!std::regex_match (scene, m, re))
    return "";
  const int n = std::stoi (m[1].str ());
  if (n >= 0 && n <= 24)
    return "box";
  if (n >= 33 && n <= 44)
    return "can";
  return "";
}

/// Binary PCD bytes of one object: FIELDS x y z rgb label (the object's points
/// and part labels, so that pre-computed segments survive), or x y z only
/// (what a user's own clustering hands over). With \a leaf > 0 the x y z
/// points are replaced by the centroids of the classifier's own voxel grid
/// (voxelGrid) of that leaf.
std::string
objectPcd (const pcl::PointCloud<pcl::PointXYZRGBL>& scene, const pcl::shape_motif::LabeledObject& obj, bool xyz_only,
           double leaf)
{
  struct Point
  {
    float x, y, z, rgb;
    std::uint32_t label;
  };
  std::vector<Point> points;
  points.reserve (obj.indices.size ());
  for (std::size_t i = 0; i < obj.indices.size (); ++i)
  {
    const auto& p = scene[obj.indices[i]];
    points.push_back ({p.x, p.y, p.z, p.rgb, obj.part_labels[i]});
  }
  if (leaf > 0.0)
  {
    pcl::PointCloud<pcl::PointXYZ> xyz, centroids;
    for (const Point& q : points)
      xyz.push_back (pcl::PointXYZ (q.x, q.y, q.z));
    pcl::shape_motif::voxelGrid (xyz, nullptr, nullptr, static_cast<float> (leaf), centroids);
    points.clear ();
    for (const auto& c : centroids)
      points.push_back ({c.x, c.y, c.z, 0.f, 0});
  }
  const std::uint32_t nfields = xyz_only ? 3 : 5, step = 4 * nfields;
  pcl::PCLPointCloud2 blob;
  blob.width = static_cast<std::uint32_t> (points.size ());
  blob.height = 1;
  blob.is_dense = true;
  const char* names[] = {"x", "y", "z", "rgb", "label"};
  for (std::uint32_t f = 0; f < nfields; ++f)
  {
    pcl::PCLPointField field;
    field.name = names[f];
    field.offset = 4 * f;
    field.datatype = f == 4 ? pcl::PCLPointField::UINT32 : pcl::PCLPointField::FLOAT32;
    field.count = 1;
    blob.fields.push_back (field);
  }
  blob.point_step = step;
  blob.row_step = blob.point_step * blob.width;
  blob.data.resize (blob.row_step);
  for (std::size_t i = 0; i < points.size (); ++i)
    std::memcpy (blob.data.data () + step * i, &points[i], step);
  pcl::PCDWriter writer;
  // generateHeaderBinary stops after POINTS; writeBinary adds the DATA line.
  std::string bytes = writer.generateHeaderBinary (blob, scene.sensor_origin_, scene.sensor_orientation_);
  bytes += "DATA binary\n";
  bytes.append (reinterpret_cast<const char*> (blob.data.data ()), blob.data.size ());
  return bytes;
}

struct Job
{
  std::string scene_path;
  std::string category;
};
} // namespace

int
main (int argc, char** argv)
{
  po::options_description desc (
      "Usage: shape_motif_extract (--scene FILE.pcd | --scenes DIR) --out DIR [options]\n"
      "Splits labeled scenes (mOSD scheme: object id = label/10 for labels >= 20; table labels 1-9\n"
      "and NaN points dropped) into one binary PCD per object (FIELDS x y z rgb label, the part\n"
      "labels kept for --segments-from-label; or x y z only), written to DIR/<category>/<scene>_<object>.pcd.\n"
      "Existing files are never overwritten (exit 2). Exit codes: 0 ok, 2 bad usage or input, 1 other.\n"
      "Options");
  // clang-format off
  desc.add_options ()
    ("help,h", "show this help")
    ("scene", po::value<std::string> (), "one labeled scene (PCD)")
    ("scenes", po::value<std::string> (), "a folder of labeled scenes (*.pcd, sorted)")
    ("out", po::value<std::string> (), "dataset folder to write into (created if missing)")
    ("category", po::value<std::string> (), "category folder of the objects (default: unknown)")
    ("mosd-categories", "category from the mOSD learn README: learn0-24 -> box, learn33-44 -> can; other scenes (learn25-32: mixed, unlabeled) are skipped unless --category is given")
    ("min-points", po::value<std::size_t> ()->default_value (500), "drop objects with fewer finite points")
    ("xyz-only", "write x y z only (no rgb, no part labels): objects as a user's own clustering gives them")
    ("leaf", po::value<double> ()->default_value (0.0), "with --xyz-only: replace the points by the centroids of a voxel grid of this leaf (m), e.g. 0.005 (the classifier's own); 0 keeps every point");
  // clang-format on
  po::variables_map vm;
  if (const int code = parseCommandLine (argc, argv, kApp, desc, vm); code >= 0)
    return code;
  if (vm.count ("scene") == vm.count ("scenes"))
    return fail (kApp, "give exactly one of --scene FILE or --scenes DIR (see --help)", kExitBadInput);
  if (!vm.count ("out"))
    return fail (kApp, "--out DIR is required (see --help)", kExitBadInput);
  const std::string out = vm["out"].as<std::string> ();
  if (const int code = checkOutputFolder (kApp, "--out", out); code >= 0)
    return code;
  const bool mosd = vm.count ("mosd-categories") > 0;
  const std::string fixed_category = vm.count ("category") ? vm["category"].as<std::string> () : "";
  if (vm.count ("category") && !validCategory (fixed_category))
    return fail (kApp, "--category '" + fixed_category + "' is not a valid folder name", kExitBadInput);
  const std::size_t min_points = vm["min-points"].as<std::size_t> ();
  const bool xyz_only = vm.count ("xyz-only") > 0;
  const double leaf = vm["leaf"].as<double> ();
  if (!(leaf >= 0.0 && leaf <= 1.0))
    return fail (kApp, "--leaf must be in [0, 1] m", kExitBadInput);
  if (leaf > 0.0 && !xyz_only)
    return fail (kApp, "--leaf needs --xyz-only (part labels are not averaged)", kExitBadInput);

  std::vector<std::string> scenes;
  if (vm.count ("scene"))
    scenes.push_back (vm["scene"].as<std::string> ());
  else
  {
    const std::string dir = vm["scenes"].as<std::string> ();
    DIR* d = ::opendir (dir.c_str ());
    if (!d)
      return fail (kApp, "'" + dir + "': not a readable folder", kExitBadInput);
    while (const dirent* e = ::readdir (d))
    {
      const std::string name = e->d_name;
      if (name.size () > 4 && name.compare (name.size () - 4, 4, ".pcd") == 0 && name[0] != '.')
        scenes.push_back (dir + "/" + name);
    }
    ::closedir (d);
    std::sort (scenes.begin (), scenes.end ());
    if (scenes.empty ())
      return fail (kApp, "'" + dir + "': no .pcd scenes", kExitBadInput);
  }

  std::vector<Job> jobs;
  for (const auto& s : scenes)
  {
    std::string cat = fixed_category;
    if (cat.empty () && mosd)
    {
      cat = mosdLearnCategory (stem (s));
      if (cat.empty ())
      {
        std::cerr << kApp << ": skipping '" << s << "': no mOSD learn category (learn25-32 are mixed)\n";
        continue;
      }
    }
    jobs.push_back ({s, cat.empty () ? "unknown" : cat});
  }

  // Load everything and check every target first, so that bad input or an
  // existing file stops the app before anything is written.
  struct Output
  {
    std::string path, category;
    std::string bytes;
  };
  std::vector<Output> outputs;
  ProgressBar bar ("extract");
  for (std::size_t j = 0; j < jobs.size (); ++j)
  {
    pcl::PointCloud<pcl::PointXYZRGBL> scene;
    std::string error;
    // checkPcdFile first: PCDReader crashes on some non-PCD files.
    if (!pcl::shape_motif::checkPcdFile (jobs[j].scene_path, &error) ||
        !pcl::shape_motif::loadLabeledScene (jobs[j].scene_path, scene, &error))
      return fail (kApp, error, kExitBadInput);
    const auto objects = pcl::shape_motif::extractLabeledObjects (scene, min_points);
    for (const auto& obj : objects)
    {
      Output o;
      o.category = jobs[j].category;
      o.path = out + "/" + o.category + "/" + stem (jobs[j].scene_path) + "_" + std::to_string (obj.id) + ".pcd";
      if (exists (o.path))
        return fail (kApp, "'" + o.path + "' exists (never overwritten; choose another --out)", kExitBadInput);
      o.bytes = objectPcd (scene, obj, xyz_only, leaf);
      outputs.push_back (std::move (o));
    }
    bar.update (j + 1, jobs.size ());
  }
  bar.finish ();
  for (const auto& o : outputs)
  {
    std::string error;
    if (!makeDirs (out + "/" + o.category, error))
      return fail (kApp, error, kExitFailure);
    if (!pcl::shape_motif::writeFileAtomic (o.path, o.bytes, &error))
      return fail (kApp, error, kExitFailure);
    std::cout << o.path << "\n";
  }
  std::cerr << kApp << ": wrote " << outputs.size () << " object(s) from " << jobs.size () << " scene(s) (min "
            << min_points << " points)\n";
  return kExitOk;
}
