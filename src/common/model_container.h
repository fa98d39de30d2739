#pragma once
// Internal: the envelope of a model file. Layout (little endian):
//   8 bytes magic "PCLSMOTF" | u32 format version | u64 payload size |
//   payload | u32 CRC-32 of the payload
// The loader checks magic, version, size and checksum before parsing anything,
// so a truncated, bit-flipped or future-version file fails with a clear error.

#include <pcl_shape_motif/export.h>

#include <cstdint>
#include <string>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
constexpr char kModelMagic[8] = {'P', 'C', 'L', 'S', 'M', 'O', 'T', 'F'};
constexpr std::uint32_t kModelFormatVersion = 15;

/// Wraps \a payload into a model file image.
PCL_SHAPE_MOTIF_EXPORT std::string
wrapModel (const std::string& payload, std::uint32_t version = kModelFormatVersion);

/// Checks and unwraps a model file image. On failure returns false and says
/// why in \a error ("not a pcl_shape_motif model", "truncated", "checksum
/// mismatch", "format version N is newer than supported M").
// Exported (internal namespace, not API) so that the tests can reach it.
PCL_SHAPE_MOTIF_EXPORT bool
unwrapModel (const std::string& bytes, std::string& payload, std::string* error, std::uint32_t* version = nullptr);

} // namespace internal
} // namespace shape_motif
} // namespace pcl
