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

scenes::Scene ForkScene() {
  auto builder = FlatGroundBuilder(10.0f, scenes::Environment::kIndoor);
  const auto wall = [&](float x0, float z0, float x1, float z1) {
    AddBoxObject(builder, scenes::PartLabel::kWall, {(x0 + x1) / 2, 0, (z0 + z1) / 2}, {x1 - x0, 2.5f, z1 - z0});
  };
  wall(-10, -10, 10, -9.8f);     // south
  wall(-10, 9.8f, 10, 10);       // north
  wall(-1.7f, -9.8f, -1.5f, 0);  // the corridor's sides
  wall(1.5f, -9.8f, 1.7f, 0);
  wall(-4.2f, -0.2f, -1.5f, 0);  // the shoulders
  wall(1.5f, -0.2f, 4.2f, 0);
  wall(-4.2f, 0, -4.0f, 9.8f);  // the channels' outer sides
  wall(4.0f, 0, 4.2f, 9.8f);
  wall(-1.0f, 1.0f, 1.0f, 9.8f);  // the block between them
  return std::move(builder).Finish();
}

}  // namespace futureloc::testing
