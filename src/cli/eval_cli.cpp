#include "app_common.h"

#include <edgegrasp/cli/cli.h>
#include <edgegrasp/cli/options.h>
#include <edgegrasp/eval/pseudo_objects.h>
#include <edgegrasp/eval/scoring.h>
#include <edgegrasp/grasp_planner.h>
#include <edgegrasp/io/cloud_io.h>
#include <edgegrasp/io/config_error.h>
#include <edgegrasp/io/edge_image.h>
#include <edgegrasp/io/output_files.h>
#include <edgegrasp/io/overlay.h>
#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/benchmark_set.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

namespace edgegrasp {
namespace cli {

namespace fs = std::filesystem;

namespace {

struct SceneRow {
  std::string name, category;
  std::size_t objects = 0, grasps = 0, valid = 0, detected = 0, free_detected = 0,
              free_grasps = 0, free_valid = 0;
  // Synthetic scenes with their YAML beside them: graspable face pairs and those found.
  bool has_faces = false;
  std::size_t faces = 0, faces_found = 0, free_faces = 0, free_faces_found = 0;
  /** Width errors of the unconstrained run's valid grasps (m), by object kind. */
  std::map<std::string, std::vector<double>> width_errors, jaw_errors;
  bool noisy = false;
  PlanTiming timing;
  /** The gripper run's missed objects and the furthest stage a candidate reached. */
  std::vector<eval::Miss> misses;
};

const char*
kindName(synth::Primitive::Type t)
{
  switch (t) {
  case synth::Primitive::Type::Box: return "box";
  case synth::Primitive::Type::Cylinder: return "cylinder";
  default: return "sphere";
  }
}

// Why objects were missed (gripper run): objects per furthest stage, "no pair" first,
// then the stages in pipeline order (CandidateStage).
std::vector<std::pair<std::string, std::size_t>>
missesByStage(const std::vector<SceneRow>& rows)
{
  std::vector<std::pair<std::string, std::size_t>> out = {{"no pair", 0}};
  for (int s = 0; s <= static_cast<int>(CandidateStage::Kept); ++s)
    out.emplace_back(stageName(static_cast<CandidateStage>(s)), 0);
  for (const SceneRow& r : rows)
    for (const eval::Miss& m : r.misses)
      for (auto& kv : out)
        kv.second += kv.first == m.stage;
  return out;
}

double
quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t at =
      std::min(v.size() - 1,
               static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[at];
}

double
median(std::vector<double> v)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string
pct(std::size_t a, std::size_t b)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << (b ? 100.0 * a / b : 0.0) << " %";
  return s.str();
}

struct Group {
  std::size_t scenes = 0, objects = 0, detected = 0, free_detected = 0, grasps = 0,
              valid = 0, free_grasps = 0, free_valid = 0, faces = 0, faces_found = 0,
              free_faces = 0, free_faces_found = 0;
  void
  add(const SceneRow& r)
  {
    faces += r.faces;
    faces_found += r.faces_found;
    free_faces += r.free_faces;
    free_faces_found += r.free_faces_found;
    ++scenes;
    objects += r.objects;
    detected += r.detected;
    free_detected += r.free_detected;
    grasps += r.grasps;
    valid += r.valid;
    free_grasps += r.free_grasps;
    free_valid += r.free_valid;
  }
  nlohmann::json
  json() const
  {
    return {{"scenes", scenes},
            {"objects", objects},
            {"objects_detected", detected},
            {"objects_detected_pct", objects ? 100.0 * detected / objects : 0.0},
            {"grasps", grasps},
            {"valid_grasps", valid},
            {"precision_pct", grasps ? 100.0 * valid / grasps : 0.0},
            {"grasps_per_scene", scenes ? static_cast<double>(grasps) / scenes : 0.0},
            {"unconstrained_objects_detected", free_detected},
            {"unconstrained_objects_detected_pct",
             objects ? 100.0 * free_detected / objects : 0.0},
            {"unconstrained_grasps", free_grasps},
            {"unconstrained_valid_grasps", free_valid},
            {"unconstrained_precision_pct",
             free_grasps ? 100.0 * free_valid / free_grasps : 0.0},
            {"graspable_faces", faces},
            {"graspable_faces_found", faces_found},
            {"graspable_face_recall_pct", faces ? 100.0 * faces_found / faces : 0.0},
            {"unconstrained_graspable_faces", free_faces},
            {"unconstrained_graspable_faces_found", free_faces_found},
            {"unconstrained_graspable_face_recall_pct",
             free_faces ? 100.0 * free_faces_found / free_faces : 0.0}};
  }
};

// Bars per category (objects detected with the gripper and unconstrained, precision)
// and the median time per stage.
cv::Mat
summaryPlot(const std::map<std::string, Group>& cats,
            const std::vector<double>& stage_ms, const std::string& gripper)
{
  const int W = 900, H = 520, left = 60, top = 40, plot_h = 300;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, "edgegrasp_eval: per category (gripper " + gripper + ")", {left, 24},
              cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  for (int k = 0; k <= 4; ++k) {
    const int y = top + plot_h - k * plot_h / 4;
    cv::line(img, {left, y}, {W - 20, y}, {220, 220, 220}, 1);
    cv::putText(img, std::to_string(25 * k) + "%", {10, y + 4},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, {80, 80, 80}, 1, cv::LINE_AA);
  }
  const cv::Scalar colours[3] = {{200, 120, 30}, {60, 160, 60}, {40, 40, 200}};
  const char* names[3] = {"objects detected (gripper)",
                          "objects detected (unconstrained)", "precision (gripper)"};
  const int n = std::max<int>(1, static_cast<int>(cats.size()));
  const int slot = (W - left - 40) / n;
  int k = 0;
  for (const auto& kv : cats) {
    const Group& g = kv.second;
    const double vals[3] = {g.objects ? double(g.detected) / g.objects : 0,
                            g.objects ? double(g.free_detected) / g.objects : 0,
                            g.grasps ? double(g.valid) / g.grasps : 0};
    const int x0 = left + k * slot + 10;
    const int bw = std::max(4, (slot - 30) / 3);
    for (int b = 0; b < 3; ++b) {
      const int hgt = static_cast<int>(vals[b] * plot_h);
      cv::rectangle(img, {x0 + b * bw, top + plot_h - hgt},
                    {x0 + (b + 1) * bw - 2, top + plot_h}, colours[b], cv::FILLED);
    }
    cv::putText(img, kv.first, {x0, top + plot_h + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
    ++k;
  }
  for (int b = 0; b < 3; ++b) {
    cv::rectangle(img, {left + b * 260, top + plot_h + 30},
                  {left + b * 260 + 12, top + plot_h + 42}, colours[b], cv::FILLED);
    cv::putText(img, names[b], {left + b * 260 + 16, top + plot_h + 41},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  }
  // Time per stage, horizontal bars.
  const char* stages[5] = {"edges", "segments", "pairs", "geometry", "ranking"};
  const double total = std::max(1e-6, stage_ms[5]);
  std::ostringstream title;
  title << "median time per stage, total " << std::fixed << std::setprecision(2)
        << stage_ms[5] << " ms/frame";
  cv::putText(img, title.str(), {left, top + plot_h + 70}, cv::FONT_HERSHEY_SIMPLEX,
              0.45, {0, 0, 0}, 1, cv::LINE_AA);
  for (int s = 0; s < 5; ++s) {
    const int y = top + plot_h + 80 + s * 18;
    const int len = static_cast<int>((W - 260) * stage_ms[s] / total);
    cv::rectangle(img, {left + 80, y}, {left + 80 + std::max(1, len), y + 12},
                  {120, 90, 30}, cv::FILLED);
    std::ostringstream lab;
    lab << stages[s] << " " << std::fixed << std::setprecision(2) << stage_ms[s];
    cv::putText(img, lab.str(), {left - 50, y + 11}, cv::FONT_HERSHEY_SIMPLEX, 0.38,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  return img;
}

// Unlabelled scoring: the support grey, each region its own colour, the rest dark.
cv::Mat
regionPicture(const filters::OrganizedXYZ& xyz, const eval::PseudoObjects& p)
{
  cv::Mat img(xyz.height, xyz.width, CV_8UC3, cv::Scalar(20, 20, 20));
  for (int v = 0; v < xyz.height; ++v)
    for (int u = 0; u < xyz.width; ++u) {
      const std::uint32_t l = p.labels[static_cast<std::size_t>(v) * xyz.width + u];
      if (l == 0)
        continue;
      if (l == 1) {
        img.at<cv::Vec3b>(v, u) = cv::Vec3b(110, 110, 110);
        continue;
      }
      const unsigned k = l / 10;
      img.at<cv::Vec3b>(v, u) =
          cv::Vec3b(static_cast<unsigned char>(60 + (k * 97) % 196),
                    static_cast<unsigned char>(60 + (k * 57) % 196),
                    static_cast<unsigned char>(60 + (k * 151) % 196));
    }
  cv::putText(img, std::to_string(p.regions) + " regions on the support", {8, 18},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1, cv::LINE_AA);
  return img;
}

} // namespace

int
runEval(int argc, char** argv)
{
  CLI::App app{
      "Score the planner on labelled organized PCDs (mOSD label scheme) and write "
      "report.md, report.json and pictures."};
  CommonFlags common;
  addCommonFlags(app, common);
  std::string dataset, out_dir, gripper_path, camera_path;
  app.add_option("dataset", dataset,
                 "folder of labelled .pcd files (searched recursively)")
      ->required();
  app.add_option("-o,--output", out_dir, "report folder")->required();
  app.add_option("--gripper", gripper_path,
                 "gripper profile: a shipped name (robotiq_2f85, ...) or a YAML file "
                 "(default: Baxter 2–7 cm)");
  app.add_option("--camera", camera_path,
                 "camera profile: a shipped name (kinect_v1, ...) or a YAML file "
                 "(default: intrinsics recovered from each cloud; "
                 "needed for depth .png frames)");
  std::string sensor_name;
  app.add_option("--sensor", sensor_name, sensorOptionHelp());
  bool unlabelled = false;
  app.add_flag(
      "--unlabelled", unlabelled,
      "frames without labels: score against the regions standing on the support "
      "plane (pictures in regions/); depth PNGs named *depth*.png are read too "
      "when --camera is given");
  int threads = 1;
  addThreadsOption(app, threads);
  bool no_open_gaps = false;
  addOpenGapsOption(app, no_open_gaps);
  if (const int rc = parseCommandLine(app, argc, argv, common); rc >= 0)
    return rc;
  io::installTempCleanup();
  try {
    const GripperProfile gripper = gripperOrDefault(gripper_path);
    const GripperProfile free = GripperProfile::unconstrained();
    const auto camera = cameraOrNone(camera_path);
    PlannerParams params;
    params.sensor = sensorOption(sensor_name, camera.get());
    params.threads = threads;
    params.edges.open_gaps_are_dd = !no_open_gaps;
    PlannerParams recording = params;
    recording.record_candidates = true; // why objects were missed, gripper run
    const GraspPlanner planner(recording, gripper), free_planner(params, free);
    if (!fs::is_directory(dataset))
      throw io::InputError(dataset + ": not a folder");
    std::vector<std::string> files = findPcdFiles(dataset);
    if (unlabelled && camera) {
      const std::vector<std::string> pngs = findDepthImageFiles(dataset);
      files.insert(files.end(), pngs.begin(), pngs.end());
      std::sort(files.begin(), files.end());
    }
    if (files.empty())
      throw io::InputError(dataset + ": no .pcd files in folder");
    makeOutputFolder(out_dir, "-o");

    std::vector<SceneRow> rows;
    std::size_t failed = 0;
    for (std::size_t k = 0; k < files.size(); ++k) {
      progress(k, files.size(), files[k]);
      try {
        const io::Frame f =
            loadInput((fs::path(dataset) / files[k]).string(), camera.get());
        eval::PseudoObjects pseudo;
        if (unlabelled)
          pseudo = eval::pseudoObjects(f.xyz, params.scene);
        else if (!f.has_labels)
          throw io::InputError(
              f.path + ": no 'label' field (mOSD label scheme) to score against; "
                       "--unlabelled scores against the regions on the support");
        const std::vector<std::uint32_t>& labels =
            unlabelled ? pseudo.labels : f.labels;
        PlanResult r, rf;
        std::string error;
        if (!planner.plan(f.xyz, camera.get(), r, error) ||
            !free_planner.plan(f.xyz, camera.get(), rf, error))
          throw io::InputError(f.path + ": " + error);
        eval::SceneScore s =
            eval::scoreScene(labels, f.xyz.width, f.xyz.height, r.grasps, gripper);
        eval::SceneScore sf =
            eval::scoreScene(labels, f.xyz.width, f.xyz.height, rf.grasps, free);
        // Synthetic scenes: the grasps judged again on the true widths under their
        // pads.
        fs::path yaml = fs::path(dataset) / files[k];
        yaml.replace_extension(".yaml");
        std::optional<synth::Scene> truth;
        if (!unlabelled && fs::exists(yaml)) {
          truth = io::loadScene(yaml.string());
          synth::judgeTrueWidths(*truth, r.grasps, gripper, s);
          synth::judgeTrueWidths(*truth, rf.grasps, free, sf);
        }
        SceneRow row;
        row.misses = eval::missReasons(labels, f.xyz.width, f.xyz.height, r.candidates,
                                       s.detected);
        row.name = files[k];
        row.category = eval::mosdCategory(files[k]);
        // Synthetic benchmark scenes are named bench_<index>_<kind>_...
        const std::string base = fs::path(files[k]).filename().string();
        if (row.category == "other" && base.rfind("bench_", 0) == 0 &&
            base.size() > 9) {
          const std::size_t end = base.find('_', 9);
          row.category =
              "synthetic " + base.substr(9, end == std::string::npos ? end : end - 9);
        }
        row.objects = s.objects.size();
        row.grasps = s.grasps;
        row.valid = s.valid;
        row.detected = s.detected.size();
        row.free_grasps = sf.grasps;
        row.free_valid = sf.valid;
        row.free_detected = sf.detected.size();
        row.timing = r.timing;
        if (truth) {
          const synth::Scene& scene = *truth;
          auto objectsOf = [](const eval::SceneScore& sc) {
            std::vector<int> ids;
            for (const auto& v : sc.verdicts)
              ids.push_back(v.valid ? v.object[0] : -1);
            return ids;
          };
          const auto pairs = synth::graspableFacePairs(scene, labels, gripper);
          const auto free_pairs = synth::graspableFacePairs(scene, labels, free);
          row.has_faces = true;
          row.faces = pairs.size();
          row.faces_found = synth::facePairsFound(scene, pairs, r.grasps, objectsOf(s));
          row.free_faces = free_pairs.size();
          row.free_faces_found =
              synth::facePairsFound(scene, free_pairs, rf.grasps, objectsOf(sf));
          row.noisy = scene.noise.enabled;
          for (const synth::WidthError& e :
               synth::widthErrors(scene, rf.grasps, objectsOf(sf), free)) {
            row.width_errors[kindName(e.type)].push_back(e.error_m);
            row.jaw_errors[kindName(e.type)].push_back(e.jaw_error_m);
          }
        }
        std::vector<bool> valid;
        for (const auto& v : s.verdicts)
          valid.push_back(v.valid);
        io::OverlayStyle style;
        style.valid = &valid;
        style.rgb = f.has_rgb ? &f.rgb : nullptr;
        io::writePng(io::renderOverlay(f.xyz, r, style),
                     io::outputUnder(out_dir, fs::path("overlays") / files[k], ".png"));
        if (unlabelled)
          io::writePng(
              regionPicture(f.xyz, pseudo),
              io::outputUnder(out_dir, fs::path("regions") / files[k], ".png"));
        rows.push_back(row); // scored only once its picture is written too
      } catch (const std::exception& e) {
        ++failed;
        std::cerr << "\nedgegrasp_eval: skipped " << e.what() << "\n";
      }
    }
    progress(files.size(), files.size(), "done");
    if (rows.empty())
      throw io::InputError(dataset + ": no file could be scored");

    Group total;
    std::map<std::string, Group> cats;
    std::vector<double> st[6];
    for (const SceneRow& r : rows) {
      total.add(r);
      cats[r.category].add(r);
      st[0].push_back(r.timing.edges_ms);
      st[1].push_back(r.timing.segments_ms);
      st[2].push_back(r.timing.pairs_ms);
      st[3].push_back(r.timing.geometry_ms);
      st[4].push_back(r.timing.ranking_ms);
      st[5].push_back(r.timing.total_ms);
    }
    std::vector<double> stage_ms;
    for (auto& v : st)
      stage_ms.push_back(median(v));
    // Width error by object kind and noise (synthetic scenes, unconstrained run).
    // Against the object's whole extent along the axis, and against what the pads
    // close on (synth::jawSpan).
    std::map<std::string, std::vector<double>> werr, jerr;
    for (const SceneRow& r : rows)
      for (const auto* m : {&r.width_errors, &r.jaw_errors})
        for (const auto& kv : *m) {
          std::vector<double>& to =
              (m == &r.width_errors ? werr
                                    : jerr)[kv.first + (r.noisy ? " noisy" : " clean")];
          to.insert(to.end(), kv.second.begin(), kv.second.end());
        }
    auto errorStats = [](const std::vector<double>& e) {
      std::vector<double> abs_e;
      for (double x : e)
        abs_e.push_back(std::fabs(x));
      return nlohmann::json{{"median_error_mm", 1e3 * median(e)},
                            {"median_abs_error_mm", 1e3 * median(abs_e)},
                            {"p95_abs_error_mm", 1e3 * quantile(abs_e, 0.95)}};
    };
    nlohmann::json jw = nlohmann::json::object();
    for (const auto& kv : werr) {
      jw[kv.first] = errorStats(kv.second);
      jw[kv.first]["grasps"] = kv.second.size();
      jw[kv.first]["pads"] = errorStats(jerr[kv.first]);
    }

    // report.json
    nlohmann::json j;
    j["schema"] = "edgegrasp.eval/1";
    j["dataset"] = dataset;
    j["gripper"] = {{"name", gripper.name},
                    {"min_opening_m", gripper.min_opening_m},
                    {"max_opening_m", gripper.max_opening_m}};
    j["skipped_files"] = failed;
    j["totals"] = total.json();
    for (const auto& kv : cats)
      j["categories"][kv.first] = kv.second.json();
    j["median_ms"] = {{"edges", stage_ms[0]},   {"segments", stage_ms[1]},
                      {"pairs", stage_ms[2]},   {"geometry", stage_ms[3]},
                      {"ranking", stage_ms[4]}, {"total", stage_ms[5]}};
    const std::vector<std::pair<std::string, std::size_t>> misses = missesByStage(rows);
    nlohmann::json jm = nlohmann::json::object();
    for (const auto& kv : misses)
      jm[kv.first] = kv.second;
    j["missed_by_stage"] = jm;
    nlohmann::json scenes = nlohmann::json::array();
    for (const SceneRow& r : rows) {
      nlohmann::json missed = nlohmann::json::array();
      for (const eval::Miss& m : r.misses)
        missed.push_back({{"object", m.object}, {"stage", m.stage}});
      scenes.push_back({{"scene", r.name},
                        {"category", r.category},
                        {"objects", r.objects},
                        {"grasps", r.grasps},
                        {"valid_grasps", r.valid},
                        {"objects_detected", r.detected},
                        {"unconstrained_grasps", r.free_grasps},
                        {"unconstrained_valid_grasps", r.free_valid},
                        {"unconstrained_objects_detected", r.free_detected},
                        {"graspable_faces", r.faces},
                        {"graspable_faces_found", r.faces_found},
                        {"unconstrained_graspable_faces", r.free_faces},
                        {"unconstrained_graspable_faces_found", r.free_faces_found},
                        {"missed", missed},
                        {"ms", r.timing.total_ms}});
    }
    j["scenes"] = scenes;
    if (!werr.empty())
      j["width_error"] = jw;

    // report.md
    std::ostringstream md;
    md << std::fixed << std::setprecision(2);
    md << "# edgegrasp evaluation\n\n"
       << "Dataset `" << dataset << "`: " << rows.size() << " scenes scored, " << failed
       << " skipped. Gripper `" << gripper.name << "` (";
    if (gripper.threeFinger())
      md << "three fingers, " << gripper.three.min_stroke_m << "–"
         << gripper.three.max_stroke_m
         << " m from the hand axis). A grasp is valid when its three contact regions "
            "lie "
            "on the same labelled object and every finger is within its stroke "
            "(METHOD.md, for three contacts).\n\n";
    else
      md << gripper.min_opening_m << "–" << gripper.max_opening_m
         << " m). A grasp is valid when both contact regions lie on "
         << "the same labelled object and its width fits the gripper (METHOD.md).\n\n";
    md << "## Totals\n\n| setting | objects detected | precision | grasps/scene |\n"
       << "|---|---|---|---|\n"
       << "| gripper " << gripper.name << " | " << pct(total.detected, total.objects)
       << " (" << total.detected << "/" << total.objects << ") | "
       << pct(total.valid, total.grasps) << " (" << total.valid << "/" << total.grasps
       << ") | " << double(total.grasps) / total.scenes << " |\n"
       << "| unconstrained (≤ 30 cm, the paper's Table 1 setting) | "
       << pct(total.free_detected, total.objects) << " (" << total.free_detected << "/"
       << total.objects << ") | " << pct(total.free_valid, total.free_grasps) << " ("
       << total.free_valid << "/" << total.free_grasps << ") | "
       << double(total.free_grasps) / total.scenes << " |\n\n";
    if (total.faces + total.free_faces > 0)
      md << "Graspable-face recall (synthetic scenes, pairs of opposite faces that fit "
            "the "
            "gripper, found by a valid grasp closing along them): gripper "
         << pct(total.faces_found, total.faces) << " (" << total.faces_found << "/"
         << total.faces << "), unconstrained "
         << pct(total.free_faces_found, total.free_faces) << " ("
         << total.free_faces_found << "/" << total.free_faces << ").\n\n";
    if (!werr.empty()) {
      md << "Width error (synthetic scenes, valid unconstrained grasps): `width_m` − "
            "the object's extent along the closing axis (whole object), and − the span "
            "the grasp's pads close on (pads: the object's extent over the pad faces, "
            "which is what the jaws touch when the object is wider than the pads, as "
            "across a box's corner):\n\n| object | grasps | median | median abs | "
            "95th pct abs | pads: median | pads: median abs | pads: 95th pct abs "
            "|\n|---|---|---|---|---|---|---|---|\n";
      for (const auto& kv : jw.items()) {
        md << "| " << kv.key() << " | " << kv.value()["grasps"].get<std::size_t>();
        for (const nlohmann::json* v : {&kv.value(), &kv.value()["pads"]})
          md << " | " << (*v)["median_error_mm"].get<double>() << " mm | "
             << (*v)["median_abs_error_mm"].get<double>() << " mm | "
             << (*v)["p95_abs_error_mm"].get<double>() << " mm";
        md << " |\n";
      }
      md << "\n";
    }
    md << "## Why objects were missed (gripper run)\n\nEach labelled object without a "
          "valid grasp, by the furthest stage any pair or triple of its segments "
          "reached (all its contacts on the object): \"no pair\" — no two of its "
          "segments were tried together (fewer than two long enough, or only with "
          "another object or the table); a stage — the first test its best candidate "
          "failed, image stages first (\"angle\", \"overlap\", \"facing\"; \"image "
          "width\": farther apart than the hand spans at that depth, or closer than "
          "min_pair_distance_px; \"image friction\"), then in metres (\"too wide\": "
          "contacts far wider apart than the hand spans; \"width\": the placed width "
          "or strokes outside the hand's range; \"collision\": the hand meets observed "
          "points; \"beneath\": clear of them, but a finger would press up from under "
          "what rests on the support); \"kept\" — a grasp was planned on it but ranked "
          "out or judged invalid.\n\n| stage | objects |\n|---|---|\n";
    for (const auto& kv : misses)
      md << "| " << kv.first << " | " << kv.second << " |\n";
    md << "\n";
    md << "## By category\n\n| category | scenes | objects | detected (gripper) | "
          "detected "
          "(unconstrained) | precision (gripper) | precision (unconstrained) | "
          "grasps/scene |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const auto& kv : cats) {
      const Group& g = kv.second;
      md << "| " << kv.first << " | " << g.scenes << " | " << g.objects << " | "
         << pct(g.detected, g.objects) << " | " << pct(g.free_detected, g.objects)
         << " | " << pct(g.valid, g.grasps) << " | " << pct(g.free_valid, g.free_grasps)
         << " | " << double(g.grasps) / g.scenes << " |\n";
    }
    md << "\n## Median time per stage (ms per frame, gripper run)\n\n"
       << "| edges | segments | pairs | geometry | ranking | total "
          "|\n|---|---|---|---|---|---|\n"
       << "| " << stage_ms[0] << " | " << stage_ms[1] << " | " << stage_ms[2] << " | "
       << stage_ms[3] << " | " << stage_ms[4] << " | " << stage_ms[5] << " |\n\n"
       << "## Scenes\n\n| scene | category | objects | grasps | valid grasps | objects "
          "detected | unconstrained detected | ms "
          "|\n|---|---|---|---|---|---|---|---|\n";
    for (const SceneRow& r : rows)
      md << "| " << r.name << " | " << r.category << " | " << r.objects << " | "
         << r.grasps << " | " << r.valid << " | " << r.detected << " | "
         << r.free_detected << " | " << r.timing.total_ms << " |\n";
    md << "\nPictures: `overlays/` (valid grasps green, invalid red), `summary.png`.\n";

    const cv::Mat plot = summaryPlot(cats, stage_ms, gripper.name);
    io::OutputSet report; // the three report files appear together
    report.writeText((fs::path(out_dir) / "report.json").string(), j.dump(2) + "\n");
    report.writeText((fs::path(out_dir) / "report.md").string(), md.str());
    io::writePng(plot, (fs::path(out_dir) / "summary.png").string(), report);
    report.commit();
    if (!common.quiet)
      std::cout << "scored " << rows.size() << " scenes (" << failed
                << " skipped): objects "
                << "detected " << pct(total.detected, total.objects)
                << " (unconstrained " << pct(total.free_detected, total.objects)
                << "), precision " << pct(total.valid, total.grasps) << "; report in "
                << out_dir << "/report.md\n";
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "edgegrasp_eval: " << e.what() << "\n";
    return 1;
  }
}

} // namespace cli
} // namespace edgegrasp
