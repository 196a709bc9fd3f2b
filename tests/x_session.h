// An X server of a test's own (Xvfb on a free display), optionally with a window
// manager (openbox) so that windows take the keyboard focus, both stopped by PID when
// the session goes out of scope.
#pragma once

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace edgegrasp {
namespace test {

class XSession {
public:
  /** Empty reason() when the server runs. */
  explicit XSession(bool window_manager = false)
  {
    if (std::system("command -v Xvfb >/dev/null 2>&1") != 0) {
      reason_ = "Xvfb not installed (package xvfb)";
      return;
    }
    if (window_manager && std::system("command -v openbox >/dev/null 2>&1") != 0) {
      reason_ = "openbox not installed (package openbox)";
      return;
    }
    // Xvfb picks a free display itself and writes its number to the pipe once it
    // accepts clients (-displayfd): no race with other tests starting servers.
    int fds[2];
    if (::pipe(fds) != 0) {
      reason_ = "no pipe for Xvfb";
      return;
    }
    pids_.push_back(spawn({"Xvfb", "-displayfd", std::to_string(fds[1]), "-screen", "0",
                           "1280x1024x24", "-nolisten", "tcp"},
                          fds[0]));
    ::close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    while (::poll(&p, 1, 20000) > 0) {
      char c = 0;
      if (::read(fds[0], &c, 1) != 1 || c == '\n')
        break;
      number += c;
    }
    ::close(fds[0]);
    if (number.empty()) {
      reason_ = "Xvfb did not start";
      return;
    }
    display_ = ":" + number;
    if (window_manager) {
      pids_.push_back(spawn({"openbox", "--sm-disable"}, -1));
      // openbox is up when it owns the root window's WM selection; give it a moment.
      for (int k = 0; k < 50; ++k) {
        if (std::system(("DISPLAY=" + display_ +
                         " xprop -root _NET_SUPPORTING_WM_CHECK 2>/dev/null | grep -q "
                         "window")
                            .c_str()) == 0)
          break;
        ::usleep(100000);
      }
    }
  }
  ~XSession()
  {
    for (auto it = pids_.rbegin(); it != pids_.rend(); ++it) {
      ::kill(*it, SIGTERM);
      ::waitpid(*it, nullptr, 0);
    }
  }
  XSession(const XSession&) = delete;
  XSession&
  operator=(const XSession&) = delete;

  const std::string&
  reason() const
  {
    return reason_;
  }
  /** "DISPLAY=:N " to put before a shell command. */
  std::string
  env() const
  {
    return "DISPLAY=" + display_ + " ";
  }
  /** ":N". */
  const std::string&
  display() const
  {
    return display_;
  }

private:
  // Starts argv with DISPLAY set (once known); `close_fd` is closed in the child.
  pid_t
  spawn(const std::vector<std::string>& argv, int close_fd)
  {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (close_fd >= 0)
        ::close(close_fd);
      if (!display_.empty())
        ::setenv("DISPLAY", display_.c_str(), 1);
      std::vector<char*> args;
      for (const std::string& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      // Quiet: the server's and the manager's chatter is not the test's output.
      std::freopen("/dev/null", "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      ::execvp(args[0], args.data());
      _exit(127);
    }
    return pid;
  }

  std::string display_, reason_;
  std::vector<pid_t> pids_;
};

} // namespace test
} // namespace edgegrasp
