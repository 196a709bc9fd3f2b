/**
 * \file scene.h
 * \brief Synthetic table-top scenes (boxes, cylinders, spheres on a table) rendered by
 * a pinhole depth camera, with mOSD-style labels and analytic ground-truth edges.
 */
#pragma once

#include <edgegrasp/camera.h>
#include <edgegrasp/filters/organized_xyz.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace edgegrasp {
namespace synth {

/** A solid resting anywhere in the world frame (z up, metres). */
struct Primitive {
  enum class Type { Box, Cylinder, Sphere };
  Type type = Type::Box;
  /** Centre of the solid. A box of height h resting on a table at z = 0 has center.z =
   * h/2. */
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /** Box: full extents along its local x, y, z. Cylinder (upright): x = radius, z =
   * height. Sphere: x = radius. */
  Eigen::Vector3d size = Eigen::Vector3d(0.05, 0.05, 0.05);
  /** Rotation about the world z axis (rad). */
  double yaw_rad = 0.0;
  /** Mass for physics simulation (kg); 0 = from the physics profile's density for the
   * kind. The renderer ignores it. */
  double mass_kg = 0.0;
};

/** Kinect-like degradations, all seeded; off by default. */
struct Noise {
  bool enabled = false;
  std::uint32_t seed = 1;
  /** Axial noise sigma(z) = scale · (0.0012 + 0.0019 (z − 0.4)²) m (Nguyen et al.
   * 2012). */
  double axial_scale = 1.0;
  /** Inverse-depth quantization step (1/m); 2.85e-3 gives 2.85 mm steps at 1 m. 0 =
   * off. */
  double inverse_depth_step = 2.85e-3;
  /** No return where the ray meets the surface more obliquely than this (deg from
   * normal). */
  double grazing_limit_deg = 80.0;
  /** Projector offset along the camera x axis (m): points it cannot see are shadows. 0
   * = off. */
  double projector_baseline_m = 0.075;
  /** Probability that a pixel drops out at random. */
  double dropout_probability = 0.001;
};

struct Scene {
  CameraIntrinsics camera = CameraIntrinsics::kinectV1();
  /** Camera centre and the point it looks at, world frame; image "up" follows world +z.
   */
  Eigen::Vector3d camera_position = Eigen::Vector3d(0.0, -0.55, 0.75);
  Eigen::Vector3d look_at = Eigen::Vector3d(0.0, 0.0, 0.0);
  /** Table top: the rectangle |x| <= size.x/2, |y| <= size.y/2 at z = table_height_m.
   */
  bool table = true;
  double table_height_m = 0.0;
  Eigen::Vector2d table_size_m = Eigen::Vector2d(1.2, 0.9);
  std::vector<Primitive> objects;
  Noise noise;

  std::string
  validate() const;
};

/** What the renderer produces; all images row-major, width x height of the camera. */
struct Rendering {
  /** Organized points in the camera optical frame; NaN where no return. */
  filters::OrganizedXYZ xyz;
  /** mOSD scheme: 0 invalid, 1 table, 10(k+1) object k (k = 1..N). */
  std::vector<std::uint32_t> labels;
  /** Ground-truth edges as filters::EdgeType flags, with the object side for DD. */
  std::vector<std::uint32_t> gt_edges;
  /** Surface id per pixel: 8·(primitive index) + face, −1 for no hit; table = 0. */
  std::vector<int> surface;
};

/** Camera pose: rotation camera→world (columns: optical x, y, z) for this scene. */
Eigen::Matrix3d
cameraRotation(const Scene& scene);

/** The first surface a ray meets. */
struct RayHit {
  /** Ray parameter of the hit, in units of the direction's length; +inf = no hit. */
  double t = std::numeric_limits<double>::infinity();
  /** 8·(primitive index) + face as in Rendering::surface (table 0); −1 = no hit. */
  int surface = -1;
  /** Outward unit surface normal at the hit, world frame. */
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

/** Casts a world-frame ray (origin, direction not necessarily unit). */
using RayCaster =
    std::function<RayHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir)>;

/** Render with any geometry behind `cast` (the physics simulator's, for instance):
 * camera, camera pose and noise come from `view`, whose objects are only validated.
 * Labels follow the surface ids (0 → table, 8k + f → object k). Same noise as render().
 */
bool
renderWith(const Scene& view, const RayCaster& cast, Rendering& out,
           std::string& error);

/** Ray-cast the scene. False + error when the scene is invalid. Deterministic for a
 * seed. */
bool
render(const Scene& scene, Rendering& out, std::string& error);

} // namespace synth
} // namespace edgegrasp
