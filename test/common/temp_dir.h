#pragma once
// Temporary folders for tests: made with mkdtemp under /tmp and removed when
// the test process exits (ctest runs every test in a process of its own), so
// a test run leaves nothing behind in /tmp, whether the test passed or not.
// ScopedTempDir removes its folder earlier, at the end of its scope.

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <stdlib.h>

namespace pcl
{
namespace shape_motif
{
namespace test
{
class TempDirRegistry
{
public:
  static TempDirRegistry&
  instance ()
  {
    static TempDirRegistry registry;
    return registry;
  }
  void
  add (const std::string& dir)
  {
    dirs_.push_back (dir);
  }
  ~TempDirRegistry ()
  {
    for (const auto& d : dirs_)
      removeTree (d);
  }

  /// Removes \a dir and everything in it (quietly; nothing if it is absent).
  static void
  removeTree (const std::string& dir)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    // Tests may have made entries read-only; give them back to the owner first.
    for (auto it = fs::recursive_directory_iterator (dir, ec); !ec && it != fs::recursive_directory_iterator ();
         it.increment (ec))
      if (it->is_directory (ec))
        fs::permissions (it->path (), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::permissions (dir, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all (dir, ec);
  }

private:
  TempDirRegistry () = default;
  std::vector<std::string> dirs_;
};

/// A fresh folder /tmp/<prefix>XXXXXX (empty string if it cannot be made),
/// removed with everything in it when the process exits.
inline std::string
makeTempDir (const std::string& prefix)
{
  std::string tmpl = "/tmp/" + prefix + "XXXXXX";
  if (!::mkdtemp (&tmpl[0]))
    return "";
  TempDirRegistry::instance ().add (tmpl);
  return tmpl;
}

/// Removes \a dir and everything in it, read-only entries too (as rm -rf;
/// nothing if it is absent).
inline void
removeTree (const std::string& dir)
{
  TempDirRegistry::removeTree (dir);
}

/// \a dir made empty: removed with everything in it, then made again with its
/// missing parents (as rm -rf then mkdir -p). False if it cannot be made.
inline bool
freshDir (const std::string& dir)
{
  removeTree (dir);
  std::error_code ec;
  std::filesystem::create_directories (dir, ec);
  return !ec && std::filesystem::is_directory (dir, ec);
}

/// A makeTempDir folder removed as soon as this object goes (at the end of a
/// test), not only when the process exits.
struct ScopedTempDir
{
  explicit ScopedTempDir (const std::string& prefix) : path (makeTempDir (prefix)) {}
  ~ScopedTempDir ()
  {
    if (!path.empty ())
      removeTree (path);
  }
  ScopedTempDir (const ScopedTempDir&) = delete;
  ScopedTempDir&
  operator= (const ScopedTempDir&) = delete;

  std::string path; ///< empty if the folder could not be made
};

} // namespace test
} // namespace shape_motif
} // namespace pcl
