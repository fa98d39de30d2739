// sac_primitives: RANSAC primitive fits (sphere, cylinder, planes) and a
// rule on their inlier fractions with two thresholds learned per split.
//
// Determinism: PCL 1.13's SACSegmentation(random = false) builds a new
// sample consensus model and a new RandomSampleConsensus in every segment()
// call, each with its own boost::mt19937 seeded with the constant 12345;
// nothing in the path calls std::rand. So the fits depend only on the
// points, and objects can be fitted concurrently. RANSAC's own OpenMP loop
// stays off (setNumberOfThreads (-1)): in parallel its sample order would
// depend on the thread schedule.

#include <pcl_shape_motif/evaluation/baselines.h>

#include "evaluation/error_support.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

namespace pcl
{
namespace shape_motif
{
namespace evaluation
{
namespace
{
using detail::fail;

using PointCloudXYZ = pcl::PointCloud<pcl::PointXYZ>;

/// Inliers of one RANSAC fit of \a model to the points \a indices of
/// \a cloud. With \a normals, the fit is a SACSegmentationFromNormals one
/// (normal distance weight \a normal_weight).
std::size_t
fitInliers (const PointCloudXYZ::ConstPtr& cloud, const pcl::PointCloud<pcl::Normal>::ConstPtr& normals,
            double normal_weight, const pcl::IndicesPtr& indices, int model, const SacPrimitiveParameters& p,
            pcl::Indices* inliers_out = nullptr)
{
  pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> with_normals (false);
  pcl::SACSegmentation<pcl::PointXYZ> points_only (false);
  pcl::SACSegmentation<pcl::PointXYZ>& seg = normals ? with_normals : points_only;
  if (normals)
  {
    with_normals.setInputNormals (normals);
    with_normals.setNormalDistanceWeight (normal_weight);
  }
  seg.setModelType (model);
  seg.setMethodType (pcl::SAC_RANSAC);
  seg.setDistanceThreshold (p.distance_threshold);
  seg.setMaxIterations (p.max_iterations);
  seg.setOptimizeCoefficients (true);
  seg.setNumberOfThreads (-1);
  if (model == pcl::SACMODEL_SPHERE || model == pcl::SACMODEL_CYLINDER)
    seg.setRadiusLimits (p.min_radius, p.max_radius);
  seg.setInputCloud (cloud);
  seg.setIndices (indices);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  seg.segment (inliers, coefficients);
  if (inliers_out)
    *inliers_out = inliers.indices;
  return inliers.indices.size ();
}
} // namespace

bool
computeSacPrimitiveFeatures (const pcl::PointCloud<pcl::PointXYZ>& cloud, SacPrimitiveFeatures& features,
                             const SacPrimitiveParameters& p, std::string* error)
{
  features = SacPrimitiveFeatures ();
  const int min_points = std::max (p.min_points, 4);
  PointCloudXYZ::Ptr finite (new PointCloudXYZ);
  finite->reserve (cloud.size ());
  for (const auto& q : cloud)
    if (std::isfinite (q.x) && std::isfinite (q.y) && std::isfinite (q.z))
      finite->push_back (q);
  finite->width = static_cast<std::uint32_t> (finite->size ());
  finite->height = 1;
  finite->is_dense = true;
  if (finite->size () < static_cast<std::size_t> (min_points))
    return fail (error, "computeSacPrimitiveFeatures: needs at least " + std::to_string (min_points) +
                            " finite points, got " + std::to_string (finite->size ()));

  PointCloudXYZ::Ptr points (new PointCloudXYZ);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud (finite);
  grid.setLeafSize (p.voxel_size, p.voxel_size, p.voxel_size);
  grid.filter (*points);
  const std::size_t n = points->size ();
  features.points = n;
  if (n < static_cast<std::size_t> (min_points))
    return fail (error, "computeSacPrimitiveFeatures: " + std::to_string (n) + " points after the voxel grid, needs " +
                            std::to_string (min_points));
  const double total = static_cast<double> (n);

  // Normals (cylinder, and planes with a normal weight); the fits that use
  // them run on the points with a finite normal (an isolated point has
  // none), the fractions stay over all points.
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree (new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals (new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud (points);
  ne.setSearchMethod (tree);
  ne.setRadiusSearch (p.normal_radius);
  const Eigen::Vector4f& vp = cloud.sensor_origin_; // the sensor, as PCL's default
  ne.setViewPoint (vp.x (), vp.y (), vp.z ());
  ne.compute (*normals);
  pcl::IndicesPtr all (new pcl::Indices);
  pcl::IndicesPtr with_normal (new pcl::Indices);
  for (std::size_t i = 0; i < n; ++i)
  {
    all->push_back (static_cast<pcl::index_t> (i));
    if (std::isfinite ((*normals)[i].normal_x) && std::isfinite ((*normals)[i].normal_y) &&
        std::isfinite ((*normals)[i].normal_z))
      with_normal->push_back (static_cast<pcl::index_t> (i));
  }

  features.sphere = fitInliers (points, nullptr, 0.0, all, pcl::SACMODEL_SPHERE, p) / total;

  // Planes in turn: the second one is fitted to what the first leaves.
  const bool plane_normals = p.plane_normal_distance_weight > 0.0;
  const int plane_model = plane_normals ? pcl::SACMODEL_NORMAL_PLANE : pcl::SACMODEL_PLANE;
  const pcl::IndicesPtr plane_points = plane_normals ? with_normal : all;
  const pcl::PointCloud<pcl::Normal>::ConstPtr plane_n = plane_normals ? normals : nullptr;
  pcl::Indices first;
  std::size_t n1 = 0, n2 = 0;
  if (plane_points->size () >= 3)
    n1 = fitInliers (points, plane_n, p.plane_normal_distance_weight, plane_points, plane_model, p, &first);
  if (n1 > 0 && plane_points->size () - n1 >= 3)
  {
    std::vector<char> taken (n, 0);
    for (const auto i : first)
      taken[static_cast<std::size_t> (i)] = 1;
    pcl::IndicesPtr rest (new pcl::Indices);
    for (const auto i : *plane_points)
      if (!taken[static_cast<std::size_t> (i)])
        rest->push_back (i);
    n2 = fitInliers (points, plane_n, p.plane_normal_distance_weight, rest, plane_model, p);
  }
  features.plane1 = n1 / total;
  features.plane2 = (n1 + n2) / total;

  if (with_normal->size () >= 3)
    features.cylinder =
        fitInliers (points, normals, p.normal_distance_weight, with_normal, pcl::SACMODEL_CYLINDER, p) / total;
  return true;
}

// ---------------------------------------------------------------------------

SacPrimitives::SacPrimitives (std::shared_ptr<const CloudPool> clouds, std::vector<std::string> categories,
                              const SacPrimitiveParameters& parameters)
    : clouds_ (std::move (clouds)), categories_ (std::move (categories)), parameters_ (parameters)
{
  for (std::size_t c = 0; c < categories_.size (); ++c)
  {
    if (categories_[c] == "ball")
      ball_ = static_cast<int> (c);
    else if (categories_[c] == "box")
      box_ = static_cast<int> (c);
    else if (categories_[c] == "can")
      can_ = static_cast<int> (c);
  }
}

bool
SacPrimitives::canAnswerAny () const
{
  return ball_ >= 0 || box_ >= 0 || can_ >= 0;
}

const SacPrimitiveFeatures*
SacPrimitives::getFeatures (std::size_t object) const
{
  return object < has_features_.size () && has_features_[object] ? &features_[object] : nullptr;
}

int
SacPrimitives::classify (const SacPrimitiveFeatures& f) const
{
  // The decision list ball, box, can without the absent categories; the
  // last remaining rule takes every object that reaches it.
  if (ball_ >= 0 && (f.sphere >= t_ball_ || (box_ < 0 && can_ < 0)))
    return ball_;
  if (box_ >= 0 && (f.plane2 >= t_box_ || can_ < 0))
    return box_;
  return can_;
}

bool
SacPrimitives::prepare (const std::vector<std::size_t>& objects, std::string* error)
{
  if (!detail::checkCloudPool (clouds_, objects, getName (), error))
    return false;
  features_.assign (clouds_->size (), SacPrimitiveFeatures ());
  has_features_.assign (clouds_->size (), 0);
  const int n = static_cast<int> (objects.size ());
  const int threads = threads_ > 0 ? threads_ : omp_get_max_threads ();
  // Each object's fits depend only on its cloud: the thread count does not
  // change the results.
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (int i = 0; i < n; ++i)
  {
    const std::size_t o = objects[i];
    SacPrimitiveFeatures f;
    if (computeSacPrimitiveFeatures (*(*clouds_)[o], f, parameters_))
    {
      features_[o] = f;
      has_features_[o] = 1;
    }
  }
  return true;
}

bool
SacPrimitives::train (const std::vector<std::size_t>& objects, const std::vector<std::size_t>& labels,
                      std::size_t num_categories, std::string* error)
{
  t_ball_ = kDefaultBallThreshold;
  t_box_ = kDefaultBoxThreshold;
  num_categories_ = num_categories;
  if (objects.size () != labels.size ())
    return fail (error, getName () + ": objects and labels differ in size");
  if (num_categories != categories_.size ())
    return fail (error, getName () + ": " + std::to_string (num_categories) + " training categories, but " +
                            std::to_string (categories_.size ()) + " category names");
  if (!canAnswerAny ())
    return fail (error, getName () + ": none of the categories is ball, box or can");
  // The training objects the rule can get right (others are wrong whatever
  // the thresholds).
  std::vector<std::pair<const SacPrimitiveFeatures*, int>> data;
  for (std::size_t i = 0; i < objects.size (); ++i)
  {
    if (labels[i] >= num_categories)
      return fail (error, getName () + ": label out of range");
    const int label = static_cast<int> (labels[i]);
    const SacPrimitiveFeatures* f = getFeatures (objects[i]);
    if (f && (label == ball_ || label == box_ || label == can_))
      data.emplace_back (f, label);
  }
  // Grid 0.10..0.99 in steps of 0.01 over the thresholds that matter (one
  // whose rule is the last remaining one, or absent, keeps its default).
  // It reaches well below the defaults: with sensor noise a ball's sphere
  // fraction drops to about 0.8 and a box's two-plane fraction to 0.4.
  const bool search_ball = ball_ >= 0 && (box_ >= 0 || can_ >= 0);
  const bool search_box = box_ >= 0 && can_ >= 0;
  const int ball_default = static_cast<int> (std::lround (kDefaultBallThreshold * 100.0));
  const int box_default = static_cast<int> (std::lround (kDefaultBoxThreshold * 100.0));
  const int ball_lo = search_ball ? 10 : ball_default, ball_hi = search_ball ? 99 : ball_default;
  const int box_lo = search_box ? 10 : box_default, box_hi = search_box ? 99 : box_default;
  long best_correct = -1;
  int best_gap = std::numeric_limits<int>::max ();
  int best_ball = ball_default, best_box = box_default;
  for (int b = ball_lo; b <= ball_hi; ++b)
    for (int x = box_lo; x <= box_hi; ++x)
    {
      t_ball_ = b / 100.0;
      t_box_ = x / 100.0;
      long correct = 0;
      for (const auto& [f, label] : data)
        correct += classify (*f) == label ? 1 : 0;
      // Ties: the pair closest to the defaults (grid steps), then the
      // first in this order.
      const int gap = std::abs (b - ball_default) + std::abs (x - box_default);
      if (correct > best_correct || (correct == best_correct && gap < best_gap))
      {
        best_correct = correct;
        best_gap = gap;
        best_ball = b;
        best_box = x;
      }
    }
  t_ball_ = best_ball / 100.0;
  t_box_ = best_box / 100.0;
  return true;
}

bool
SacPrimitives::score (std::size_t object, Eigen::VectorXd& scores)
{
  scores.resize (0);
  const SacPrimitiveFeatures* f = getFeatures (object);
  if (!f || num_categories_ == 0)
    return false;
  const int answer = classify (*f);
  if (answer < 0 || answer >= static_cast<int> (num_categories_))
    return false;
  scores = Eigen::VectorXd::Constant (static_cast<Eigen::Index> (num_categories_),
                                      -std::numeric_limits<double>::infinity ());
  if (ball_ >= 0)
    scores[ball_] = f->sphere - 1.0;
  if (box_ >= 0)
    scores[box_] = f->plane2 - 1.0;
  if (can_ >= 0)
    scores[can_] = f->cylinder - 1.0;
  scores[answer] = 1.0;
  return true;
}

} // namespace evaluation
} // namespace shape_motif
} // namespace pcl
