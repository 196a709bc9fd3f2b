// The three simulated experiments: single objects, clutter clearing, robustness.
#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/filters/edge_label.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/overlay.h>
#include <edgegrasp/sim/experiment.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <random>
#include <regex>
#include <thread>

namespace edgegrasp {
namespace sim {

namespace {

const char*
kindOf(synth::Primitive::Type t)
{
  switch (t) {
  case synth::Primitive::Type::Box: return "box";
  case synth::Primitive::Type::Cylinder: return "cylinder";
  case synth::Primitive::Type::Sphere: return "sphere";
  }
  return "none";
}

std::string
targetKind(const WorldState& st, int object_id)
{
  for (const Body& b : st.bodies)
    if (b.index + 2 == object_id)
      return kindOf(b.shape.type);
  return "none";
}

double
restingHalfHeight(const synth::Primitive& p)
{
  return p.type == synth::Primitive::Type::Sphere ? p.size.x() : 0.5 * p.size.z();
}

// Run fn(i) for i in [0, n) on `threads` workers. After a failure no new unit starts;
// the failure of the lowest index is rethrown as one line naming it (describe(i)), so
// the message does not depend on thread timing.
void
parallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& fn,
            const std::function<std::string(std::size_t)>& describe)
{
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex failure_mutex;
  std::size_t failure_index = n;
  std::string failure;
  auto work = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        fn(i);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        failed = true;
        if (i < failure_index) {
          failure_index = i;
          failure = describe(i) + ": " + e.what();
        }
      }
    }
  };
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k)
    pool.emplace_back(work);
  work();
  for (std::thread& th : pool)
    th.join();
  if (failed)
    throw std::runtime_error(failure);
}

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reports finished units of the current phase to ExperimentOptions::progress.
class Progress {
public:
  explicit Progress(const ExperimentOptions& opt) : opt_(opt) {}
  void
  start(std::size_t total)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    total_ = total;
    done_ = 0;
  }
  void
  tick(const std::string& what)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (opt_.progress)
      opt_.progress(done_, total_, what);
  }

private:
  const ExperimentOptions& opt_;
  std::mutex mutex_;
  std::size_t done_ = 0, total_ = 0;
};

double
secondsSince(std::chrono::steady_clock::time_point t)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One deterministic generator per trial key.
std::mt19937
rngFor(std::uint32_t seed, std::initializer_list<std::uint32_t> key)
{
  std::vector<std::uint32_t> v{seed};
  v.insert(v.end(), key.begin(), key.end());
  std::seed_seq seq(v.begin(), v.end());
  return std::mt19937(seq);
}

// Jaws: the width plus the clearance on both sides; three fingers: every pad the
// clearance outside its contact (twice the largest such stroke).
double
tightOpening(const Grasp& g, const GripperProfile& gr)
{
  if (g.fingers.empty())
    return std::min(gr.max_opening_m, g.width_m + 2 * gr.clearance_m);
  double stroke = 0;
  for (const Finger& f : g.fingers)
    stroke = std::max(stroke, f.stroke_m + gr.clearance_m);
  return std::min(gr.max_opening_m, 2 * stroke);
}

double
openingFor(const Grasp& g, const GripperProfile& gr, ExperimentOptions::Opening o)
{
  switch (o) {
  case ExperimentOptions::Opening::Full: return gr.max_opening_m;
  case ExperimentOptions::Opening::Tight: return tightOpening(g, gr);
  case ExperimentOptions::Opening::Planned:
  default: return g.pregrasp_opening_m > 0 ? g.pregrasp_opening_m : tightOpening(g, gr);
  }
}

// A settled, rendered and planned world.
struct Planned {
  WorldState state;
  synth::Rendering frame;
  PlanResult plan;
};

void
settleRenderPlan(WorldState& st, const PhysicsProfile& ph, const GraspPlanner& planner,
                 Planned& out, bool settle_first)
{
  std::string error;
  if (settle_first && !settle(st, ph, error))
    throw Failure(error);
  out.state = st;
  if (!renderState(st, ph, out.frame, error))
    throw Failure(error);
  if (!planner.plan(out.frame.xyz, &st.view.camera, out.plan, error))
    throw Failure(error);
}

int
targetOf(const synth::Rendering& frame, const Grasp& g)
{
  // Every contact on one object: that object; otherwise the grasp has no single target
  // (a wrong-object or no-target trial when it lifts something or nothing). Three
  // contacts: each one's object side faces their centre.
  Contact hub;
  hub.pixel = Eigen::Vector2d::Zero();
  for (const Contact& c : g.contacts)
    hub.pixel += c.pixel / static_cast<double>(g.contacts.size());
  int target = -1;
  for (std::size_t k = 0; k < g.contacts.size(); ++k) {
    const Contact& other = g.contacts.size() == 2 ? g.contacts[1 - k] : hub;
    const int o = eval::contactObject(frame.labels, frame.xyz.width, frame.xyz.height,
                                      g.contacts[k], other);
    if (target >= 0 && o != target)
      return 0;
    target = o;
  }
  return target >= 2 ? target : 0;
}

// What a trial needs of a planned frame: the world, the grasp and its target.
struct Attempt {
  WorldState state;
  Grasp grasp;
  int rank = 1;
  int target = 0;
};

Attempt
attemptOf(const Planned& p, int rank)
{
  Attempt a;
  a.state = p.state;
  a.grasp = p.plan.grasps[rank - 1];
  a.rank = rank;
  a.target = targetOf(p.frame, a.grasp);
  return a;
}

TrialRecord
execute(const Attempt& a, const GripperProfile& gr, const PhysicsProfile& ph,
        const ExperimentOptions& opt, const Eigen::Vector3d& dt,
        const Eigen::Vector3d& drot_deg, WorldState* after)
{
  const Grasp& g = a.grasp;
  TrialRecord r;
  r.rank = a.rank;
  r.score = g.score;
  r.planned_width_m = g.width_m;
  r.pregrasp_opening_m = openingFor(g, gr, opt.opening);
  // The hand model has its tips finger_insertion_m past its origin: a deeper planned
  // insertion moves the origin along the approach.
  const double deeper =
      opt.fixed_insertion ? 0.0 : g.insertion_m - gr.finger_insertion_m;
  HandGoal goal = handGoalFromGrasp(a.state.view, g.position + deeper * g.approach,
                                    g.orientation.toRotationMatrix(),
                                    r.pregrasp_opening_m, gr.pregrasp_backoff_m);
  r.insertion_m = opt.fixed_insertion ? gr.finger_insertion_m : g.insertion_m;
  r.approach_world = goal.rotation.col(2);
  r.closing_world = goal.rotation.col(1);
  for (const Contact& c : g.contacts)
    r.contact_types += std::string(r.contact_types.empty() ? "" : "+") +
                       filters::edgeTypeName(c.edge_type);
  if (!dt.isZero() || !drot_deg.isZero()) {
    // Perturb about the grasp position (the contacts' midpoint, not the hand origin
    // that a deeper insertion moves): rotation about the world axes, then a shift.
    const Eigen::Matrix3d dR =
        (Eigen::AngleAxisd(drot_deg.z() * M_PI / 180, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(drot_deg.y() * M_PI / 180, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(drot_deg.x() * M_PI / 180, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const Eigen::Vector3d centre =
        a.state.view.camera_position + synth::cameraRotation(a.state.view) * g.position;
    goal.rotation = dR * goal.rotation;
    goal.position = centre + dR * (goal.position - centre) + dt;
    r.perturb_translation_m = dt;
    r.perturb_rotation_deg = drot_deg;
  }
  r.object_kind = targetKind(a.state, a.target);
  std::string error;
  if (!runTrial(a.state, a.target, goal, gr, ph, r.result, error, after))
    throw Failure(error);
  return r;
}

void
writeOverlay(const ExperimentOptions& opt, const std::string& name, const Planned& p,
             const std::vector<TrialRecord>& executed)
{
  if (!opt.frame_dir.empty())
    io::saveOrganized(
        p.frame.xyz, &p.frame.labels,
        (std::filesystem::path(opt.frame_dir) / (name + ".pcd")).string());
  if (opt.overlay_dir.empty())
    return;
  // Only the executed grasps, green when they held, red when not.
  PlanResult shown = p.plan;
  shown.grasps.clear();
  std::vector<bool> ok;
  std::vector<int> ranks;
  for (const TrialRecord& t : executed) {
    shown.grasps.push_back(p.plan.grasps[t.rank - 1]);
    ok.push_back(t.result.success);
    ranks.push_back(t.rank);
  }
  io::OverlayStyle style;
  style.valid = &ok;
  style.ranks = &ranks;
  style.valid_word = "held";
  style.invalid_word = "dropped";
  const cv::Mat img = io::renderOverlay(p.frame.xyz, shown, style);
  io::writePng(img,
               (std::filesystem::path(opt.overlay_dir) / (name + ".png")).string());
}

} // namespace

namespace {

// Clutter clearing on every scene with enough objects: plan, execute rank 1, remove
// what was lifted, re-settle, re-render, repeat.
void
runClutter(const std::vector<SceneInput>& scenes, const GripperProfile& gr,
           const PhysicsProfile& ph, const GraspPlanner& planner,
           const ExperimentOptions& opt, Progress& progress, ExperimentResult& res)
{
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::size_t> todo;
  for (std::size_t s = 0; s < scenes.size(); ++s)
    if (static_cast<int>(scenes[s].scene.objects.size()) >= opt.clutter_min_objects)
      todo.push_back(s);
  std::vector<std::vector<TrialRecord>> per(todo.size());
  std::vector<std::vector<NoGrasp>> none(todo.size());
  std::vector<ClutterRun> runs(todo.size());
  progress.start(todo.size());
  parallelFor(
      todo.size(), opt.threads,
      [&](std::size_t i) {
        const SceneInput& in = scenes[todo[i]];
        ClutterRun& run = runs[i];
        run.scene = in.name;
        run.scene_kind = in.kind;
        run.objects = static_cast<int>(in.scene.objects.size());
        for (const synth::Primitive& o : in.scene.objects) {
          // A jaw closing vertically would need a finger under the object:
          // horizontal spans only.
          const double span = o.type == synth::Primitive::Type::Box
                                  ? std::min(o.size.x(), o.size.y())
                                  : 2 * o.size.x();
          run.graspable += span >= gr.min_opening_m && span <= gr.maxObjectWidth();
        }
        WorldState st = initialState(in.scene, ph);
        std::string err;
        if (!settle(st, ph, err))
          throw Failure(err);
        run.lost = run.objects - static_cast<int>(st.bodies.size());
        int fails_in_row = 0;
        const int limit = 2 * run.objects + 2;
        run.ended = "attempt limit";
        for (int attempt = 1; attempt <= limit; ++attempt) {
          if (st.bodies.empty()) {
            run.ended = "table clear";
            break;
          }
          WorldState view_state = st;
          view_state.view.noise.seed = in.scene.noise.seed + 104729u * attempt;
          Planned pl;
          settleRenderPlan(view_state, ph, planner, pl, false);
          if (pl.plan.grasps.empty()) {
            none[i].push_back(NoGrasp{"clutter", in.name, in.kind, "",
                                      pl.plan.stats.reason(), -1, 0, attempt});
            // What the planner saw when it gave up, for the report's reader.
            writeOverlay(opt,
                         in.name + "_clutter_attempt" + std::to_string(attempt) +
                             "_no_grasp",
                         pl, {});
            run.ended = "no grasp";
            break;
          }
          WorldState after;
          TrialRecord r =
              execute(attemptOf(pl, 1), gr, ph, opt, Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::Zero(), &after);
          r.mode = "clutter";
          r.scene = in.name;
          r.scene_kind = in.kind;
          r.scene_objects = run.objects;
          r.attempt = attempt;
          ++run.attempts;
          if (attempt == 1)
            writeOverlay(opt, in.name + "_clutter_attempt1", pl, {r});
          const std::size_t before = st.bodies.size();
          if (r.result.success)
            ++run.successes;
          if (r.result.lifted_object)
            ++run.cleared;
          per[i].push_back(r);
          fails_in_row =
              r.result.lifted_object == r.result.target_object && r.result.lifted_object
                  ? 0
                  : fails_in_row + 1;
          st = after;
          if (!settle(st, ph, err)) {
            run.ended = "simulation diverged";
            break;
          }
          // Bodies gone without being lifted fell off the table.
          const int gone =
              static_cast<int>(before) - static_cast<int>(st.bodies.size());
          run.lost += std::max(0, gone - (r.result.lifted_object ? 1 : 0));
          if (st.bodies.empty()) {
            run.ended = "table clear";
            break;
          }
          if (fails_in_row >= 2) {
            run.ended = "two failures in a row";
            break;
          }
        }
        progress.tick(in.name);
      },
      [&](std::size_t i) { return scenes[todo[i]].name + " clutter clearing"; });
  for (std::size_t i = 0; i < todo.size(); ++i) {
    res.trials.insert(res.trials.end(), per[i].begin(), per[i].end());
    res.no_grasp.insert(res.no_grasp.end(), none[i].begin(), none[i].end());
    res.clutter.push_back(runs[i]);
  }
  res.wall_clutter_s = secondsSince(t0);
}

} // namespace

std::string
sceneKindFromName(const std::string& name)
{
  static const std::regex bench("bench_[0-9]+_([a-z]+)_.*");
  std::smatch m;
  if (std::regex_match(name, m, bench))
    return m[1];
  return "sample";
}

bool
runExperiment(const std::vector<SceneInput>& scenes, const GripperProfile& gr,
              const PhysicsProfile& ph, const PlannerParams& pp,
              const ExperimentOptions& opt, ExperimentResult& res, std::string& error)
{
  res = ExperimentResult{};
  error = ph.validate();
  if (error.empty())
    error = gr.validate();
  if (error.empty())
    error = simulatorGripperProblem(gr, ph);
  if (error.empty())
    error = pp.validate();
  if (error.empty() &&
      (opt.top_k < 1 || opt.poses < 1 || opt.perturbations < 0 || !(opt.sigma_m >= 0) ||
       !(opt.sigma_deg >= 0) || opt.threads < 1))
    error = "experiment options: top_k, poses and threads must be >= 1, perturbations "
            "and sigmas >= 0";
  if (!error.empty())
    return false;
  for (const SceneInput& s : scenes) {
    const std::string bad = s.scene.validate();
    if (!bad.empty()) {
      error = s.name + ": " + bad;
      return false;
    }
  }
  const GraspPlanner planner(pp, gr);
  Progress progress(opt);

  try {
    // --- single objects: every object alone, at several poses, top-K grasps each.
    struct Unit {
      std::size_t scene;
      int object, pose;
    };
    std::vector<Unit> units;
    for (std::size_t s = 0; s < scenes.size(); ++s)
      for (std::size_t k = 0; k < scenes[s].scene.objects.size(); ++k)
        for (int j = 0; j < opt.poses; ++j)
          units.push_back({s, static_cast<int>(k), j});
    std::vector<Attempt> robust_base(units.size());
    std::vector<char> has_rank1(units.size(), 0);
    if (opt.single || opt.robust) {
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::vector<TrialRecord>> per(units.size());
      std::vector<std::vector<NoGrasp>> none(units.size());
      progress.start(units.size());
      parallelFor(
          units.size(), opt.threads,
          [&](std::size_t u) {
            const Unit& un = units[u];
            const SceneInput& in = scenes[un.scene];
            synth::Scene alone = in.scene;
            synth::Primitive p = in.scene.objects[un.object];
            p.yaw_rad += un.pose * 37.0 * M_PI / 180.0;
            p.center += Eigen::Vector3d(
                0.04 * (un.pose % 2 ? 1 : -1) * ((un.pose + 1) / 2), 0.0, 0.0);
            p.center.z() = in.scene.table_height_m + restingHalfHeight(p);
            alone.objects = {p};
            alone.noise.seed = in.scene.noise.seed + 7919u * (un.object + 1) + un.pose;
            WorldState st = initialState(alone, ph);
            Planned pl;
            settleRenderPlan(st, ph, planner, pl, true);
            std::vector<TrialRecord> executed;
            if (pl.plan.grasps.empty()) {
              NoGrasp ng{
                  "single",  in.name, in.kind, kindOf(p.type), pl.plan.stats.reason(),
                  un.object, un.pose, 0};
              none[u].push_back(ng);
            }
            const int k_max =
                std::min<int>(opt.top_k, static_cast<int>(pl.plan.grasps.size()));
            for (int rank = 1; rank <= k_max; ++rank) {
              TrialRecord r =
                  execute(attemptOf(pl, rank), gr, ph, opt, Eigen::Vector3d::Zero(),
                          Eigen::Vector3d::Zero(), nullptr);
              r.mode = "single";
              r.scene = in.name;
              r.scene_kind = in.kind;
              r.scene_objects = static_cast<int>(in.scene.objects.size());
              r.object_index = un.object;
              r.pose = un.pose;
              executed.push_back(r);
            }
            if (opt.single && un.object == 0 && un.pose == 0)
              writeOverlay(opt, in.name + "_single_object1_pose0", pl, executed);
            if (opt.single)
              per[u] = std::move(executed);
            if (k_max > 0) {
              has_rank1[u] = 1;
              robust_base[u] = attemptOf(pl, 1);
            }
            progress.tick(in.name + " object " + std::to_string(un.object + 1));
          },
          [&](std::size_t u) {
            return scenes[units[u].scene].name + " object " +
                   std::to_string(units[u].object + 1) + " pose " +
                   std::to_string(units[u].pose);
          });
      for (std::size_t u = 0; u < units.size(); ++u) {
        res.trials.insert(res.trials.end(), per[u].begin(), per[u].end());
        if (opt.single)
          res.no_grasp.insert(res.no_grasp.end(), none[u].begin(), none[u].end());
      }
      res.wall_single_s = secondsSince(t0);
    }

    // --- robustness: each single-object rank-1 grasp under seeded pose perturbations.
    if (opt.robust && opt.perturbations > 0) {
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<std::size_t> todo;
      for (std::size_t u = 0; u < units.size(); ++u)
        if (has_rank1[u])
          todo.push_back(u);
      const std::size_t n = todo.size() * opt.perturbations;
      std::vector<TrialRecord> out(n);
      progress.start(n);
      parallelFor(
          n, opt.threads,
          [&](std::size_t i) {
            const std::size_t u = todo[i / opt.perturbations];
            const int k = static_cast<int>(i % opt.perturbations);
            const Unit& un = units[u];
            std::mt19937 rng = rngFor(opt.seed, {static_cast<std::uint32_t>(un.scene),
                                                 static_cast<std::uint32_t>(un.object),
                                                 static_cast<std::uint32_t>(un.pose),
                                                 static_cast<std::uint32_t>(k)});
            std::normal_distribution<double> gt(0.0, opt.sigma_m),
                ga(0.0, opt.sigma_deg);
            const Eigen::Vector3d dt(gt(rng), gt(rng), gt(rng));
            const Eigen::Vector3d da(ga(rng), ga(rng), ga(rng));
            TrialRecord r = execute(robust_base[u], gr, ph, opt, dt, da, nullptr);
            const SceneInput& in = scenes[un.scene];
            r.mode = "robust";
            r.scene = in.name;
            r.scene_kind = in.kind;
            r.scene_objects = static_cast<int>(in.scene.objects.size());
            r.object_index = un.object;
            r.pose = un.pose;
            r.perturbation = k;
            out[i] = r;
            progress.tick(in.name + " object " + std::to_string(un.object + 1) +
                          " perturbation " + std::to_string(k + 1));
          },
          [&](std::size_t i) {
            const Unit& un = units[todo[i / opt.perturbations]];
            return scenes[un.scene].name + " object " + std::to_string(un.object + 1) +
                   " perturbation " + std::to_string(i % opt.perturbations + 1);
          });
      res.trials.insert(res.trials.end(), out.begin(), out.end());
      res.wall_robust_s = secondsSince(t0);
    }
    robust_base.clear();

    // --- clutter clearing: plan, execute rank 1, remove what was lifted, repeat.
    if (opt.clutter)
      runClutter(scenes, gr, ph, planner, opt, progress, res);
  } catch (const std::exception& e) {
    error = e.what();
    res = ExperimentResult{};
    return false;
  }
  return true;
}

} // namespace sim
} // namespace edgegrasp
