// What every edgegrasp_* program shares on its command line (README, "Exit codes"):
// --version, -q/--quiet, -v/--verbose, defaults shown in --help, usage errors as one
// line and exit 2, progress only on a terminal, PCL's console quiet unless -v.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace edgegrasp {
namespace cli {

/** Exit codes of every program. */
enum ExitCode : int {
  kExitOk = 0,
  /** Bad input (a file, a key, a value), or some files of a batch failed. */
  kExitFailure = 1,
  /** The command line itself: unknown option, missing argument, bad number. */
  kExitUsage = 2,
  /** No camera: no device connected, or none with the serial asked for. */
  kExitNoDevice = 3,
  /** The live source stalled (edgegrasp_live --exit-on-stall). */
  kExitStalled = 4,
  /** edgegrasp_live -o FILE ended without a chosen grasp; FILE is not written. */
  kExitNothingChosen = 5,
  /** Stopped by SIGINT / SIGTERM (Ctrl-C) before its work was done. */
  kExitInterrupted = 130,
};

struct CommonFlags {
  bool quiet = false;
  bool verbose = false;
};

/** Adds --version, -q/--quiet and -v/--verbose to `app` and shows option defaults in
 * --help. */
void
addCommonFlags(CLI::App& app, CommonFlags& flags);

/** Adds --threads N (into `threads`, 1 by default): threads for edge labelling (and,
 * where the program plans, the candidates' geometry), 0 = one per hardware thread, at
 * most 256; the results are the same for any N. */
void
addThreadsOption(CLI::App& app, int& threads);

/** Adds --no-open-gaps (sets `no_open_gaps`): missing depth with no return out to the
 * frame's edge makes NaN boundaries, not silhouettes (EdgeParams::open_gaps_are_dd),
 * for clouds cropped through the objects. */
void
addOpenGapsOption(CLI::App& app, bool& no_open_gaps);

/** Parses the command line. Returns -1 to go on, else the exit code: kExitOk after
 * --help or --version (printed on stdout), kExitUsage after a usage error (one line
 * "NAME: message (run NAME --help)" on stderr). Then applies the flags: progress bars
 * only when stderr is a terminal and not -q, PCL's console output off unless -v. */
int
parseCommandLine(CLI::App& app, int argc, char** argv, const CommonFlags& flags);

/** A usage mistake found after parsing (values that contradict each other, a missing
 * source): the same one line as a parse error on stderr; returns kExitUsage. */
int
usageError(const CLI::App& app, const std::string& message);

/** -1 when `path` is empty, "-" (refused later, by name) or names a PNG (.png in any
 * case); else usageError "OPTION PATH: the picture's name must end in .png". */
int
checkPngName(const CLI::App& app, const std::string& option, const std::string& path);

/** Whether progress bars are drawn (parseCommandLine() decides; tests may force). */
bool
progressEnabled();
void
setProgressEnabled(bool on);

/** A non-negative integer option's check with a short message (CLI11's own prints its
 * range, 300 digits long). Use it with ->transform(): it also rewrites the value in
 * decimal, which CLI11 would otherwise read "010" as octal. */
CLI::Validator
nonNegative();
/** A number > 0, with a short message. */
CLI::Validator
positiveNumber();

} // namespace cli
} // namespace edgegrasp
