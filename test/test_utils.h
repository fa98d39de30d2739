#pragma once
// Helpers shared by the tests: where the real data is, and how to skip
// cleanly when a user's clone does not have it.

#include <cstdlib>
#include <string>
#include <sys/stat.h>

namespace pcl
{
namespace shape_motif
{
namespace test
{
/// Folder of the mOSD learn scenes: $PCL_SHAPE_MOTIF_MOSD_DIR, else the
/// configured default (../shared/data/mOSD/learn beside the clone).
inline std::string
mosdDir ()
{
  if (const char* env = std::getenv ("PCL_SHAPE_MOTIF_MOSD_DIR"))
    return env;
  return PCL_SHAPE_MOTIF_MOSD_DEFAULT_DIR;
}

inline bool
fileExists (const std::string& path)
{
  struct stat st;
  return ::stat (path.c_str (), &st) == 0;
}

/// True if the mOSD learn scenes are present (learn0.pcd exists).
inline bool
haveMosd ()
{
  return fileExists (mosdDir () + "/learn0.pcd");
}

inline std::string
dataDir ()
{
  return PCL_SHAPE_MOTIF_TEST_DATA_DIR;
}

} // namespace test
} // namespace shape_motif
} // namespace pcl

/// Skip the current test with a message when the mOSD scenes are absent.
#define SHAPE_MOTIF_REQUIRE_MOSD()                                                                                     \
  do                                                                                                                   \
  {                                                                                                                    \
    if (!::pcl::shape_motif::test::haveMosd ())                                                                        \
      GTEST_SKIP () << "mOSD learn scenes not found at '" << ::pcl::shape_motif::test::mosdDir ()                      \
                    << "' (set PCL_SHAPE_MOTIF_MOSD_DIR); skipping real-data test";                                    \
  } while (0)
