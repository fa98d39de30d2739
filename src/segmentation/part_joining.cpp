// Joins candidate parts of one object: hollowness toward the sensor finds a
// container's inside (which joins the part in front of it), and shared planes
// hidden in between by a nearer object join the pieces of an occluded box.
#include "segmentation/part_joining.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
/// What the interior merge needs of a part: its points at the front end's
/// 5 mm voxels with their normals toward the sensor, and their bounds.
struct PartShape
{
  std::vector<Eigen::Vector3f> voxels;
  std::vector<Eigen::Vector3f> normals; ///< one per voxel, NaN where it has too few neighbours
  Eigen::Vector3f low = Eigen::Vector3f::Constant (std::numeric_limits<float>::max ());
  Eigen::Vector3f high = Eigen::Vector3f::Constant (std::numeric_limits<float>::lowest ());

  Eigen::Vector3f
  centroid () const
  {
    Eigen::Vector3f c = Eigen::Vector3f::Zero ();
    for (const auto& v : voxels)
      c += v;
    return voxels.empty () ? c : Eigen::Vector3f (c / static_cast<float> (voxels.size ()));
  }

  /// The mean of n . (c - x) / rms |c - x| over the voxels (c the centroid):
  /// below 0 for a convex surface seen from the sensor, about 0 for a flat
  /// one, above 0 for a hollow.
  float
  hollowness () const
  {
    const Eigen::Vector3f c = centroid ();
    double toward = 0.0, spread = 0.0;
    std::size_t used = 0;
    for (std::size_t i = 0; i < voxels.size (); ++i)
    {
      if (!normals[i].allFinite ())
        continue;
      const Eigen::Vector3f r = c - voxels[i];
      toward += normals[i].dot (r);
      spread += r.squaredNorm ();
      ++used;
    }
    if (used == 0 || !(spread > 0.0))
      return 0.0f;
    return static_cast<float> (toward / static_cast<double> (used) / std::sqrt (spread / static_cast<double> (used)));
  }

  void
  absorb (const PartShape& other)
  {
    voxels.insert (voxels.end (), other.voxels.begin (), other.voxels.end ());
    normals.insert (normals.end (), other.normals.begin (), other.normals.end ());
    low = low.cwiseMin (other.low);
    high = high.cwiseMax (other.high);
  }
};

constexpr float kShapeLeaf = 0.005f;        ///< voxel leaf of PartShape [m]
constexpr double kShapeNormalRadius = 0.02; ///< normal radius of PartShape [m]

PartShape
partShape (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& part,
           const Eigen::Vector3f& sensor)
{
  auto voxels = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud (cloud);
  grid.setIndices (std::make_shared<pcl::Indices> (part));
  grid.setLeafSize (kShapeLeaf, kShapeLeaf, kShapeLeaf);
  grid.filter (*voxels);
  PartShape shape;
  const Eigen::Vector3f none = Eigen::Vector3f::Constant (std::numeric_limits<float>::quiet_NaN ());
  shape.normals.assign (voxels->size (), none);
  constexpr std::size_t kMinVoxels = 10; // fewer: no surface to judge
  if (voxels->size () >= kMinVoxels)
  {
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
    estimation.setInputCloud (voxels);
    estimation.setSearchMethod (std::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ());
    estimation.setRadiusSearch (kShapeNormalRadius);
    estimation.setViewPoint (sensor.x (), sensor.y (), sensor.z ());
    pcl::PointCloud<pcl::Normal> normals;
    estimation.compute (normals);
    for (std::size_t i = 0; i < voxels->size (); ++i)
      shape.normals[i] = normals[i].getNormalVector3fMap ();
  }
  for (const auto& v : *voxels)
  {
    shape.voxels.push_back (v.getVector3fMap ());
    shape.low = shape.low.cwiseMin (shape.voxels.back ());
    shape.high = shape.high.cwiseMax (shape.voxels.back ());
  }
  return shape;
}

/// Smallest distance between the voxels of \a a and \a b, at most \a limit
/// (\a limit when none is nearer, or when their bounds are farther apart).
float
gapBetween (const PartShape& a, const PartShape& b, float limit)
{
  const Eigen::Vector3f apart = (a.low - b.high).cwiseMax (b.low - a.high).cwiseMax (0.0f);
  if (a.voxels.empty () || b.voxels.empty () || apart.norm () >= limit)
    return limit;
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (const auto& v : b.voxels)
    cloud->push_back (pcl::PointXYZ (v.x (), v.y (), v.z ()));
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  float best = limit * limit;
  pcl::Indices nearest (1);
  std::vector<float> distance (1);
  for (const auto& v : a.voxels)
    if (tree.nearestKSearch (pcl::PointXYZ (v.x (), v.y (), v.z ()), 1, nearest, distance) == 1)
      best = std::min (best, distance[0]);
  return std::sqrt (best);
}

/// A plane of a part (RANSAC on its voxels): unit normal toward the sensor,
/// offset (n . x + d = 0) and its voxels.
struct Face
{
  Eigen::Vector3f normal = Eigen::Vector3f::Zero ();
  float offset = 0.0f;
  std::vector<Eigen::Vector3f> voxels;
};

constexpr float kFaceDistance = 0.006f;     ///< RANSAC inlier distance of a face [m]
constexpr std::size_t kMinFaceVoxels = 30;  ///< smallest face (voxels)
constexpr float kFaceShare = 0.15f;         ///< a face holds at least this share of its part
constexpr float kCoplanarCos = 0.985f;      ///< faces of one plane: normals within 10 degrees
constexpr float kCoplanarDistance = 0.012f; ///< ... and each face's voxels this near the other's plane [m]
constexpr float kBridgeStep = 0.005f;       ///< spacing of the samples along a bridge [m]
constexpr float kSightRadius = 0.008f;      ///< a line of sight's width (chord on the unit sphere)
constexpr float kHiddenMargin = 0.01f;      ///< an occluder is this much nearer than the sample [m]

/// Up to three planes of \a shape, largest first.
std::vector<Face>
facesOf (const PartShape& shape, const Eigen::Vector3f& sensor)
{
  std::vector<Face> faces;
  auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (const auto& v : shape.voxels)
    rest->push_back (pcl::PointXYZ (v.x (), v.y (), v.z ()));
  const std::size_t total = rest->size ();
  while (faces.size () < 3 && rest->size () >= kMinFaceVoxels)
  {
    pcl::SACSegmentation<pcl::PointXYZ> sac; // seeded with a fixed number: the same faces every run
    sac.setModelType (pcl::SACMODEL_PLANE);
    sac.setMethodType (pcl::SAC_RANSAC);
    sac.setDistanceThreshold (kFaceDistance);
    sac.setMaxIterations (200);
    sac.setInputCloud (rest);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients plane;
    sac.segment (inliers, plane);
    if (inliers.indices.size () < kMinFaceVoxels ||
        static_cast<float> (inliers.indices.size ()) < kFaceShare * static_cast<float> (total) ||
        plane.values.size () != 4)
      break;
    Face face;
    face.normal = Eigen::Vector3f (plane.values[0], plane.values[1], plane.values[2]);
    face.offset = plane.values[3];
    const float length = face.normal.norm ();
    if (!(length > 0.0f))
      break;
    face.normal /= length;
    face.offset /= length;
    if (face.normal.dot (sensor) + face.offset < 0.0f)
    {
      face.normal = -face.normal;
      face.offset = -face.offset;
    }
    std::vector<bool> in (rest->size (), false);
    for (const auto i : inliers.indices)
    {
      in[static_cast<std::size_t> (i)] = true;
      face.voxels.push_back ((*rest)[static_cast<std::size_t> (i)].getVector3fMap ());
    }
    auto next = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    for (std::size_t i = 0; i < rest->size (); ++i)
      if (!in[i])
        next->push_back ((*rest)[i]);
    rest = next;
    faces.push_back (std::move (face));
  }
  return faces;
}

/// Whether \a a and \a b lie on one plane.
bool
coplanar (const Face& a, const Face& b)
{
  if (a.normal.dot (b.normal) < kCoplanarCos)
    return false;
  auto mean_distance = [] (const Face& plane, const Face& other) {
    double sum = 0.0;
    for (const auto& v : other.voxels)
      sum += std::abs (plane.normal.dot (v) + plane.offset);
    return sum / static_cast<double> (other.voxels.size ());
  };
  return mean_distance (a, b) <= kCoplanarDistance && mean_distance (b, a) <= kCoplanarDistance;
}

/// The nearest pair of voxels of \a a and \a b.
std::pair<Eigen::Vector3f, Eigen::Vector3f>
nearestPair (const Face& a, const Face& b)
{
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (const auto& v : b.voxels)
    cloud->push_back (pcl::PointXYZ (v.x (), v.y (), v.z ()));
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
  pcl::Indices nearest (1);
  std::vector<float> distance (1);
  float best = std::numeric_limits<float>::max ();
  std::pair<Eigen::Vector3f, Eigen::Vector3f> pair (a.voxels.front (), b.voxels.front ());
  for (const auto& v : a.voxels)
    if (tree.nearestKSearch (pcl::PointXYZ (v.x (), v.y (), v.z ()), 1, nearest, distance) == 1 && distance[0] < best)
    {
      best = distance[0];
      pair = {v, b.voxels[static_cast<std::size_t> (nearest[0])]};
    }
  return pair;
}

/// The parts of a cluster set, joined where one object was cut: the inside
/// of a container to its outside, and the pieces of a surface that a nearer
/// object hides in between. Parts are given largest first and taken in that
/// order, so the result is fixed.
class PartJoiner
{
public:
  PartJoiner (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, std::vector<pcl::Indices> parts,
              const CandidateExtractionParameters& p, const Eigen::Vector3f& sensor)
      : parts_ (std::move (parts)), p_ (p), sensor_ (sensor), n_ (parts_.size ()), alive_ (n_, true)
  {
    shapes_.reserve (n_);
    for (const auto& part : parts_)
      shapes_.push_back (partShape (cloud, part, sensor));
    const float limit = std::max ({p.interior_max_gap, p.cluster_tolerance, p.occlusion_max_gap});
    gap_.assign (n_, std::vector<float> (n_, limit));
    for (std::size_t a = 0; a < n_; ++a)
      for (std::size_t b = a + 1; b < n_; ++b)
        gap_[a][b] = gap_[b][a] = gapBetween (shapes_[a], shapes_[b], limit);
    hollow_.resize (n_);
    for (std::size_t k = 0; k < n_; ++k)
      hollow_[k] = shapes_[k].hollowness ();
  }

  /// Two touching parts, each somewhat hollow, join when together they are
  /// more hollow than either (LCCP cuts an inside into pieces at small
  /// concavity tolerances); the pair that gains the most first.
  void
  joinFragments ()
  {
    for (;;)
    {
      std::size_t best_a = n_, best_b = n_;
      float best = 0.0f;
      for (std::size_t a = 0; a < n_; ++a)
        for (std::size_t b = a + 1; b < n_; ++b)
        {
          if (!alive_[a] || !alive_[b] || !(hollow_[a] > 0.0f && hollow_[b] > 0.0f) ||
              gap_[a][b] > p_.cluster_tolerance)
            continue;
          PartShape both = shapes_[a];
          both.absorb (shapes_[b]);
          const float gain = both.hollowness () - std::max (hollow_[a], hollow_[b]);
          if (gain > best)
          {
            best = gain;
            best_a = a;
            best_b = b;
          }
        }
      if (best_a == n_)
        return;
      join (best_a, best_b);
    }
  }

  /// A part of hollowness >= interior_min_hollowness joins the nearest part
  /// nearer to the sensor within interior_max_gap.
  void
  joinInteriors ()
  {
    std::vector<float> range (n_);
    for (std::size_t k = 0; k < n_; ++k)
      range[k] = (shapes_[k].centroid () - sensor_).norm ();
    for (std::size_t b = 0; b < n_; ++b)
    {
      if (!alive_[b] || hollow_[b] < p_.interior_min_hollowness)
        continue;
      std::size_t best = n_;
      float best_gap = p_.interior_max_gap;
      for (std::size_t a = 0; a < n_; ++a)
        if (a != b && alive_[a] && range[a] < range[b] && gap_[b][a] < best_gap)
        {
          best_gap = gap_[b][a];
          best = a;
        }
      if (best != n_)
        join (best, b);
    }
  }

  /// Two parts with faces on one plane join when the plane between them (up
  /// to occlusion_max_gap wide; touching faces need nothing between them) is
  /// hidden from the sensor by something nearer: a box seen on both sides of
  /// the box standing on it or in front of it. Where the plane between them
  /// is seen through, or not seen at all, they stay apart.
  void
  joinOccludedSurfaces ()
  {
    std::vector<std::vector<Face>> faces (n_);
    for (std::size_t k = 0; k < n_; ++k)
      if (alive_[k])
        faces[k] = facesOf (shapes_[k], sensor_);
    buildSight ();
    bool joined = true;
    while (joined)
    {
      joined = false;
      for (std::size_t a = 0; a < n_ && !joined; ++a)
        for (std::size_t b = a + 1; b < n_ && !joined; ++b)
          if (alive_[a] && alive_[b] && gap_[a][b] < p_.occlusion_max_gap && bridged (faces[a], faces[b]))
          {
            join (a, b);
            faces[a].insert (faces[a].end (), faces[b].begin (), faces[b].end ());
            faces[b].clear ();
            joined = true;
          }
    }
  }

  std::vector<pcl::Indices>
  release ()
  {
    std::vector<pcl::Indices> out;
    for (auto& part : parts_)
      if (!part.empty ())
      {
        std::sort (part.begin (), part.end ());
        out.push_back (std::move (part));
      }
    return out;
  }

private:
  void
  join (std::size_t into, std::size_t from)
  {
    shapes_[into].absorb (shapes_[from]);
    parts_[into].insert (parts_[into].end (), parts_[from].begin (), parts_[from].end ());
    parts_[from].clear ();
    alive_[from] = false;
    for (std::size_t k = 0; k < n_; ++k)
      gap_[into][k] = gap_[k][into] = std::min (gap_[into][k], gap_[from][k]);
    hollow_[into] = shapes_[into].hollowness ();
  }

  /// The lines of sight to every voxel of every part: directions from the
  /// sensor (unit vectors) and ranges.
  void
  buildSight ()
  {
    auto directions = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    for (const auto& shape : shapes_)
      for (const auto& v : shape.voxels)
      {
        const Eigen::Vector3f ray = v - sensor_;
        const float range = ray.norm ();
        if (!(range > 0.0f))
          continue;
        const Eigen::Vector3f u = ray / range;
        directions->push_back (pcl::PointXYZ (u.x (), u.y (), u.z ()));
        range_.push_back (range);
      }
    if (!directions->empty ())
    {
      sight_ = std::make_unique<pcl::search::KdTree<pcl::PointXYZ>> ();
      sight_->setInputCloud (directions);
    }
  }

  /// Whether something lies on the line of sight to \a x, nearer than it.
  bool
  hidden (const Eigen::Vector3f& x) const
  {
    const Eigen::Vector3f ray = x - sensor_;
    const float range = ray.norm ();
    if (!sight_ || !(range > 0.0f))
      return false;
    const Eigen::Vector3f u = ray / range;
    pcl::Indices near;
    std::vector<float> distance;
    sight_->radiusSearch (pcl::PointXYZ (u.x (), u.y (), u.z ()), kSightRadius, near, distance);
    return std::any_of (near.begin (), near.end (),
                        [&] (pcl::index_t i) { return range_[static_cast<std::size_t> (i)] < range - kHiddenMargin; });
  }

  /// Whether a face of one part and a face of the other lie on one plane
  /// and every sample of the plane between them is hidden.
  bool
  bridged (const std::vector<Face>& a, const std::vector<Face>& b) const
  {
    for (const auto& fa : a)
      for (const auto& fb : b)
      {
        if (!coplanar (fa, fb))
          continue;
        const auto [from, to] = nearestPair (fa, fb);
        const float length = (to - from).norm ();
        if (length > p_.occlusion_max_gap)
          continue;
        bool all_hidden = true;
        for (float t = kBridgeStep; t < length - kBridgeStep && all_hidden; t += kBridgeStep)
          all_hidden = hidden (from + (to - from) * (t / length));
        if (all_hidden)
          return true;
      }
    return false;
  }

  std::vector<pcl::Indices> parts_;
  const CandidateExtractionParameters& p_;
  Eigen::Vector3f sensor_;
  std::size_t n_;
  std::vector<bool> alive_;
  std::vector<PartShape> shapes_;
  std::vector<std::vector<float>> gap_;
  std::vector<float> hollow_;
  std::unique_ptr<pcl::search::KdTree<pcl::PointXYZ>> sight_;
  std::vector<float> range_;
};
} // namespace

std::vector<pcl::Indices>
joinObjectParts (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, std::vector<pcl::Indices> parts,
                 const CandidateExtractionParameters& params, const Eigen::Vector3f& sensor)
{
  PartJoiner joiner (cloud, std::move (parts), params, sensor);
  if (params.merge_interiors)
  {
    joiner.joinFragments ();
    joiner.joinInteriors ();
  }
  if (params.merge_occluded)
    joiner.joinOccludedSurfaces ();
  return joiner.release ();
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
