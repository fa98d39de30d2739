#pragma once
// Temporary folders for tests: made with mkdtemp under /tmp and removed when
// the test process exits (ctest runs every test in a process of its own), so
// a test run leaves nothing behind in /tmp, whether the test passed or not.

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
    namespace fs = std::filesystem;
    for (const auto& d : dirs_)
    {
      std::error_code ec;
      // Tests may have made entries read-only; give them back to the owner first.
      for (auto it = fs::recursive_directory_iterator (d, ec); !ec && it != fs::recursive_directory_iterator ();
           it.increment (ec))
        if (it->is_directory (ec))
          fs::permissions (it->path (), fs::perms::owner_all, fs::perm_options::add, ec);
      fs::permissions (d, fs::perms::owner_all, fs::perm_options::add, ec);
      fs::remove_all (d, ec);
    }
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

} // namespace test
} // namespace shape_motif
} // namespace pcl
