#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <thread>

namespace edgegrasp {
namespace io {

namespace fs = std::filesystem;

namespace {

// Temp files still on disk, for the signal handler: fixed storage, no allocation, and
// only async-signal-safe calls (unlink) in the handler.
struct TempSlot {
  std::atomic<int> used{0};
  char path[4096];
};
std::array<TempSlot, 64> g_temps;
std::mutex g_temps_mutex;

int
registerTemp(const std::string& path)
{
  std::lock_guard<std::mutex> lock(g_temps_mutex);
  if (path.size() >= sizeof(g_temps[0].path))
    return -1;
  for (std::size_t k = 0; k < g_temps.size(); ++k)
    if (g_temps[k].used.load() == 0) {
      std::memcpy(g_temps[k].path, path.c_str(), path.size() + 1);
      g_temps[k].used.store(1);
      return static_cast<int>(k);
    }
  return -1;
}

void
unregisterTemp(const std::string& path)
{
  std::lock_guard<std::mutex> lock(g_temps_mutex);
  for (TempSlot& s : g_temps)
    if (s.used.load() == 1 && path == s.path)
      s.used.store(0);
}

extern "C" void
removeTempsAndDie(int sig)
{
  for (TempSlot& s : g_temps)
    if (s.used.load() == 1)
      ::unlink(s.path);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string
tempBeside(const std::string& path)
{
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string name = "." + p.stem().string() + ".tmp" +
                           std::to_string(::getpid()) + "_" +
                           std::to_string(counter++) + p.extension().string();
  return (p.parent_path() / name).string();
}

std::string
prefix(const std::string& what)
{
  return what.empty() ? std::string() : what + " ";
}

} // namespace

void
checkOutputFile(const std::string& path, const std::string& what)
{
  if (path.empty())
    throw InputError(prefix(what) + "'': an empty output name");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    const std::string at = prefix(what) + path + ": ";
    if (S_ISLNK(st.st_mode))
      throw InputError(at + "is a symbolic link; refusing to replace it (name the "
                            "file it points to)");
    if (S_ISDIR(st.st_mode))
      throw InputError(at + "is a directory, not a file name");
    if (!S_ISREG(st.st_mode))
      throw InputError(at +
                       "is a device, FIFO or socket; outputs must be regular files");
  }
  else if (errno != ENOENT)
    throw InputError(prefix(what) + path + ": " + std::strerror(errno));
  fs::path parent = fs::path(path).parent_path();
  if (parent.empty())
    parent = ".";
  struct stat pst {};
  if (::stat(parent.c_str(), &pst) != 0)
    throw InputError(prefix(what) + path + ": folder " + parent.string() +
                     " does not exist (" + std::strerror(errno) + ")");
  if (!S_ISDIR(pst.st_mode))
    throw InputError(prefix(what) + path + ": " + parent.string() + " is not a folder");
  if (::access(parent.c_str(), W_OK) != 0)
    throw InputError(prefix(what) + path + ": folder " + parent.string() +
                     " is not writable (" + std::strerror(errno) + ")");
}

std::string
outputUnder(const std::string& root, const fs::path& rel, const std::string& ext)
{
  if (rel.empty() || rel.is_absolute())
    throw InputError(root + ": output name '" + rel.string() +
                     "' is not a relative path");
  for (const fs::path& part : rel)
    if (part == "..")
      throw InputError(root + ": output name '" + rel.string() +
                       "' leaves the output folder ('..')");
  fs::path out = fs::path(root) / rel;
  out.replace_extension(ext);
  // Every folder between root and the file: created when missing, refused when it is
  // a link (writing through it would leave root).
  fs::path dir = root;
  const fs::path rel_dir = rel.parent_path();
  for (const fs::path& part : rel_dir) {
    dir /= part;
    std::error_code ec;
    const fs::file_status s = fs::symlink_status(dir, ec);
    if (fs::is_symlink(s))
      throw InputError(dir.string() + ": a symbolic link inside the output folder; "
                                      "refusing to write through it");
    if (!fs::exists(s)) {
      if (!fs::create_directory(dir, ec) && ec)
        throw InputError(dir.string() + ": cannot create folder (" + ec.message() +
                         ")");
    }
    else if (!fs::is_directory(s))
      throw InputError(dir.string() + ": exists and is not a folder");
  }
  return out.string();
}

OutputSet::~OutputSet()
{
  if (committed_)
    return;
  for (const auto& f : files_) {
    ::unlink(f.first.c_str());
    unregisterTemp(f.first);
  }
}

std::string
OutputSet::reserve(const std::string& path)
{
  checkOutputFile(path);
  for (const auto& f : files_)
    if (f.second == path)
      throw InputError(path + ": the same output is written twice in one run");
  const std::string tmp = tempBeside(path);
  registerTemp(tmp);
  files_.emplace_back(tmp, path);
  return tmp;
}

void
OutputSet::writeText(const std::string& path, const std::string& content)
{
  const std::string tmp = reserve(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path + ": cannot write file (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;
      ::close(fd);
      throw InputError(path + ": write failed (" + std::strerror(err) + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0)
    throw InputError(path + ": write failed (" + std::strerror(errno) + ")");
}

void
OutputSet::commit()
{
  // Test hook: hold the written temps this long before placing them, so that a test
  // can interrupt a run while temps are on disk.
  static const char* hold = std::getenv("EDGEGRASP_TEST_HOLD_TEMPS_MS");
  if (hold)
    std::this_thread::sleep_for(std::chrono::milliseconds(std::atoi(hold)));
  std::vector<std::string> placed;
  for (const auto& f : files_) {
    if (::rename(f.first.c_str(), f.second.c_str()) != 0) {
      const int err = errno;
      for (const std::string& p : placed)
        ::unlink(p.c_str());
      throw InputError(f.second + ": cannot write file (" + std::strerror(err) + ")");
    }
    unregisterTemp(f.first);
    placed.push_back(f.second);
  }
  committed_ = true;
}

void
installTempCleanup()
{
  std::signal(SIGINT, removeTempsAndDie);
  std::signal(SIGTERM, removeTempsAndDie);
}

} // namespace io
} // namespace edgegrasp
