// Shared command-line conventions (app_common.h).
#include "app_common.h"

#include <edgegrasp/io/edge_image.h>

#include <pcl/console/print.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>

namespace edgegrasp {
namespace cli {

namespace {
bool g_progress = false;
} // namespace

void
addCommonFlags(CLI::App& app, CommonFlags& flags)
{
#ifdef EDGEGRASP_VERSION
  app.set_version_flag("--version", std::string(EDGEGRASP_VERSION));
#endif
  app.add_flag("-q,--quiet", flags.quiet, "no progress bars and no summary lines");
  app.add_flag("-v,--verbose", flags.verbose, "also show PCL's own console messages");
  app.option_defaults()->always_capture_default();
}

void
addThreadsOption(CLI::App& app, int& threads)
{
  app.add_option(
         "--threads", threads,
         "threads for edge labelling and, when planning, the candidates' geometry (0 = "
         "one per hardware thread); the edges and grasps are the same for any "
         "number")
      ->check(CLI::Range(0, 256));
}

void
addOpenGapsOption(CLI::App& app, bool& no_open_gaps)
{
  app.add_flag("--no-open-gaps", no_open_gaps,
               "missing depth with no return out to the frame's edge is a NaN "
               "boundary, not the silhouette of what borders it (for clouds cropped "
               "through the objects)");
}

int
parseCommandLine(CLI::App& app, int argc, char** argv, const CommonFlags& flags)
{
  // An empty list has no default worth showing ("=[]" in --help).
  for (CLI::Option* o : app.get_options())
    if (o->get_default_str() == "[]")
      o->default_str("");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  } catch (const CLI::ParseError& e) {
    return usageError(app, e.what());
  }
  setProgressEnabled(!flags.quiet && ::isatty(STDERR_FILENO));
  pcl::console::setVerbosityLevel(flags.verbose ? pcl::console::L_INFO
                                                : pcl::console::L_ALWAYS);
  return -1;
}

int
usageError(const CLI::App& app, const std::string& message)
{
  const std::string name = std::filesystem::path(app.get_name()).filename().string();
  std::cerr << name << ": " << message << " (run " << name << " --help)\n";
  return kExitUsage;
}

int
checkPngName(const CLI::App& app, const std::string& option, const std::string& path)
{
  if (path.empty() || path == "-" || io::isPngPath(path))
    return -1;
  return usageError(app, option + " " + path + ": the picture's name must end in .png");
}

bool
progressEnabled()
{
  return g_progress;
}

void
setProgressEnabled(bool on)
{
  g_progress = on;
}

CLI::Validator
nonNegative()
{
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const long long v = std::stoll(s, &used);
          if (used == s.size() && v >= 0) {
            s = std::to_string(v); // CLI11 would read "010" as octal
            return {};
          }
        } catch (const std::exception&) {
        }
        return "expected a whole number >= 0, got '" + s + "'";
      },
      "N>=0");
}

CLI::Validator
positiveNumber()
{
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(s, &used);
          if (used == s.size() && std::isfinite(v) && v > 0)
            return {};
        } catch (const std::exception&) {
        }
        return "expected a number > 0, got '" + s + "'";
      },
      "X>0");
}

} // namespace cli
} // namespace edgegrasp
