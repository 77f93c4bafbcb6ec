// Constructed scenes with known answers, for tests of scenes/, render/, sim/ and eval/.
#pragma once

#include <Eigen/Core>

#include "scenes/builder.h"
#include "scenes/scene.h"

namespace futureloc::testing {

// A builder holding one textured ground square [-half, half]^2 at y = 0 and
// a few materials: material 0 is the ground, 1 a wall texture, 2 a prop texture.
scenes::SceneBuilder FlatGroundBuilder(float half_size = 20.0f,
                                       scenes::Environment environment = scenes::Environment::kOutdoor);

// Adds an axis-aligned box object; returns its instance id.
uint32_t AddBoxObject(scenes::SceneBuilder& builder, scenes::PartLabel label, const Eigen::Vector3f& center_bottom,
                      const Eigen::Vector3f& size, uint32_t material = 1);

// A fork (tests of plausible futures): on a 20 x 20 m walled floor, a 3 m
// corridor from the south (z -9.8 to 0) opens into two 3 m channels (x -4 to
// -1 and 1 to 4) that run north either side of a 2 m wide block attached to
// the north wall. The branch ends: (-2.5, 8) and (2.5, 8); the corridor's
// foot: (0, -7).
scenes::Scene ForkScene();

}  // namespace futureloc::testing
