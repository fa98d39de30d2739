#include "common/app_util.h"

#include <pcl_shape_motif/shape_motif_hierarchy.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace shape_motif_apps
{
/// The items of a comma-separated list, in order. Empty items are kept unless
/// \a skip_empty (the caller decides whether "1,,2" is an error or a slip).
std::vector<std::string>
splitList (const std::string& text, bool skip_empty)
{
  std::vector<std::string> items;
  std::string item;
  std::stringstream in (text);
  while (std::getline (in, item, ','))
    if (!skip_empty || !item.empty ())
      items.push_back (item);
  return items;
}

namespace
{
/// True when \a path can be written: its folder exists and is writable and
/// \a path is not a folder; otherwise false with the reason in \a problem.
bool
folderWritable (const std::string& path, std::string& problem)
{
  const auto slash = path.find_last_of ('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr (0, slash));
  struct stat st;
  if (::stat (dir.c_str (), &st) != 0)
  {
    problem = "folder '" + dir + "' does not exist";
    return false;
  }
  if (!S_ISDIR (st.st_mode))
  {
    problem = "'" + dir + "' is not a folder";
    return false;
  }
  if (::access (dir.c_str (), W_OK) != 0)
  {
    problem = "folder '" + dir + "' is not writable";
    return false;
  }
  if (::stat (path.c_str (), &st) == 0 && S_ISDIR (st.st_mode))
  {
    problem = "it is a folder";
    return false;
  }
  return true;
}
} // namespace

int
checkOutputFile (const char* app, const char* flag, const std::string& path)
{
  std::string problem;
  if (path.empty () || folderWritable (path, problem))
    return -1;
  return fail (app, std::string (flag) + " '" + path + "' cannot be written: " + problem, kExitBadInput);
}

int
checkOutputFolder (const char* app, const char* flag, const std::string& path)
{
  if (path.empty ())
    return -1;
  struct stat st;
  std::string trimmed = path;
  while (trimmed.size () > 1 && trimmed.back () == '/')
    trimmed.pop_back ();
  if (::stat (trimmed.c_str (), &st) == 0)
  {
    if (!S_ISDIR (st.st_mode))
      return fail (app, std::string (flag) + " '" + path + "' is a file, not a folder", kExitBadInput);
    if (::access (trimmed.c_str (), W_OK) != 0)
      return fail (app, std::string (flag) + " '" + path + "': folder is not writable", kExitBadInput);
    return -1;
  }
  // Missing: it is created, so its parent must be a writable folder.
  return checkOutputFile (app, flag, trimmed);
}

std::string
asFlagMessage (const std::string& why)
{
  const auto end = why.find (' ');
  std::string name = why.substr (0, end);
  if (name.find ('_') == std::string::npos && name != "sigma")
    return why;
  std::replace (name.begin (), name.end (), '_', '-');
  return "--" + name + (end == std::string::npos ? "" : why.substr (end));
}

std::string
rejectionQuantileRange ()
{
  std::ostringstream os;
  os << "[0, " << pcl::shape_motif::ShapeMotifModel::kMaxRejectionQuantile << "]";
  return os.str ();
}

int
fail (const char* app, const std::string& message, int code)
{
  std::fprintf (stderr, "%s: %s\n", app, message.c_str ());
  return code;
}

/// Parses the command line of an app into \a vm. Returns -1 to go on, or the
/// exit code to return at once: 0 after printing --help (the \a visible
/// options), 2 after a one-line parse error. \a positional, when given, names
/// a hidden option of \a visible_and_hidden that takes the positional args.
int
parseCommandLine (int argc, char** argv, const char* app, const boost::program_options::options_description& visible,
                  boost::program_options::variables_map& vm,
                  const boost::program_options::options_description* visible_and_hidden,
                  const boost::program_options::positional_options_description* positional)
{
  namespace po = boost::program_options;
  try
  {
    auto parser = po::command_line_parser (argc, argv).options (visible_and_hidden ? *visible_and_hidden : visible);
    if (positional)
      parser.positional (*positional);
    po::store (parser.run (), vm);
    po::notify (vm);
  }
  catch (const std::exception& e)
  {
    return fail (app, std::string (e.what ()) + " (see --help)", kExitBadInput);
  }
  if (vm.count ("help"))
  {
    std::cout << visible << "\n";
    return kExitOk;
  }
  return -1;
}

/// parseCommandLine for apps that take any number of positional arguments
/// (files): they land in \a positional; \a visible is what --help shows.
int
parseCommandLine (int argc, char** argv, const char* app, const boost::program_options::options_description& visible,
                  boost::program_options::variables_map& vm, std::vector<std::string>& positional)
{
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options () ("input", po::value (&positional));
  po::options_description all;
  all.add (visible).add (hidden);
  po::positional_options_description pos;
  pos.add ("input", -1);
  return parseCommandLine (argc, argv, app, visible, vm, &all, &pos);
}

ProgressBar::ProgressBar (std::string label)
    : label_ (std::move (label)), tty_ (::isatty (2) == 1), start_ (std::chrono::steady_clock::now ())
{}

void
ProgressBar::update (std::size_t done, std::size_t total)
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
ProgressBar::finish ()
{
  if (shown_)
    std::fprintf (stderr, "\n");
  shown_ = false;
}
} // namespace shape_motif_apps
