#pragma once
/// \file synthetic_scan.h
/// Synthetic single-view 2.5D scans of the paper's seven shape categories
/// (sack, can, box, teddy, ball, amphora, plate), rendered exactly by ray
/// casting through a Kinect v1 camera model with the Nguyen-Izadi-Lovell
/// (2012) noise model: a stand-in for the paper's Object Shape Category
/// Dataset (OSCD), which cannot be downloaded.
///
/// World frame of a scan: the supporting plane is z = 0 with z up, the object
/// stands on it around the origin. Clouds are given in the camera (optical)
/// frame: x right, y down, z forward, metres.

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// The seven categories of the paper's experiments, in the paper's order.
enum class ShapeCategory : std::uint8_t
{
  SACK = 0,
  CAN,
  BOX,
  TEDDY,
  BALL,
  AMPHORA,
  PLATE
};
constexpr std::size_t kNumShapeCategories = 7;

/// All categories in the paper's order (sack, can, box, teddy, ball, amphora, plate).
PCL_SHAPE_MOTIF_EXPORT const std::vector<ShapeCategory>&
allShapeCategories ();

/// Lower-case name as used in file names ("sack", "can", ...).
PCL_SHAPE_MOTIF_EXPORT std::string
shapeCategoryName (ShapeCategory category);

/// Parses a lower-case category name; false if it is not one of the seven.
PCL_SHAPE_MOTIF_EXPORT bool
parseShapeCategory (const std::string& name, ShapeCategory& category);

/// Candidates outside the seven categories that a scene pipeline hands the
/// classifier besides objects (for rejection tests): the generator renders
/// them through the same sensor model as the objects.
enum class UnknownKind : std::uint8_t
{
  WALL = 0,    ///< a planar piece of a wall or panel, 0.1-2 m, cut by the image border
  TABLE_EDGE,  ///< two perpendicular planes: a strip of a table top and its front face
  ROOM_CORNER, ///< three perpendicular planes (two walls and the floor, or a box corner of a room)
  ROD,         ///< a pole or pipe, radius 0.5-2.5 cm, 0.4-1.2 m long
  DOME,        ///< a hemisphere of radius 0.4-0.6 m on the support plane
  NOISE_BLOB,  ///< a Gaussian cloud of points (sensor noise, flying pixels), std 2-8 cm
  CLUTTER      ///< 5-20 small fragments scattered over 20-50 cm
};

/// All unknown kinds, in the order above.
PCL_SHAPE_MOTIF_EXPORT const std::vector<UnknownKind>&
allUnknownKinds ();

/// Lower-case name ("wall", "table_edge", "room_corner", "rod", "dome", "noise_blob", "clutter").
PCL_SHAPE_MOTIF_EXPORT std::string
unknownKindName (UnknownKind kind);

/// Pinhole intrinsics of the Kinect v1 depth camera (defaults).
struct KinectIntrinsics
{
  int width = 640;
  int height = 480;
  double fx = 525.0;
  double fy = 525.0;
  double cx = 319.5;
  double cy = 239.5;
};

/// Kinect v1 depth noise after C. V. Nguyen, S. Izadi, D. Lovell, "Modeling
/// Kinect Sensor Noise for Improved 3D Reconstruction and Tracking", 3DIMPVT
/// 2012: axial and lateral standard deviations as functions of depth z (m)
/// and of the angle theta between the surface normal and the viewing ray,
/// plus the structured-light disparity quantization and grazing-angle dropout.
struct PCL_SHAPE_MOTIF_EXPORT KinectNoiseModel
{
  bool enabled = true;
  double baseline = 0.075;       ///< projector-camera baseline b (m)
  double disparity_step = 0.125; ///< disparity quantum (px): 1/8 px
  double dropout_begin = 1.2217; ///< theta (rad, 70 deg) where dropout starts
  double dropout_end = 1.4835;   ///< theta (rad, 85 deg) beyond which no depth is measured
  bool projector_shadow = true;  ///< drop points the projector cannot illuminate
  /// Spatial correlation of the axial and lateral noise: std (px) of the
  /// Gaussian over which neighbouring pixels share their noise (structured
  /// light matches blocks of pixels, so real depth errors come in smooth
  /// patches); 0 draws every pixel independently.
  /// The default is fitted to real Kinect planes (mOSD boxes at 0.6-0.75 m:
  /// local RMS to the plane and surface variation at the 1.5 cm normal radius).
  double correlation_pixels = 5.0;
  /// Share of the noise variance that stays independent per pixel when
  /// correlation_pixels > 0, in [0, 1].
  double white_fraction = 0.05;
  /// When > 0, the axial noise of a stereo matcher instead of the Kinect v1
  /// fit: sigma = z^2 / (f b) * stereo_disparity_sigma (px), plus the fit's
  /// incidence-angle term (activeStereoSensor ()).
  double stereo_disparity_sigma = 0.0;

  /// The axial sigma (m) this model uses at depth z, incidence theta and focal length f (px).
  double
  sigmaAt (double z, double theta, double focal) const;

  /// Axial sigma (m): 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2.
  static double
  axialSigma (double z, double theta);

  /// Lateral sigma (px): 0.8 + 0.035 theta / (pi/2 - theta).
  static double
  lateralSigmaPixels (double theta);

  /// Depth quantum (m) at depth z from disparity d = f b / z quantized to
  /// disparity_step: dz = z^2 / (f b) * disparity_step.
  double
  depthStep (double z, double focal) const;
};

/// A depth camera: its name (as in shape_motif_synth --sensors), intrinsics
/// and noise model.
struct DepthSensor
{
  std::string name;
  KinectIntrinsics intrinsics;
  KinectNoiseModel noise;
};

/// Kinect v1 (structured light): the generator's default camera and noise.
PCL_SHAPE_MOTIF_EXPORT DepthSensor
kinectV1Sensor ();

/// An active stereo camera like Intel's RealSense D435 at 848 x 480 (f = 427
/// px, baseline 5 cm, disparity noise 0.08 px, 1/32 px subpixel steps,
/// matching windows correlating the noise over ~2.5 px; the second camera's
/// occlusion shadow takes the place of the projector shadow).
PCL_SHAPE_MOTIF_EXPORT DepthSensor
activeStereoSensor ();

/// Every sensor the generator models, in the order above.
PCL_SHAPE_MOTIF_EXPORT const std::vector<DepthSensor>&
allDepthSensors ();

/// The sensor of that name ("kinect_v1", "active_stereo"); false otherwise.
PCL_SHAPE_MOTIF_EXPORT bool
depthSensorByName (const std::string& name, DepthSensor& sensor);

/// The shape parameters of one object instance (drawn from seed, category
/// and instance number). Lengths in metres.
struct SyntheticInstance
{
  ShapeCategory category = ShapeCategory::BOX;
  int instance = 0;
  /// Extent of the object's axis-aligned bounding box in the world frame
  /// (z = height). For a sack it is a conservative box around the
  /// sphere-traced surface; a teddy is re-posed a little per view (here: view 0).
  Eigen::Vector3d extent = Eigen::Vector3d::Zero ();
  /// Ball radius; mean body radius of a can; outer radius of a plate; widest
  /// body radius of an amphora; 0 for box, sack and teddy.
  double radius = 0.0;
  /// Number of handles (amphora), 0 otherwise.
  int handles = 0;
  /// One-line human-readable description of the instance's parameters.
  std::string description;
};

/// Identity of one scan: the instance of a category seen from one view.
struct SyntheticScanId
{
  ShapeCategory category = ShapeCategory::BOX;
  int instance = 0;
  int view = 0;
};

/// One rendered scan.
struct PCL_SHAPE_MOTIF_EXPORT SyntheticScan
{
  SyntheticScanId id;
  SyntheticInstance instance;
  /// Object points in the camera frame (unorganized, dense; row-major pixel order).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Pixel (u, v) of every point of \a cloud (same order), e.g. for depth images.
  std::vector<std::pair<std::uint16_t, std::uint16_t>> pixels;
  /// Camera-to-world transform (world: supporting plane z = 0, z up).
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity ();
  /// Fraction of the object's visible pixels hidden by the occluder (0 if none).
  double occluded_fraction = 0.0;
};

/// Renders synthetic OSCD-like scans. All methods are const and thread-safe;
/// a scan depends only on the settings and on (seed, category, instance,
/// view), never on the order or the thread in which scans are made.
///
/// Instances differ in size, proportions and details; the instance's shape is
/// drawn from (seed, category, instance), the viewpoint and the occluder from
/// (seed, category, instance, view), so a split by scan sees every instance
/// from other views (as in OSCD) while a split by instance does not.
class PCL_SHAPE_MOTIF_EXPORT SyntheticScanGenerator
{
public:
  using Ptr = std::shared_ptr<SyntheticScanGenerator>;
  using ConstPtr = std::shared_ptr<const SyntheticScanGenerator>;

  SyntheticScanGenerator () = default;

  void
  setSeed (std::uint64_t seed)
  {
    seed_ = seed;
  }
  std::uint64_t
  getSeed () const
  {
    return seed_;
  }

  /// Upper bound of the fraction of the object an occluder may hide. Half of
  /// the views get an occluder hiding a uniform fraction in (0, max]; 0 disables.
  void
  setMaxOcclusion (double fraction)
  {
    max_occlusion_ = fraction;
  }
  double
  getMaxOcclusion () const
  {
    return max_occlusion_;
  }

  /// Camera distance to the object centre (m), default [0.6, 1.5].
  void
  setDistanceRange (double min_distance, double max_distance)
  {
    min_distance_ = min_distance;
    max_distance_ = max_distance;
  }
  /// Camera elevation above the supporting plane (rad), default [10, 70] deg.
  void
  setElevationRange (double min_elevation, double max_elevation)
  {
    min_elevation_ = min_elevation;
    max_elevation_ = max_elevation;
  }

  void
  setIntrinsics (const KinectIntrinsics& intrinsics)
  {
    intrinsics_ = intrinsics;
  }
  const KinectIntrinsics&
  getIntrinsics () const
  {
    return intrinsics_;
  }

  void
  setNoiseModel (const KinectNoiseModel& noise)
  {
    noise_ = noise;
  }
  const KinectNoiseModel&
  getNoiseModel () const
  {
    return noise_;
  }

  /// The parameters of an instance (no rendering).
  SyntheticInstance
  getInstance (ShapeCategory category, int instance) const;

  /// Renders one scan. Returns false (with PCL_ERROR) for invalid settings
  /// (negative instance or view, bad ranges); \a scan is then cleared.
  bool
  generate (const SyntheticScanId& id, SyntheticScan& scan) const;

  /// Renders a large plane at \a distance (m) in front of the camera, tilted
  /// by \a tilt (rad) about the camera's vertical axis, with the same noise
  /// model (a calibration target for checking the noise statistics). The
  /// camera frame is the world frame; nothing is removed. Returns false for
  /// distance <= 0 or |tilt| >= 90 deg.
  bool
  generatePlane (double distance, double tilt, std::uint64_t seed, pcl::PointCloud<pcl::PointXYZ>& cloud) const;

  /// Renders candidate \a instance (>= 0) of an unknown kind in the camera
  /// frame, from (seed, kind, instance) only, through this generator's sensor.
  /// \a description (optional) gets a one-line summary of its parameters.
  /// Returns false (with PCL_ERROR) on invalid settings or a negative instance.
  bool
  generateUnknown (UnknownKind kind, int instance, pcl::PointCloud<pcl::PointXYZ>& cloud,
                   std::string* description = nullptr) const;

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  const std::string&
  getClassName () const
  {
    return class_name_;
  }

private:
  std::string class_name_ = "SyntheticScanGenerator";
  bool
  checkSettings (const std::string& method) const;

  std::uint64_t seed_ = 1;
  double max_occlusion_ = 0.3;
  double min_distance_ = 0.6, max_distance_ = 1.5;
  double min_elevation_ = 0.17453292519943295, max_elevation_ = 1.2217304763960306;
  KinectIntrinsics intrinsics_;
  KinectNoiseModel noise_;
};

} // namespace shape_motif
} // namespace pcl
