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

}  // namespace futureloc::testing
