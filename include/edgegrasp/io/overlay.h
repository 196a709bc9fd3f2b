/**
 * \file overlay.h
 * \brief The paper's Figure 18 picture: edge map by type, each candidate grasp as a
 * pair of same-coloured contact segments numbered by rank.
 */
#pragma once

#include <edgegrasp/grasp.h>

#include <opencv2/core.hpp>

#include <vector>

namespace edgegrasp {
namespace io {

/** `top` > 0 draws only the best `top`. With `valid` (one flag per drawn grasp) grasps
 * are green when valid and red when not, instead of one colour per rank. */
cv::Mat
renderOverlay(const filters::OrganizedXYZ& xyz, const PlanResult& r, int top,
              const std::vector<bool>* valid = nullptr);

} // namespace io
} // namespace edgegrasp
