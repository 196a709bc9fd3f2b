/**
 * \file scoring.h
 * \brief Scoring grasps against per-object labels (mOSD scheme), as METHOD.md defines
 * it. One implementation, used by the tests and by edgegrasp_eval.
 */
#pragma once

#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>

#include <cstdint>
#include <string>
#include <vector>

namespace edgegrasp {
namespace eval {

/** mOSD label → object id: 0 invalid, 1 table (labels 1–9), k >= 2 object (label / 10).
 */
int
objectId(std::uint32_t label);

/** Object a contact region belongs to: the majority id of the valid pixels 2 px inside
 * its object side, or 0 when no id has a strict majority. The object side is the side
 * of the region's line (`pixel_segment`; the contact pixel when the segment is a
 * point) that `other` is on: the other contact of a pair, the mean of the three
 * contact pixels for three fingers. */
int
contactObject(const std::vector<std::uint32_t>& labels, int width, int height,
              const Contact& contact, const Contact& other);

struct Verdict {
  bool valid = false;
  /** Each contact's object; a two-contact grasp repeats contact 0's as the third. */
  int object[3] = {0, 0, 0};
  /** "valid", "contact on the table", "contacts on objects 2 and 3", "width outside the
   * gripper range", "a finger outside its stroke", "contact on no object". */
  std::string why;
};

/** A grasp is valid when all its contact regions belong to the same object (id >= 2)
 * and its width lies within [min_opening_m, max_opening_m] of the gripper — for a
 * three-finger hand, every finger's stroke within [min_stroke_m, max_stroke_m] (a
 * three-contact grasp judged against a parallel gripper is not valid). A three-finger
 * contact's object side is the one facing the contacts' centre. */
Verdict
judge(const std::vector<std::uint32_t>& labels, int width, int height,
      const Grasp& grasp, const GripperProfile& gripper);

struct SceneScore {
  /** Object ids present in the labels (>= 2), sorted. */
  std::vector<int> objects;
  /** Objects with at least one valid grasp. */
  std::vector<int> detected;
  std::size_t grasps = 0, valid = 0;
  std::vector<Verdict> verdicts;
};

SceneScore
scoreScene(const std::vector<std::uint32_t>& labels, int width, int height,
           const std::vector<Grasp>& grasps, const GripperProfile& gripper);

/** Totals over scenes: objects detected / labelled, valid / returned. */
struct Totals {
  std::size_t scenes = 0, objects = 0, detected = 0, grasps = 0, valid = 0;
  void
  add(const SceneScore& s);
  double
  objectsDetected() const
  {
    return objects ? static_cast<double>(detected) / objects : 0.0;
  }
  double
  precision() const
  {
    return grasps ? static_cast<double>(valid) / grasps : 0.0;
  }
  double
  graspsPerScene() const
  {
    return scenes ? static_cast<double>(grasps) / scenes : 0.0;
  }
};

/** Why each labelled object without a valid grasp was missed: the furthest stage
 * (stageName, image stages first) that any recorded candidate whose contacts all lie
 * on it reached (PlannerParams::record_candidates), or "no pair" when none did — no
 * two of its segments were tried together (fewer than two at least min_segment_px
 * long, or only pairs shared with another object or the table). A contact's object is
 * the id that two of
 * the three pixels 2, 3 and 4 px from it toward the other contacts carry (pixels
 * without depth vote for none). Sorted by object id. */
struct Miss {
  int object = 0;
  std::string stage;
};
std::vector<Miss>
missReasons(const std::vector<std::uint32_t>& labels, int width, int height,
            const std::vector<CandidateRecord>& candidates,
            const std::vector<int>& detected);

/** mOSD scene category from a file name such as "learn12.pcd" or "test57.pcd" (OSD
 * numbering, METHOD.md): boxes, stacked, occluded, cylindric, mixed, complex; "other"
 * for names outside that scheme. */
std::string
mosdCategory(const std::string& file_name);

} // namespace eval
} // namespace edgegrasp
