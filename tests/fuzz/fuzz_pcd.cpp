// libFuzzer harness: PCD bytes -> edgegrasp's reader -> edge labeller and planner.
// Every input must load or fail with InputError; nothing may crash, hang or trip a
// sanitizer.
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace edgegrasp;
  io::Frame frame;
  try {
    frame = io::frameFromPcd("fuzz.pcd", reinterpret_cast<const char*>(data), size);
  } catch (const io::InputError&) {
    return 0;
  }
  // Planning cost grows with the frame; small frames keep the harness fast while still
  // reaching every stage.
  if (frame.xyz.size() > 96 * 96)
    return 0;
  static const GraspPlanner planner(PlannerParams{}, GripperProfile::unconstrained());
  PlanResult result;
  std::string error;
  planner.plan(frame.xyz, nullptr, result, error);
  return 0;
}
