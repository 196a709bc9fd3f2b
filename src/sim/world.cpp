// The MuJoCo world: MJCF from the scene, settling, ray-cast depth frames and the grasp
// trial protocol.
#include <edgegrasp/robot.h>
#include <edgegrasp/sim/world.h>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace edgegrasp {
namespace sim {

namespace {

constexpr double kGravity = 9.81;
// Rays see geom group 0 (table top, objects); physics-only geoms (the table's body, the
// floor) are in group 1 and the hand in group 2, so the camera never sees the hand.
constexpr int kVisibleGroup = 0, kHiddenGroup = 1, kHandGroup = 2;

// MuJoCo's default error handler calls exit(); its warning handler prints. Turn errors
// into exceptions and keep warnings quiet: divergence is detected from mjData.
void
throwingError(const char* msg)
{
  throw std::runtime_error(std::string("MuJoCo: ") + msg);
}
void
quietWarning(const char*)
{}

void
installHandlers()
{
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throwingError;
    mju_user_warning = quietWarning;
  });
}

std::string
num(double v)
{
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string
vec(const Eigen::Vector3d& v)
{
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// MJCF quaternions are w x y z.
std::string
quat(const Eigen::Quaterniond& q)
{
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

double
volume(const synth::Primitive& p)
{
  switch (p.type) {
  case synth::Primitive::Type::Box: return p.size.x() * p.size.y() * p.size.z();
  case synth::Primitive::Type::Cylinder:
    return M_PI * p.size.x() * p.size.x() * p.size.z();
  case synth::Primitive::Type::Sphere:
  default: return 4.0 / 3.0 * M_PI * std::pow(p.size.x(), 3);
  }
}

// Geometry of the hand in the grasp frame (x third, y closing, z approach), origin at
// the grasp position when the hand has arrived: the planner's boxes (handBoxes) with
// the fingers fully open, so this palm spans the full opening (a real palm does not
// shrink with the fingers; the planner's follows them). Two jaws, or three fingers by
// the profile's layout, each sliding along its closing direction.
struct HandGeometry {
  int fingers = 2;
  /** Each finger closes this far from fully open (m): half the jaw range, or the
   * stroke range. */
  double travel = 0;
  double palm_z = 0;
  Eigen::Vector3d finger_half, palm_half, palm_centre = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 3> base, axis;
  std::array<Eigen::Quaterniond, 3> turn;
};

HandGeometry
handGeometry(const GripperProfile& g)
{
  HandGeometry h;
  h.fingers = g.threeFinger() ? 3 : 2;
  h.travel = g.threeFinger() ? g.three.max_stroke_m - g.three.min_stroke_m
                             : 0.5 * (g.max_opening_m - g.min_opening_m);
  h.finger_half = Eigen::Vector3d(0.5 * g.finger_width_m, 0.5 * g.finger_thickness_m,
                                  0.5 * g.finger_length_m);
  const std::vector<HandBox> boxes =
      handBoxes(g, g.max_opening_m, g.finger_insertion_m);
  for (int f = 0; f < h.fingers; ++f) {
    h.base[f] = boxes[f].centre;
    h.turn[f] = boxes[f].rotation;
    // Toward the hand axis, across the pad.
    const Eigen::Vector3d out(boxes[f].centre.x(), boxes[f].centre.y(), 0.0);
    h.axis[f] = g.threeFinger()
                    ? Eigen::Vector3d(boxes[f].rotation * Eigen::Vector3d::UnitY())
                    : Eigen::Vector3d(-out.normalized());
    if (h.axis[f].dot(out) > 0)
      h.axis[f] = -h.axis[f];
  }
  h.palm_z = g.finger_insertion_m - g.finger_length_m - 0.5 * g.palm_thickness_m;
  if (boxes.size() > static_cast<std::size_t>(h.fingers)) {
    h.palm_centre = boxes.back().centre;
    h.palm_half = 0.5 * boxes.back().size;
  }
  return h;
}

// The loaded model and its data, with the ids the protocol needs.
struct Sim {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<int> body_of;    // per state body: MuJoCo body id
  std::vector<int> surface_of; // per geom: 8·prim (surface base), −1 when invisible
  int hand_body = -1, fingers = 0;
  int pad[3] = {-1, -1, -1}, finger_body[3] = {-1, -1, -1};
  int slide_qpos[3] = {-1, -1, -1}, slide_dof[3] = {-1, -1, -1};
  int finger_qpos[3] = {-1, -1, -1};
  /** One drive for coupled fingers (jaws, linked jaws: act_grip[0]), else one each. */
  int act_slide[3] = {-1, -1, -1}, act_grip[3] = {-1, -1, -1};

  Sim() = default;
  Sim(const Sim&) = delete;
  Sim&
  operator=(const Sim&) = delete;
  ~Sim()
  {
    if (d)
      mj_deleteData(d);
    if (m)
      mj_deleteModel(m);
  }

  bool
  load(const std::string& xml, std::string& error)
  {
    installHandlers();
    // mjVFS is ~2 MB: keep it off the stack.
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "edgegrasp_world.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
      error = "MuJoCo: cannot allocate the model file in memory";
      return false;
    }
    const int slot = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
    char msg[1000] = "";
    try {
      m = mj_loadXML(name, vfs.get(), msg, sizeof(msg));
    } catch (const std::exception& e) {
      mj_deleteVFS(vfs.get());
      error = e.what();
      return false;
    }
    mj_deleteVFS(vfs.get());
    if (!m) {
      std::string one_line(msg);
      std::replace(one_line.begin(), one_line.end(), '\n', ' ');
      error = "MuJoCo rejected the simulated world: " + one_line;
      return false;
    }
    d = mj_makeData(m);
    if (!d) {
      error = "MuJoCo: cannot allocate simulation data";
      return false;
    }
    return true;
  }

  int
  id(int type, const std::string& name) const
  {
    return mj_name2id(m, type, name.c_str());
  }

  bool
  diverged() const
  {
    if (d->warning[mjWARN_BADQACC].number > 0 ||
        d->warning[mjWARN_BADQPOS].number > 0 ||
        d->warning[mjWARN_BADQVEL].number > 0 ||
        d->warning[mjWARN_CNSTRFULL].number > 0 ||
        d->warning[mjWARN_CONTACTFULL].number > 0)
      return true;
    for (int i = 0; i < m->nq; ++i)
      if (!std::isfinite(d->qpos[i]))
        return true;
    return false;
  }

  Eigen::Vector3d
  bodyPos(int b) const
  {
    return Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  }
  Eigen::Quaterniond
  bodyQuat(int b) const
  {
    return Eigen::Quaterniond(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2],
                              d->xquat[4 * b + 3]);
  }

  // True when geom `g` touches any geom of body `b`.
  bool
  touches(int g, int b) const
  {
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if ((c.geom1 == g && m->geom_bodyid[c.geom2] == b) ||
          (c.geom2 == g && m->geom_bodyid[c.geom1] == b))
        return true;
    }
    return false;
  }
};

void
writeBody(std::ostringstream& x, const Body& b)
{
  const synth::Primitive& p = b.shape;
  x << "    <body name=\"obj" << b.index << "\" pos=\"" << vec(b.position)
    << "\" quat=\"" << quat(b.orientation)
    << "\">\n      <freejoint/>\n      <geom name=\"obj" << b.index << "\" group=\""
    << kVisibleGroup << "\" mass=\"" << num(b.mass_kg) << "\" ";
  switch (p.type) {
  case synth::Primitive::Type::Box:
    x << "type=\"box\" size=\"" << vec(0.5 * p.size) << "\"";
    break;
  case synth::Primitive::Type::Cylinder:
    x << "type=\"cylinder\" size=\"" << num(p.size.x()) << " " << num(0.5 * p.size.z())
      << "\"";
    break;
  case synth::Primitive::Type::Sphere:
    x << "type=\"sphere\" size=\"" << num(p.size.x()) << "\"";
    break;
  }
  x << "/>\n    </body>\n";
}

// Initial world position of the hand body (the pre-grasp pose).
Eigen::Vector3d
pregraspOrigin(const HandGoal& g)
{
  return g.position - g.backoff_m * g.rotation.col(2);
}

void
writeHand(std::ostringstream& x, const GripperProfile& gr, const PhysicsProfile& ph,
          const HandGoal& goal)
{
  const HandGeometry h = handGeometry(gr);
  const Eigen::Matrix3d& R = goal.rotation;
  const Eigen::Quaterniond q(R);
  const std::string hand_geom = "group=\"" + std::to_string(kHandGroup) + "\"";
  x << "    <body name=\"hand\" pos=\"" << vec(pregraspOrigin(goal)) << "\" quat=\""
    << quat(q.normalized()) << "\">\n";
  x << "      <inertial pos=\"0 0 " << num(h.palm_z) << "\" mass=\""
    << num(ph.hand_mass_kg) << "\" diaginertia=\"0.005 0.005 0.005\"/>\n";
  // Three slides along the world axes (expressed in the hand frame): a Cartesian arm
  // that holds the hand's orientation.
  const char* names[3] = {"arm_x", "arm_y", "arm_z"};
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d axis = R.transpose() * Eigen::Vector3d::Unit(a);
    x << "      <joint name=\"" << names[a] << "\" type=\"slide\" axis=\"" << vec(axis)
      << "\" damping=\"" << num(ph.arm_damping_n_s_m) << "\"/>\n";
  }
  if (gr.palm_thickness_m > 0)
    x << "      <geom name=\"palm\" type=\"box\" " << hand_geom << " pos=\""
      << vec(h.palm_centre) << "\" size=\"" << vec(h.palm_half) << "\"/>\n";
  for (int s = 0; s < h.fingers; ++s) {
    x << "      <body name=\"finger" << s << "\" pos=\"" << vec(h.base[s]) << "\">\n";
    x << "        <inertial pos=\"0 0 0\" mass=\"" << num(ph.finger_mass_kg)
      << "\" diaginertia=\"0.0001 0.0001 0.0001\"/>\n";
    x << "        <joint name=\"finger" << s << "\" type=\"slide\" axis=\""
      << vec(h.axis[s]) << "\" limited=\"true\" range=\"0 " << num(h.travel)
      << "\" damping=\"" << num(ph.finger_damping_n_s_m) << "\"/>\n";
    x << "        <geom name=\"pad" << s << "\" type=\"box\" " << hand_geom
      << " priority=\"1\" friction=\"" << num(gr.friction_coefficient) << " "
      << num(ph.torsional_friction_m) << " " << num(ph.rolling_friction_m)
      << "\" size=\"" << vec(h.finger_half) << "\" quat=\""
      << quat(h.turn[s].normalized()) << "\"/>\n";
    x << "      </body>\n";
  }
  x << "    </body>\n";
}

} // namespace

std::string
worldXml(const WorldState& st, const PhysicsProfile& ph, const GripperProfile* gr,
         const HandGoal* goal)
{
  std::ostringstream x;
  const synth::Scene& v = st.view;
  x << "<mujoco model=\"edgegrasp\">\n";
  x << "  <compiler angle=\"radian\"/>\n";
  x << "  <option timestep=\"" << num(ph.timestep_s) << "\" integrator=\""
    << ph.integrator << "\" cone=\"" << ph.cone << "\" impratio=\"" << num(ph.impratio)
    << "\" noslip_iterations=\"" << ph.noslip_iterations << "\" gravity=\"0 0 "
    << num(-kGravity) << "\"/>\n";
  // Constraint memory grows with the bodies (an oversized njmax slows every step).
  const std::size_t n = st.bodies.size() + (goal ? 3 : 0);
  x << "  <size njmax=\"" << 300 + 120 * n << "\" nconmax=\"" << 60 + 25 * n
    << "\"/>\n";
  x << "  <default>\n    <geom condim=\"" << ph.condim << "\" solref=\""
    << num(ph.solref[0]) << " " << num(ph.solref[1]) << "\" solimp=\""
    << num(ph.solimp[0]) << " " << num(ph.solimp[1]) << " " << num(ph.solimp[2])
    << "\" friction=\"" << num(ph.object_friction) << " "
    << num(ph.torsional_friction_m) << " " << num(ph.rolling_friction_m)
    << "\"/>\n  </default>\n";
  x << "  <worldbody>\n";
  const double top = v.table_height_m;
  const std::string table_friction = num(ph.table_friction) + " " +
                                     num(ph.torsional_friction_m) + " " +
                                     num(ph.rolling_friction_m);
  // The table top is a plane for contacts: MuJoCo 2.2's box-box collider makes bogus
  // deep contacts between a table-sized box and a small one (measured: −0.76 m
  // penetration launching a resting box). Bodies that leave the table's rectangle are
  // taken off it by settle(). Without a table the plane is the floor at z = 0.
  x << "    <geom name=\"table\" type=\"plane\" group=\"" << kHiddenGroup
    << "\" size=\"5 5 0.1\" pos=\"0 0 " << num(v.table ? top : 0.0) << "\" friction=\""
    << table_friction << "\"/>\n";
  if (v.table) {
    const double hx = 0.5 * v.table_size_m.x(), hy = 0.5 * v.table_size_m.y();
    // What the camera sees of the table: its top face only (as the synthetic renderer
    // draws it), a 0.1 mm sheet that takes no part in contacts. Its top stands 10 µm
    // above the contact plane: mj_ray missed the sheet where the two faces coincided.
    x << "    <geom name=\"table_top\" type=\"box\" group=\"" << kVisibleGroup
      << "\" contype=\"0\" conaffinity=\"0\" pos=\"0 0 " << num(top - 0.00004)
      << "\" size=\"" << num(hx) << " " << num(hy) << " 0.00005\"/>\n";
  }
  for (const Body& b : st.bodies)
    writeBody(x, b);
  if (gr && goal)
    writeHand(x, *gr, ph, *goal);
  x << "  </worldbody>\n";
  if (gr && goal) {
    // Jaws and linked jaws move together: one drive, the others coupled to finger 0.
    const bool coupled = !gr->threeFinger() || gr->three.linked;
    const int fingers = gr->threeFinger() ? 3 : 2;
    if (coupled) {
      x << "  <equality>\n";
      for (int s = 1; s < fingers; ++s)
        x << "    <joint joint1=\"finger" << s
          << "\" joint2=\"finger0\" polycoef=\"0 1 0 0 0\" solref=\"0.004 1\"/>\n";
      x << "  </equality>\n";
    }
    x << "  <actuator>\n";
    const char* names[3] = {"arm_x", "arm_y", "arm_z"};
    for (const char* n : names)
      x << "    <position name=\"" << n << "\" joint=\"" << n << "\" kp=\""
        << num(ph.arm_stiffness_n_m) << "\" forcelimited=\"true\" forcerange=\""
        << num(-ph.arm_force_limit_n) << " " << num(ph.arm_force_limit_n) << "\"/>\n";
    // One drive for coupled fingers: the coupling splits its force, so it is limited to
    // the per-pad grip force times the fingers; it saturates within 4 mm of error.
    // Independent fingers: one drive each, at the per-pad grip force.
    for (int s = 0; s < (coupled ? 1 : fingers); ++s) {
      const double f = (coupled ? fingers : 1) * gr->grip_force_n;
      x << "    <position name=\"grip" << s << "\" joint=\"finger" << s << "\" kp=\""
        << num(f / 0.004) << "\" forcelimited=\"true\" forcerange=\"" << num(-f) << " "
        << num(f) << "\"/>\n";
    }
    x << "  </actuator>\n";
  }
  x << "</mujoco>\n";
  return x.str();
}

namespace {

bool
buildSimChecked(const WorldState& st, const PhysicsProfile& ph,
                const GripperProfile* gr, const HandGoal* goal, Sim& sim,
                std::string& error);

bool
buildSim(const WorldState& st, const PhysicsProfile& ph, const GripperProfile* gr,
         const HandGoal* goal, Sim& sim, std::string& error)
{
  error = ph.validate();
  if (error.empty() && gr)
    error = gr->validate();
  if (error.empty() && gr)
    error = simulatorGripperProblem(*gr, ph);
  if (!error.empty())
    return false;
  try {
    return buildSimChecked(st, ph, gr, goal, sim, error);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
}

bool
buildSimChecked(const WorldState& st, const PhysicsProfile& ph,
                const GripperProfile* gr, const HandGoal* goal, Sim& sim,
                std::string& error)
{
  if (!sim.load(worldXml(st, ph, gr, goal), error))
    return false;
  for (const Body& b : st.bodies)
    sim.body_of.push_back(sim.id(mjOBJ_BODY, "obj" + std::to_string(b.index)));
  sim.surface_of.assign(sim.m->ngeom, -1);
  const int top = sim.id(mjOBJ_GEOM, "table_top");
  if (top >= 0)
    sim.surface_of[top] = 0;
  for (const Body& b : st.bodies) {
    const int g = sim.id(mjOBJ_GEOM, "obj" + std::to_string(b.index));
    sim.surface_of[g] = 8 * (b.index + 1);
  }
  if (gr && goal) {
    sim.hand_body = sim.id(mjOBJ_BODY, "hand");
    const char* names[3] = {"arm_x", "arm_y", "arm_z"};
    for (int a = 0; a < 3; ++a) {
      const int j = sim.id(mjOBJ_JOINT, names[a]);
      sim.slide_qpos[a] = sim.m->jnt_qposadr[j];
      sim.slide_dof[a] = sim.m->jnt_dofadr[j];
      sim.act_slide[a] = sim.id(mjOBJ_ACTUATOR, names[a]);
    }
    sim.fingers = gr->threeFinger() ? 3 : 2;
    for (int s = 0; s < sim.fingers; ++s) {
      sim.pad[s] = sim.id(mjOBJ_GEOM, "pad" + std::to_string(s));
      sim.finger_body[s] = sim.id(mjOBJ_BODY, "finger" + std::to_string(s));
      sim.finger_qpos[s] =
          sim.m->jnt_qposadr[sim.id(mjOBJ_JOINT, "finger" + std::to_string(s))];
      // grip1, grip2 exist only for independent fingers.
      sim.act_grip[s] =
          mj_name2id(sim.m, mjOBJ_ACTUATOR, ("grip" + std::to_string(s)).c_str());
    }
    // Gravity compensation of the hand (MuJoCo 2.2 has no gravcomp): an upward force on
    // every hand body equal to its weight.
    sim.d->xfrc_applied[6 * sim.hand_body + 2] =
        sim.m->body_mass[sim.hand_body] * kGravity;
    for (int s = 0; s < sim.fingers; ++s)
      sim.d->xfrc_applied[6 * sim.finger_body[s] + 2] =
          sim.m->body_mass[sim.finger_body[s]] * kGravity;
  }
  mj_forward(sim.m, sim.d);
  return true;
}

// Step for `seconds`; false when the simulation diverged.
bool
run(Sim& sim, double seconds)
{
  const int steps = static_cast<int>(std::lround(seconds / sim.m->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    mj_step(sim.m, sim.d);
    if ((k & 63) == 0 && sim.diverged())
      return false;
  }
  return !sim.diverged();
}

double
maxBodySpeed(const Sim& sim)
{
  double v = 0;
  for (int b : sim.body_of) {
    const int j = sim.m->body_jntadr[b];
    const int dof = sim.m->jnt_dofadr[j];
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> qv(sim.d->qvel + dof);
    // Linear speed, and angular speed times 5 cm (a point on a typical object's rim).
    v = std::max({v, qv.head<3>().norm(), 0.05 * qv.tail<3>().norm()});
  }
  return v;
}

// Still on the table top: inside its rectangle (the contact plane is unbounded).
bool
onTable(const synth::Scene& v, const Eigen::Vector3d& p)
{
  if (!v.table)
    return true;
  return std::fabs(p.x()) <= 0.5 * v.table_size_m.x() &&
         std::fabs(p.y()) <= 0.5 * v.table_size_m.y() &&
         p.z() > v.table_height_m - 0.01;
}

double
tiltDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b)
{
  const Eigen::Vector3d za = a * Eigen::Vector3d::UnitZ(),
                        zb = b * Eigen::Vector3d::UnitZ();
  return std::acos(std::max(-1.0, std::min(1.0, za.dot(zb)))) * 180.0 / M_PI;
}

} // namespace

std::string
PhysicsProfile::validate() const
{
  std::ostringstream e;
  auto in = [&](double v, double lo, double hi, const char* f) {
    if (e.str().empty() && !(v >= lo && v <= hi))
      e << "physics " << f << " must be in [" << lo << ", " << hi << "], got " << v;
  };
  in(timestep_s, 1e-5, 0.02, "timestep_s");
  if (integrator != "implicit" && integrator != "euler" && integrator != "rk4")
    e << "physics integrator must be implicit, euler or rk4, got '" << integrator
      << "'";
  if (e.str().empty() && cone != "elliptic" && cone != "pyramidal")
    e << "physics cone must be elliptic or pyramidal, got '" << cone << "'";
  in(impratio, 0.1, 1000, "impratio");
  in(noslip_iterations, 0, 1000, "noslip_iterations");
  if (e.str().empty() && condim != 3 && condim != 4 && condim != 6)
    e << "physics condim must be 3, 4 or 6, got " << condim;
  in(solref[0], 1e-4, 1, "solref[0]");
  in(solref[1], 0.01, 10, "solref[1]");
  in(solimp[0], 0, 0.9999, "solimp[0]");
  in(solimp[1], solimp[0], 0.9999, "solimp[1]");
  in(solimp[2], 1e-6, 1, "solimp[2]");
  in(object_friction, 0.01, 5, "object_friction");
  in(table_friction, 0.01, 5, "table_friction");
  in(torsional_friction_m, 0, 1, "torsional_friction_m");
  in(rolling_friction_m, 0, 1, "rolling_friction_m");
  in(box_density_kg_m3, 1, 30000, "box_density_kg_m3");
  in(cylinder_density_kg_m3, 1, 30000, "cylinder_density_kg_m3");
  in(sphere_density_kg_m3, 1, 30000, "sphere_density_kg_m3");
  in(min_mass_kg, 1e-3, 100, "min_mass_kg");
  in(max_mass_kg, min_mass_kg, 100, "max_mass_kg");
  in(hand_mass_kg, 0.01, 100, "hand_mass_kg");
  in(finger_mass_kg, 0.001, 10, "finger_mass_kg");
  in(arm_stiffness_n_m, 1, 1e7, "arm_stiffness_n_m");
  in(arm_damping_n_s_m, 0, 1e6, "arm_damping_n_s_m");
  in(arm_force_limit_n, 0.1, 1e5, "arm_force_limit_n");
  in(finger_damping_n_s_m, 0, 1e6, "finger_damping_n_s_m");
  in(settle_s, 0, 60, "settle_s");
  in(approach_speed_m_s, 1e-3, 10, "approach_speed_m_s");
  in(close_s, 0.01, 60, "close_s");
  in(lift_height_m, 0.001, 2, "lift_height_m");
  in(lift_speed_m_s, 1e-3, 10, "lift_speed_m_s");
  in(hold_s, 0, 600, "hold_s");
  in(success_height_m, 0, lift_height_m, "success_height_m");
  in(pushed_m, 1e-4, 1, "pushed_m");
  in(knocked_deg, 1, 180, "knocked_deg");
  return e.str();
}

std::string
simulatorGripperProblem(const GripperProfile& g, const PhysicsProfile& ph)
{
  std::ostringstream e;
  if (g.finger_thickness_m < 0.002 || g.finger_width_m < 0.002)
    e << "gripper '" << g.name << "': fingers of " << g.finger_width_m * 1000 << " x "
      << g.finger_thickness_m * 1000
      << " mm are thinner than the simulator's 2 mm minimum (they would tunnel "
         "through objects at its time step)";
  else if (g.max_opening_m - g.min_opening_m < 0.002)
    e << "gripper '" << g.name << "': " << (g.max_opening_m - g.min_opening_m) * 1000
      << " mm of jaw travel is less than the simulator's 2 mm minimum";
  else if (2.0 * g.friction_coefficient * g.grip_force_n < ph.max_mass_kg * kGravity)
    e << "gripper '" << g.name << "': a grip of 2 pads x friction "
      << g.friction_coefficient << " x " << g.grip_force_n
      << " N cannot carry an object of the physics profile's max_mass_kg ("
      << ph.max_mass_kg << " kg)";
  return e.str();
}

WorldState
initialState(const synth::Scene& scene, const PhysicsProfile& ph)
{
  WorldState st;
  st.view = scene;
  st.view.objects.clear();
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const synth::Primitive& p = scene.objects[k];
    Body b;
    b.index = static_cast<int>(k);
    b.shape = p;
    const double density = p.type == synth::Primitive::Type::Box ? ph.box_density_kg_m3
                           : p.type == synth::Primitive::Type::Cylinder
                               ? ph.cylinder_density_kg_m3
                               : ph.sphere_density_kg_m3;
    b.mass_kg = p.mass_kg > 0 ? p.mass_kg
                              : std::min(ph.max_mass_kg,
                                         std::max(ph.min_mass_kg, density * volume(p)));
    b.position = p.center;
    b.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ()));
    st.bodies.push_back(b);
  }
  return st;
}

bool
settle(WorldState& st, const PhysicsProfile& ph, std::string& error)
{
  Sim sim;
  if (!buildSim(st, ph, nullptr, nullptr, sim, error))
    return false;
  const double chunk = 0.05;
  double t = 0;
  try {
    while (t < ph.settle_s) {
      if (!run(sim, chunk)) {
        error = "the simulation diverged while the objects settled";
        return false;
      }
      t += chunk;
      if (t >= 0.2 && maxBodySpeed(sim) < 1e-3)
        break;
    }
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  std::vector<Body> kept;
  for (std::size_t k = 0; k < st.bodies.size(); ++k) {
    Body b = st.bodies[k];
    b.position = sim.bodyPos(sim.body_of[k]);
    b.orientation = sim.bodyQuat(sim.body_of[k]).normalized();
    if (onTable(st.view, b.position))
      kept.push_back(b);
  }
  st.bodies = kept;
  return true;
}

bool
renderState(const WorldState& st, const PhysicsProfile& ph, synth::Rendering& out,
            std::string& error)
{
  Sim sim;
  if (!buildSim(st, ph, nullptr, nullptr, sim, error))
    return false;
  const mjModel* m = sim.m;
  const mjData* d = sim.d;
  const mjtByte groups[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const std::vector<int>& surface_of = sim.surface_of;
  auto cast = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& dir) {
    synth::RayHit hit;
    int geom = -1;
    const mjtNum t = mj_ray(m, d, o.data(), dir.data(), groups, 1, -1, &geom);
    if (t < 0 || geom < 0 || surface_of[geom] < 0)
      return hit;
    const Eigen::Vector3d p = o + t * dir;
    const Eigen::Vector3d c(d->geom_xpos[3 * geom], d->geom_xpos[3 * geom + 1],
                            d->geom_xpos[3 * geom + 2]);
    // geom_xmat is row-major: world = R · local.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(
        d->geom_xmat + 9 * geom);
    const Eigen::Vector3d l = R.transpose() * (p - c);
    const double* size = m->geom_size + 3 * geom;
    Eigen::Vector3d n_local = Eigen::Vector3d::UnitZ();
    int face = 0;
    switch (m->geom_type[geom]) {
    case mjGEOM_BOX: {
      int axis = 0;
      double best = -1;
      for (int a = 0; a < 3; ++a) {
        const double r = std::fabs(l[a]) / size[a];
        if (r > best) {
          best = r;
          axis = a;
        }
      }
      const double sign = l[axis] >= 0 ? 1.0 : -1.0;
      n_local = sign * Eigen::Vector3d::Unit(axis);
      face = 2 * axis + (sign > 0 ? 1 : 0);
      break;
    }
    case mjGEOM_CYLINDER:
      if (std::fabs(l.z()) >= size[1] - 1e-7) {
        face = l.z() > 0 ? 1 : 2;
        n_local = Eigen::Vector3d(0, 0, l.z() > 0 ? 1 : -1);
      }
      else
        n_local = Eigen::Vector3d(l.x(), l.y(), 0).normalized();
      break;
    case mjGEOM_SPHERE: n_local = l.normalized(); break;
    default: break;
    }
    hit.t = t;
    hit.surface = surface_of[geom] == 0 ? 0 : surface_of[geom] + face;
    hit.normal = R * n_local;
    return hit;
  };
  // Labels and edges take object ids from the ray hits (8·(index + 1) + face): the
  // view's own object list is not needed.
  synth::Scene view = st.view;
  view.objects.clear();
  return synth::renderWith(view, cast, out, error);
}

HandGoal
handGoalFromGrasp(const synth::Scene& view, const Eigen::Vector3d& p_cam,
                  const Eigen::Matrix3d& R_cam, double opening, double backoff)
{
  const Eigen::Matrix3d Rc = synth::cameraRotation(view);
  HandGoal g;
  g.position = view.camera_position + Rc * p_cam;
  g.rotation = Rc * R_cam;
  g.pregrasp_opening_m = opening;
  g.backoff_m = backoff;
  return g;
}

const char*
outcomeName(Outcome o)
{
  switch (o) {
  case Outcome::Success: return "success";
  case Outcome::BlockedApproach: return "blocked_approach";
  case Outcome::PushedApproach: return "pushed_approach";
  case Outcome::MissedClosing: return "missed_closing";
  case Outcome::DroppedLift: return "dropped_lift";
  case Outcome::DroppedHold: return "dropped_hold";
  case Outcome::WrongObject: return "wrong_object";
  case Outcome::KnockedNeighbours: return "knocked_neighbours";
  case Outcome::NoTarget: return "no_target";
  case Outcome::Diverged: return "diverged";
  }
  return "unknown";
}

bool
runTrial(const WorldState& st, int target, const HandGoal& goal,
         const GripperProfile& gr, const PhysicsProfile& ph, TrialResult& res,
         std::string& error, WorldState* after)
{
  const auto wall0 = std::chrono::steady_clock::now();
  res = TrialResult{};
  res.target_object = target;
  if (!(goal.pregrasp_opening_m > 0 &&
        goal.pregrasp_opening_m <= gr.max_opening_m + 1e-9)) {
    error = "pre-grasp opening " + num(goal.pregrasp_opening_m) +
            " m is outside the gripper's opening range (0, " + num(gr.max_opening_m) +
            "]";
    return false;
  }
  Sim sim;
  if (!buildSim(st, ph, &gr, &goal, sim, error))
    return false;
  mjModel* m = sim.m;
  mjData* d = sim.d;
  const HandGeometry h = handGeometry(gr);
  const double travel = h.travel;
  // Every finger starts at the pre-grasp opening: half of it from the hand axis.
  const double q_open =
      std::max(0.0, 0.5 * (gr.max_opening_m - goal.pregrasp_opening_m));
  for (int s = 0; s < sim.fingers; ++s) {
    d->qpos[sim.finger_qpos[s]] = q_open;
    if (sim.act_grip[s] >= 0)
      d->ctrl[sim.act_grip[s]] = q_open;
  }
  try {
    mj_forward(m, d);
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }

  int target_k = -1;
  for (std::size_t k = 0; k < st.bodies.size(); ++k)
    if (st.bodies[k].index + 2 == target)
      target_k = static_cast<int>(k);
  std::vector<Eigen::Vector3d> start_pos;
  std::vector<Eigen::Quaterniond> start_quat;
  for (int b : sim.body_of) {
    start_pos.push_back(sim.bodyPos(b));
    start_quat.push_back(sim.bodyQuat(b));
  }
  auto setArm = [&](const Eigen::Vector3d& offset) {
    for (int a = 0; a < 3; ++a)
      d->ctrl[sim.act_slide[a]] = offset[a];
  };
  auto armOffset = [&]() {
    return Eigen::Vector3d(d->qpos[sim.slide_qpos[0]], d->qpos[sim.slide_qpos[1]],
                           d->qpos[sim.slide_qpos[2]]);
  };
  // Move the arm's set point along a straight line at `speed`, then let it settle.
  auto moveTo = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                    double speed) {
    const double len = (to - from).norm();
    const int steps =
        std::max(1, static_cast<int>(std::ceil(len / speed / m->opt.timestep)));
    for (int k = 1; k <= steps; ++k) {
      setArm(from + (to - from) * (static_cast<double>(k) / steps));
      mj_step(m, d);
      if ((k & 63) == 0 && sim.diverged())
        return false;
    }
    return run(sim, 0.2);
  };
  auto heldBy = [&](int k) {
    for (int s = 0; s < sim.fingers; ++s)
      if (!sim.touches(sim.pad[s], sim.body_of[k]))
        return false;
    return true;
  };

  bool ok = true;
  bool pushed = false, held_after_close = false, held_after_lift = false;
  const Eigen::Vector3d approach_offset = goal.backoff_m * goal.rotation.col(2);
  try {
    ok = run(sim, 0.1); // the hand takes its weight before moving
    // Approach.
    if (ok)
      ok = moveTo(Eigen::Vector3d::Zero(), approach_offset, ph.approach_speed_m_s);
    if (ok) {
      res.reach_error_m = (armOffset() - approach_offset).norm();
      if (target_k >= 0) {
        res.pushed_m =
            (sim.bodyPos(sim.body_of[target_k]) - start_pos[target_k]).norm();
        pushed = res.pushed_m > ph.pushed_m;
      }
      // Close: the set point goes 1 cm past fully closed, so the drive saturates at the
      // grip force whatever the object's width; keep closing while the fingers move.
      for (int s = 0; s < sim.fingers; ++s)
        if (sim.act_grip[s] >= 0)
          d->ctrl[sim.act_grip[s]] = travel + 0.01;
      ok = run(sim, ph.close_s);
      for (double extra = 0; ok && extra < 5.0; extra += 0.1) {
        bool moving = false;
        for (int s = 0; s < sim.fingers; ++s)
          moving |=
              std::fabs(d->qvel[m->jnt_dofadr[m->body_jntadr[sim.finger_body[s]]]]) >=
              1e-3;
        if (!moving)
          break;
        ok = run(sim, 0.1);
      }
    }
    if (ok) {
      // Jaws: the distance between them; three fingers: twice the mean stroke.
      double closed = 0;
      for (int s = 0; s < sim.fingers; ++s)
        closed += d->qpos[sim.finger_qpos[s]];
      res.closed_width_m = sim.fingers == 2
                               ? gr.max_opening_m - closed
                               : gr.max_opening_m - 2.0 * closed / sim.fingers;
      held_after_close = target_k >= 0 && heldBy(target_k);
      const Eigen::Vector3d up =
          approach_offset + Eigen::Vector3d(0, 0, ph.lift_height_m);
      ok = moveTo(approach_offset, up, ph.lift_speed_m_s);
    }
    if (ok) {
      held_after_lift = target_k >= 0 && heldBy(target_k);
      ok = run(sim, ph.hold_s);
    }
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  res.simulated_s = d->time;
  if (!ok) {
    // A diverged contact solve is reported as a failed trial, not an error: the grasp
    // drove the hand into something it could not resolve.
    res.outcome = Outcome::Diverged;
    res.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (after)
      *after = st;
    return true;
  }
  // Who is in the hand now.
  for (std::size_t k = 0; k < sim.body_of.size(); ++k) {
    const double rise = sim.bodyPos(sim.body_of[k]).z() - start_pos[k].z();
    if (rise >= ph.success_height_m && heldBy(static_cast<int>(k))) {
      res.lifted_object = st.bodies[k].index + 2;
      break;
    }
  }
  if (target_k >= 0)
    res.lift_m = sim.bodyPos(sim.body_of[target_k]).z() - start_pos[target_k].z();
  for (std::size_t k = 0; k < sim.body_of.size(); ++k)
    if (static_cast<int>(k) != target_k &&
        st.bodies[k].shape.type !=
            synth::Primitive::Type::Sphere && // rolls, not topples
        tiltDeg(start_quat[k], sim.bodyQuat(sim.body_of[k])) > ph.knocked_deg &&
        st.bodies[k].index + 2 != res.lifted_object)
      ++res.knocked_neighbours;

  if (target <= 0 || target_k < 0)
    res.outcome = res.lifted_object ? Outcome::WrongObject : Outcome::NoTarget;
  else if (res.lifted_object == target)
    res.outcome =
        res.knocked_neighbours ? Outcome::KnockedNeighbours : Outcome::Success;
  else if (res.lifted_object)
    res.outcome = Outcome::WrongObject;
  else if (res.reach_error_m > 0.01 && !held_after_close)
    res.outcome = Outcome::BlockedApproach;
  else if (pushed && !held_after_close)
    res.outcome = Outcome::PushedApproach;
  else if (!held_after_close)
    res.outcome = Outcome::MissedClosing;
  else if (!held_after_lift)
    res.outcome = Outcome::DroppedLift;
  else
    res.outcome = Outcome::DroppedHold;
  res.success = res.outcome == Outcome::Success;

  if (after) {
    after->view = st.view;
    after->bodies.clear();
    for (std::size_t k = 0; k < sim.body_of.size(); ++k) {
      Body b = st.bodies[k];
      if (b.index + 2 == res.lifted_object)
        continue;
      b.position = sim.bodyPos(sim.body_of[k]);
      b.orientation = sim.bodyQuat(sim.body_of[k]).normalized();
      // Whatever the hand still carries (or dragged up) leaves the table with it.
      if (b.position.z() - start_pos[k].z() >= ph.success_height_m)
        continue;
      after->bodies.push_back(b);
    }
  }
  res.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return true;
}

} // namespace sim
} // namespace edgegrasp
