// The deep baselines' inputs: view frame, range image, sampled points.
#include <pcl_shape_motif/deep/deep_inputs.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
bool
viewFramePoints (const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<Eigen::Vector3f>& points, std::string* error)
{
  points.clear ();
  const Eigen::Vector3f origin = cloud.sensor_origin_.head<3> ();
  const Eigen::Matrix3f to_sensor = cloud.sensor_orientation_.normalized ().toRotationMatrix ().transpose ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const auto& p : cloud)
  {
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      continue;
    points.push_back (to_sensor * (p.getVector3fMap () - origin));
    centroid += points.back ().cast<double> ();
  }
  if (points.empty ())
  {
    if (error)
      *error = "the candidate has no finite point";
    return false;
  }
  centroid /= static_cast<double> (points.size ());
  const Eigen::Vector3f z = centroid.cast<float> ();
  if (!(z.norm () > 1e-6f))
  {
    if (error)
      *error = "the candidate's centroid is at the sensor";
    points.clear ();
    return false;
  }
  const Eigen::Vector3f axis_z = z.normalized ();
  Eigen::Vector3f axis_x = Eigen::Vector3f::UnitX () - axis_z.x () * axis_z;
  if (axis_x.norm () < 1e-3f) // looking along the sensor's x: take its y
    axis_x = Eigen::Vector3f::UnitY () - axis_z.y () * axis_z;
  axis_x.normalize ();
  Eigen::Matrix3f view;
  view.row (0) = axis_x;
  view.row (1) = axis_z.cross (axis_x);
  view.row (2) = axis_z;
  for (auto& p : points)
    p = view * p;
  return true;
}

std::vector<float>
renderRangeImage (const std::vector<Eigen::Vector3f>& points, const RangeImageParameters& params)
{
  const int size = std::max (params.size, 1);
  std::vector<float> image (static_cast<std::size_t> (size) * static_cast<std::size_t> (size), 0.0f);
  if (points.empty ())
    return image;
  double distance = 0.0, nearest = std::numeric_limits<double>::max ();
  for (const auto& p : points)
  {
    distance += p.z ();
    nearest = std::min (nearest, static_cast<double> (p.z ()));
  }
  distance /= static_cast<double> (points.size ());
  if (!(distance > 0.0))
    return image;
  // Pixels per unit of x/z: the window spans the image at the centroid's distance.
  const double focal = static_cast<double> (size) * distance / static_cast<double> (params.window);
  const double c = std::cos (params.rotation), s = std::sin (params.rotation);
  std::vector<float> depth (image.size (), std::numeric_limits<float>::max ());
  for (const auto& p : points)
  {
    if (!(p.z () > 0.0f))
      continue;
    double u = p.x () / p.z (), v = p.y () / p.z ();
    const double ru = c * u - s * v, rv = s * u + c * v;
    u = params.flip ? -ru : ru;
    v = rv;
    const int col = static_cast<int> (std::floor (0.5 * size + focal * u));
    const int row = static_cast<int> (std::floor (0.5 * size + focal * v));
    if (col < 0 || row < 0 || col >= size || row >= size)
      continue;
    auto& d = depth[static_cast<std::size_t> (row) * static_cast<std::size_t> (size) + static_cast<std::size_t> (col)];
    d = std::min (d, p.z ());
  }
  for (std::size_t i = 0; i < image.size (); ++i)
    if (depth[i] < std::numeric_limits<float>::max ())
    {
      const double below = params.depth_scale * (depth[i] - nearest) / params.window;
      image[i] = static_cast<float> (std::max (0.05, 1.0 - below));
    }
  return image;
}

std::vector<float>
samplePoints (const std::vector<Eigen::Vector3f>& points, int count, PointNormalization normalization,
              float metric_scale, std::mt19937_64& rng, float jitter, float rotation)
{
  const std::size_t n = static_cast<std::size_t> (std::max (count, 1));
  std::vector<float> out (3 * n, 0.0f);
  if (points.empty ())
    return out;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const auto& p : points)
    centroid += p.cast<double> ();
  const Eigen::Vector3f c = (centroid / static_cast<double> (points.size ())).cast<float> ();
  // Without replacement when there are enough points (a partial shuffle), else with.
  std::vector<std::size_t> pick (n);
  if (points.size () >= n)
  {
    std::vector<std::size_t> all (points.size ());
    std::iota (all.begin (), all.end (), 0);
    for (std::size_t i = 0; i < n; ++i)
    {
      std::uniform_int_distribution<std::size_t> at (i, all.size () - 1);
      std::swap (all[i], all[at (rng)]);
      pick[i] = all[i];
    }
  }
  else
  {
    std::uniform_int_distribution<std::size_t> at (0, points.size () - 1);
    for (auto& k : pick)
      k = at (rng);
  }
  float scale = 1.0f / std::max (metric_scale, 1e-6f);
  if (normalization == PointNormalization::UNIT_SPHERE)
  {
    float radius = 0.0f;
    for (const auto& p : points)
      radius = std::max (radius, (p - c).norm ());
    scale = radius > 0.0f ? 1.0f / radius : 1.0f;
  }
  const float cr = std::cos (rotation), sr = std::sin (rotation);
  std::normal_distribution<float> noise (0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i)
  {
    Eigen::Vector3f p = points[pick[i]] - c;
    if (jitter > 0.0f)
      p += jitter * Eigen::Vector3f (noise (rng), noise (rng), noise (rng));
    const float x = cr * p.x () - sr * p.y (), y = sr * p.x () + cr * p.y ();
    out[3 * i] = scale * x;
    out[3 * i + 1] = scale * y;
    out[3 * i + 2] = scale * p.z ();
  }
  return out;
}
} // namespace deep
} // namespace shape_motif
} // namespace pcl
