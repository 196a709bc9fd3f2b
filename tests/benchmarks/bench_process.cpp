// Whole-process cost of the programs (start-up, shared-library loading, one frame), as
// a user's script pays it: posix_spawn + wait per iteration, against /bin/true (the
// floor of starting any process) and against an empty program that only links OpenCV's
// imgcodecs (what every program paid before src/io/image_codec.h), in the same run.
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

std::string
app(const std::string& name)
{
  return std::string(EDGEGRASP_BINARY_DIR) + "/apps/" + name;
}

std::string
scratch()
{
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("edgegrasp_bench_process_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

// Runs argv with stdout and stderr on /dev/null; the exit code.
int
spawn(const std::vector<std::string>& argv)
{
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The README sample frame, rendered once.
const std::string&
samplePcd()
{
  static const std::string pcd = [] {
    const std::string p = scratch() + "/table_mixed.pcd";
    spawn({app("edgegrasp_synth"),
           std::string(EDGEGRASP_SOURCE_DIR) + "/samples/scenes/table_mixed.yaml", "-o",
           p});
    return p;
  }();
  return pcd;
}

void
run(benchmark::State& state, const std::vector<std::string>& argv)
{
  for (auto _ : state)
    if (spawn(argv) != 0) {
      state.SkipWithError((argv[0] + " failed").c_str());
      break;
    }
}

void
BM_ProcessTrue(benchmark::State& s)
{
  run(s, {"/bin/true"});
}
void
BM_EmptyProgramLinkingImgcodecs(benchmark::State& s)
{
  run(s, {std::string(EDGEGRASP_BINARY_DIR) +
          "/tests/benchmarks/edgegrasp_empty_imgcodecs"});
}
void
BM_PcdHelp(benchmark::State& s)
{
  run(s, {app("edgegrasp_pcd"), "--help"});
}
void
BM_PcdOneFrame(benchmark::State& s)
{
  run(s, {app("edgegrasp_pcd"), samplePcd(), "-o", scratch() + "/g.json"});
}
void
BM_PcdOneFrameWithOverlay(benchmark::State& s)
{
  run(s, {app("edgegrasp_pcd"), samplePcd(), "-o", scratch() + "/g.json", "--overlay",
          scratch() + "/g.png"});
}
void
BM_EdgesHelp(benchmark::State& s)
{
  run(s, {app("edgegrasp_edges"), "--help"});
}

} // namespace

BENCHMARK(BM_ProcessTrue)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_EmptyProgramLinkingImgcodecs)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PcdHelp)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_EdgesHelp)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PcdOneFrame)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_PcdOneFrameWithOverlay)->Unit(benchmark::kMillisecond)->MinTime(1.0);

int
main(int argc, char** argv)
{
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::filesystem::remove_all(scratch());
  return 0;
}
