/**
 * \file edge_label.h
 * \brief The per-pixel edge label written by the edgegrasp organized edge filters.
 *
 * A label is one `std::uint32_t` (stored in `pcl::Label::label`), organized like the
 * input cloud:
 *
 * | bits   | meaning                                                                 |
 * |--------|-------------------------------------------------------------------------|
 * | 0..7   | edge-type flags (`EdgeType`); zero = no edge                            |
 * | 8..15  | object-side direction, angle in image coordinates quantized to 256 steps |
 * | 16     | `EDGE_SIDE_VALID`: bits 8..15 hold a direction                          |
 *
 * Image coordinates are u to the right, v down (row-major, as PCL organizes clouds).
 * The object-side direction of a DD pixel is the unit vector (cos a, sin a) pointing
 * from free space into the object, i.e. the finger force direction at that pixel.
 */
#pragma once

#include <cmath>
#include <cstdint>

namespace edgegrasp {
namespace filters {

/** Edge-type flags. DD and CD are mutually exclusive; SHADOW and OPEN only come with
 * DD. */
enum EdgeType : std::uint32_t {
  EDGE_NONE = 0u,
  /** Depth discontinuity; the pixel lies on the near (object) surface. */
  EDGE_DD = 1u << 0,
  /** Far side of a depth discontinuity: background just beside an occluding edge. */
  EDGE_DD_OCCLUDED = 1u << 1,
  /** Curvature discontinuity bending away from the camera (a ridge, reachable). */
  EDGE_CD_CONVEX = 1u << 2,
  /** Curvature discontinuity bending toward the camera (a valley, not reachable). */
  EDGE_CD_CONCAVE = 1u << 3,
  /** Valid pixel beside missing depth with no farther surface behind the gap, and the
   * gap not open (EDGE_OPEN) either. */
  EDGE_NAN_BOUNDARY = 1u << 4,
  /** Set with EDGE_DD when the jump was found across a shadow (missing returns). */
  EDGE_SHADOW = 1u << 5,
  /** Set with EDGE_DD when the missing depth beside the pixel holds no return out to
   * the edge of the frame (or of the ROI) along that row or column: nothing is seen
   * beyond the pixel, which is then the silhouette of the nearest surface there
   * (EdgeParams::open_gaps_are_dd). */
  EDGE_OPEN = 1u << 6,
};

/** Mask of the edge-type bits. */
constexpr std::uint32_t EDGE_TYPE_MASK = 0xFFu;
/** Bits 8..15 hold a valid object-side direction. */
constexpr std::uint32_t EDGE_SIDE_VALID = 1u << 16;
/** Edge types a finger can be placed on. */
constexpr std::uint32_t EDGE_REACHABLE = EDGE_DD | EDGE_CD_CONVEX;
/** Number of distinct type indices used by per-type index lists. */
constexpr int EDGE_TYPE_COUNT = 5;

/** Index of a type in per-type index lists: DD, DD_OCCLUDED, CD_CONVEX, CD_CONCAVE,
 * NAN_BOUNDARY; -1 for anything else. */
inline int
edgeTypeIndex(std::uint32_t single_type)
{
  switch (single_type) {
  case EDGE_DD: return 0;
  case EDGE_DD_OCCLUDED: return 1;
  case EDGE_CD_CONVEX: return 2;
  case EDGE_CD_CONCAVE: return 3;
  case EDGE_NAN_BOUNDARY: return 4;
  default: return -1;
  }
}

/** Short name of a single edge type ("DD", "CD_CONVEX", ...). */
inline const char*
edgeTypeName(std::uint32_t single_type)
{
  switch (single_type) {
  case EDGE_DD: return "DD";
  case EDGE_DD_OCCLUDED: return "DD_OCCLUDED";
  case EDGE_CD_CONVEX: return "CD_CONVEX";
  case EDGE_CD_CONCAVE: return "CD_CONCAVE";
  case EDGE_NAN_BOUNDARY: return "NAN_BOUNDARY";
  case EDGE_SHADOW: return "SHADOW";
  case EDGE_OPEN: return "OPEN";
  default: return "NONE";
  }
}

/** Store the object-side direction (du, dv) in a label; a zero vector clears it. */
inline std::uint32_t
withObjectSide(std::uint32_t label, float du, float dv)
{
  label &= ~(EDGE_SIDE_VALID | 0xFF00u);
  if (du == 0.0f && dv == 0.0f)
    return label;
  constexpr float two_pi = 6.28318530718f;
  float a = std::atan2(dv, du);
  if (a < 0.0f)
    a += two_pi;
  const auto q = static_cast<std::uint32_t>(std::lround(a / two_pi * 256.0f)) & 0xFFu;
  return label | (q << 8) | EDGE_SIDE_VALID;
}

/** Read the object-side direction; false when the label holds none. */
inline bool
objectSide(std::uint32_t label, float& du, float& dv)
{
  if (!(label & EDGE_SIDE_VALID))
    return false;
  const float a = static_cast<float>((label >> 8) & 0xFFu) * (6.28318530718f / 256.0f);
  du = std::cos(a);
  dv = std::sin(a);
  return true;
}

} // namespace filters
} // namespace edgegrasp
