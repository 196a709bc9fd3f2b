/**
 * \file overlay.h
 * \brief The paper's Figure 18 picture: the edge map by type over the scene (its colour
 * when the cloud has RGB, else its depth), each candidate grasp as a pair of
 * same-coloured contact segments with a label "rank  score  width" placed where it
 * covers no other label, and a legend strip under the image.
 *
 * The picture is the frame's size plus the strip: pixel (u, v) of the frame is pixel
 * (u, v) of the picture, so clicks map back without scaling. Fonts and line widths
 * scale with the frame's size.
 */
#pragma once

#include <edgegrasp/grasp.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace io {

/** What renderOverlay draws besides the edges. */
struct OverlayStyle {
  /** > 0: only the best `top` grasps. */
  int top = 0;
  /** Packed 0x00RRGGBB per pixel (io::Frame::rgb): the background instead of depth. */
  const std::vector<std::uint32_t>* rgb = nullptr;
  /** One flag per drawn grasp: green when valid, red when not (eval, simulation),
   * instead of one colour per rank. */
  const std::vector<bool>* valid = nullptr;
  /** Rank printed for each drawn grasp (default k + 1). */
  const std::vector<int>* ranks = nullptr;
  /** Grasp drawn thicker and outlined (the live window's selection), or −1. */
  int highlighted = -1;
  /** Words for the valid/invalid colours in the legend. */
  std::string valid_word = "valid", invalid_word = "invalid";
  /** Text on the strip's first line (the live window's status), left of the legend. */
  std::string status;
  bool legend = true;
};

/** Where renderOverlay put things, in picture pixels. */
struct OverlayLayout {
  /** Label box of each drawn grasp (index = position in the drawn list). */
  std::vector<cv::Rect> labels;
  /** The strip under the frame: rows frame height … picture height. */
  cv::Rect strip;
  /** Scale of fonts and lines against a 480-row frame. */
  double scale = 1;
};

cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r,
              const OverlayStyle& style, OverlayLayout* layout = nullptr);

/** renderOverlay with `top` and optional validity, nothing else. */
cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r, int top,
              const std::vector<bool>* valid = nullptr);

/** Label boxes for anchors (best first): each box of its size goes to the first of a
 * ring of places around its anchor, tried nearest first, that lies inside `bounds`
 * and overlaps no box placed before it and no rect of `keep_clear`; when none is free,
 * the place overlapping least. Deterministic. */
std::vector<cv::Rect>
placeLabels(const std::vector<cv::Point>& anchors, const std::vector<cv::Size>& sizes,
            const cv::Rect& bounds, const std::vector<cv::Rect>& keep_clear = {});

} // namespace io
} // namespace edgegrasp
