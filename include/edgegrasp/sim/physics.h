/**
 * \file physics.h
 * \brief Everything the grasp simulator needs beyond the scene and the gripper: contact
 * solver settings, friction of objects and table, object densities, the arm's servo and
 * the trial protocol's speeds and durations.
 *
 * The defaults are settings measured on MuJoCo 2.2.2 to hold a force-closed grasp over
 * a 5 s hold (implicit integrator, elliptic cones, impratio 10, condim 4, stiff
 * contacts, noslip iterations); MuJoCo's own defaults drop most grasps.
 */
#pragma once

#include <array>
#include <string>

namespace edgegrasp {
namespace sim {

struct PhysicsProfile {
  std::string name = "default";

  // --- solver (MuJoCo <option>, <default><geom>)
  double timestep_s = 0.002;
  /** "implicit" (default), "euler" or "rk4". */
  std::string integrator = "implicit";
  /** "elliptic" (default) or "pyramidal". */
  std::string cone = "elliptic";
  double impratio = 10.0;
  int noslip_iterations = 10;
  /** Contact dimensionality: 3 (sliding), 4 (+ torsional), 6 (+ rolling). */
  int condim = 4;
  std::array<double, 2> solref = {0.004, 1.0};
  std::array<double, 3> solimp = {0.95, 0.99, 0.001};

  // --- materials
  /** Sliding friction of objects (against the table and each other). Pads use the
   * gripper profile's friction_coefficient. */
  double object_friction = 0.5;
  double table_friction = 0.5;
  /** Torsional friction (m) and rolling friction (m) of every contact (condim >= 4). */
  double torsional_friction_m = 0.005;
  double rolling_friction_m = 0.0001;
  /** Densities per kind (kg/m³); the resulting mass is clamped to [min, max] unless the
   * scene gives the object a mass_kg. */
  double box_density_kg_m3 = 400.0;
  double cylinder_density_kg_m3 = 600.0;
  double sphere_density_kg_m3 = 500.0;
  double min_mass_kg = 0.1;
  double max_mass_kg = 0.5;

  // --- the arm carrying the hand: a stiff Cartesian servo with gravity compensation
  double hand_mass_kg = 1.0;
  double finger_mass_kg = 0.1;
  double arm_stiffness_n_m = 10000.0;
  double arm_damping_n_s_m = 300.0;
  double arm_force_limit_n = 100.0;
  /** Finger joint damping (N·s/m): with the force limit it sets the closing speed. */
  double finger_damping_n_s_m = 400.0;

  // --- protocol
  double settle_s = 1.0;
  double approach_speed_m_s = 0.1;
  double close_s = 0.8;
  double lift_height_m = 0.10;
  double lift_speed_m_s = 0.1;
  double hold_s = 5.0;
  /** Success: the object ends at least this far above its start, touching every pad. */
  double success_height_m = 0.08;
  /** Moved further than this before the fingers close: "pushed during the approach". */
  double pushed_m = 0.02;
  /** A neighbour tilted more than this: "knocked over". */
  double knocked_deg = 45.0;

  /** Empty when valid, otherwise one sentence naming the bad field. */
  std::string
  validate() const;
};

/** Strict YAML reader (samples/physics/ holds them): every key optional except `name`;
 * unknown keys, duplicates, wrong types or out-of-range values throw io::InputError
 * naming the file and the key. */
PhysicsProfile
loadPhysicsProfile(const std::string& path);

} // namespace sim
} // namespace edgegrasp
