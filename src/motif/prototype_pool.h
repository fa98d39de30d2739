#pragma once
// Internal: the distinct prototypes of an ensemble, stored once.
//
// The hierarchies of an ensemble share their training objects' propagation,
// so every occurrence's description is a prototype in each hierarchy (and
// twice in one when it is also a whole-object occurrence). An exact model
// holds each description three or more times; the ensemble blob stores each
// distinct row once and every prototype set as row indices.

#include <pcl_shape_motif/common.h>

#include "common/binary_io.h"
#include "common/description_rows.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
struct PrototypePool
{
  /// Distinct rows, kDescriptionSize floats each, in first-seen order.
  std::vector<float> rows;

  std::size_t
  size () const
  {
    return rows.size () / kDescriptionSize;
  }

  /// Index of the row bit-identical to \a row, appended if new.
  std::uint32_t
  add (const float* row)
  {
    const std::string key (reinterpret_cast<const char*> (row), kDescriptionSize * sizeof (float));
    const auto it = index_.emplace (key, static_cast<std::uint32_t> (size ()));
    if (it.second)
      rows.insert (rows.end (), row, row + kDescriptionSize);
    return it.first->second;
  }

  /// Indices of the rows of \a sqrt_values (kDescriptionSize per row).
  std::vector<std::uint32_t>
  addRows (const std::vector<float>& sqrt_values)
  {
    std::vector<std::uint32_t> ids (sqrt_values.size () / kDescriptionSize);
    for (std::size_t i = 0; i < ids.size (); ++i)
      ids[i] = add (sqrt_values.data () + i * kDescriptionSize);
    return ids;
  }

private:
  std::unordered_map<std::string, std::uint32_t> index_;
};

/// Reads stored prototype rows of \a bins each (a pool, or an unpooled
/// set) as rows of kDescriptionSize, checking every value is finite and >= 0.
inline std::vector<float>
readPrototypeRows (BinaryReader& r, std::size_t bins, const char* what)
{
  const auto stored = r.readVector<float> (what);
  if (stored.size () % bins != 0)
    throw FormatError (std::string ("length of ") + what + " is not a multiple of " + std::to_string (bins));
  auto rows = resizeRows (stored, bins, kDescriptionSize);
  for (const auto x : rows)
    if (!(x >= 0.0f) || !std::isfinite (x))
      throw FormatError ("invalid prototype value");
  return rows;
}
} // namespace internal
} // namespace shape_motif
} // namespace pcl
