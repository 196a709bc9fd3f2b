/**
 * \file scene_yaml.h
 * \brief Strict reader of synthetic scene descriptions (the YAML files under
 * samples/scenes).
 *
 * \code{.yaml}
 * camera: {preset: kinect_v1}        # or kinect_one, or width/height/fx/fy/cx/cy
 * camera_pose: {position: [0, -0.55, 0.75], look_at: [0, 0, 0]}
 * table: {height_m: 0.0, size_m: [1.2, 0.9]}      # optional; `table: none` is not
 * allowed, # use {enabled: false} noise: {enabled: true, seed: 7}                 #
 * optional, see synth::Noise for all keys objects:
 *   - {type: box, center: [0, 0, 0.05], size: [0.05, 0.08, 0.1], yaw_deg: 20}
 *   - {type: cylinder, center: [0.1, 0, 0.06], radius: 0.035, height: 0.12}
 *   - {type: sphere, center: [-0.1, 0, 0.04], radius: 0.04}
 * \endcode
 */
#pragma once

#include <edgegrasp/synth/scene.h>

#include <string>

namespace edgegrasp {
namespace io {

class OutputSet;

/** Throws InputError naming file and key on any problem. */
synth::Scene
loadScene(const std::string& path);

/** The same from YAML text in memory; `name` stands for the file in messages. */
synth::Scene
parseScene(const std::string& name, const std::string& text);

/** Write a scene in the format loadScene reads (atomically); loadScene(saveScene(s)) ==
 * s up to the printed precision (1e-9). */
void
saveScene(const synth::Scene& scene, const std::string& path,
          const std::string& comment);
/** The same, as one file of `set`. */
void
saveScene(const synth::Scene& scene, const std::string& path,
          const std::string& comment, OutputSet& set);

} // namespace io
} // namespace edgegrasp
