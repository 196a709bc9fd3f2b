// Shared by the tests that run the edge labeller's stages one by one.
#pragma once

#include <edgegrasp/filters/detail/edge_stages.h>

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace edgegrasp {
namespace test {

/** Runs stages 2-5 (valid mask and every DD stage) as labelEdges() does, on labels
 * zeroed first (the jump test writes every label either way). */
inline void
runDepthStages(const filters::OrganizedXYZ& f, const filters::EdgeParams& p,
               filters::detail::Workspace& ws, std::vector<std::uint32_t>& labels)
{
  using namespace filters::detail;
  bool any_inf = true;
  ASSERT_GT(markValid(f, p, ws.valid, any_inf), 0u);
  ASSERT_FALSE(any_inf);
  labels.assign(f.size(), 0u);
  labelDepthJumps(f, p, ws.valid, labels);
  labelMissingDepth(f, p, ws.valid, labels, ws.shadow_dirs);
  assignObjectSide(f, p, ws.valid, labels, ws.shadow_dirs, ws.dd_px);
}

} // namespace test
} // namespace edgegrasp
