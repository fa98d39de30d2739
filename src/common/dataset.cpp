#include <pcl_shape_motif/dataset.h>

#include "pcd_viewpoint.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <sys/stat.h>

namespace pcl
{
namespace shape_motif
{
namespace
{
bool
isDirectory (const std::string& path)
{
  struct stat st;
  return ::stat (path.c_str (), &st) == 0 && S_ISDIR (st.st_mode);
}

bool
isRegularFile (const std::string& path)
{
  struct stat st;
  return ::stat (path.c_str (), &st) == 0 && S_ISREG (st.st_mode);
}

/// Sorted entry names of \a dir (without "." entries); false if unreadable.
bool
listDirectory (const std::string& dir, std::vector<std::string>& names)
{
  names.clear ();
  DIR* d = ::opendir (dir.c_str ());
  if (!d)
    return false;
  while (const dirent* e = ::readdir (d))
  {
    if (e->d_name[0] == '.')
      continue;
    names.emplace_back (e->d_name);
  }
  ::closedir (d);
  std::sort (names.begin (), names.end ());
  return true;
}

bool
endsWith (const std::string& s, const std::string& suffix)
{
  return s.size () >= suffix.size () && s.compare (s.size () - suffix.size (), suffix.size (), suffix) == 0;
}

const pcl::PCLPointField*
findField (const pcl::PCLPointCloud2& blob, const std::string& name)
{
  for (const auto& f : blob.fields)
    if (f.name == name)
      return &f;
  return nullptr;
}

/// Reads one scalar of any PCD datatype as double.
double
readScalar (const std::uint8_t* p, std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
  {
    std::int8_t v;
    std::memcpy (&v, p, 1);
    return v;
  }
  case pcl::PCLPointField::UINT8:
  {
    std::uint8_t v;
    std::memcpy (&v, p, 1);
    return v;
  }
  case pcl::PCLPointField::INT16:
  {
    std::int16_t v;
    std::memcpy (&v, p, 2);
    return v;
  }
  case pcl::PCLPointField::UINT16:
  {
    std::uint16_t v;
    std::memcpy (&v, p, 2);
    return v;
  }
  case pcl::PCLPointField::INT32:
  {
    std::int32_t v;
    std::memcpy (&v, p, 4);
    return v;
  }
  case pcl::PCLPointField::UINT32:
  {
    std::uint32_t v;
    std::memcpy (&v, p, 4);
    return v;
  }
  case pcl::PCLPointField::FLOAT32:
  {
    float v;
    std::memcpy (&v, p, 4);
    return v;
  }
  case pcl::PCLPointField::FLOAT64:
  {
    double v;
    std::memcpy (&v, p, 8);
    return v;
  }
  default:
    return std::nan ("");
  }
}

std::size_t
datatypeSize (std::uint8_t datatype)
{
  switch (datatype)
  {
  case pcl::PCLPointField::INT8:
  case pcl::PCLPointField::UINT8:
    return 1;
  case pcl::PCLPointField::INT16:
  case pcl::PCLPointField::UINT16:
    return 2;
  case pcl::PCLPointField::INT32:
  case pcl::PCLPointField::UINT32:
  case pcl::PCLPointField::FLOAT32:
    return 4;
  case pcl::PCLPointField::FLOAT64:
    return 8;
  default:
    return 0;
  }
}

bool
fail (std::string* error, const std::string& message)
{
  if (error)
    *error = message;
  return false;
}
} // namespace

bool
checkPcdFile (const std::string& path, std::string* error)
{
  const std::string where = "'" + path + "': ";
  if (!isRegularFile (path))
    return fail (error, where + "no such file");
  std::FILE* f = std::fopen (path.c_str (), "rb");
  if (!f)
    return fail (error, where + "cannot be opened");
  // PCDReader 1.13 accepts a header without FIELDS/DATA (e.g. any text file)
  // and then crashes in read(): check the header lines ourselves first.
  std::string header;
  char buf[4096];
  bool have_data = false;
  std::vector<std::string> keys;
  std::size_t n_fields = 0, n_size = 0, n_type = 0;
  while (!have_data && header.size () < (1u << 16) && std::fgets (buf, sizeof buf, f))
  {
    std::string line (buf);
    header += line;
    while (!line.empty () && (line.back () == '\n' || line.back () == '\r'))
      line.pop_back ();
    if (line.empty () || line[0] == '#')
      continue;
    const std::string key = line.substr (0, line.find (' '));
    auto count = [&line] {
      std::size_t c = 0;
      bool in = false;
      for (std::size_t i = line.find (' '); i < line.size (); ++i)
      {
        const bool sp = line[i] == ' ' || line[i] == '\t';
        c += (!sp && !in) ? 1 : 0;
        in = !sp;
      }
      return c;
    };
    if (key == "FIELDS" || key == "COLUMNS")
      n_fields = count ();
    else if (key == "SIZE")
      n_size = count ();
    else if (key == "TYPE")
      n_type = count ();
    else if (key == "DATA")
      have_data = true;
    else if (key != "VERSION" && key != "COUNT" && key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT" &&
             key != "POINTS")
    {
      std::fclose (f);
      return fail (error, where + "not a PCD file (unexpected header line '" + line.substr (0, 40) + "')");
    }
    keys.push_back (key);
  }
  std::fclose (f);
  auto has = [&keys] (const char* k) { return std::find (keys.begin (), keys.end (), k) != keys.end (); };
  if (!have_data || n_fields == 0 || !has ("WIDTH") || !has ("POINTS"))
    return fail (error, where + "not a PCD file (header without FIELDS, WIDTH, POINTS or DATA)");
  if (n_size != n_fields || n_type != n_fields)
    return fail (error, where + "corrupt PCD header (FIELDS, SIZE and TYPE differ in length)");
  return true;
}

std::vector<std::size_t>
Dataset::getLabels () const
{
  std::vector<std::size_t> labels;
  labels.reserve (objects.size ());
  for (const auto& o : objects)
    labels.push_back (o.category);
  return labels;
}

std::vector<std::size_t>
Dataset::getCategoryCounts () const
{
  std::vector<std::size_t> counts (categories.size (), 0);
  for (const auto& o : objects)
    if (o.category < counts.size ())
      ++counts[o.category];
  return counts;
}

bool
loadObjectCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels,
                 std::string* error)
{
  cloud.clear ();
  labels.clear ();
  const std::string where = "'" + path + "': ";
  if (!checkPcdFile (path, error))
    return false;

  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // Probe the header first so that a non-PCD file gets a clear message;
  // PCDReader prints its own PCL_ERROR lines in either case.
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader (path, blob, origin, orientation, version, data_type, data_idx) < 0)
    return fail (error, where + "not a PCD file (unreadable header)");
  // The VIEWPOINT is the sensor pose the front end describes the candidate in.
  if (!internal::usableViewpoint (origin, orientation))
    return fail (error, where + "the VIEWPOINT position is not finite");
  if (reader.read (path, blob) < 0)
    return fail (error, where + "truncated or corrupt PCD data");

  const pcl::PCLPointField* fx = findField (blob, "x");
  const pcl::PCLPointField* fy = findField (blob, "y");
  const pcl::PCLPointField* fz = findField (blob, "z");
  if (!fx || !fy || !fz)
    return fail (error, where + "has no x/y/z fields");
  const pcl::PCLPointField* fl = findField (blob, "label");

  const std::size_t n = static_cast<std::size_t> (blob.width) * blob.height;
  // PCDReader has checked the sizes, but a hand-made header could still
  // place a field beyond the point: check before reading.
  for (const pcl::PCLPointField* f : {fx, fy, fz, fl})
    if (f && (datatypeSize (f->datatype) == 0 || f->offset + datatypeSize (f->datatype) > blob.point_step))
      return fail (error, where + "field '" + f->name + "' has a bad type or offset");
  if (blob.data.size () < static_cast<std::size_t> (blob.row_step) * blob.height ||
      static_cast<std::size_t> (blob.point_step) * blob.width > blob.row_step)
    return fail (error, where + "truncated or corrupt PCD data");

  cloud.reserve (n);
  for (std::uint32_t r = 0; r < blob.height; ++r)
    for (std::uint32_t c = 0; c < blob.width; ++c)
    {
      const std::uint8_t* p = blob.data.data () + static_cast<std::size_t> (r) * blob.row_step +
                              static_cast<std::size_t> (c) * blob.point_step;
      const double x = readScalar (p + fx->offset, fx->datatype);
      const double y = readScalar (p + fy->offset, fy->datatype);
      const double z = readScalar (p + fz->offset, fz->datatype);
      if (!std::isfinite (x) || !std::isfinite (y) || !std::isfinite (z))
        continue;
      cloud.push_back (pcl::PointXYZ (static_cast<float> (x), static_cast<float> (y), static_cast<float> (z)));
      if (fl)
      {
        const double l = readScalar (p + fl->offset, fl->datatype);
        labels.push_back (std::isfinite (l) && l >= 0.0 ? static_cast<std::uint32_t> (l) : 0u);
      }
    }
  cloud.width = static_cast<std::uint32_t> (cloud.size ());
  cloud.height = 1;
  cloud.is_dense = true;
  // The VIEWPOINT: the sensor pose in the cloud's frame.
  cloud.sensor_origin_ = origin;
  cloud.sensor_orientation_ = orientation;
  return true;
}

bool
loadDataset (const std::string& dir, Dataset& dataset, const DatasetLoadOptions& options, std::string* error)
{
  dataset = Dataset ();
  if (!isDirectory (dir))
    return fail (error, "'" + dir + "': not a folder");
  std::vector<std::string> entries;
  if (!listDirectory (dir, entries))
    return fail (error, "'" + dir + "': cannot list the folder");

  Dataset out;
  for (const auto& name : entries)
  {
    const std::string cat_dir = dir + "/" + name;
    if (!isDirectory (cat_dir))
      continue;
    std::vector<std::string> files;
    if (!listDirectory (cat_dir, files))
      return fail (error, "'" + cat_dir + "': cannot list the folder");
    std::vector<DatasetObject> objects;
    for (const auto& file : files)
    {
      if (!endsWith (file, ".pcd"))
        continue;
      DatasetObject obj;
      obj.path = cat_dir + "/" + file;
      std::string problem;
      bool ok = true;
      if (!options.load_clouds)
        ok = checkPcdFile (obj.path, &problem); // listed only: the caller loads it
      else
      {
        obj.cloud.reset (new pcl::PointCloud<pcl::PointXYZ>);
        ok = loadObjectCloud (obj.path, *obj.cloud, obj.labels, &problem);
      }
      if (!options.segments_from_label)
        obj.labels.clear ();
      if (ok && obj.cloud && obj.cloud->size () < std::max<std::size_t> (options.min_points, 1))
      {
        ok = false;
        problem = "'" + obj.path + "': " + std::to_string (obj.cloud->size ()) +
                  " finite points, fewer than the minimum of " +
                  std::to_string (std::max<std::size_t> (options.min_points, 1));
      }
      if (!ok)
      {
        if (!options.skip_bad_files)
          return fail (error, problem);
        out.warnings.push_back ("skipped " + problem);
        continue;
      }
      objects.push_back (std::move (obj));
    }
    if (objects.empty ())
    {
      out.warnings.push_back ("skipped category folder '" + cat_dir + "': no usable .pcd files");
      continue;
    }
    for (auto& o : objects)
    {
      o.category = out.categories.size ();
      out.objects.push_back (std::move (o));
    }
    out.categories.push_back (name);
  }
  if (out.categories.empty ())
    return fail (error, "'" + dir + "': no category folder with .pcd objects (expected DIR/<category>/*.pcd)");
  if (out.categories.size () < options.min_categories)
    return fail (error, "'" + dir + "': " + std::to_string (out.categories.size ()) + " categor" +
                            (out.categories.size () == 1 ? "y" : "ies") + ", at least " +
                            std::to_string (options.min_categories) + " needed");
  dataset = std::move (out);
  return true;
}

} // namespace shape_motif
} // namespace pcl
