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
  std::error_code ec;
  if (!s.empty() && std::filesystem::exists(s, ec))
    return load(s);
  if (s.find('/') != std::string::npos || s.find('.') != std::string::npos)
    throw InputError(std::string(what) + " " + s + ": no such file");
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
