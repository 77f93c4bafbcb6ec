#include "sim/collision_world.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::sim {
namespace {

using scenes::PartLabel;

scenes::Scene BoxOnGround(uint32_t* box_id) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  *box_id = testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 0, 0}, {2, 1, 2});
  return std::move(builder).Finish();
}

TEST(CollisionWorld, CapsuleTouchesTheBoxNotTheGround) {
  uint32_t box = 0;
  const CollisionWorld world(BoxOnGround(&box));
  EXPECT_TRUE(world.CapsuleFree({5, 0, 5}, 0.25, 1.8));  // standing on the ground is free
  EXPECT_FALSE(world.CapsuleFree({0, 0, 0}, 0.25, 1.8));
  EXPECT_FALSE(world.CapsuleFree({1.2, 0, 0}, 0.25, 1.8)) << "0.2 m from the side, radius 0.25";
  EXPECT_TRUE(world.CapsuleFree({1.3, 0, 0}, 0.25, 1.8)) << "0.3 m from the side";
  // A capsule whose lower end starts above the box (step height 1.2 m) does not touch it.
  EXPECT_TRUE(world.CapsuleFree({0, 0, 0}, 0.25, 2.5, 1.2));
}

TEST(CollisionWorld, RaysReportWhatTheyHit) {
  uint32_t box = 0;
  CollisionWorld world(BoxOnGround(&box));
  const auto ground = world.CastRay({5, 2, 5}, {5, -1, 5});
  ASSERT_TRUE(ground);
  EXPECT_NEAR(ground->point.y(), 0.0, 1e-9);
  EXPECT_EQ(scenes::LabelOf(ground->label_code), PartLabel::kGround);
  const auto hit = world.CastRay({-5, 0.5, 0}, {5, 0.5, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.x(), -1.0, 1e-9);
  EXPECT_EQ(hit->label_code, scenes::EncodeLabel(PartLabel::kObstacle, box));
  EXPECT_FALSE(world.CastRay({-5, 3, 0}, {5, 3, 0})) << "over the box";
  // People block rays too.
  AgentCapsule person;
  person.feet = {-3, 0, 0};
  person.instance_id = scenes::kAgentInstanceBase + 4;
  world.SetAgents({person});
  const auto blocked = world.CastRay({-5, 0.5, 0}, {5, 0.5, 0});
  ASSERT_TRUE(blocked);
  EXPECT_EQ(blocked->label_code, scenes::EncodeLabel(PartLabel::kAgent, person.instance_id));
  EXPECT_NEAR(blocked->point.x(), -3.25, 1e-9) << "exact on the capsule's side";
  const auto over_head = world.CastRay({-5, 1.76, 0}, {5, 1.76, 0});
  EXPECT_FALSE(over_head) << "a ray above the person and the box";
  const auto head = world.CastRay({-3, 3, 0}, {-3, 0.5, 0});
  ASSERT_TRUE(head);
  EXPECT_NEAR(head->point.y(), 1.75, 1e-9) << "the top of the head";
  world.SetAgents({});
  const auto cleared = world.CastRay({-5, 0.5, 0}, {5, 0.5, 0});
  ASSERT_TRUE(cleared);
  EXPECT_EQ(cleared->label_code, scenes::EncodeLabel(PartLabel::kObstacle, box));
}

TEST(CollisionWorld, NonFiniteInputIsRefusedAndDegenerateTrianglesSkipped) {
  auto builder = testing::FlatGroundBuilder(5.0f);
  scenes::Scene scene = std::move(builder).Finish();
  // A degenerate triangle (all three corners on a line) in the ground mesh.
  scenes::Mesh& ground = scene.meshes[0];
  const auto base = static_cast<uint32_t>(ground.positions.size());
  ground.positions.insert(ground.positions.end(), {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  ground.indices.insert(ground.indices.end(), {base, base + 1, base + 2});
  CollisionWorld world(scene);
  EXPECT_EQ(world.static_triangles(), 2u);
  EXPECT_THROW(world.CapsuleFree({std::nan(""), 0, 0}, 0.25, 1.8), InputError);
  EXPECT_THROW(world.CastRay({0, 1, 0}, {0, std::numeric_limits<double>::infinity(), 0}), InputError);
  AgentCapsule bad;
  bad.radius = std::nan("");
  EXPECT_THROW(world.SetAgents({bad}), InputError);
}

}  // namespace
}  // namespace futureloc::sim
