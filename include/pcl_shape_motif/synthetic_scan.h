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
constexpr std::size_t kNumShapeCategories = 7; ///< Number of ShapeCategory values.

/// All categories in the paper's order (sack, can, box, teddy, ball, amphora, plate).
/// \return the kNumShapeCategories categories
PCL_SHAPE_MOTIF_EXPORT const std::vector<ShapeCategory>&
allShapeCategories ();

/// Lower-case name as used in file names ("sack", "can", ...).
/// \param[in] category the category
/// \return its name; "unknown" for a value that is not a category
PCL_SHAPE_MOTIF_EXPORT std::string
shapeCategoryName (ShapeCategory category);

/// Parses a lower-case category name; false if it is not one of the seven.
/// \param[in] name a name as given by shapeCategoryName
/// \param[out] category the parsed category (unchanged on failure)
/// \return true when \a name is a category name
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
/// \return the seven kinds
PCL_SHAPE_MOTIF_EXPORT const std::vector<UnknownKind>&
allUnknownKinds ();

/// Lower-case name ("wall", "table_edge", "room_corner", "rod", "dome", "noise_blob", "clutter").
/// \param[in] kind the kind
/// \return its name; "invalid" for a value that is not a kind
PCL_SHAPE_MOTIF_EXPORT std::string
unknownKindName (UnknownKind kind);

/// Pinhole intrinsics of the Kinect v1 depth camera (defaults).
struct KinectIntrinsics
{
  int width = 640;   ///< image width (px)
  int height = 480;  ///< image height (px)
  double fx = 525.0; ///< focal length along x (px)
  double fy = 525.0; ///< focal length along y (px)
  double cx = 319.5; ///< principal point x (px)
  double cy = 239.5; ///< principal point y (px)
};

/// Kinect v1 depth noise after C. V. Nguyen, S. Izadi, D. Lovell, "Modeling
/// Kinect Sensor Noise for Improved 3D Reconstruction and Tracking", 3DIMPVT
/// 2012: axial and lateral standard deviations as functions of depth z (m)
/// and of the angle theta between the surface normal and the viewing ray,
/// plus the structured-light disparity quantization and grazing-angle dropout.
struct PCL_SHAPE_MOTIF_EXPORT KinectNoiseModel
{
  bool enabled = true;           ///< false: exact depths (no noise, quantization, dropout or projector shadow)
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
  /// \param[in] z depth (m)
  /// \param[in] theta angle between surface normal and viewing ray (rad)
  /// \param[in] focal focal length (px), used by the stereo model only
  /// \return axialSigma (z, theta), or the stereo sigma when stereo_disparity_sigma > 0
  double
  sigmaAt (double z, double theta, double focal) const;

  /// Axial sigma (m): 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2.
  /// \param[in] z depth (m)
  /// \param[in] theta angle between surface normal and viewing ray (rad; |theta|
  /// is used, clamped just below pi/2)
  /// \return the standard deviation (m)
  static double
  axialSigma (double z, double theta);

  /// Lateral sigma (px): 0.8 + 0.035 theta / (pi/2 - theta).
  /// \param[in] theta angle between surface normal and viewing ray (rad; |theta|
  /// is used, clamped just below pi/2)
  /// \return the standard deviation (px)
  static double
  lateralSigmaPixels (double theta);

  /// Depth quantum (m) at depth z from disparity d = f b / z quantized to
  /// disparity_step: dz = z^2 / (f b) * disparity_step.
  /// \param[in] z depth (m)
  /// \param[in] focal focal length f (px)
  /// \return the depth step (m)
  double
  depthStep (double z, double focal) const;
};

/// A depth camera: its name (as in shape_motif_synth --sensors), intrinsics
/// and noise model.
struct DepthSensor
{
  std::string name;            ///< "kinect_v1" or "active_stereo"
  KinectIntrinsics intrinsics; ///< camera model
  KinectNoiseModel noise;      ///< depth noise model
};

/// Kinect v1 (structured light): the generator's default camera and noise.
/// \return the sensor "kinect_v1" (default KinectIntrinsics and KinectNoiseModel)
PCL_SHAPE_MOTIF_EXPORT DepthSensor
kinectV1Sensor ();

/// An active stereo camera like Intel's RealSense D435 at 848 x 480 (f = 427
/// px, baseline 5 cm, disparity noise 0.08 px, 1/32 px subpixel steps,
/// matching windows correlating the noise over ~2.5 px; the second camera's
/// occlusion shadow takes the place of the projector shadow).
/// \return the sensor "active_stereo"
PCL_SHAPE_MOTIF_EXPORT DepthSensor
activeStereoSensor ();

/// Every sensor the generator models, in the order above.
/// \return kinectV1Sensor () and activeStereoSensor ()
PCL_SHAPE_MOTIF_EXPORT const std::vector<DepthSensor>&
allDepthSensors ();

/// The sensor of that name ("kinect_v1", "active_stereo"); false otherwise.
/// \param[in] name the sensor's name
/// \param[out] sensor the sensor (unchanged on failure)
/// \return true when \a name is known
PCL_SHAPE_MOTIF_EXPORT bool
depthSensorByName (const std::string& name, DepthSensor& sensor);

/// The shape parameters of one object instance (drawn from seed, category
/// and instance number). Lengths in metres.
struct SyntheticInstance
{
  ShapeCategory category = ShapeCategory::BOX; ///< category of the object
  int instance = 0;                            ///< instance number within the category, >= 0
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
  ShapeCategory category = ShapeCategory::BOX; ///< category of the object
  int instance = 0;                            ///< instance number within the category, >= 0
  int view = 0;                                ///< view number of the instance, >= 0
};

/// One rendered scan.
struct PCL_SHAPE_MOTIF_EXPORT SyntheticScan
{
  SyntheticScanId id;         ///< what was rendered
  SyntheticInstance instance; ///< the instance's shape parameters (extent of this view)
  /// Object points in the camera frame (unorganized, dense; row-major pixel order).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Pixel (u, v) of every point of \a cloud (same order), e.g. for depth images.
  std::vector<std::pair<std::uint16_t, std::uint16_t>> pixels;
  /// Camera-to-world transform (world: supporting plane z = 0, z up).
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity ();
  /// Fraction of the object's visible pixels hidden by the occluder (0 if none).
  double occluded_fraction = 0.0;
  /// Share of the object's image box cut away by an image border (0 if none).
  double border_cut = 0.0;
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
  using Ptr = std::shared_ptr<SyntheticScanGenerator>;            ///< shared pointer to a generator
  using ConstPtr = std::shared_ptr<const SyntheticScanGenerator>; ///< shared pointer to a const generator

  SyntheticScanGenerator () = default;

  /// Seed of the shape, view and noise draws of getInstance, generate and generateUnknown.
  /// \param[in] seed the seed (default 1)
  void
  setSeed (std::uint64_t seed)
  {
    seed_ = seed;
  }
  /// Seed of the shape, view and noise draws of getInstance, generate and generateUnknown.
  /// \return the seed
  std::uint64_t
  getSeed () const
  {
    return seed_;
  }

  /// Upper bound of the fraction of the object an occluder may hide. Half of
  /// the views get an occluder hiding a uniform fraction in (0, max]; 0 disables.
  /// \param[in] fraction the bound, in [0, 1) (default 0.3)
  void
  setMaxOcclusion (double fraction)
  {
    max_occlusion_ = fraction;
  }
  /// Upper bound of the fraction of the object an occluder may hide.
  /// \return the bound
  double
  getMaxOcclusion () const
  {
    return max_occlusion_;
  }

  /// Upper bound of the share of the object's image box an image border may
  /// cut away: half of the views are cut at one side (left, right, top or
  /// bottom, drawn), by a uniform share in (0, max] of the box's width or
  /// height, as when the object lies at the edge of the camera's view.
  /// 0 (default) disables.
  /// \param[in] fraction the bound, in [0, 0.9]
  void
  setMaxBorderCut (double fraction)
  {
    max_border_cut_ = fraction;
  }
  /// Upper bound of the share of the object's image box an image border may cut away.
  /// \return the bound
  double
  getMaxBorderCut () const
  {
    return max_border_cut_;
  }

  /// Camera distance to the object centre (m), default [0.6, 1.5].
  /// \param[in] min_distance smallest distance (m), > 0
  /// \param[in] max_distance largest distance (m), >= min_distance
  void
  setDistanceRange (double min_distance, double max_distance)
  {
    min_distance_ = min_distance;
    max_distance_ = max_distance;
  }
  /// Camera elevation above the supporting plane (rad), default [10, 70] deg.
  /// \param[in] min_elevation smallest elevation (rad), > 0
  /// \param[in] max_elevation largest elevation (rad), >= min_elevation and < pi/2
  void
  setElevationRange (double min_elevation, double max_elevation)
  {
    min_elevation_ = min_elevation;
    max_elevation_ = max_elevation;
  }

  /// Camera model of the renderings.
  /// \param[in] intrinsics the camera (default: Kinect v1)
  void
  setIntrinsics (const KinectIntrinsics& intrinsics)
  {
    intrinsics_ = intrinsics;
  }
  /// Camera model of the renderings.
  /// \return the camera
  const KinectIntrinsics&
  getIntrinsics () const
  {
    return intrinsics_;
  }

  /// Depth noise model of the renderings.
  /// \param[in] noise the model (default: Kinect v1)
  void
  setNoiseModel (const KinectNoiseModel& noise)
  {
    noise_ = noise;
  }
  /// Depth noise model of the renderings.
  /// \return the model
  const KinectNoiseModel&
  getNoiseModel () const
  {
    return noise_;
  }

  /// The parameters of an instance (no rendering).
  /// \param[in] category the category
  /// \param[in] instance instance number, >= 0
  /// \return its shape parameters (extent as seen in view 0)
  SyntheticInstance
  getInstance (ShapeCategory category, int instance) const;

  /// Renders one scan. Returns false (with PCL_ERROR) for invalid settings
  /// (negative instance or view, bad ranges); \a scan is then cleared.
  /// \param[in] id category, instance and view to render
  /// \param[out] scan the rendered scan
  /// \return true on success
  bool
  generate (const SyntheticScanId& id, SyntheticScan& scan) const;

  /// Renders a large plane at \a distance (m) in front of the camera, tilted
  /// by \a tilt (rad) about the camera's vertical axis, with the same noise
  /// model (a calibration target for checking the noise statistics). The
  /// camera frame is the world frame; nothing is removed. Returns false for
  /// distance <= 0 or |tilt| >= 90 deg.
  /// \param[in] distance distance of the plane along the optical axis (m), > 0
  /// \param[in] tilt rotation about the camera's vertical axis (rad)
  /// \param[in] seed seed of the noise draws (the generator's seed is not used)
  /// \param[out] cloud the plane's points in the camera frame
  /// \return false also for invalid settings (with PCL_ERROR)
  bool
  generatePlane (double distance, double tilt, std::uint64_t seed, pcl::PointCloud<pcl::PointXYZ>& cloud) const;

  /// Renders candidate \a instance (>= 0) of an unknown kind in the camera
  /// frame, from (seed, kind, instance) only, through this generator's sensor.
  /// \a description (optional) gets a one-line summary of its parameters.
  /// Returns false (with PCL_ERROR) on invalid settings or a negative instance.
  /// \param[in] kind the kind of candidate
  /// \param[in] instance candidate number, >= 0
  /// \param[out] cloud its points in the camera frame
  /// \param[out] description one-line summary of its parameters (may be null)
  /// \return true on success
  bool
  generateUnknown (UnknownKind kind, int instance, pcl::PointCloud<pcl::PointXYZ>& cloud,
                   std::string* description = nullptr) const;

  /// \brief The class name its error messages start with (as PCL's getClassName ()).
  /// \return "SyntheticScanGenerator"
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
  double max_border_cut_ = 0.0;
  double min_distance_ = 0.6, max_distance_ = 1.5;
  double min_elevation_ = 0.17453292519943295, max_elevation_ = 1.2217304763960306;
  KinectIntrinsics intrinsics_;
  KinectNoiseModel noise_;
};

} // namespace shape_motif
} // namespace pcl
