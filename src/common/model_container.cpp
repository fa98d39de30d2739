#include "common/model_container.h"

#include "common/binary_io.h"

#include <boost/crc.hpp>

#include <cstring>

namespace pcl
{
namespace shape_motif
{
namespace internal
{
namespace
{
// The checksum covers the version too (except in the oldest model files), so
// that a damaged version field cannot pass for an older format.
std::uint32_t
containerChecksum (std::uint32_t version, const char* payload, std::size_t size)
{
  boost::crc_32_type crc;
  if (version >= 3)
  {
    BinaryWriter v; // the version as stored: 4 bytes, little endian
    v.write<std::uint32_t> (version);
    crc.process_bytes (v.bytes ().data (), v.bytes ().size ());
  }
  crc.process_bytes (payload, size);
  return crc.checksum ();
}
} // namespace

std::string
wrapModel (const std::string& payload, std::uint32_t version)
{
  BinaryWriter w;
  w.writeBytes (std::string (kModelMagic, sizeof (kModelMagic)));
  w.write<std::uint32_t> (version);
  w.write<std::uint64_t> (payload.size ());
  w.writeBytes (payload);
  w.write<std::uint32_t> (containerChecksum (version, payload.data (), payload.size ()));
  return w.bytes ();
}

bool
unwrapModel (const std::string& bytes, std::string& payload, std::string* error, std::uint32_t* version_out)
{
  auto fail = [&] (const std::string& why) {
    if (error)
      *error = why;
    payload.clear ();
    return false;
  };
  constexpr std::size_t header = sizeof (kModelMagic) + 4 + 8;
  if (bytes.empty ())
    return fail ("empty file, not a pcl_shape_motif model");
  if (bytes.size () < sizeof (kModelMagic) || std::memcmp (bytes.data (), kModelMagic, sizeof (kModelMagic)) != 0)
    return fail ("not a pcl_shape_motif model (wrong magic)");
  if (bytes.size () < header + 4)
    return fail ("truncated model file (header incomplete)");
  BinaryReader r (bytes.data () + sizeof (kModelMagic), bytes.size () - sizeof (kModelMagic));
  const auto version = r.read<std::uint32_t> ("format version");
  if (version > kModelFormatVersion)
    return fail ("model format version " + std::to_string (version) + " is newer than the supported version " +
                 std::to_string (kModelFormatVersion) + "; update pcl_shape_motif");
  if (version == 0)
    return fail ("corrupt model file (format version 0)");
  const auto size = r.read<std::uint64_t> ("payload size");
  if (size != bytes.size () - header - 4)
    return fail ("truncated or corrupt model file (payload size " + std::to_string (size) +
                 " does not match file size " + std::to_string (bytes.size ()) + ")");
  payload.assign (bytes.data () + header, static_cast<std::size_t> (size));
  if (version_out)
    *version_out = version;
  std::uint32_t stored;
  std::memcpy (&stored, bytes.data () + header + size, 4);
  if (stored != containerChecksum (version, payload.data (), payload.size ()))
  {
    payload.clear ();
    return fail ("corrupt model file (checksum mismatch)");
  }
  return true;
}

} // namespace internal
} // namespace shape_motif
} // namespace pcl
