#pragma once
// Running an app as a child process in the tests: no shell (each argument
// reaches the app exactly as given, whatever characters it holds), stdout and
// stderr captured, and the exit code as a shell would report it (128 + the
// signal number when the app was killed by a signal, 127 when it could not be
// started). App paths come from the build: PCL_SHAPE_MOTIF_APP_<APP>
// definitions (shape_motif_test_apps in test/cmake/shape_motif_testing.cmake).

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace pcl
{
namespace shape_motif
{
namespace test
{
/// Outcome of one app run.
struct AppRun
{
  int code = -1;        ///< exit code; 128 + signal if killed by one
  std::string out, err; ///< everything written to stdout and to stderr
};

namespace detail
{
/// This process's environment with \a extra ("NAME=value") added, an entry
/// of the same name replaced.
inline std::vector<std::string>
environmentWith (const std::vector<std::string>& extra)
{
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e)
  {
    const std::string entry (*e);
    bool replaced = false;
    for (const auto& x : extra)
    {
      const auto eq = x.find ('=');
      replaced = replaced || (eq != std::string::npos && entry.compare (0, eq + 1, x, 0, eq + 1) == 0);
    }
    if (!replaced)
      env.push_back (entry);
  }
  env.insert (env.end (), extra.begin (), extra.end ());
  return env;
}

/// fork + execve of \a app with \a args; the child's stdout and stderr are
/// \a out_fd and \a err_fd (its stdin is this process's). Returns the pid, -1
/// if fork failed.
inline pid_t
startApp (const std::string& app, const std::vector<std::string>& args, const std::vector<std::string>& env, int out_fd,
          int err_fd)
{
  // Everything the child needs is built before the fork.
  std::vector<std::string> argv_s{app};
  argv_s.insert (argv_s.end (), args.begin (), args.end ());
  std::vector<char*> argv;
  for (auto& a : argv_s)
    argv.push_back (&a[0]);
  argv.push_back (nullptr);
  std::vector<std::string> env_s = environmentWith (env);
  std::vector<char*> envp;
  for (auto& e : env_s)
    envp.push_back (&e[0]);
  envp.push_back (nullptr);
  const pid_t pid = ::fork ();
  if (pid == 0)
  {
    ::dup2 (out_fd, 1);
    ::dup2 (err_fd, 2);
    ::execve (argv[0], argv.data (), envp.data ());
    ::_exit (127);
  }
  return pid;
}

inline int
exitCode (int status)
{
  if (WIFEXITED (status))
    return WEXITSTATUS (status);
  if (WIFSIGNALED (status))
    return 128 + WTERMSIG (status);
  return -1;
}

inline int
waitFor (pid_t pid)
{
  int status = 0;
  while (::waitpid (pid, &status, 0) < 0)
    if (errno != EINTR)
      return -1;
  return exitCode (status);
}
} // namespace detail

/// Runs \a app with \a args and waits for it; \a env: extra "NAME=value"
/// environment entries.
inline AppRun
runApp (const std::string& app, const std::vector<std::string>& args = {}, const std::vector<std::string>& env = {})
{
  AppRun r;
  int out[2], err[2];
  if (::pipe2 (out, O_CLOEXEC) != 0)
    return r;
  if (::pipe2 (err, O_CLOEXEC) != 0)
  {
    ::close (out[0]);
    ::close (out[1]);
    return r;
  }
  const pid_t pid = detail::startApp (app, args, env, out[1], err[1]);
  ::close (out[1]);
  ::close (err[1]);
  if (pid < 0)
  {
    ::close (out[0]);
    ::close (err[0]);
    return r;
  }
  // Both pipes read as the app writes them (neither can fill up and block it).
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* text[2] = {&r.out, &r.err};
  int open_pipes = 2;
  char buf[65536];
  while (open_pipes > 0)
  {
    if (::poll (fds, 2, -1) < 0)
    {
      if (errno == EINTR)
        continue;
      break;
    }
    for (int i = 0; i < 2; ++i)
    {
      if (fds[i].fd < 0 || fds[i].revents == 0)
        continue;
      const ssize_t n = ::read (fds[i].fd, buf, sizeof (buf));
      if (n > 0)
        text[i]->append (buf, static_cast<std::size_t> (n));
      else if (n == 0 || errno != EINTR)
      {
        ::close (fds[i].fd);
        fds[i].fd = -1; // poll ignores negative fds
        --open_pipes;
      }
    }
  }
  for (const auto& f : fds)
    if (f.fd >= 0)
      ::close (f.fd);
  r.code = detail::waitFor (pid);
  return r;
}

/// runApp for its exit code; stdout and stderr copied into \a out and \a err
/// when given.
inline int
runForExitCode (const std::string& app, const std::vector<std::string>& args = {}, std::string* out = nullptr,
                std::string* err = nullptr)
{
  AppRun r = runApp (app, args);
  if (out)
    *out = std::move (r.out);
  if (err)
    *err = std::move (r.err);
  return r.code;
}

/// Starts \a app with \a args without waiting for it (stdout and stderr go to
/// /dev/null): the caller kills it and/or waits for it (waitpid, or
/// waitApp). Returns the pid, -1 if it could not be started.
inline pid_t
spawnApp (const std::string& app, const std::vector<std::string>& args = {}, const std::vector<std::string>& env = {})
{
  const int null = ::open ("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0)
    return -1;
  const pid_t pid = detail::startApp (app, args, env, null, null);
  ::close (null);
  return pid;
}

/// Waits for an app started by spawnApp; its exit code as runApp gives it.
inline int
waitApp (pid_t pid)
{
  return detail::waitFor (pid);
}

} // namespace test
} // namespace shape_motif
} // namespace pcl
