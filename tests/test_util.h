// Shared helpers for the edgegrasp tests: data locations and synthetic fixtures.
#pragma once

#include <edgegrasp/synth/scene.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace edgegrasp {
namespace test {

/** ../shared/data beside the checkout, or $EDGEGRASP_DATA; empty when absent. */
inline std::string
sharedDataDir()
{
  const char* env = std::getenv("EDGEGRASP_DATA");
  const std::string dir = env ? env : EDGEGRASP_SHARED_DATA;
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

inline std::string
sourceDir()
{
  return EDGEGRASP_SOURCE_DIR;
}

/** All mOSD pcd files, sorted; empty when the data folder is absent. */
inline std::vector<std::string>
mosdFiles()
{
  std::vector<std::string> out;
  const std::string d = sharedDataDir();
  if (d.empty() || !std::filesystem::is_directory(d + "/mosd"))
    return out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(d + "/mosd"))
    if (e.path().extension() == ".pcd")
      out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

/** Why a test on the mOSD frames is skipped: GTEST_SKIP() << test::kNoMosd. */
inline constexpr const char* kNoMosd =
    "../shared/data/mosd not found (set EDGEGRASP_DATA): real frames skipped";

/** Every `every`-th mOSD file, or every `every_sanitized`-th in sanitizer builds (10-20
 * times slower); empty when the data folder is absent. */
inline std::vector<std::string>
mosdSample(std::size_t every, std::size_t every_sanitized)
{
#ifdef EDGEGRASP_SANITIZED
  const std::size_t step = every_sanitized;
#else
  const std::size_t step = every;
#endif
  const std::vector<std::string> all = mosdFiles();
  std::vector<std::string> out;
  for (std::size_t k = 0; k < all.size(); k += step)
    out.push_back(all[k]);
  return out;
}

/** A box resting on the table, seen obliquely (0.9 m away) or from nearly above. */
inline synth::Scene
boxScene(bool oblique, double width_x = 0.06, double yaw_deg = 20.0)
{
  synth::Scene s;
  s.camera_position =
      oblique ? Eigen::Vector3d(0.0, -0.5, 0.6) : Eigen::Vector3d(0, -0.01, 0.8);
  s.look_at = Eigen::Vector3d(0, 0, 0.03);
  synth::Primitive b;
  b.type = synth::Primitive::Type::Box;
  b.size = Eigen::Vector3d(width_x, 0.10, 0.12);
  b.center = Eigen::Vector3d(0, 0, 0.06);
  b.yaw_rad = yaw_deg * M_PI / 180.0;
  s.objects.push_back(b);
  return s;
}

inline synth::Scene
cylinderScene(double radius = 0.035)
{
  synth::Scene s;
  s.camera_position = Eigen::Vector3d(0.0, -0.5, 0.6);
  s.look_at = Eigen::Vector3d(0, 0, 0.05);
  synth::Primitive c;
  c.type = synth::Primitive::Type::Cylinder;
  c.size = Eigen::Vector3d(radius, 0, 0.12);
  c.center = Eigen::Vector3d(0, 0, 0.06);
  s.objects.push_back(c);
  return s;
}

} // namespace test
} // namespace edgegrasp
