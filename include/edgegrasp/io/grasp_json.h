/**
 * \file grasp_json.h
 * \brief The JSON document of a planning run (schema in the README,
 * "edgegrasp.grasps/1").
 */
#pragma once

#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>
#include <edgegrasp/robot.h>

#include <nlohmann/json.hpp>

#include <string>

namespace edgegrasp {
namespace io {

/** One grasp as its JSON object (rank is 1-based). */
nlohmann::json
graspToJson(const Grasp& g, int rank);

/** What a controller executes for grasp `g` of `r` (robot.h): TCP poses for the
 * approach, the grasp and the lift in the camera frame, and in the base frame when
 * `extrinsics` is given (else "base" is null), with the jaw openings. */
nlohmann::json
robotToJson(const Grasp& g, const PlanResult& r, const GripperProfile& gripper,
            const Extrinsics* extrinsics);

/** The whole document for one input; `top` > 0 keeps only the best `top` grasps. Each
 * grasp carries its "robot" block; `extrinsics` adds the base-frame poses and the
 * document's "extrinsics" block. */
nlohmann::json
planToJson(const PlanResult& r, const GripperProfile& gripper, const std::string& input,
           int top, const Extrinsics* extrinsics = nullptr);

/** Stable text form (2-space indent, keys in insertion order, trailing newline); bytes
 * that are not UTF-8 in a string become U+FFFD. */
std::string
dumpJson(const nlohmann::json& j);

} // namespace io
} // namespace edgegrasp
