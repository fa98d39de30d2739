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
#include <map>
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
/// The sums behind a part's hollowness, the mean of n . (c - x) / rms |c - x|
/// over its voxels with a normal (c the centroid of all its voxels): below 0
/// for a convex surface seen from the sensor, about 0 for a flat one, above 0
/// for a hollow. Sums add, so two parts together cost no pass over points.
struct HollowSums
{
  Eigen::Vector3d all = Eigen::Vector3d::Zero (); ///< every voxel: the centroid
  double voxels = 0.0;
  double count = 0.0; ///< voxels with a normal, and their sums:
  Eigen::Vector3d normal = Eigen::Vector3d::Zero (), position = Eigen::Vector3d::Zero ();
  double normal_dot_position = 0.0, squared_position = 0.0;

  HollowSums&
  operator+= (const HollowSums& o)
  {
    all += o.all;
    voxels += o.voxels;
    count += o.count;
    normal += o.normal;
    position += o.position;
    normal_dot_position += o.normal_dot_position;
    squared_position += o.squared_position;
    return *this;
  }

  float
  hollowness () const
  {
    if (!(count > 0.0) || !(voxels > 0.0))
      return 0.0f;
    const Eigen::Vector3d c = all / voxels;
    const double toward = c.dot (normal) - normal_dot_position;
    const double spread = count * c.squaredNorm () - 2.0 * c.dot (position) + squared_position;
    if (!(spread > 0.0))
      return 0.0f;
    return static_cast<float> (toward / count / std::sqrt (spread / count));
  }
};

/// What the joins need of a part: its points at the front end's 5 mm voxels
/// (a cloud, for searches), their bounds and its hollowness sums.
struct PartShape
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxels = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  Eigen::Vector3f low = Eigen::Vector3f::Constant (std::numeric_limits<float>::max ());
  Eigen::Vector3f high = Eigen::Vector3f::Constant (std::numeric_limits<float>::lowest ());
  HollowSums sums;

  Eigen::Vector3f
  centroid () const
  {
    return sums.voxels > 0.0 ? Eigen::Vector3f ((sums.all / sums.voxels).cast<float> ()) : Eigen::Vector3f::Zero ();
  }

  void
  absorb (const PartShape& other)
  {
    *voxels += *other.voxels;
    low = low.cwiseMin (other.low);
    high = high.cwiseMax (other.high);
    sums += other.sums;
  }
};

constexpr float kShapeLeaf = 0.005f;        ///< voxel leaf of PartShape [m]
constexpr double kShapeNormalRadius = 0.02; ///< normal radius of PartShape [m]

PartShape
partShape (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& part,
           const Eigen::Vector3f& sensor)
{
  PartShape shape;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud (cloud);
  grid.setIndices (std::make_shared<pcl::Indices> (part));
  grid.setLeafSize (kShapeLeaf, kShapeLeaf, kShapeLeaf);
  grid.filter (*shape.voxels);
  const auto& voxels = *shape.voxels;
  for (const auto& v : voxels)
  {
    shape.low = shape.low.cwiseMin (v.getVector3fMap ());
    shape.high = shape.high.cwiseMax (v.getVector3fMap ());
    shape.sums.all += v.getVector3fMap ().cast<double> ();
  }
  shape.sums.voxels = static_cast<double> (voxels.size ());
  constexpr std::size_t kMinVoxels = 10; // fewer: no surface to judge
  if (voxels.size () < kMinVoxels)
    return shape;
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud (shape.voxels);
  estimation.setSearchMethod (std::make_shared<pcl::search::KdTree<pcl::PointXYZ>> ());
  estimation.setRadiusSearch (kShapeNormalRadius);
  estimation.setViewPoint (sensor.x (), sensor.y (), sensor.z ());
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute (normals);
  for (std::size_t i = 0; i < voxels.size (); ++i)
  {
    const Eigen::Vector3d n = normals[i].getNormalVector3fMap ().cast<double> ();
    if (!n.allFinite ())
      continue;
    const Eigen::Vector3d x = voxels[i].getVector3fMap ().cast<double> ();
    shape.sums.count += 1.0;
    shape.sums.normal += n;
    shape.sums.position += x;
    shape.sums.normal_dot_position += n.dot (x);
    shape.sums.squared_position += x.squaredNorm ();
  }
  return shape;
}

/// Whether the bounds of \a a and \a b are at least \a limit apart.
bool
boundsApart (const PartShape& a, const PartShape& b, float limit)
{
  return a.voxels->empty () || b.voxels->empty () ||
         (a.low - b.high).cwiseMax (b.low - a.high).cwiseMax (0.0f).norm () >= limit;
}

/// Smallest distance from the voxels of \a from to \a to (searched with \a
/// tree); infinity when \a from has none.
float
gapBetween (const PartShape& from, const pcl::search::KdTree<pcl::PointXYZ>& tree)
{
  float best = std::numeric_limits<float>::infinity ();
  pcl::Indices nearest (1);
  std::vector<float> distance (1);
  for (const auto& v : *from.voxels)
    if (tree.nearestKSearch (v, 1, nearest, distance) == 1)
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
  auto rest = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> (*shape.voxels);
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
/// order, so the result is fixed. Distances are searched only between parts
/// whose bounds are near, and each part's search tree is built once (again
/// after a join), so that scenes of many parts stay cheap.
class PartJoiner
{
public:
  PartJoiner (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, std::vector<pcl::Indices> parts,
              const CandidateExtractionParameters& p, const Eigen::Vector3f& sensor)
      : parts_ (std::move (parts)), p_ (p), sensor_ (sensor), n_ (parts_.size ()), alive_ (n_, true), trees_ (n_),
        version_ (n_, 0)
  {
    shapes_.reserve (n_);
    for (const auto& part : parts_)
      shapes_.push_back (partShape (cloud, part, sensor));
    hollow_.resize (n_);
    for (std::size_t k = 0; k < n_; ++k)
      hollow_[k] = shapes_[k].sums.hollowness ();
  }

  /// Two touching parts, each somewhat hollow, join when together they are
  /// more hollow than either (LCCP cuts an inside into pieces at small
  /// concavity tolerances); the pair that gains the most first.
  void
  joinFragments ()
  {
    std::vector<std::pair<std::size_t, std::size_t>> touching;
    for (std::size_t a = 0; a < n_; ++a)
      for (std::size_t b = a + 1; b < n_; ++b)
        if (hollow_[a] > 0.0f && hollow_[b] > 0.0f && gap (a, b, p_.cluster_tolerance) <= p_.cluster_tolerance)
          touching.emplace_back (a, b);
    // Parts stand for the union they joined into: owner_ of a joined part.
    std::vector<std::size_t> owner (n_);
    for (std::size_t k = 0; k < n_; ++k)
      owner[k] = k;
    auto root = [&owner] (std::size_t k) {
      while (owner[k] != k)
        k = owner[k];
      return k;
    };
    for (;;)
    {
      std::size_t best_a = n_, best_b = n_;
      float best = 0.0f;
      for (const auto& [x, y] : touching)
      {
        std::size_t a = root (x), b = root (y);
        if (a == b)
          continue;
        if (a > b)
          std::swap (a, b);
        if (!(hollow_[a] > 0.0f && hollow_[b] > 0.0f))
          continue;
        HollowSums both = shapes_[a].sums;
        both += shapes_[b].sums;
        const float gain = both.hollowness () - std::max (hollow_[a], hollow_[b]);
        if (gain > best || (gain == best && gain > 0.0f && std::make_pair (a, b) < std::make_pair (best_a, best_b)))
        {
          best = gain;
          best_a = a;
          best_b = b;
        }
      }
      if (best_a == n_)
        return;
      join (best_a, best_b);
      owner[best_b] = best_a;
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
        if (a != b && alive_[a] && range[a] < range[b])
        {
          const float g = gap (b, a, p_.interior_max_gap);
          if (g < best_gap)
          {
            best_gap = g;
            best = a;
          }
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
    // Pairs found apart, by the versions of the two parts then: not tried again.
    std::map<std::pair<std::size_t, std::size_t>, std::pair<std::size_t, std::size_t>> apart;
    bool joined = true;
    while (joined)
    {
      joined = false;
      for (std::size_t a = 0; a < n_ && !joined; ++a)
        for (std::size_t b = a + 1; b < n_ && !joined; ++b)
        {
          if (!alive_[a] || !alive_[b] || faces[a].empty () || faces[b].empty ())
            continue;
          const auto seen = apart.find ({a, b});
          if (seen != apart.end () && seen->second == std::make_pair (version_[a], version_[b]))
            continue;
          if (gap (a, b, p_.occlusion_max_gap) < p_.occlusion_max_gap && bridged (faces[a], faces[b]))
          {
            join (a, b);
            faces[a].insert (faces[a].end (), faces[b].begin (), faces[b].end ());
            faces[b].clear ();
            joined = true;
          }
          else
            apart[{a, b}] = {version_[a], version_[b]};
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
    trees_[into].reset ();
    trees_[from].reset ();
    ++version_[into];
    hollow_[into] = shapes_[into].sums.hollowness ();
  }

  /// The smallest distance between parts \a a and \a b; infinity when their
  /// bounds are \a limit or more apart (no search then).
  float
  gap (std::size_t a, std::size_t b, float limit)
  {
    if (boundsApart (shapes_[a], shapes_[b], limit))
      return std::numeric_limits<float>::infinity ();
    // Search the larger part's tree with the smaller part's voxels.
    if (shapes_[a].voxels->size () > shapes_[b].voxels->size ())
      std::swap (a, b);
    if (!trees_[b])
    {
      trees_[b] = std::make_unique<pcl::search::KdTree<pcl::PointXYZ>> ();
      trees_[b]->setInputCloud (shapes_[b].voxels);
    }
    return gapBetween (shapes_[a], *trees_[b]);
  }

  /// The lines of sight to every voxel of every part: directions from the
  /// sensor (unit vectors) and ranges.
  void
  buildSight ()
  {
    auto directions = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    for (const auto& shape : shapes_)
      for (const auto& v : *shape.voxels)
      {
        const Eigen::Vector3f ray = v.getVector3fMap () - sensor_;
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
  std::vector<float> hollow_;
  std::vector<std::unique_ptr<pcl::search::KdTree<pcl::PointXYZ>>> trees_; ///< built when first searched
  std::vector<std::size_t> version_;                                       ///< counts a part's joins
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
