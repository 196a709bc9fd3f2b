// libFuzzer harness: YAML text -> gripper profile, camera profile and scene loaders.
// Every input must load or fail with InputError naming the file.
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/scene_yaml.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace edgegrasp;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    io::parseGripperProfile("fuzz.yaml", text);
  } catch (const io::InputError&) {
  }
  try {
    io::parseCameraProfile("fuzz.yaml", text);
  } catch (const io::InputError&) {
  }
  try {
    io::parseScene("fuzz.yaml", text);
  } catch (const io::InputError&) {
  }
  return 0;
}
