#include <edgegrasp/io/strict_yaml.h>
#include <edgegrasp/sim/physics.h>

namespace edgegrasp {
namespace sim {

PhysicsProfile
loadPhysicsProfile(const std::string& path)
{
  io::StrictMap m(io::loadYamlFile(path), path, "");
  PhysicsProfile p;
  const PhysicsProfile d;
  p.name = m.text("name");
  p.timestep_s = m.number("timestep_s", 1e-5, 0.02, &d.timestep_s);
  p.integrator = m.text("integrator", &d.integrator);
  if (p.integrator != "implicit" && p.integrator != "euler" && p.integrator != "rk4")
    throw io::InputError(m.where("integrator") +
                         ": expected implicit, euler or rk4, got '" + p.integrator +
                         "'");
  p.cone = m.text("cone", &d.cone);
  if (p.cone != "elliptic" && p.cone != "pyramidal")
    throw io::InputError(m.where("cone") + ": expected elliptic or pyramidal, got '" +
                         p.cone + "'");
  p.impratio = m.number("impratio", 0.1, 1000, &d.impratio);
  p.noslip_iterations = m.integer("noslip_iterations", 0, 1000, &d.noslip_iterations);
  p.condim = m.integer("condim", 3, 6, &d.condim);
  if (p.condim == 5)
    throw io::InputError(m.where("condim") + ": expected 3, 4 or 6, got 5");
  const std::vector<double> solref0(d.solref.begin(), d.solref.end());
  const std::vector<double> solref = m.numbers("solref", 2, &solref0);
  p.solref = {solref[0], solref[1]};
  const std::vector<double> solimp0(d.solimp.begin(), d.solimp.end());
  const std::vector<double> solimp = m.numbers("solimp", 3, &solimp0);
  p.solimp = {solimp[0], solimp[1], solimp[2]};
  p.object_friction = m.number("object_friction", 0.01, 5, &d.object_friction);
  p.table_friction = m.number("table_friction", 0.01, 5, &d.table_friction);
  p.torsional_friction_m =
      m.number("torsional_friction_m", 0, 1, &d.torsional_friction_m);
  p.rolling_friction_m = m.number("rolling_friction_m", 0, 1, &d.rolling_friction_m);
  p.box_density_kg_m3 = m.number("box_density_kg_m3", 1, 30000, &d.box_density_kg_m3);
  p.cylinder_density_kg_m3 =
      m.number("cylinder_density_kg_m3", 1, 30000, &d.cylinder_density_kg_m3);
  p.sphere_density_kg_m3 =
      m.number("sphere_density_kg_m3", 1, 30000, &d.sphere_density_kg_m3);
  p.min_mass_kg = m.number("min_mass_kg", 1e-3, 100, &d.min_mass_kg);
  p.max_mass_kg = m.number("max_mass_kg", 1e-3, 100, &d.max_mass_kg);
  p.hand_mass_kg = m.number("hand_mass_kg", 0.01, 100, &d.hand_mass_kg);
  p.finger_mass_kg = m.number("finger_mass_kg", 0.001, 10, &d.finger_mass_kg);
  p.arm_stiffness_n_m = m.number("arm_stiffness_n_m", 1, 1e7, &d.arm_stiffness_n_m);
  p.arm_damping_n_s_m = m.number("arm_damping_n_s_m", 0, 1e6, &d.arm_damping_n_s_m);
  p.arm_force_limit_n = m.number("arm_force_limit_n", 0.1, 1e5, &d.arm_force_limit_n);
  p.finger_damping_n_s_m =
      m.number("finger_damping_n_s_m", 0, 1e6, &d.finger_damping_n_s_m);
  p.settle_s = m.number("settle_s", 0, 60, &d.settle_s);
  p.approach_speed_m_s =
      m.number("approach_speed_m_s", 1e-3, 10, &d.approach_speed_m_s);
  p.close_s = m.number("close_s", 0.01, 60, &d.close_s);
  p.lift_height_m = m.number("lift_height_m", 0.001, 2, &d.lift_height_m);
  p.lift_speed_m_s = m.number("lift_speed_m_s", 1e-3, 10, &d.lift_speed_m_s);
  p.hold_s = m.number("hold_s", 0, 600, &d.hold_s);
  p.success_height_m = m.number("success_height_m", 0, 2, &d.success_height_m);
  p.pushed_m = m.number("pushed_m", 1e-4, 1, &d.pushed_m);
  p.knocked_deg = m.number("knocked_deg", 1, 180, &d.knocked_deg);
  m.done();
  const std::string bad = p.validate();
  if (!bad.empty())
    throw io::InputError(path + ": " + bad);
  return p;
}

} // namespace sim
} // namespace edgegrasp
