// Internal to edgegrasp_io: reading an input file whole, safely.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace edgegrasp {
namespace io {

struct FileBytes {
  std::unique_ptr<char[]> data; ///< not zero-filled: every byte was read from the file
  std::size_t size = 0;
};

/** The file's first `max_bytes` (all of it when `whole`: a larger file is then an
 * error), or InputError naming the file with the system's reason. Missing files,
 * dangling links, directories and special files each get their own message; the file
 * is opened without blocking and checked on the open descriptor, so a FIFO swapped in
 * cannot hang the read. */
FileBytes
readRegularFile(const std::string& path, std::size_t max_bytes, bool whole);

/** `text` in lower case (ASCII). */
std::string
lowerCase(std::string text);

/** The file name's extension with its dot, in lower case ("X.TIFF" → ".tiff"). */
std::string
lowerExtension(const std::string& path);

} // namespace io
} // namespace edgegrasp
