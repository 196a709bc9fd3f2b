/**
 * \file output_files.h
 * \brief Where outputs may go, and writing them so that a failed or interrupted run
 * leaves none of them: each file is written to a hidden temp beside its final name and
 * renamed only when every file of the set was written. Temps are removed when the set
 * is dropped, and on SIGINT/SIGTERM once installTempCleanup() is in place.
 */
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace edgegrasp {
namespace io {

/**
 * Refuse `path` as an output file unless nothing or a regular file is there and its
 * folder exists: an empty name, a directory, a device, FIFO, socket or symbolic link
 * (rename would replace the link, not write through it) each get their own message;
 * so does "-" (standard output: the callers that can write there handle it first).
 * `what` names the option in the message ("-o", "--overlay"); may be empty.
 */
void
checkOutputFile(const std::string& path, const std::string& what = "");

/** True for the name of a temp file this module writes before the rename
 * (".STEM.tmp<16 hex digits>EXT"), which an interrupted write may leave behind. */
bool
isTempName(const std::string& filename);

/**
 * `root`/`rel` with the extension `ext` (".json"): `rel` must be relative and free of
 * `..`; no folder between `root` and the file may be a symbolic link (so the file is
 * inside `root` whatever the input folder's links are). Creates the folders. Throws
 * InputError naming the path.
 */
std::string
outputUnder(const std::string& root, const std::filesystem::path& rel,
            const std::string& ext);

/** Output files written together: none of them appears unless all of them were
 * written. */
class OutputSet {
public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet&
  operator=(const OutputSet&) = delete;
  /** Removes every temp that was not committed. */
  ~OutputSet();

  /** Write `content` to a new hidden temp beside `path` (after checkOutputFile(path));
   * throws InputError with the system's reason (disk full, permission denied). */
  void
  writeText(const std::string& path, const std::string& content);
  /** The same for bytes. */
  void
  writeBytes(const std::string& path, const char* data, std::size_t size);

  /** Rename every temp onto its final name, with SIGINT/SIGTERM held back until the
   * set is placed. When one rename fails, the files this set already placed are removed
   * again and InputError is thrown. */
  void
  commit();

private:
  std::vector<std::pair<std::string, std::string>> files_; ///< (temp, final)
  bool committed_ = false;
};

/** Install SIGINT/SIGTERM handlers that remove every temp file still registered and
 * then end the process by the same signal. For the batch programs; the live program
 * handles the signals itself and finishes its last write. */
void
installTempCleanup();

} // namespace io
} // namespace edgegrasp
