/**
 * \file grasp_json.h
 * \brief The JSON document of a planning run (schema in the README,
 * "edgegrasp.grasps/1").
 */
#pragma once

#include <edgegrasp/grasp.h>
#include <edgegrasp/gripper.h>

#include <nlohmann/json.hpp>

#include <string>

namespace edgegrasp {
namespace io {

/** One grasp as its JSON object (rank is 1-based). */
nlohmann::json
graspToJson(const Grasp& g, int rank);

/** The whole document for one input; `top` > 0 keeps only the best `top` grasps. */
nlohmann::json
planToJson(const PlanResult& r, const GripperProfile& gripper, const std::string& input,
           int top);

/** Stable text form (2-space indent, keys in insertion order, trailing newline). */
std::string
dumpJson(const nlohmann::json& j);

} // namespace io
} // namespace edgegrasp
