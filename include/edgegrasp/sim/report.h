/**
 * \file report.h
 * \brief What a simulated experiment leaves on disk: trials.jsonl (one line per trial),
 * summary.json, report.md (tables by object kind, rank, scene kind, with 95 % Wilson
 * intervals) and success_vs_score.png. Every file is written atomically.
 */
#pragma once

#include <edgegrasp/sim/experiment.h>

#include <nlohmann/json.hpp>

#include <string>

namespace edgegrasp {
namespace sim {

/** 95 % Wilson score interval of k successes in n trials: {low, high}; {0, 1} for n 0.
 */
std::pair<double, double>
wilson95(std::size_t k, std::size_t n);

/** One trial as its JSON line object (timings under "wall_s" and "simulated_s"). */
nlohmann::json
trialToJson(const TrialRecord& t);

/** The summary document (schema "edgegrasp.sim_summary/1"). */
nlohmann::json
summarize(const ExperimentResult& r, const ExperimentOptions& opt,
          const GripperProfile& gripper, const PhysicsProfile& physics);

/** trials.jsonl, summary.json, report.md, success_vs_score.png into `dir` (created);
 * returns the summary it wrote. Throws io::InputError when the folder cannot be
 * written.
 */
nlohmann::json
writeReport(const ExperimentResult& r, const ExperimentOptions& opt,
            const GripperProfile& gripper, const PhysicsProfile& physics,
            const std::string& dir);

} // namespace sim
} // namespace edgegrasp
