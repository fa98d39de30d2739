#pragma once
/// \file synthetic_dataset.h
/// Writes a whole synthetic OSCD-like dataset (what shape_motif_synth does):
///
///   `DIR/<category>/<category>_<instance>_<view>.pcd`   binary PCD, pcl::PointXYZ, camera frame
///   DIR/index.csv            one row per scan (columns: kSyntheticIndexHeader)
///   DIR/synth_manifest.txt   the arguments; marks DIR as a synthetic dataset
///
/// The dataset is built in a hidden temporary sibling folder and renamed onto
/// DIR only when complete, so a failed or interrupted run never leaves a
/// half-written folder that claims to be a dataset. An existing DIR is
/// replaced only if it is empty or is itself a synthetic dataset (has the
/// manifest); any other non-empty DIR is refused.

#include <pcl_shape_motif/export.h>
#include <pcl_shape_motif/synthetic_scan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// Header line of index.csv. The camera pose is camera-to-world (world: the
/// supporting plane z = 0, z up, object centred on the origin): translation
/// in metres and a unit quaternion with qw >= 0. The last column, in double
/// quotes, is the instance's shape parameters (SyntheticInstance::description),
/// so that errors can be read against sizes, lids, poses.
constexpr const char* kSyntheticIndexHeader = "file,category,instance,view,cam_tx,cam_ty,cam_tz,cam_qw,cam_qx,cam_qy,"
                                              "cam_qz,visible_points,occluded_fraction,sensor,description";

/// File name of the manifest that marks a folder as a synthetic dataset.
constexpr const char* kSyntheticManifestName = "synth_manifest.txt";

/// Settings of writeSyntheticDataset (the options of shape_motif_synth).
struct SyntheticDatasetOptions
{
  std::string output_dir;          ///< the dataset folder DIR
  int scans_per_category = 264;    ///< scans of each category, >= 1
  int instances_per_category = 40; ///< instances of each category, >= 1 (see syntheticScanId)
  std::uint64_t seed = 1;          ///< seed of every draw (SyntheticScanGenerator::setSeed)
  std::vector<ShapeCategory> categories = allShapeCategories (); ///< categories to write, each at most once
  double occlusion = 0.3;                                        ///< maximum occluded fraction, in [0, 0.9]
  /// Maximum share of the object's image box an image border cuts away, in
  /// [0, 0.9] (SyntheticScanGenerator::setMaxBorderCut; 0: none).
  double border_cut = 0.0;
  /// Camera distance to the object centre [m] and elevation [rad] ranges.
  double min_distance = 0.6, max_distance = 1.5; ///< largest camera distance [m], >= min_distance and <= 20
  /// smallest camera elevation [rad], > 0
  double min_elevation = 0.17453292519943295, max_elevation = 1.2217304763960306; ///< largest elevation [rad], < pi/2
  /// The Kinect v1's noise model (see KinectNoiseModel).
  KinectNoiseModel noise;
  /// Depth sensors the scans are taken with (depthSensorByName names): one
  /// for all scans, or several, each scan's drawn from (seed, category,
  /// instance, view). "kinect_v1" uses \a noise.
  std::vector<std::string> sensors{"kinect_v1"};
  /// > 0: instead of the categories' scans, write this many candidates of
  /// every UnknownKind (`DIR/<kind>/<kind>_<instance>.pcd`; index.csv: file,
  /// kind, instance, points, sensor, description), for rejection tests.
  int unknown_per_kind = 0;
  int threads = 0;         ///< 0: all available cores
  std::string preview_png; ///< empty: no preview
};

/// Outcome of writeSyntheticDataset (also the exit code of shape_motif_synth).
enum class SyntheticDatasetStatus
{
  OK = 0,       ///< the dataset (and the preview, if asked for) was written
  FAILURE = 1,  ///< e.g. disk full, cancelled
  BAD_INPUT = 2 ///< invalid options or an output folder that may not be written
};

/// Visible-point counts of the written scans, per category (in options order).
struct SyntheticDatasetSummary
{
  std::vector<ShapeCategory> categories;        ///< empty when unknown candidates were written
  std::vector<std::string> names;               ///< folder names: categories or unknown kinds
  std::vector<std::vector<std::size_t>> points; ///< [category or kind][scan]
  std::size_t scans = 0;                        ///< total number of files written
};

/// Scan number \a scan of a category shows instance scan % instances from
/// view scan / instances, so every instance is seen from several views.
/// \param[in] category the category of the scan
/// \param[in] scan scan number within the category, >= 0
/// \param[in] instances_per_category number of instances (values below 1 count as 1)
/// \return the scan's category, instance and view
PCL_SHAPE_MOTIF_EXPORT SyntheticScanId
syntheticScanId (ShapeCategory category, int scan, int instances_per_category);

/// Path of a scan relative to the dataset folder: `<category>/<category>_<instance>_<view>.pcd`.
/// \param[in] id the scan
/// \return the relative path
PCL_SHAPE_MOTIF_EXPORT std::string
syntheticScanPath (const SyntheticScanId& id);

/// True if \a dir holds a synthetic dataset's manifest.
/// \param[in] dir a folder
/// \return true when \a dir holds kSyntheticManifestName with the expected first line
PCL_SHAPE_MOTIF_EXPORT bool
isSyntheticDataset (const std::string& dir);

/// Binary PCD file contents (fields x y z, viewpoint identity) of \a cloud.
/// \param[in] cloud the points (written as one row, width = size)
/// \return the header and the binary data, ready to be written to a .pcd file
PCL_SHAPE_MOTIF_EXPORT std::string
pcdBinaryBytes (const pcl::PointCloud<pcl::PointXYZ>& cloud);

/// Generates and writes the dataset (in parallel over scans; the bytes do not
/// depend on the thread count). \a progress is called after every scan with
/// (done, total) and may return false to cancel. On anything but OK, \a error
/// holds a one-line description and nothing is left at options.output_dir
/// that was not there before. Exception: when only the preview PNG cannot be
/// written, the dataset is already in place and FAILURE is returned.
/// \param[in] options what to write and where
/// \param[out] error a one-line description of the problem (cleared first)
/// \param[out] summary the visible-point counts (reset first), filled once the dataset is in
/// place (may be null)
/// \param[in] progress called with (done, total) after every scan; may be empty
/// \return OK, BAD_INPUT for invalid options or an output folder that may not
/// be written, FAILURE for a failed write, generation or cancellation
PCL_SHAPE_MOTIF_EXPORT SyntheticDatasetStatus
writeSyntheticDataset (const SyntheticDatasetOptions& options, std::string& error,
                       SyntheticDatasetSummary* summary = nullptr,
                       const std::function<bool (std::size_t, std::size_t)>& progress = {});

} // namespace shape_motif
} // namespace pcl
