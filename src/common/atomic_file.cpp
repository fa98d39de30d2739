#include "common/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace pcl
{
namespace shape_motif
{
namespace
{
void
setError (std::string* error, const std::string& what)
{
  if (error)
    *error = what;
}

std::string
folderOf (const std::string& path)
{
  const auto slash = path.find_last_of ('/');
  if (slash == std::string::npos)
    return ".";
  return slash == 0 ? "/" : path.substr (0, slash);
}
} // namespace

bool
writeFileAtomic (const std::string& path, const std::string& bytes, std::string* error)
{
  if (path.empty ())
  {
    setError (error, "empty output path");
    return false;
  }
  std::string tmpl = path + ".tmp.XXXXXX";
  const int fd = ::mkstemp (tmpl.data ());
  if (fd < 0)
  {
    setError (error, "cannot create a temporary file next to '" + path + "': " + std::strerror (errno));
    return false;
  }
  const char* p = bytes.data ();
  std::size_t left = bytes.size ();
  while (left > 0)
  {
    const ssize_t n = ::write (fd, p, left);
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      const std::string why = std::strerror (errno);
      ::close (fd);
      ::unlink (tmpl.c_str ());
      setError (error, "cannot write '" + tmpl + "': " + why);
      return false;
    }
    p += n;
    left -= static_cast<std::size_t> (n);
  }
  // The temporary is private (mkstemp uses 0600); give it ordinary permissions.
  ::fchmod (fd, 0644);
  if (::fsync (fd) != 0 || ::close (fd) != 0)
  {
    const std::string why = std::strerror (errno);
    ::unlink (tmpl.c_str ());
    setError (error, "cannot flush '" + tmpl + "': " + why);
    return false;
  }
  // Test hook: PCL_SHAPE_MOTIF_TEST_SAVE_PAUSE_MS=N sleeps N ms
  // between the complete temporary and the rename, so that a test can kill
  // the process exactly there. Unset (always, outside tests) it costs a getenv.
  if (const char* pause = std::getenv ("PCL_SHAPE_MOTIF_TEST_SAVE_PAUSE_MS"))
    ::usleep (static_cast<useconds_t> (std::strtoul (pause, nullptr, 10) % 60000u) * 1000u);
  if (std::rename (tmpl.c_str (), path.c_str ()) != 0)
  {
    const std::string why = std::strerror (errno);
    ::unlink (tmpl.c_str ());
    setError (error, "cannot rename the temporary onto '" + path + "': " + why);
    return false;
  }
  // Make the rename itself durable.
  const int dfd = ::open (folderOf (path).c_str (), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0)
  {
    ::fsync (dfd);
    ::close (dfd);
  }
  return true;
}

bool
readFile (const std::string& path, std::string& bytes, std::string* error)
{
  // Regular files only: a folder reads as empty and /dev/zero never ends.
  struct stat st
  {};
  if (::stat (path.c_str (), &st) == 0 && !S_ISREG (st.st_mode))
  {
    setError (error, "'" + path + "' is not a regular file");
    return false;
  }
  std::ifstream in (path, std::ios::binary);
  if (!in)
  {
    setError (error, "cannot open '" + path + "': " + std::strerror (errno));
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf ();
  if (in.bad ())
  {
    setError (error, "cannot read '" + path + "'");
    return false;
  }
  bytes = ss.str ();
  return true;
}

} // namespace shape_motif
} // namespace pcl
