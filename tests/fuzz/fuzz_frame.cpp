// libFuzzer harness: raw bytes -> an organized frame -> edge labeller and planner, with
// and without a camera profile. The first bytes choose the size and the encoding; the
// rest are depths (a projected depth image, the common case) or raw x/y/z floats (any
// value at all, NaN and inf included).
#include <edgegrasp/camera.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/filters/edge_params.h>
#include <edgegrasp/grasp_planner.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace edgegrasp;
  if (size < 3)
    return 0;
  const int w = 1 + data[0] % 80, h = 1 + data[1] % 60;
  const bool raw = data[2] & 1, with_camera = data[2] & 2;
  data += 3;
  size -= 3;
  filters::OrganizedXYZ xyz;
  xyz.resize(w, h);
  CameraIntrinsics k;
  k.width = w;
  k.height = h;
  k.fx = k.fy = 0.8 * std::max(w, h);
  k.cx = 0.5 * (w - 1);
  k.cy = 0.5 * (h - 1);
  const std::size_t n = xyz.size();
  if (raw) {
    for (std::size_t i = 0; i < n && 12 * (i + 1) <= size; ++i) {
      std::memcpy(&xyz.x[i], data + 12 * i, 4);
      std::memcpy(&xyz.y[i], data + 12 * i + 4, 4);
      std::memcpy(&xyz.z[i], data + 12 * i + 8, 4);
    }
  }
  else {
    // Two bytes a pixel: 0 = no depth, else 0.2 m to 3.5 m.
    for (std::size_t i = 0; i < n && 2 * (i + 1) <= size; ++i) {
      const unsigned d = data[2 * i] | (data[2 * i + 1] << 8);
      if (d == 0)
        continue;
      const float z = 0.2f + 3.3f * static_cast<float>(d) / 65535.0f;
      const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
      xyz.x[i] = static_cast<float>((u - k.cx) * z / k.fx);
      xyz.y[i] = static_cast<float>((v - k.cy) * z / k.fy);
      xyz.z[i] = z;
    }
  }
  std::vector<std::uint32_t> labels;
  std::string error;
  filters::labelEdges(xyz, filters::EdgeParams{}, labels, error);
  static const GraspPlanner planner(PlannerParams{}, GripperProfile{});
  PlanResult result;
  planner.plan(xyz, with_camera ? &k : nullptr, result, error);
  return 0;
}
