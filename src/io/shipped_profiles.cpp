#include <edgegrasp/io/profiles.h>
#include <edgegrasp/io/shipped_profiles.h>

#include <filesystem>
#include <system_error>

namespace edgegrasp {
namespace io {

namespace {

template <typename T, typename Parse, typename Load>
T
byNameOrPath(const std::string& s, const std::map<std::string, std::string>& shipped,
             const char* what, Parse parse, Load load)
{
  const auto it = shipped.find(s);
  if (it != shipped.end())
    return parse(s, it->second);
  // A file, or meant as one: the loader names it and what is wrong ("no such file").
  std::error_code ec;
  if ((!s.empty() && std::filesystem::exists(s, ec)) ||
      s.find('/') != std::string::npos || s.find('.') != std::string::npos)
    return load(s);
  std::string list;
  for (const auto& kv : shipped)
    list += (list.empty() ? "" : ", ") + kv.first;
  throw UnknownProfileError(std::string(what) + " '" + s +
                            "' is not a shipped profile (" + list + ") nor a file");
}

} // namespace

GripperProfile
gripperByNameOrPath(const std::string& name_or_path)
{
  return byNameOrPath<GripperProfile>(name_or_path, shippedGrippers(), "gripper",
                                      parseGripperProfile, loadGripperProfile);
}

CameraIntrinsics
cameraByNameOrPath(const std::string& name_or_path)
{
  return byNameOrPath<CameraIntrinsics>(name_or_path, shippedCameras(), "camera",
                                        parseCameraProfile, loadCameraProfile);
}

} // namespace io
} // namespace edgegrasp
