// The interactive paths, driven as a user drives them: an X server and a window
// manager of the test's own (tests/x_session.h), keys and clicks sent by xdotool to the
// live window (select by key or click, Enter confirms) and to the 3D view (step through
// the ranks).
#include "process_fixture.h"
#include "x_session.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;
using edgegrasp::test::app;
using edgegrasp::test::slurp;
using nlohmann::json;

namespace {

class Interactive : public edgegrasp::test::ProcessTest {
protected:
  void
  SetUp() override
  {
    ProcessTest::SetUp();
    if (std::system("command -v xdotool >/dev/null 2>&1") != 0)
      GTEST_SKIP()
          << "xdotool not installed (package xdotool): interactive paths untested";
    x_ = std::make_unique<edgegrasp::test::XSession>(true);
    if (!x_->reason().empty())
      GTEST_SKIP() << x_->reason() << ": interactive paths untested";
  }
  void
  TearDown() override
  {
    stop();
    x_.reset();
    ProcessTest::TearDown();
  }
  /** Starts `cmd` as a child of the test (the shell execs it: the PID is the
   * program's own) under the test's display; stdout and stderr into bg.out, bg.err. */
  void
  start(const std::string& cmd)
  {
    const std::string script = x_->env() + "; export DISPLAY; exec " + cmd + " > " +
                               path("bg.out") + " 2> " + path("bg.err");
    pid_ = ::fork();
    ASSERT_GE(pid_, 0);
    if (pid_ == 0) {
      ::execl("/bin/sh", "sh", "-c", script.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  /** The id of the visible window named `name`, waiting up to 30 s. */
  std::string
  window(const std::string& name)
  {
    EXPECT_EQ(run(x_->env() +
                  "timeout 30 xdotool search --sync --onlyvisible --name '^" + name +
                  "$'"),
              0)
        << err_ << slurp(path("bg.err"));
    std::istringstream ids(out_);
    std::string id;
    ids >> id;
    return id;
  }
  /** Gives `w` the keyboard focus: activation through the window manager, tried
   * again while the manager or the window is still starting (a loaded machine), then
   * a plain X focus. */
  void
  focus(const std::string& w)
  {
    for (int k = 0; k < 20; ++k) {
      if (run(x_->env() + "xdotool windowactivate --sync " + w) == 0)
        return;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    run(x_->env() + "xdotool windowfocus --sync " + w);
  }
  /** xdotool with the test's display. */
  void
  xdo(const std::string& args)
  {
    EXPECT_EQ(run(x_->env() + "xdotool " + args), 0) << args << ": " << err_;
  }
  /** Repeats `poke` (a key, a click) every second until the background program's
   * stderr holds `needle`, up to `seconds`: the first events may reach a window that
   * is still taking the focus. */
  bool
  until(const std::string& needle, const std::function<void()>& poke, double seconds)
  {
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      poke();
      for (int k = 0; k < 10; ++k) {
        if (slurp(path("bg.err")).find(needle) != std::string::npos)
          return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    }
    return false;
  }
  /** Waits up to `seconds` for the background program; its exit code, or -1. */
  int
  wait(double seconds)
  {
    const auto end =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = 0;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      if (r < 0)
        return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return -1;
  }
  void
  stop()
  {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      if (wait(5) < 0 && pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, nullptr, 0);
      }
      pid_ = 0;
    }
  }
  /** edgegrasp_live replaying `pcd` in a loop (10 fps, 5 candidates, the choice to
   * chosen.json), its window found and focused; the window id ("" when none came). */
  std::string
  startLoopingLive(const std::string& pcd)
  {
    fs::create_directories(path("frames"));
    fs::copy_file(pcd, path("frames/f.pcd"));
    start(app("edgegrasp_live") + " --replay " + path("frames") +
          " --loop --fps 10 --top 5 -o " + path("chosen.json"));
    const std::string w = window("edgegrasp_live");
    if (!w.empty())
      focus(w);
    return w;
  }
  /** The pcd document of the sample frame (the live app plans the same frame). */
  json
  planned(const std::string& pcd)
  {
    EXPECT_EQ(run(app("edgegrasp_pcd") + " " + pcd + " -o " + path("ref.json")), 0)
        << err_;
    return json::parse(slurp(path("ref.json")));
  }

  std::unique_ptr<edgegrasp::test::XSession> x_;
  pid_t pid_ = 0;
};

// The same grasp: position within a micrometre.
bool
sameGrasp(const json& a, const json& b)
{
  for (int k = 0; k < 3; ++k)
    if (std::abs(a.at("position")[k].get<double>() -
                 b.at("position")[k].get<double>()) > 1e-6)
      return false;
  return true;
}

} // namespace

TEST_F(Interactive, LiveSelectsByKeyAndConfirmsWithEnter)
{
  const std::string pcd = sample("table_mixed");
  const json ref = planned(pcd);
  ASSERT_GE(ref.at("grasps").size(), 3u);
  const std::string w = startLoopingLive(pcd);
  ASSERT_FALSE(w.empty());
  ASSERT_TRUE(until(
      "[live] selected rank 3",
      [&] {
        focus(w);
        xdo("key 3");
      },
      15))
      << slurp(path("bg.err"));
  xdo("key Return");
  ASSERT_EQ(wait(30), 0) << slurp(path("bg.err"));
  const json chosen = json::parse(slurp(path("chosen.json")));
  ASSERT_EQ(chosen.at("grasps").size(), 1u);
  EXPECT_EQ(chosen["grasps"][0].at("rank"), 3);
  EXPECT_TRUE(sameGrasp(chosen["grasps"][0], ref["grasps"][2]))
      << chosen["grasps"][0].dump() << "\nvs\n"
      << ref["grasps"][2].dump();
}

TEST_F(Interactive, LiveSelectsByClickingAGrasp)
{
  const std::string pcd = sample("table_mixed");
  const json ref = planned(pcd);
  ASSERT_GE(ref.at("grasps").size(), 2u);
  // The middle of rank 2's contact line: the picture's pixels are the frame's.
  const json& g = ref["grasps"][1];
  const double u = 0.5 * (g["contacts"][0]["pixel"][0].get<double>() +
                          g["contacts"][1]["pixel"][0].get<double>()),
               v = 0.5 * (g["contacts"][0]["pixel"][1].get<double>() +
                          g["contacts"][1]["pixel"][1].get<double>());
  const std::string w = startLoopingLive(pcd);
  ASSERT_FALSE(w.empty());
  ASSERT_TRUE(until(
      "[live] selected rank 2",
      [&] {
        xdo("mousemove --window " + w + " " + std::to_string(std::lround(u)) + " " +
            std::to_string(std::lround(v)) + " click 1");
      },
      15))
      << slurp(path("bg.err"));
  xdo("key Return");
  ASSERT_EQ(wait(30), 0) << slurp(path("bg.err"));
  const json chosen = json::parse(slurp(path("chosen.json")));
  EXPECT_EQ(chosen["grasps"][0].at("rank"), 2);
  EXPECT_TRUE(sameGrasp(chosen["grasps"][0], ref["grasps"][1]));
}

// A replay without --loop keeps its last frame on screen until the user decides; q
// ends the session without a choice (exit 5, no file).
TEST_F(Interactive, LiveKeepsTheLastReplayedFrameAndQuitsWithoutChoosing)
{
  const std::string pcd = sample("table_mixed");
  start(app("edgegrasp_live") + " --replay " + pcd + " -o " + path("chosen.json"));
  const std::string w = window("edgegrasp_live");
  ASSERT_FALSE(w.empty());
  ASSERT_TRUE(until(
      "the replay is over", [] {}, 20))
      << slurp(path("bg.err"));
  EXPECT_EQ(wait(1.5), -1) << "the window closed by itself";
  // 9 names no grasp of this frame (5 or fewer): nothing is selected by it.
  focus(w);
  xdo("key 9");
  ASSERT_TRUE(until(
      "selected rank 2",
      [&] {
        focus(w);
        xdo("key 2");
      },
      15))
      << slurp(path("bg.err"));
  EXPECT_EQ(slurp(path("bg.err")).find("selected rank 9"), std::string::npos);
  xdo("key q");
  EXPECT_EQ(wait(30), 5) << slurp(path("bg.err")); // nothing chosen
  EXPECT_FALSE(fs::exists(path("chosen.json")));
}

TEST_F(Interactive, ViewStepsThroughTheRanksByKey)
{
  const std::string view = app("edgegrasp_view");
  if (!fs::exists(view))
    GTEST_SKIP() << "edgegrasp_view not built (PCL's visualization module missing)";
  const std::string pcd = sample("table_mixed");
  const json ref = planned(pcd);
  const std::size_t n = std::min<std::size_t>(5, ref.at("grasps").size());
  ASSERT_GE(n, 3u);
  start(view + " " + pcd + " --grasps " + path("ref.json") + " --size 640 480");
  const std::string w = window("edgegrasp_view");
  ASSERT_FALSE(w.empty());
  focus(w);
  // n, n, Left (previous), a (all off), g (pre-grasp off), then quit; each key once
  // its line is out (the first status line is the view's start).
  const auto count = [&] {
    const std::string out = slurp(path("bg.out"));
    return static_cast<std::size_t>(std::count(out.begin(), out.end(), '\n'));
  };
  for (int k = 0; k < 100 && count() < 1; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::size_t expected = 1;
  for (const char* k : {"n", "n", "Left", "a", "g"}) {
    xdo(std::string("key ") + k);
    ++expected;
    for (int t = 0; t < 100 && count() < expected; ++t)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_EQ(count(), expected) << "key " << k << " had no effect:\n"
                                 << slurp(path("bg.out"));
  }
  xdo("key q");
  ASSERT_EQ(wait(30), 0) << slurp(path("bg.err"));
  std::istringstream lines(slurp(path("bg.out")));
  std::vector<std::string> got;
  for (std::string l; std::getline(lines, l);)
    got.push_back(l);
  ASSERT_EQ(got.size(), 6u) << slurp(path("bg.out"));
  const std::string of = " of " + std::to_string(n) + ": ";
  EXPECT_EQ(got[0].rfind("rank 1" + of, 0), 0u) << got[0];
  EXPECT_EQ(got[1].rfind("rank 2" + of, 0), 0u) << got[1];
  EXPECT_EQ(got[2].rfind("rank 3" + of, 0), 0u) << got[2];
  EXPECT_EQ(got[3].rfind("rank 2" + of, 0), 0u) << got[3];
  EXPECT_NE(got[4].find("this grasp only, pre-grasp shown"), std::string::npos)
      << got[4];
  EXPECT_NE(got[5].find("this grasp only, pre-grasp hidden"), std::string::npos)
      << got[5];
}
