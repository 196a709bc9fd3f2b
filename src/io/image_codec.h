// PNG, TIFF and JPEG without OpenCV's imgcodecs: that library pulls in GDAL and about a
// hundred more shared libraries, which cost every program that links it ~0.2 s at start
// (README, "Benchmark"). Debian's libpng, libtiff and libjpeg are read and written here
// directly, in memory; nothing is printed (errors come back as text).
#pragma once

#include <opencv2/core.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {
namespace codec {

/** Largest image decoded: more pixels are refused before any allocation. */
constexpr std::size_t kMaxPixels = std::size_t(1) << 26; // 67 M
constexpr int kMaxSide = 1 << 15;

/** Decodes a PNG, TIFF (striped, 8 or 16 bits per sample, 1, 3 or 4 samples) or JPEG
 * by its first bytes, as its file holds it: CV_8U or CV_16U with 1 channel (grey; grey
 * + alpha loses the alpha), 3 (BGR) or 4 (BGRA); palette and low-bit PNGs expanded to
 * 8 bits. An empty Mat and `error` set when the bytes are no such image, are damaged,
 * or exceed kMaxPixels / kMaxSide. */
cv::Mat
decode(const unsigned char* data, std::size_t size, std::string& error);

/** PNG of a CV_8UC1, CV_8UC3 (BGR), CV_8UC4 (BGRA) or CV_16UC1 image. */
bool
encodePng(const cv::Mat& image, std::vector<unsigned char>& out, std::string& error);

/** TIFF (LZW) of a CV_8UC1, CV_8UC3 (BGR) or CV_16UC1 image. */
bool
encodeTiff(const cv::Mat& image, std::vector<unsigned char>& out, std::string& error);

} // namespace codec
} // namespace io
} // namespace edgegrasp
