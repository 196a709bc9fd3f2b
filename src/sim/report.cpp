// Experiment results on disk: JSON lines, summary, Markdown report, pictures.
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/sim/report.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace edgegrasp {
namespace sim {

namespace {

struct Tally {
  std::size_t n = 0, k = 0;
  void
  add(bool ok)
  {
    ++n;
    k += ok;
  }
  double
  rate() const
  {
    return n ? static_cast<double>(k) / n : 0.0;
  }
};

nlohmann::json
tallyJson(const Tally& t)
{
  const auto ci = wilson95(t.k, t.n);
  return {{"trials", t.n},
          {"successes", t.k},
          {"rate", t.rate()},
          {"ci95", {ci.first, ci.second}}};
}

std::string
pct(double x)
{
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << 100.0 * x << " %";
  return s.str();
}

std::string
tallyCell(const Tally& t)
{
  if (t.n == 0)
    return "– | 0 | –";
  const auto ci = wilson95(t.k, t.n);
  std::ostringstream s;
  s << pct(t.rate()) << " | " << t.k << "/" << t.n << " | " << pct(ci.first) << " – "
    << pct(ci.second);
  return s.str();
}

std::string
fixed(double v, int digits)
{
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// Score bins of width 0.1 (the score is a mean of terms in [0, 1]).
int
scoreBin(double score)
{
  return std::max(0, std::min(9, static_cast<int>(std::floor(score * 10.0))));
}

struct Tables {
  Tally single_rank1, single_topk, robust, clutter;
  std::map<std::string, Tally> single_rank1_kind, single_topk_kind, robust_kind,
      clutter_kind;
  std::map<int, Tally> single_rank, clutter_count, score_bins;
  /** Robustness by jaw margin: pre-grasp opening − planned width, in whole cm. */
  std::map<int, Tally> robust_margin_cm;
  std::map<std::string, std::map<std::string, std::size_t>> failures; // mode → class
  std::map<std::string, std::size_t> grasp_robust_n;                  // per grasp
  std::map<std::string, double> grasp_robust_sum;
  double simulated_s = 0, trial_wall_s = 0;
  std::size_t closed_width_n = 0;
  double closed_width_abs_sum = 0;
};

Tables
tabulate(const ExperimentResult& r)
{
  Tables t;
  for (const TrialRecord& tr : r.trials) {
    const bool ok = tr.result.success;
    t.simulated_s += tr.result.simulated_s;
    t.trial_wall_s += tr.result.wall_s;
    if (!ok)
      ++t.failures[tr.mode][outcomeName(tr.result.outcome)];
    if (tr.mode == "single") {
      if (tr.rank == 1) {
        t.single_rank1.add(ok);
        t.single_rank1_kind[tr.object_kind].add(ok);
      }
      t.single_topk.add(ok);
      t.single_topk_kind[tr.object_kind].add(ok);
      t.single_rank[tr.rank].add(ok);
      t.score_bins[scoreBin(tr.score)].add(ok);
      if (ok) {
        ++t.closed_width_n;
        t.closed_width_abs_sum +=
            std::fabs(tr.result.closed_width_m - tr.planned_width_m);
      }
    }
    else if (tr.mode == "robust") {
      t.robust.add(ok);
      t.robust_kind[tr.object_kind].add(ok);
      t.robust_margin_cm[std::min(3, static_cast<int>(
                                         std::floor(100.0 * (tr.pregrasp_opening_m -
                                                             tr.planned_width_m))))]
          .add(ok);
      const std::string key = tr.scene + "/" + std::to_string(tr.object_index) + "/" +
                              std::to_string(tr.pose);
      ++t.grasp_robust_n[key];
      t.grasp_robust_sum[key] += ok ? 1.0 : 0.0;
    }
    else if (tr.mode == "clutter") {
      t.clutter.add(ok);
      t.clutter_kind[tr.scene_kind].add(ok);
      t.clutter_count[tr.scene_objects].add(ok);
    }
  }
  return t;
}

void
drawBars(cv::Mat& img, const cv::Rect& area, const std::vector<std::string>& labels,
         const std::vector<Tally>& bars, const std::string& title)
{
  cv::rectangle(img, area, cv::Scalar(230, 230, 230), cv::FILLED);
  cv::putText(img, title, cv::Point(area.x + 6, area.y + 18), cv::FONT_HERSHEY_SIMPLEX,
              0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const int top = area.y + 30, bottom = area.y + area.height - 34;
  for (int pc = 0; pc <= 100; pc += 25) {
    const int y = bottom - (bottom - top) * pc / 100;
    cv::line(img, cv::Point(area.x + 40, y), cv::Point(area.x + area.width - 6, y),
             cv::Scalar(200, 200, 200), 1);
    cv::putText(img, std::to_string(pc) + "%", cv::Point(area.x + 2, y + 4),
                cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  }
  const int n = static_cast<int>(bars.size());
  const int slot = std::max(1, (area.width - 50) / std::max(1, n));
  for (int i = 0; i < n; ++i) {
    const int x0 = area.x + 44 + i * slot;
    const Tally& b = bars[i];
    if (b.n > 0) {
      const int h = static_cast<int>((bottom - top) * b.rate());
      cv::rectangle(img, cv::Point(x0 + 3, bottom - h),
                    cv::Point(x0 + slot - 3, bottom), cv::Scalar(80, 160, 60),
                    cv::FILLED);
      const auto ci = wilson95(b.k, b.n);
      const int ylo = bottom - static_cast<int>((bottom - top) * ci.first);
      const int yhi = bottom - static_cast<int>((bottom - top) * ci.second);
      const int xm = x0 + slot / 2;
      cv::line(img, cv::Point(xm, ylo), cv::Point(xm, yhi), cv::Scalar(0, 0, 0), 1);
      cv::putText(img, "n=" + std::to_string(b.n), cv::Point(x0 + 2, bottom + 26),
                  cv::FONT_HERSHEY_SIMPLEX, 0.3, cv::Scalar(60, 60, 60), 1,
                  cv::LINE_AA);
    }
    cv::putText(img, labels[i], cv::Point(x0 + 2, bottom + 13),
                cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
}

cv::Mat
scorePicture(const Tables& t)
{
  cv::Mat img(360, 900, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<std::string> labels;
  std::vector<Tally> bars;
  for (int b = 0; b < 10; ++b) {
    labels.push_back(fixed(b / 10.0, 1) + "-" + fixed((b + 1) / 10.0, 1));
    const auto it = t.score_bins.find(b);
    bars.push_back(it == t.score_bins.end() ? Tally{} : it->second);
  }
  drawBars(img, cv::Rect(0, 0, 590, 360), labels, bars,
           "single objects: success by planner score (95% Wilson)");
  labels.clear();
  bars.clear();
  for (const auto& kv : t.single_rank) {
    labels.push_back("rank " + std::to_string(kv.first));
    bars.push_back(kv.second);
  }
  drawBars(img, cv::Rect(600, 0, 300, 360), labels, bars, "success by rank");
  return img;
}

} // namespace

std::pair<double, double>
wilson95(std::size_t k, std::size_t n)
{
  if (n == 0)
    return {0.0, 1.0};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n;
  const double z2n = z * z / n;
  const double centre = (p + 0.5 * z2n) / (1 + z2n);
  const double half =
      z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

nlohmann::json
trialToJson(const TrialRecord& t)
{
  const TrialResult& r = t.result;
  nlohmann::json j;
  j["mode"] = t.mode;
  j["scene"] = t.scene;
  j["scene_kind"] = t.scene_kind;
  j["scene_objects"] = t.scene_objects;
  j["object_index"] = t.object_index;
  j["pose"] = t.pose;
  j["attempt"] = t.attempt;
  j["object"] = r.target_object;
  j["kind"] = t.object_kind;
  j["rank"] = t.rank;
  j["score"] = t.score;
  j["perturbation"] = t.perturbation;
  j["perturb_translation_m"] = {t.perturb_translation_m.x(),
                                t.perturb_translation_m.y(),
                                t.perturb_translation_m.z()};
  j["perturb_rotation_deg"] = {t.perturb_rotation_deg.x(), t.perturb_rotation_deg.y(),
                               t.perturb_rotation_deg.z()};
  j["outcome"] = r.success ? "success" : "failure";
  j["failure_class"] = r.success ? "" : outcomeName(r.outcome);
  j["lifted_object"] = r.lifted_object;
  j["planned_width_m"] = t.planned_width_m;
  j["closed_width_m"] = r.closed_width_m;
  j["pregrasp_opening_m"] = t.pregrasp_opening_m;
  j["insertion_m"] = t.insertion_m;
  j["approach_world"] = {t.approach_world.x(), t.approach_world.y(),
                         t.approach_world.z()};
  j["closing_world"] = {t.closing_world.x(), t.closing_world.y(), t.closing_world.z()};
  j["contact_types"] = t.contact_types;
  j["reach_error_m"] = r.reach_error_m;
  j["pushed_m"] = r.pushed_m;
  j["lift_m"] = r.lift_m;
  j["knocked_neighbours"] = r.knocked_neighbours;
  j["simulated_s"] = r.simulated_s;
  j["wall_s"] = r.wall_s;
  return j;
}

namespace {

nlohmann::json
summarizeTables(const ExperimentResult& r, const Tables& t,
                const ExperimentOptions& opt, const GripperProfile& gr,
                const PhysicsProfile& ph)
{
  nlohmann::json j;
  j["schema"] = "edgegrasp.sim_summary/1";
  j["gripper"] = gr.name;
  j["physics"] = ph.name;
  j["options"] = {
      {"top_k", opt.top_k},
      {"poses", opt.poses},
      {"perturbations", opt.perturbations},
      {"sigma_m", opt.sigma_m},
      {"sigma_deg", opt.sigma_deg},
      {"seed", opt.seed},
      {"opening", opt.opening == ExperimentOptions::Opening::Planned ? "planned"
                  : opt.opening == ExperimentOptions::Opening::Tight ? "tight"
                                                                     : "full"}};
  auto kinds = [](const std::map<std::string, Tally>& m) {
    nlohmann::json o = nlohmann::json::object();
    for (const auto& kv : m)
      o[kv.first] = tallyJson(kv.second);
    return o;
  };
  std::size_t no_single = 0;
  for (const NoGrasp& n : r.no_grasp)
    no_single += n.mode == "single";
  nlohmann::json by_rank = nlohmann::json::object();
  for (const auto& kv : t.single_rank)
    by_rank[std::to_string(kv.first)] = tallyJson(kv.second);
  nlohmann::json by_score = nlohmann::json::object();
  for (const auto& kv : t.score_bins)
    by_score[fixed(kv.first / 10.0, 1)] = tallyJson(kv.second);
  j["single"] = {{"rank1", tallyJson(t.single_rank1)},
                 {"top_k", tallyJson(t.single_topk)},
                 {"rank1_by_kind", kinds(t.single_rank1_kind)},
                 {"top_k_by_kind", kinds(t.single_topk_kind)},
                 {"by_rank", by_rank},
                 {"by_score", by_score},
                 {"poses_without_grasp", no_single},
                 {"closed_minus_planned_width_mean_abs_m",
                  t.closed_width_n ? t.closed_width_abs_sum / t.closed_width_n : 0.0}};
  double mean_robust = 0;
  for (const auto& kv : t.grasp_robust_sum)
    mean_robust += kv.second / t.grasp_robust_n.at(kv.first);
  if (!t.grasp_robust_sum.empty())
    mean_robust /= t.grasp_robust_sum.size();
  nlohmann::json by_margin = nlohmann::json::object();
  for (const auto& kv : t.robust_margin_cm)
    by_margin[std::to_string(kv.first)] = tallyJson(kv.second);
  j["robust"] = {{"trials", tallyJson(t.robust)},
                 {"by_kind", kinds(t.robust_kind)},
                 {"by_jaw_margin_cm", by_margin},
                 {"grasps", t.grasp_robust_sum.size()},
                 {"mean_robust_success", mean_robust}};
  std::size_t objects = 0, cleared = 0, lost = 0, graspable = 0;
  std::map<std::string, std::pair<std::size_t, std::size_t>> cleared_kind;
  std::map<int, std::pair<std::size_t, std::size_t>> cleared_count;
  for (const ClutterRun& c : r.clutter) {
    objects += c.objects;
    cleared += c.cleared;
    lost += c.lost;
    graspable += c.graspable;
    cleared_kind[c.scene_kind].first += c.cleared;
    cleared_kind[c.scene_kind].second += c.objects;
    cleared_count[c.objects].first += c.cleared;
    cleared_count[c.objects].second += c.objects;
  }
  nlohmann::json by_count = nlohmann::json::object();
  for (const auto& kv : t.clutter_count)
    by_count[std::to_string(kv.first)] = {{"attempts", tallyJson(kv.second)},
                                          {"objects", cleared_count[kv.first].second},
                                          {"cleared", cleared_count[kv.first].first}};
  nlohmann::json clutter_kind = nlohmann::json::object();
  for (const auto& kv : t.clutter_kind)
    clutter_kind[kv.first] = {{"attempts", tallyJson(kv.second)},
                              {"objects", cleared_kind[kv.first].second},
                              {"cleared", cleared_kind[kv.first].first}};
  j["clutter"] = {
      {"scenes", r.clutter.size()},
      {"attempts", tallyJson(t.clutter)},
      {"objects", objects},
      {"cleared", cleared},
      {"cleared_share", objects ? static_cast<double>(cleared) / objects : 0.0},
      {"graspable_objects", graspable},
      {"cleared_share_of_graspable",
       graspable ? static_cast<double>(cleared) / graspable : 0.0},
      {"lost_off_table", lost},
      {"by_scene_kind", clutter_kind},
      {"by_object_count", by_count}};
  nlohmann::json no_grasp = nlohmann::json::object();
  for (const NoGrasp& n : r.no_grasp) {
    nlohmann::json& slot = no_grasp[n.mode][n.reason];
    slot = slot.is_null() ? 1 : slot.get<int>() + 1;
  }
  j["no_grasp_reasons"] = no_grasp;
  nlohmann::json failures = nlohmann::json::object();
  for (const auto& mode : t.failures)
    for (const auto& kv : mode.second)
      failures[mode.first][kv.first] = kv.second;
  j["failures"] = failures;
  const double wall = r.wall_single_s + r.wall_robust_s + r.wall_clutter_s;
  j["timing"] = {{"wall_single_s", r.wall_single_s},
                 {"wall_robust_s", r.wall_robust_s},
                 {"wall_clutter_s", r.wall_clutter_s},
                 {"wall_total_s", wall},
                 {"trials", r.trials.size()},
                 {"trials_per_s", wall > 0 ? r.trials.size() / wall : 0.0},
                 {"simulated_s", t.simulated_s},
                 {"trial_wall_s", t.trial_wall_s},
                 {"threads", opt.threads}};
  return j;
}

} // namespace

nlohmann::json
summarize(const ExperimentResult& r, const ExperimentOptions& opt,
          const GripperProfile& gr, const PhysicsProfile& ph)
{
  return summarizeTables(r, tabulate(r), opt, gr, ph);
}

nlohmann::json
writeReport(const ExperimentResult& r, const ExperimentOptions& opt,
            const GripperProfile& gr, const PhysicsProfile& ph, const std::string& dir)
{
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw io::InputError(dir + ": cannot create the output folder" +
                         (ec ? " (" + ec.message() + ")" : std::string()));
  std::ostringstream lines;
  for (const TrialRecord& t : r.trials)
    lines << trialToJson(t).dump() << "\n";
  const Tables t = tabulate(r);
  const nlohmann::json sum = summarizeTables(r, t, opt, gr, ph);

  std::ostringstream md;
  md << "# edgegrasp_sim report\n\n";
  md << "Gripper `" << gr.name << "` (" << gr.min_opening_m * 100 << "–"
     << gr.max_opening_m * 100 << " cm, μ " << gr.friction_coefficient << ", "
     << gr.grip_force_n << " N per pad), physics `" << ph.name << "`, seed " << opt.seed
     << ", pre-grasp opening " << sum.at("options").at("opening").get<std::string>()
     << ".\n\n";
  md << "Protocol: settle → pre-grasp pose → straight approach → close → lift "
     << ph.lift_height_m * 100 << " cm → hold " << ph.hold_s
     << " s. Success: the target ends ≥ " << ph.success_height_m * 100
     << " cm above its start touching every pad. Intervals are 95 % Wilson.\n\n";
  md << "## Single objects (each object alone, " << opt.poses << " poses, top "
     << opt.top_k << ")\n\n";
  md << "| grasps | success | successes / trials | 95 % interval "
        "|\n|---|---|---|---|\n";
  md << "| rank 1 | " << tallyCell(t.single_rank1) << " |\n";
  md << "| top " << opt.top_k << " | " << tallyCell(t.single_topk) << " |\n\n";
  md << "Object poses without any grasp: " << sum.at("single").at("poses_without_grasp")
     << ".\n\n";
  md << "| object kind | rank 1 | k/n | interval | top " << opt.top_k
     << " | k/n | interval |\n|---|---|---|---|---|---|---|\n";
  for (const auto& kv : t.single_topk_kind) {
    const auto it = t.single_rank1_kind.find(kv.first);
    md << "| " << kv.first << " | "
       << tallyCell(it == t.single_rank1_kind.end() ? Tally{} : it->second) << " | "
       << tallyCell(kv.second) << " |\n";
  }
  md << "\n| rank | success | k/n | interval |\n|---|---|---|---|\n";
  for (const auto& kv : t.single_rank)
    md << "| " << kv.first << " | " << tallyCell(kv.second) << " |\n";
  md << "\n| planner score | success | k/n | interval |\n|---|---|---|---|\n";
  for (const auto& kv : t.score_bins)
    md << "| " << fixed(kv.first / 10.0, 1) << "–" << fixed((kv.first + 1) / 10.0, 1)
       << " | " << tallyCell(kv.second) << " |\n";
  md << "\n![success against score](success_vs_score.png)\n\n";
  md << "## Robustness (rank-1 grasps, " << opt.perturbations
     << " perturbations each, σ " << opt.sigma_m * 1000 << " mm and " << opt.sigma_deg
     << "° per axis)\n\n";
  md << "| object kind | success | k/n | interval |\n|---|---|---|---|\n";
  md << "| all | " << tallyCell(t.robust) << " |\n";
  for (const auto& kv : t.robust_kind)
    md << "| " << kv.first << " | " << tallyCell(kv.second) << " |\n";
  md << "\n| jaw margin (pre-grasp opening − width) | success | k/n | interval "
        "|\n|---|---|---|---|\n";
  for (const auto& kv : t.robust_margin_cm)
    md << "| "
       << (kv.first >= 3
               ? std::string("≥ 3")
               : std::to_string(kv.first) + "–" + std::to_string(kv.first + 1))
       << " cm | " << tallyCell(kv.second) << " |\n";
  md << "\nMean robust success per grasp: "
     << pct(sum.at("robust").at("mean_robust_success").get<double>()) << " over "
     << sum.at("robust").at("grasps") << " grasps.\n\n";
  md << "## Clutter clearing (rank 1 each time, until clear or two failures in a "
        "row)\n\n";
  md << "| scene kind | success per attempt | k/n | interval | objects cleared |\n"
        "|---|---|---|---|---|\n";
  for (const auto& kv : sum.at("clutter").at("by_scene_kind").items()) {
    Tally tl = t.clutter_kind.at(kv.key());
    md << "| " << kv.key() << " | " << tallyCell(tl) << " | " << kv.value()["cleared"]
       << "/" << kv.value()["objects"] << " |\n";
  }
  md << "\n| objects in scene | success per attempt | k/n | interval | objects cleared "
        "|\n"
        "|---|---|---|---|---|\n";
  // In object-count order (the JSON object sorts its keys as text).
  for (const auto& kv : t.clutter_count) {
    const nlohmann::json& c =
        sum.at("clutter").at("by_object_count").at(std::to_string(kv.first));
    md << "| " << kv.first << " | " << tallyCell(kv.second) << " | " << c.at("cleared")
       << "/" << c.at("objects") << " |\n";
  }
  md << "| all | " << tallyCell(t.clutter) << " | " << sum.at("clutter").at("cleared")
     << "/" << sum.at("clutter").at("objects") << " |\n\n";
  md << "Objects the gripper can span at all (a box's smaller horizontal extent, a "
        "diameter within the opening range): "
     << sum.at("clutter").at("graspable_objects") << "; cleared "
     << pct(sum.at("clutter").at("cleared_share_of_graspable").get<double>())
     << " of them. Objects that left the table without being lifted: "
     << sum.at("clutter").at("lost_off_table") << ".\n\n";
  md << "## Frames without a grasp, by the planner's reason\n\n| mode | reason | "
        "frames "
        "|\n|---|---|---|\n";
  for (const auto& mode : sum.at("no_grasp_reasons").items())
    for (const auto& kv : mode.value().items())
      md << "| " << mode.key() << " | " << kv.key() << " | " << kv.value() << " |\n";
  md << "\n## Failures by class\n\n| mode | class | trials |\n|---|---|---|\n";
  for (const auto& mode : t.failures)
    for (const auto& kv : mode.second)
      md << "| " << mode.first << " | " << kv.first << " | " << kv.second << " |\n";
  const nlohmann::json& tm = sum.at("timing");
  md << "\n## Time\n\n"
     << r.trials.size() << " trials in "
     << fixed(tm.at("wall_total_s").get<double>(), 1) << " s wall on " << opt.threads
     << " threads (" << fixed(tm.at("trials_per_s").get<double>(), 2)
     << " trials/s; single " << fixed(r.wall_single_s, 1) << " s, robustness "
     << fixed(r.wall_robust_s, 1) << " s, clutter " << fixed(r.wall_clutter_s, 1)
     << " s), " << fixed(tm.at("simulated_s").get<double>(), 0) << " s simulated.\n";

  const cv::Mat picture = scorePicture(t);
  io::OutputSet out; // the three files appear together
  out.writeText((fs::path(dir) / "trials.jsonl").string(), lines.str());
  out.writeText((fs::path(dir) / "summary.json").string(), sum.dump(2) + "\n");
  out.writeText((fs::path(dir) / "report.md").string(), md.str());
  out.commit();
  io::writePng(picture, (fs::path(dir) / "success_vs_score.png").string());
  return sum;
}

} // namespace sim
} // namespace edgegrasp
