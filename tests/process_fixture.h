// A gtest fixture for tests that run the project's programs: a scratch folder per test,
// the path of a built program, and run() keeping the exit code, stdout and stderr.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace edgegrasp {
namespace test {

inline std::string
app(const std::string& name)
{
  return std::string(EDGEGRASP_BINARY_DIR) + "/apps/" + name;
}

inline std::string
slurp(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ProcessTest : public ::testing::Test {
protected:
  void
  SetUp() override
  {
    dir_ = std::filesystem::temp_directory_path() /
           ("edgegrasp_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void
  TearDown() override
  {
    std::filesystem::remove_all(dir_);
  }
  /** Runs a shell command; returns its exit code and keeps stdout in out_, stderr in
   * err_. */
  int
  run(const std::string& cmd)
  {
    const int rc = std::system(
        (cmd + " > " + path("stdout.txt") + " 2> " + path("stderr.txt")).c_str());
    out_ = slurp(path("stdout.txt"));
    err_ = slurp(path("stderr.txt"));
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  std::string
  path(const std::string& name) const
  {
    return (dir_ / name).string();
  }
  /** samples/scenes/<name>.yaml rendered by edgegrasp_synth into this test's folder
   * (once per test). */
  std::string
  sample(const std::string& name = "box_top")
  {
    const std::string pcd = path(name + ".pcd");
    if (!std::filesystem::exists(pcd)) {
      EXPECT_EQ(run(app("edgegrasp_synth") + " " + EDGEGRASP_SOURCE_DIR +
                    "/samples/scenes/" + name + ".yaml -o " + pcd),
                0)
          << err_;
    }
    return pcd;
  }
  /** A failure printed exactly one line, containing `needle`. */
  void
  expectOneLineError(const std::string& needle)
  {
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_NE(err_.find(needle), std::string::npos) << err_;
  }
  std::filesystem::path dir_;
  std::string out_, err_;
};

} // namespace test
} // namespace edgegrasp
