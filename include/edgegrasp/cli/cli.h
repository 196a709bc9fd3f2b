/**
 * \file cli.h
 * \brief The command-line programs as functions: each apps/<name>.cpp main() forwards
 * here. All return the process exit code and print one line on error.
 */
#pragma once

namespace edgegrasp {
namespace cli {

/** edgegrasp_synth SCENE.yaml -o OUT.pcd [--gt-edges GT.png] [--seed N] */
int
runSynth(int argc, char** argv);
/** edgegrasp_edges IN.pcd -o OUT.pcd [--png EDGES.png] [--ticks] */
int
runEdges(int argc, char** argv);
/** edgegrasp_pcd INPUT -o OUTPUT [--gripper FILE] [--camera FILE] [--top N] [--overlay
 * PNG] */
int
runPcd(int argc, char** argv);
/** edgegrasp_eval DATASET_DIR -o REPORT_DIR [--gripper FILE] */
int
runEval(int argc, char** argv);
/** edgegrasp_sim SCENES... -o DIR [--gripper FILE] [--physics FILE] [--modes ...] */
int
runSim(int argc, char** argv);
/** edgegrasp_live (--replay DIR | --device ID) ... */
int
runLive(int argc, char** argv);
/** edgegrasp_view IN.pcd [--grasps IN.json] [--screenshot OUT.png] ... */
int
runView(int argc, char** argv);

} // namespace cli
} // namespace edgegrasp
