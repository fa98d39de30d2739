#pragma once
/// \file description_rows.h
/// Descriptions stored as rows of bins (dictionary words, motif prototypes).
/// Rows whose normal scatter bins are all 0 (the paper's descriptions) are
/// stored with the FPFH bins only, so that such models keep their bytes; the
/// others with every bin. Internal (not installed).

#include <pcl_shape_motif/common.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
/// Bins per row to store for \a rows (kDescriptionSize per row in memory).
template <typename T>
std::size_t
storedBins (const std::vector<T>& rows)
{
  for (std::size_t i = kFpfhBins; i < rows.size (); i += kDescriptionSize)
    for (std::size_t k = 0; k < kScatterBins; ++k)
      if (rows[i + k] != T (0))
        return kDescriptionSize;
  return kFpfhBins;
}

/// \a rows (kDescriptionSize per row) with \a bins per row (the first ones).
template <typename T>
std::vector<T>
packRows (const std::vector<T>& rows, std::size_t bins)
{
  if (bins == kDescriptionSize)
    return rows;
  const std::size_t n = rows.size () / kDescriptionSize;
  std::vector<T> out (n * bins);
  for (std::size_t i = 0; i < n; ++i)
    std::copy_n (rows.begin () + i * kDescriptionSize, bins, out.begin () + i * bins);
  return out;
}

/// Inverse of packRows: rows of \a bins widened to kDescriptionSize with
/// zeros. \a stored.size () must be a multiple of \a bins.
template <typename T>
std::vector<T>
unpackRows (const std::vector<T>& stored, std::size_t bins)
{
  if (bins == kDescriptionSize)
    return stored;
  const std::size_t n = stored.size () / bins;
  std::vector<T> out (n * kDescriptionSize, T (0));
  for (std::size_t i = 0; i < n; ++i)
    std::copy_n (stored.begin () + i * bins, bins, out.begin () + i * kDescriptionSize);
  return out;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
