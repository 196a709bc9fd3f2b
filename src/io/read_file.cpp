#include "read_file.h"

#include <edgegrasp/io/config_error.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace edgegrasp {
namespace io {

namespace fs = std::filesystem;

FileBytes
readRegularFile(const std::string& path, std::size_t max_bytes, bool whole)
{
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec)) && !fs::exists(path, ec))
    throw InputError(path + ": no such file");
  if (!fs::exists(path, ec))
    throw InputError(path + ": dangling symbolic link");
  if (fs::is_directory(path, ec))
    throw InputError(path + ": is a directory, not a file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0)
    throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": not a regular file (a device, FIFO or socket)");
  }
  const std::size_t file_size = static_cast<std::size_t>(st.st_size);
  if (whole && file_size > max_bytes) {
    ::close(fd);
    throw InputError(path + ": " + std::to_string(file_size) +
                     " bytes, more than the " + std::to_string(max_bytes) +
                     " edgegrasp reads from such a file");
  }
  FileBytes out;
  const std::size_t want = std::min(file_size, max_bytes);
  out.data.reset(new char[want + 1]);
  while (out.size < want) {
    const ssize_t n = ::read(fd, out.data.get() + out.size, want - out.size);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(path + ": read error (" + std::strerror(err) + ")");
    }
    if (n == 0)
      break; // the file shrank while being read: what is there is decoded and checked
    out.size += static_cast<std::size_t>(n);
  }
  ::close(fd);
  return out;
}

std::string
lowerCase(std::string text)
{
  for (char& c : text)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string
lowerExtension(const std::string& path)
{
  return lowerCase(std::filesystem::path(path).extension().string());
}

} // namespace io
} // namespace edgegrasp
