#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/output_files.h>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <random>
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

// A temp that cannot be registered could outlive a signal: refuse to write it.
void
registerTemp(const std::string& path)
{
  std::lock_guard<std::mutex> lock(g_temps_mutex);
  if (path.size() < sizeof(g_temps[0].path))
    for (TempSlot& t : g_temps)
      if (t.used.load() == 0) {
        std::memcpy(t.path, path.c_str(), path.size() + 1);
        t.used.store(1);
        return;
      }
  throw InputError(path + ": too many output files open at once (at most " +
                   std::to_string(g_temps.size()) + ")");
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

// A hidden name beside `path` that nobody can guess in advance (it is created with
// O_EXCL | O_NOFOLLOW anyway: a planted file or link makes the write fail, never
// redirects it).
std::string
tempBeside(const std::string& path)
{
  static std::mutex m;
  static std::mt19937_64 rng{std::random_device{}() ^
                             static_cast<std::uint64_t>(::getpid()) << 32};
  std::uint64_t r;
  {
    std::lock_guard<std::mutex> lock(m);
    r = rng();
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(r));
  const fs::path p(path);
  const std::string name =
      "." + p.stem().string() + ".tmp" + hex + p.extension().string();
  return (p.parent_path() / name).string();
}

// SIGINT and SIGTERM held back while a set is placed, so that it is placed whole.
class SignalsHeld {
public:
  SignalsHeld()
  {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGINT);
    sigaddset(&s, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~SignalsHeld()
  {
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }

private:
  sigset_t old_;
};

std::string
prefix(const std::string& what)
{
  return what.empty() ? std::string() : what + " ";
}

} // namespace

bool
isTempName(const std::string& filename)
{
  const fs::path p(filename);
  const std::string stem = p.stem().string(); // ".STEM.tmp0123456789abcdef"
  const std::size_t at = stem.rfind(".tmp");
  if (stem.size() < 2 || stem[0] != '.' || at == std::string::npos || at == 0 ||
      stem.size() - at != 4 + 16)
    return false;
  for (std::size_t k = at + 4; k < stem.size(); ++k)
    if (!std::isxdigit(static_cast<unsigned char>(stem[k])))
      return false;
  return true;
}

void
checkOutputFile(const std::string& path, const std::string& what)
{
  if (path.empty())
    throw InputError(prefix(what) + "'': an empty output name");
  if (path == "-")
    throw InputError(prefix(what) +
                     "-: standard output is not an output here (it takes "
                     "a JSON document: edgegrasp_pcd -o -); name a file");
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

void
OutputSet::writeText(const std::string& path, const std::string& content)
{
  writeBytes(path, content.data(), content.size());
}

void
OutputSet::writeBytes(const std::string& path, const char* data, std::size_t size)
{
  checkOutputFile(path);
  for (const auto& f : files_)
    if (f.second == path)
      throw InputError(path + ": the same output is written twice in one run");
  const std::string tmp = tempBeside(path);
  registerTemp(tmp);
  files_.emplace_back(tmp, path);
  const int fd =
      ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError(path + ": cannot write file (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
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
  const SignalsHeld held; // a signal now takes effect once the set is placed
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
  // A signal the caller ignores (a background job's SIGINT) stays ignored.
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN)
      continue;
    std::signal(sig, removeTempsAndDie);
  }
}

} // namespace io
} // namespace edgegrasp
