#pragma once
// What the deep baselines see of a candidate: its points in a view frame
// centred on it, as a range image (cnn_range) or a fixed number of points
// (pointnet). No torch here: these are plain arrays, testable without it.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace deep
{
/// \brief The finite points of \a cloud in its view frame: the sensor at the
/// origin (the cloud's sensor_origin_ and sensor_orientation_), z toward the
/// points' centroid, x as near the sensor's x as that allows. A candidate
/// anywhere in the sensor's image so looks as if it were at its centre.
/// \param[in] cloud the candidate (sensor pose in its header)
/// \param[out] points its finite points in the view frame (m)
/// \param[out] error the problem when it fails (may be null)
/// \return false (with \a error) when it has no finite point or its centroid
/// is at the sensor
PCL_SHAPE_MOTIF_EXPORT bool
viewFramePoints (const pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<Eigen::Vector3f>& points,
                 std::string* error = nullptr);

/// How a range image is drawn (and randomly varied for training).
struct RangeImageParameters
{
  int size = 64;        ///< pixels per side
  float window = 0.48f; ///< metres the image spans at the candidate's distance (7.5 mm pixels at 64)
  /// Training augmentation (all off for inference): a mirror image, an
  /// in-plane rotation and a depth scale.
  bool flip = false;
  float rotation = 0.0f;    ///< radians, about the view axis
  float depth_scale = 1.0f; ///< multiplies the depth below the candidate's nearest point
};

/// \brief A range image of \a points (view frame): perspective projection,
/// the image centred on the points' centroid direction, a metric window at
/// the centroid's distance (so size stays visible), the nearest point per
/// pixel. Pixel = 1 - (depth - nearest depth) / window for covered pixels
/// (the nearest point 1, deeper ones less, clamped at 0.05) and 0 where no
/// point falls.
/// \param[in] points view-frame points (viewFramePoints)
/// \param[in] params size, window and augmentation
/// \return size x size values, row-major
PCL_SHAPE_MOTIF_EXPORT std::vector<float>
renderRangeImage (const std::vector<Eigen::Vector3f>& points, const RangeImageParameters& params);

/// How points are normalized for PointNet.
enum class PointNormalization : std::uint8_t
{
  METRIC,     ///< centred on the centroid, metres / metric_scale: size stays visible
  UNIT_SPHERE ///< centred, scaled into the unit sphere (the PointNet paper's)
};

/// \brief \a count points drawn from \a points (with replacement when there
/// are fewer), centred on their centroid and normalized; \a jitter adds
/// Gaussian noise of that many metres and \a rotation turns them about the
/// view axis (training augmentation; 0 for inference).
/// \return count x 3 values, row-major
PCL_SHAPE_MOTIF_EXPORT std::vector<float>
samplePoints (const std::vector<Eigen::Vector3f>& points, int count, PointNormalization normalization,
              float metric_scale, std::mt19937_64& rng, float jitter = 0.0f, float rotation = 0.0f);
} // namespace deep
} // namespace shape_motif
} // namespace pcl
