// A private ROS 1 world for the edgegrasp_ros test and benchmark: a master on a free
// loopback port, ROS_HOME and logs under the build folder, the node started with its
// parameters in a namespace of its own, and every process started stopped by its PID.
#pragma once

#include <edgegrasp/filters/organized_xyz.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <pcl_conversions/pcl_conversions.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace edgegrasp {
namespace test {

/** A port on 127.0.0.1 that was free a moment ago (the kernel's choice). */
inline int
freeLoopbackPort()
{
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0)
    throw std::runtime_error("socket() failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof(a);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    throw std::runtime_error("bind() on 127.0.0.1 failed");
  }
  const int port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/** A child process, its output in `log`; stopped by its PID when destroyed (stop()). */
class Child {
public:
  Child(const std::vector<std::string>& argv, const std::string& log) : log_(log)
  {
    std::vector<char*> args;
    for (const auto& a : argv)
      args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_ = ::fork();
    if (pid_ < 0)
      throw std::runtime_error("fork() failed");
    if (pid_ == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
      }
      // Gone with the test process, even when it crashes.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      // A parent started in the background may ignore SIGINT; the child must not.
      ::signal(SIGINT, SIG_DFL);
      ::signal(SIGTERM, SIG_DFL);
      ::execv(args[0], args.data());
      _exit(127);
    }
  }
  ~Child()
  {
    stop();
  }
  Child(const Child&) = delete;
  Child&
  operator=(const Child&) = delete;

  /** True while the process runs; otherwise its exit status is in exitCode(). */
  bool
  running()
  {
    if (pid_ <= 0)
      return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0)
      return true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    pid_ = -1;
    return false;
  }
  /** Waits up to `timeout_s` for the process to end; false when it still runs. */
  bool
  waitExit(double timeout_s)
  {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
    while (running()) {
      if (std::chrono::steady_clock::now() > end)
        return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }
  /** Sends `sig` (SIGINT: a ROS node's clean shutdown), then SIGKILL after 5 s. */
  void
  stop(int sig = SIGINT)
  {
    if (!running())
      return;
    ::kill(pid_, sig);
    if (!waitExit(5.0)) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      pid_ = -1;
    }
  }
  int
  exitCode() const
  {
    return code_;
  }
  std::string
  output() const
  {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

private:
  std::string log_;
  pid_t pid_ = -1;
  int code_ = -1;
};

/** The master and this process's ROS connection; one per test process. */
class RosWorld {
public:
  /** `dir`: a fresh folder for ROS_HOME and the logs. */
  explicit RosWorld(const std::string& dir) : dir_(dir)
  {
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ + "/log");
    const int port = freeLoopbackPort();
    uri_ = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOSTNAME", "127.0.0.1", 1);
    ::setenv("ROS_HOME", dir_.c_str(), 1);
    ::setenv("ROS_LOG_DIR", (dir_ + "/log").c_str(), 1);
    ::setenv("ROSCONSOLE_STDOUT_LINE_BUFFERED", "1", 1);
    master_ = std::make_unique<Child>(
        std::vector<std::string>{"/usr/bin/rosmaster", "--core", "-p",
                                 std::to_string(port), "-w", "2"},
        dir_ + "/master.log");
    int argc = 0;
    ros::init(argc, nullptr, "edgegrasp_test",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler |
                  ros::init_options::NoRosout);
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!ros::master::check()) {
      if (!master_->running())
        throw std::runtime_error("rosmaster exited: " + master_->output());
      if (std::chrono::steady_clock::now() > end)
        throw std::runtime_error("rosmaster did not answer on " + uri_);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ros::start();
    spinner_ = std::make_unique<ros::AsyncSpinner>(2);
    spinner_->start();
  }
  ~RosWorld()
  {
    spinner_->stop();
    ros::shutdown();
    master_->stop(SIGTERM);
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec); // the logs were shown with any failure
  }

  const std::string&
  dir() const
  {
    return dir_;
  }

private:
  std::string dir_, uri_;
  std::unique_ptr<Child> master_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
};

/** An organized frame as a driver publishes it (PCL's padded PointXYZ layout). */
inline sensor_msgs::PointCloud2
cloudMessage(const filters::OrganizedXYZ& xyz, const std::string& frame_id,
             const ros::Time& stamp)
{
  pcl::PointCloud<pcl::PointXYZ> c(xyz.width, xyz.height);
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    c[i].x = xyz.x[i];
    c[i].y = xyz.y[i];
    c[i].z = xyz.z[i];
  }
  c.is_dense = false;
  sensor_msgs::PointCloud2 m;
  pcl::toROSMsg(c, m);
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  return m;
}

/** The latest message on a topic, waited for. */
template <typename M>
class Latest {
public:
  Latest(ros::NodeHandle& nh, const std::string& topic)
  {
    sub_ = nh.subscribe<M>(topic, 10, [this](const boost::shared_ptr<const M>& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      msg_ = *m;
      arrived_ = std::chrono::steady_clock::now();
      cv_.notify_all();
    });
  }
  /** The next message after this call, or nothing within `timeout_s`. */
  std::optional<M>
  next(double timeout_s)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    msg_.reset();
    cv_.wait_for(lock, std::chrono::milliseconds(static_cast<int>(timeout_s * 1000)),
                 [&] { return msg_.has_value(); });
    return msg_;
  }
  /** Clears what arrived so far; take() then waits for the next one. */
  void
  clear()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg_.reset();
  }
  std::optional<M>
  take(double timeout_s)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(static_cast<int>(timeout_s * 1000)),
                 [&] { return msg_.has_value(); });
    return msg_;
  }
  std::chrono::steady_clock::time_point
  arrived()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrived_;
  }

  /** Waits until a publisher is connected (false after `timeout_s`). */
  bool
  connected(double timeout_s) const
  {
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
    while (sub_.getNumPublishers() == 0) {
      if (std::chrono::steady_clock::now() > end)
        return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
  }

private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<M> msg_;
  std::chrono::steady_clock::time_point arrived_;
  // Last: unsubscribed first, before the state its callback uses is gone.
  ros::Subscriber sub_;
};

} // namespace test
} // namespace edgegrasp
