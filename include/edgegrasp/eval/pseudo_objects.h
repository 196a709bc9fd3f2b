/**
 * \file pseudo_objects.h
 * \brief Objects of an unlabelled frame, for scoring without ground truth: the support
 * plane (PCL SAC plane, as the planner finds it) and the regions standing on it.
 *
 * Limits, by construction: objects that touch each other at similar depth merge into
 * one region; an object lying on another is part of it; a region must reach down to
 * within `touch_m` of the plane, so anything floating above it (or hidden at its foot)
 * is not an object; what lies outside the plane's extent (walls, the floor beyond the
 * table) is not either.
 */
#pragma once

#include <edgegrasp/filters/organized_xyz.h>
#include <edgegrasp/grasp_planner.h>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace eval {

struct PseudoObjectParams {
  double min_height_m =
      0.012;                  ///< a point this far above the plane belongs to an object
  double max_height_m = 0.45; ///< and no farther
  double touch_m = 0.03; ///< a region's lowest point at most this far above the plane
  double jump_ratio = 0.03;      ///< neighbours split when |Δz| > jump_ratio · z
  int min_pixels = 150;          ///< smaller regions are noise
  double extent_margin_m = 0.05; ///< beyond the support's own extent (in the plane)
};

/** Labels in the mOSD scheme (0 none, 1 support, 10·(k+2) for region k) and the number
 * of regions; `why` says what went wrong when there is no support plane (then every
 * label is 0). */
struct PseudoObjects {
  std::vector<std::uint32_t> labels;
  int regions = 0;
  bool support_found = false;
  std::string why;
};

PseudoObjects
pseudoObjects(const filters::OrganizedXYZ& xyz, const SceneParams& scene,
              const PseudoObjectParams& params = PseudoObjectParams{});

} // namespace eval
} // namespace edgegrasp
