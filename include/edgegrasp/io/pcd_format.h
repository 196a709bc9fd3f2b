/**
 * \file pcd_format.h
 * \brief edgegrasp's own PCD v0.7 reader: a strict header grammar and decoders for the
 * three encodings (ascii, binary, binary_compressed). Nothing reaches PCL's reader:
 * every size is checked against the bytes that are really there before anything is
 * allocated, and every error names the file and the header line, field or point.
 */
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
struct PCLPointCloud2;
}

namespace edgegrasp {
namespace io {

/** One FIELDS entry with its SIZE, TYPE and COUNT. */
struct PcdField {
  std::string name;
  char type = 'F';         ///< 'F', 'I' or 'U'
  std::uint32_t size = 4;  ///< bytes of one value: 1, 2, 4 or 8
  std::uint32_t count = 1; ///< values per point
  std::uint32_t offset = 0;
};

/** A header that passed the grammar: keywords in the v0.7 order, each at most once,
 * consistent lengths, positive sizes. */
struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0, height = 0;
  std::size_t point_bytes = 0; ///< sum of size·count over the fields
  enum class Data { Ascii, Binary, BinaryCompressed } data = Data::Binary;
  std::size_t body_offset = 0; ///< first byte after the DATA line
  std::size_t
  points() const
  {
    return static_cast<std::size_t>(width) * height;
  }
};

/** Largest frame accepted (points): more than any depth camera delivers (8K is 33 M).
 */
constexpr std::size_t kMaxPcdPoints = std::size_t(1) << 26;
/** Largest point data accepted (bytes, decoded): a 4K frame of 32-byte points is 265
 * MiB. Bounds the memory a small binary_compressed file can claim. */
constexpr std::size_t kMaxPcdBodyBytes = std::size_t(1) << 30;
/** Largest header accepted (bytes), comments included. */
constexpr std::size_t kMaxPcdHeaderBytes = 1 << 20;

/**
 * Parse and check the header of `bytes` (the start of a file, or the whole file), and
 * check that the body the header announces fits in `file_size` bytes. Throws
 * InputError "<name>: PCD header line N: ..." and the like.
 */
PcdHeader
parsePcdHeader(const std::string& name, const char* bytes, std::size_t n,
               std::size_t file_size);

/**
 * Decode a whole PCD file held in memory into `out` (fields in file order, packed,
 * little-endian). Throws InputError naming `name` and what is wrong; `out` is only
 * written when the file is good.
 */
void
decodePcd(const std::string& name, const char* bytes, std::size_t n,
          pcl::PCLPointCloud2& out);

/** LZF decompression as PCD's binary_compressed uses it: true only when `in` decodes
 * to exactly `out_n` bytes without reading or writing out of bounds. */
bool
lzfDecompress(const unsigned char* in, std::size_t in_n, unsigned char* out,
              std::size_t out_n);

} // namespace io
} // namespace edgegrasp
