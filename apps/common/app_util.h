#pragma once
// Shared by the sample apps: exit codes, one-line errors, progress bar.
// Exit codes (contract of all apps): 0 ok, 2 bad usage or bad input, 1 other failure.

#include <boost/program_options.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace shape_motif_apps
{
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

/// The items of a comma-separated list, in order. Empty items are kept unless
/// \a skip_empty (the caller decides whether "1,,2" is an error or a slip).
std::vector<std::string>
splitList (const std::string& text, bool skip_empty = false);

/// Checks, before any work, that the output file \a path of \a flag can be
/// written: its folder exists and is writable and \a path is not a folder. Returns -1 to go on (also for an empty \a
/// path: the output was not asked for), or exit code 2 after a one-line error of \a app naming the flag, the path and
/// the problem.
int
checkOutputFile (const char* app, const char* flag, const std::string& path);

/// The same for an output folder that is created when missing: \a path is a
/// writable folder, or does not exist and its parent folder is writable.
int
checkOutputFolder (const char* app, const char* flag, const std::string& path);

/// A problem reported by pcl::shape_motif::validateParameters, in the words
/// of the command line: a leading member name becomes its flag
/// ("scatter_weight must be in [0, 1)" -> "--scatter-weight must be in [0, 1)").
std::string
asFlagMessage (const std::string& why);

/// The values --rejection-quantile takes, "[0, max]" (ShapeMotifModel::kMaxRejectionQuantile).
std::string
rejectionQuantileRange ();

/// Prints "<app>: <message>" on stderr and returns \a code.
int
fail (const char* app, const std::string& message, int code);

/// Parses the command line of an app into \a vm. Returns -1 to go on, or the
/// exit code to return at once: 0 after printing --help (the \a visible
/// options), 2 after a one-line parse error. \a positional, when given, names
/// a hidden option of \a visible_and_hidden that takes the positional args.
int
parseCommandLine (int argc, char** argv, const char* app, const boost::program_options::options_description& visible,
                  boost::program_options::variables_map& vm,
                  const boost::program_options::options_description* visible_and_hidden = nullptr,
                  const boost::program_options::positional_options_description* positional = nullptr);

/// parseCommandLine for apps that take any number of positional arguments
/// (files): they land in \a positional; \a visible is what --help shows.
int
parseCommandLine (int argc, char** argv, const char* app, const boost::program_options::options_description& visible,
                  boost::program_options::variables_map& vm, std::vector<std::string>& positional);

/// A progress bar on stderr, shown only when stderr is a terminal and the
/// work has taken more than a second.
class ProgressBar
{
public:
  explicit ProgressBar (std::string label);
  ~ProgressBar () { finish (); }

  void
  update (std::size_t done, std::size_t total);

  void
  finish ();

private:
  std::string label_;
  bool tty_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_;
};
} // namespace shape_motif_apps
