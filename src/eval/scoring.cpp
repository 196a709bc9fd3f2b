#include <edgegrasp/eval/scoring.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

namespace edgegrasp {
namespace eval {

int
objectId(std::uint32_t label)
{
  if (label == 0)
    return 0;
  if (label < 10)
    return 1;
  return static_cast<int>(label / 10);
}

int
contactObject(const std::vector<std::uint32_t>& labels, int w, int h, const Contact& c,
              const Contact& other)
{
  const Eigen::Vector2d a(c.pixel_segment[0], c.pixel_segment[1]);
  const Eigen::Vector2d b(c.pixel_segment[2], c.pixel_segment[3]);
  const bool line = (b - a).norm() > 1e-9;
  // The side of the region's line the other contact is on, seen from the line, not
  // from the contact pixel: on a curved rim the pad may touch a few pixels inside the
  // chord its region spans (a noisy sphere's lower arc: 7 px), and from there a hand
  // centre just inside the chord lies behind it.
  Eigen::Vector2d inward =
      other.pixel - (line ? Eigen::Vector2d(0.5 * (a + b)) : c.pixel);
  const Eigen::Vector2d along =
      line ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d(0, 0);
  inward -= inward.dot(along) * along;
  if (inward.norm() < 1e-9)
    return 0;
  inward.normalize();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm())));
  std::map<int, int> votes;
  int total = 0;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n) + 2.0 * inward;
    const int u = static_cast<int>(std::lround(q.x())),
              v = static_cast<int>(std::lround(q.y()));
    if (u < 0 || v < 0 || u >= w || v >= h)
      continue;
    const int id = objectId(labels[static_cast<std::size_t>(v) * w + u]);
    if (id == 0)
      continue;
    ++votes[id];
    ++total;
  }
  for (const auto& kv : votes)
    if (2 * kv.second > total)
      return kv.first;
  return 0;
}

Verdict
judge(const std::vector<std::uint32_t>& labels, int w, int h, const Grasp& g,
      const GripperProfile& gripper)
{
  Verdict v;
  if (g.contacts.size() == 3) {
    // Three fingers: each contact's object side faces the hand axis.
    Contact hub;
    hub.pixel = Eigen::Vector2d::Zero();
    for (const Contact& c : g.contacts)
      hub.pixel += c.pixel / 3.0;
    for (int k = 0; k < 3; ++k)
      v.object[k] = contactObject(labels, w, h, g.contacts[k], hub);
  }
  else {
    v.object[0] = contactObject(labels, w, h, g.contacts[0], g.contacts[1]);
    v.object[1] = contactObject(labels, w, h, g.contacts[1], g.contacts[0]);
    v.object[2] = v.object[0];
  }
  const bool none = v.object[0] == 0 || v.object[1] == 0 || v.object[2] == 0;
  const bool table = v.object[0] == 1 || v.object[1] == 1 || v.object[2] == 1;
  bool strokes = true;
  for (const Finger& f : g.fingers)
    strokes &= f.stroke_m >= gripper.three.min_stroke_m - 1e-9 &&
               f.stroke_m <= gripper.three.max_stroke_m + 1e-9;
  if (none)
    v.why = "contact on no object";
  else if (table)
    v.why = "contact on the table";
  else if (v.object[0] != v.object[1] || v.object[0] != v.object[2]) {
    v.why = "contacts on objects " + std::to_string(v.object[0]) + " and " +
            std::to_string(v.object[1]);
    if (g.contacts.size() == 3)
      v.why += " and " + std::to_string(v.object[2]);
  }
  else if (g.fingers.empty() &&
           (g.width_m < gripper.min_opening_m || g.width_m > gripper.max_opening_m))
    v.why = "width outside the gripper range";
  else if (!strokes || (!g.fingers.empty() && !gripper.threeFinger()))
    v.why = "a finger outside its stroke";
  else {
    v.valid = true;
    v.why = "valid";
  }
  return v;
}

SceneScore
scoreScene(const std::vector<std::uint32_t>& labels, int w, int h,
           const std::vector<Grasp>& grasps, const GripperProfile& gripper)
{
  SceneScore s;
  std::set<int> objects, detected;
  for (std::uint32_t l : labels)
    if (objectId(l) >= 2)
      objects.insert(objectId(l));
  for (const Grasp& g : grasps) {
    s.verdicts.push_back(judge(labels, w, h, g, gripper));
    if (s.verdicts.back().valid) {
      ++s.valid;
      detected.insert(s.verdicts.back().object[0]);
    }
  }
  s.grasps = grasps.size();
  s.objects.assign(objects.begin(), objects.end());
  s.detected.assign(detected.begin(), detected.end());
  return s;
}

namespace {

// The object 2–4 px from `at` toward `toward`: two of the three samples must agree.
int
objectToward(const std::vector<std::uint32_t>& labels, int w, int h,
             const Eigen::Vector2f& at, const Eigen::Vector2f& toward)
{
  const Eigen::Vector2f d = toward - at;
  if (!(d.norm() > 1e-6f))
    return 0;
  const Eigen::Vector2f step = d.normalized();
  std::map<int, int> votes;
  for (int s = 2; s <= 4; ++s) {
    const Eigen::Vector2f q = at + static_cast<float>(s) * step;
    const int u = static_cast<int>(std::lround(q.x())),
              v = static_cast<int>(std::lround(q.y()));
    if (u < 0 || v < 0 || u >= w || v >= h)
      continue;
    ++votes[objectId(labels[static_cast<std::size_t>(v) * w + u])];
  }
  for (const auto& kv : votes)
    if (kv.second >= 2)
      return kv.first;
  return 0;
}

} // namespace

std::vector<Miss>
missReasons(const std::vector<std::uint32_t>& labels, int w, int h,
            const std::vector<CandidateRecord>& candidates,
            const std::vector<int>& detected)
{
  std::map<int, int> furthest; // object -> stage, -1 = no pair
  for (std::uint32_t l : labels)
    if (objectId(l) >= 2)
      furthest.emplace(objectId(l), -1);
  for (int o : detected)
    furthest.erase(o);
  for (const CandidateRecord& c : candidates) {
    Eigen::Vector2f centre = Eigen::Vector2f::Zero();
    for (int k = 0; k < c.count; ++k)
      centre += c.pixel[static_cast<std::size_t>(k)] / static_cast<float>(c.count);
    int object = -1;
    for (int k = 0; k < c.count && object != 0; ++k) {
      const int o =
          objectToward(labels, w, h, c.pixel[static_cast<std::size_t>(k)], centre);
      object = object == -1 || object == o ? o : 0;
    }
    const auto it = furthest.find(object);
    if (it != furthest.end())
      it->second = std::max(it->second, static_cast<int>(c.stage));
  }
  std::vector<Miss> out;
  for (const auto& kv : furthest)
    out.push_back({kv.first, kv.second < 0
                                 ? std::string("no pair")
                                 : stageName(static_cast<CandidateStage>(kv.second))});
  return out;
}

std::string
mosdCategory(const std::string& name)
{
  const std::size_t slash = name.find_last_of('/');
  const std::string base = slash == std::string::npos ? name : name.substr(slash + 1);
  auto number = [&](const std::string& prefix) -> int {
    if (base.compare(0, prefix.size(), prefix) != 0)
      return -1;
    std::size_t k = prefix.size(), end = k;
    while (end < base.size() && std::isdigit(static_cast<unsigned char>(base[end])))
      ++end;
    if (end == k || base.substr(end) != ".pcd")
      return -1;
    return std::stoi(base.substr(k, end - k));
  };
  const int l = number("learn"), t = number("test");
  if (l >= 0)
    return l <= 16   ? "boxes"
           : l <= 24 ? "stacked"
           : l <= 32 ? "occluded"
           : l <= 44 ? "cylindric"
                     : "other";
  if (t >= 0)
    return t <= 15   ? "boxes"
           : t <= 23 ? "stacked"
           : t <= 30 ? "occluded"
           : t <= 42 ? "cylindric"
           : t <= 54 ? "mixed"
           : t <= 65 ? "complex"
                     : "other";
  return "other";
}

void
Totals::add(const SceneScore& s)
{
  ++scenes;
  objects += s.objects.size();
  detected += s.detected.size();
  grasps += s.grasps;
  valid += s.valid;
}

} // namespace eval
} // namespace edgegrasp
