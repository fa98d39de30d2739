#pragma once
// Internal (not installed): crash-safe file output. Write to a temporary
// file in the target's folder, fsync, then rename over the target, so that a
// failed or interrupted save never leaves a half-written file nor destroys
// the previous one. Exported from the core for the apps, the other
// components and the tests.

#include <pcl_shape_motif/export.h>

#include <string>

namespace pcl
{
namespace shape_motif
{
/// \brief Atomically replace \a path with \a bytes.
/// On failure returns false, leaves
/// any existing file untouched, removes the temporary and describes the
/// problem in \a error (if given). Test hook: the environment variable
/// PCL_SHAPE_MOTIF_TEST_SAVE_PAUSE_MS=N makes it sleep N ms (< 60 s) after the
/// temporary is complete and before the rename (test/reliability kills a save there).
/// \param[in] path the file to create or replace (not empty)
/// \param[in] bytes the complete new contents
/// \param[out] error if not null, receives the reason of a failure
/// \return true if \a path now holds \a bytes, false on failure
PCL_SHAPE_MOTIF_EXPORT bool
writeFileAtomic (const std::string& path, const std::string& bytes, std::string* error = nullptr);

/// \brief Read a whole regular file into \a bytes.
/// Returns false with a message in
/// \a error if it cannot be opened or read, or is not a regular file.
/// \param[in] path the file to read
/// \param[out] bytes the file's contents (only written on success)
/// \param[out] error if not null, receives the reason of a failure
/// \return true on success, false on failure
PCL_SHAPE_MOTIF_EXPORT bool
readFile (const std::string& path, std::string& bytes, std::string* error = nullptr);

} // namespace shape_motif
} // namespace pcl
