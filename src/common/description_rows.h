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

/// \a rows of \a from bins each as rows of \a to bins: the first
/// min(from, to) bins of every row kept, the others 0. Stores rows with
/// (from kDescriptionSize to storedBins) and reads them back (the other way).
template <typename T>
std::vector<T>
resizeRows (const std::vector<T>& rows, std::size_t from, std::size_t to)
{
  if (from == to)
    return rows;
  const std::size_t n = rows.size () / from, kept = std::min (from, to);
  std::vector<T> out (n * to, T (0));
  for (std::size_t i = 0; i < n; ++i)
    std::copy_n (rows.begin () + static_cast<std::ptrdiff_t> (i * from), kept,
                 out.begin () + static_cast<std::ptrdiff_t> (i * to));
  return out;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
