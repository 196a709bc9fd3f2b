// Shared by the tests that run on the project's sample scenes (samples/scenes).
#pragma once

#include "test_util.h"

#include <edgegrasp/io/scene_yaml.h>
#include <edgegrasp/synth/scene.h>

#include <gtest/gtest.h>

#include <string>

namespace edgegrasp {
namespace test {

/** samples/scenes/NAME rendered (a failure is reported with the renderer's reason). */
inline synth::Rendering
renderSample(const std::string& name)
{
  synth::Rendering r;
  std::string error;
  EXPECT_TRUE(
      synth::render(io::loadScene(sourceDir() + "/samples/scenes/" + name), r, error))
      << error;
  return r;
}

} // namespace test
} // namespace edgegrasp
