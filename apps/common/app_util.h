#pragma once
// Shared by the sample apps: exit codes, one-line errors, progress bar.
// Exit codes (contract of all apps): 0 ok, 2 bad usage or bad input, 1 other failure.

#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace shape_motif_apps
{
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

/// Prints "<app>: <message>" on stderr and returns \a code.
inline int
fail (const char* app, const std::string& message, int code)
{
  std::fprintf (stderr, "%s: %s\n", app, message.c_str ());
  return code;
}

/// A progress bar on stderr, shown only when stderr is a terminal and the
/// work has taken more than a second.
class ProgressBar
{
public:
  explicit ProgressBar (std::string label)
    : label_ (std::move (label)), tty_ (::isatty (2) == 1), start_ (std::chrono::steady_clock::now ())
  {}
  ~ProgressBar () { finish (); }

  void
  update (std::size_t done, std::size_t total)
  {
    if (!tty_ || total == 0)
      return;
    const double elapsed = std::chrono::duration<double> (std::chrono::steady_clock::now () - start_).count ();
    if (elapsed < 1.0)
      return;
    const int width = 30;
    const int filled = static_cast<int> (width * done / total);
    std::fprintf (stderr, "\r%s [%.*s%*s] %zu/%zu", label_.c_str (), filled, "##############################",
                  width - filled, "", done, total);
    std::fflush (stderr);
    shown_ = true;
  }

  void
  finish ()
  {
    if (shown_)
      std::fprintf (stderr, "\n");
    shown_ = false;
  }

private:
  std::string label_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};
} // namespace shape_motif_apps
