/**
 * \file edge_image.h
 * \brief Colour pictures of edge maps (the first picture a user sees) and atomic PNG
 * writes.
 *
 * Colours: DD red, DD occluded side orange, CD convex green, CD concave blue, NaN
 * boundary grey, object-side ticks yellow, on a dimmed depth image (near = bright) or
 * the cloud's own colours.
 */
#pragma once

#include <edgegrasp/filters/organized_xyz.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {

class OutputSet;

/** BGR picture of the labels over the depth image, or over the colour image when
 * `rgb` (packed 0x00RRGGBB, one per pixel, io::Frame::rgb) is given. */
cv::Mat
renderEdgeImage(const filters::OrganizedXYZ& xyz,
                const std::vector<std::uint32_t>& labels, bool side_ticks,
                const std::vector<std::uint32_t>* rgb = nullptr);

/** True when the name ends in .png (any case). */
bool
isPngPath(const std::string& path);

/** Write a PNG atomically; throws InputError naming the file on failure. */
void
writePng(const cv::Mat& image, const std::string& path);
/** The same, as one file of `set` (placed when the set is committed). */
void
writePng(const cv::Mat& image, const std::string& path, OutputSet& set);

} // namespace io
} // namespace edgegrasp
