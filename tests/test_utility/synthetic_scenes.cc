#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::testing {

scenes::SceneBuilder FlatGroundBuilder(float half_size, scenes::Environment environment) {
  using P = scenes::TexturePattern;
  scenes::SceneBuilder builder("test", 0, environment);
  builder.AddMaterial({"ground", P::kTiles, {0.7f, 0.7f, 0.6f}, {0.4f, 0.4f, 0.35f}, 0.5f, 1});
  builder.AddMaterial({"wall", P::kBricks, {0.6f, 0.3f, 0.2f}, {0.8f, 0.8f, 0.7f}, 0.25f, 2});
  builder.AddMaterial({"prop", P::kNoise, {0.2f, 0.4f, 0.7f}, {0.1f, 0.2f, 0.4f}, 0.2f, 3});
  auto ground = builder.NewObject(scenes::PartLabel::kGround, "ground");
  ground.HorizontalRect(0, -half_size, -half_size, half_size, half_size, 0.0f);
  return builder;
}

uint32_t AddBoxObject(scenes::SceneBuilder& builder, scenes::PartLabel label, const Eigen::Vector3f& center_bottom,
                      const Eigen::Vector3f& size, uint32_t material) {
  auto object = builder.NewObject(label, "box");
  object.Box(material, center_bottom, size);
  return object.instance_id();
}

}  // namespace futureloc::testing
