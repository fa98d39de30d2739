#pragma once
/// \file dataset.h
/// Object datasets in the layout the apps share: `DIR/<category>/*.pcd`, one
/// object candidate per file (any point type with x/y/z; an optional `label`
/// field is read as pre-computed segment labels only on request).

#include <pcl_shape_motif/export.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl
{
namespace shape_motif
{
/// One object candidate of a dataset.
struct DatasetObject
{
  /// Path of the PCD file.
  std::string path;
  /// Index into Dataset::categories.
  std::size_t category = 0;
  /// The object's finite points (non-finite points are dropped on load).
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  /// Segment label of each point of \a cloud (the file's `label` field) when
  /// DatasetLoadOptions::segments_from_label is set; empty otherwise or when
  /// the file has no label field.
  std::vector<std::uint32_t> labels;
};

/// A loaded dataset. Categories are the sub-folder names in sorted order
/// (std::string comparison); objects are ordered by category, then by file
/// name, so that the same folder always gives the same object indices.
struct Dataset
{
  /// Category names (the sub-folder names), sorted.
  std::vector<std::string> categories;
  /// The objects, ordered by category, then by file name.
  std::vector<DatasetObject> objects;
  /// One line per skipped file or folder (see DatasetLoadOptions).
  std::vector<std::string> warnings;

  /// \brief Category index of every object, in object order.
  /// \return one DatasetObject::category per entry of \a objects
  PCL_SHAPE_MOTIF_EXPORT std::vector<std::size_t>
  getLabels () const;
  /// \brief Number of objects per category.
  /// \return one count per entry of \a categories
  PCL_SHAPE_MOTIF_EXPORT std::vector<std::size_t>
  getCategoryCounts () const;
};

/// How bad input is treated by loadDataset.
///
/// Always an error (false, message): \a dir missing or not a folder, no
/// category folder with at least one object, fewer categories than
/// \a min_categories.
/// Always skipped with a warning: a category folder without .pcd files
/// (the category is left out of Dataset::categories).
/// Ignored silently: files not ending in ".pcd" (README, images, ...) and
/// hidden entries (names starting with '.').
/// A bad .pcd file (unreadable, truncated, not PCD, no x/y/z field, fewer
/// than \a min_points finite points): an error naming the file and the
/// problem by default; with \a skip_bad_files it is left out with a warning.
struct DatasetLoadOptions
{
  /// Leave bad .pcd files out with a warning instead of failing.
  bool skip_bad_files = false;
  /// Minimum number of finite points of an object (values below 1 count as 1).
  std::size_t min_points = 1;
  /// Keep each file's `label` field as pre-computed segment labels
  /// (DatasetObject::labels). Off by default: a PCD's label field often means
  /// something else (a semantic class, an instance id, ground-truth parts).
  bool segments_from_label = false;
  /// Minimum number of non-empty categories; fewer is an error.
  std::size_t min_categories = 1;
  /// false: list the objects only (paths and categories; each file's header
  /// checked with checkPcdFile, DatasetObject::cloud left null) for callers
  /// that load and release one object at a time with loadObjectCloud, so
  /// that memory does not grow with the dataset. \a min_points is then the
  /// caller's to check.
  bool load_clouds = true;
};

/// \brief Checks that \a path looks like a PCD file (header with FIELDS, SIZE,
/// TYPE, WIDTH, POINTS and DATA lines).
/// pcl::PCDReader 1.13 accepts other
/// text files and then crashes in read(), so call this before any PCD read
/// of untrusted input. Returns false with "'<path>': <problem>".
/// \param[in] path the file to check
/// \param[out] error if not null, receives "'<path>': <problem>" on failure
/// \return true if the file is a regular file with a plausible PCD header
PCL_SHAPE_MOTIF_EXPORT bool
checkPcdFile (const std::string& path, std::string* error = nullptr);

/// \brief Loads one object file.
/// Converts any point type with x/y/z to PointXYZ,
/// drops non-finite points and keeps the `label` field (if any) aligned with
/// the kept points. Returns false with "'<path>': <problem>" in \a error.
/// \param[in] path the PCD file
/// \param[out] cloud the finite points (cleared first)
/// \param[out] labels the `label` value of each point of \a cloud; empty
/// when the file has no label field (cleared first)
/// \param[out] error if not null, receives "'<path>': <problem>" on failure
/// \return true on success, false on failure
PCL_SHAPE_MOTIF_EXPORT bool
loadObjectCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<std::uint32_t>& labels,
                 std::string* error = nullptr);

/// \brief Loads `DIR/<category>/*.pcd`.
/// On failure returns false, leaves \a dataset
/// empty and puts one line naming the file (or folder) and the problem into
/// \a error.
/// \param[in] dir the dataset folder DIR
/// \param[out] dataset the loaded dataset (reset first)
/// \param[in] options how bad input is treated and what is loaded
/// \param[out] error if not null, receives the reason of a failure
/// \return true on success, false on failure
PCL_SHAPE_MOTIF_EXPORT bool
loadDataset (const std::string& dir, Dataset& dataset, const DatasetLoadOptions& options = DatasetLoadOptions (),
             std::string* error = nullptr);

} // namespace shape_motif
} // namespace pcl
