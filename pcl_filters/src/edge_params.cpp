#include <edgegrasp/filters/edge_params.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace edgegrasp {
namespace filters {

namespace {

std::string
fieldError(const char* field, const std::string& expected, double got)
{
  std::ostringstream s;
  s << "EdgeParams." << field << " must be " << expected << ", got " << got;
  return s.str();
}

} // namespace

std::string
EdgeParams::validate() const
{
  if (!(min_depth_m > 0.0f) || !std::isfinite(min_depth_m))
    return fieldError("min_depth_m", "a finite depth > 0 m", min_depth_m);
  if (!(max_depth_m > min_depth_m) || !std::isfinite(max_depth_m))
    return fieldError("max_depth_m", "finite and > min_depth_m", max_depth_m);
  if (!(max_depth_m <= 1e6f * min_depth_m))
    return fieldError("max_depth_m", "at most 1e6 x min_depth_m", max_depth_m);
  if (border_px < 0 || border_px > 1000)
    return fieldError("border_px", "in [0, 1000] px", border_px);
  if (roi_u0 < 0 || roi_v0 < 0 || roi_width < 0 || roi_height < 0)
    return fieldError(
        "roi_u0/roi_v0/roi_width/roi_height", ">= 0 px",
        std::min(std::min(roi_u0, roi_v0), std::min(roi_width, roi_height)));
  if (!(depth_jump_ratio > 0.0f && depth_jump_ratio < 1.0f))
    return fieldError("depth_jump_ratio", "in (0, 1)", depth_jump_ratio);
  if (!(depth_jump_min_m >= 0.0f && depth_jump_min_m < 1.0f))
    return fieldError("depth_jump_min_m", "in [0, 1) m", depth_jump_min_m);
  if (shadow_search_px < 0 || shadow_search_px > 200)
    return fieldError("shadow_search_px", "in [0, 200] px", shadow_search_px);
  if (smooth_radius_px < 0 || smooth_radius_px > 20)
    return fieldError("smooth_radius_px", "in [0, 20] px", smooth_radius_px);
  if (crease_step_px < 1 || crease_step_px > 50)
    return fieldError("crease_step_px", "in [1, 50] px", crease_step_px);
  if (!(crease_angle_deg > 0.0f && crease_angle_deg < 180.0f))
    return fieldError("crease_angle_deg", "in (0, 180) deg", crease_angle_deg);
  if (!(crease_low_angle_deg > 0.0f && crease_low_angle_deg <= crease_angle_deg))
    return fieldError("crease_low_angle_deg", "in (0, crease_angle_deg] deg",
                      crease_low_angle_deg);
  if (!(crease_scale_ratio_max >= 1.0f && crease_scale_ratio_max <= 2.5f))
    return fieldError("crease_scale_ratio_max", "in [1, 2.5]", crease_scale_ratio_max);
  if (!(noise_sigma_const_m >= 0.0f && noise_sigma_const_m < 0.1f))
    return fieldError("noise_sigma_const_m", "in [0, 0.1) m", noise_sigma_const_m);
  if (!(noise_sigma_quad_m >= 0.0f && noise_sigma_quad_m < 0.1f))
    return fieldError("noise_sigma_quad_m", "in [0, 0.1) m", noise_sigma_quad_m);
  if (!(noise_step_quad_m >= 0.0f && noise_step_quad_m < 0.1f))
    return fieldError("noise_step_quad_m", "in [0, 0.1) m", noise_step_quad_m);
  if (!(crease_noise_sigmas >= 0.0f && crease_noise_sigmas <= 10.0f))
    return fieldError("crease_noise_sigmas", "in [0, 10]", crease_noise_sigmas);
  if (!(dd_noise_sigmas >= 0.0f && dd_noise_sigmas <= 10.0f))
    return fieldError("dd_noise_sigmas", "in [0, 10]", dd_noise_sigmas);
  if (min_component_px < 0 || min_component_px > 100000)
    return fieldError("min_component_px", "in [0, 100000] px", min_component_px);
  if (min_cd_component_px < 0 || min_cd_component_px > 100000)
    return fieldError("min_cd_component_px", "in [0, 100000] px", min_cd_component_px);
  if (threads < 0 || threads > 256)
    return fieldError("threads", "in [0, 256] (0 = one per hardware thread)", threads);
  return {};
}

std::string
findInfinite(const OrganizedXYZ& xyz)
{
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const char* axis = std::isinf(xyz.x[i])   ? "x"
                       : std::isinf(xyz.y[i]) ? "y"
                       : std::isinf(xyz.z[i]) ? "z"
                                              : nullptr;
    if (axis) {
      std::ostringstream s;
      s << "point " << i << " (u " << i % xyz.width << ", v " << i / xyz.width
        << ") has an infinite " << axis << "; missing depth must be NaN";
      return s.str();
    }
  }
  return {};
}

} // namespace filters
} // namespace edgegrasp
