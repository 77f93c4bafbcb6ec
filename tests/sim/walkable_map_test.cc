#include "sim/walkable_map.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/synthetic_scenes.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/two_storey_house.h"

namespace futureloc::sim {
namespace {

using scenes::PartLabel;

TEST(WalkableMap, KeepsARadiusFromObstaclesAndEdges) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 0, 0}, {2, 1, 2});
  const scenes::Scene scene = std::move(builder).Finish();
  const CollisionWorld world(scene);
  const WalkableMap map(scene, world);
  EXPECT_TRUE(map.IsWalkable({5, 5}));
  EXPECT_FALSE(map.IsWalkable({0, 0}));
  EXPECT_FALSE(map.IsWalkable({1.15, 0})) << "within the radius of the box's side";
  EXPECT_FALSE(map.IsWalkable({1.25, 0})) << "within the radius and margin (0.28 m)";
  EXPECT_TRUE(map.IsWalkable({1.45, 0}));
  EXPECT_FALSE(map.IsWalkable({9.9, 0})) << "within the radius of the ground's edge";
  EXPECT_NEAR(map.Clearance({4.0, 0.0}), 3.0, 0.15);
  // Area, counted in cells whose centres clear the radius and margin (0.28 m):
  // the 20 x 20 m square less a band at its edge (cells from 0.3 m in), less
  // the box grown by about 0.28 m (2.6 m across, a little less at the corners).
  const double expected = 19.4 * 19.4 - 2.6 * 2.6;
  EXPECT_NEAR(map.WalkableArea(), expected, 1.5);
  EXPECT_GT(map.bullet_checks(), 100u) << "the boundary band was settled by Bullet";
}

// The house's bedroom (x in [0, 5], z in [0, 4]) is closed by a door: with
// door leaves left out (the default) it joins the living room; with doors
// kept (an empty pattern) it is a component of its own. The walkers stay on
// the ground floor, indoors.
TEST(WalkableMap, OpenDoorsJoinTheRoomsBehindThem) {
  const auto path = ::futureloc::testing::ScratchDir() / "house.gltf";
  ::futureloc::testing::WriteTwoStoreyHouse(path);
  const auto components = [&](const std::optional<std::string>& door_pattern) {
    scenes::LoadOptions options;
    options.environment = scenes::Environment::kIndoor;
    options.door_pattern = door_pattern;
    const scenes::Scene scene = scenes::LoadScene(path, options);
    const CollisionWorld world(scene);
    const WalkableMap map(scene, world);
    EXPECT_NEAR(map.GroundHeight({-2.0, 1.0}), 0.15, 1e-3);
    EXPECT_FALSE(map.IsWalkable({-10.0, -10.0})) << "the terrain outside is not the indoor scene's ground";
    return std::pair(map.Component({-2.0, 1.0}), map.Component({2.5, 2.0}));
  };
  const auto [living_open, bedroom_open] = components(std::nullopt);
  EXPECT_GE(living_open, 0);
  EXPECT_EQ(living_open, bedroom_open);
  const auto [living_closed, bedroom_closed] = components("");
  EXPECT_GE(living_closed, 0);
  EXPECT_GE(bedroom_closed, 0);
  EXPECT_NE(living_closed, bedroom_closed);
}

TEST(WalkableMap, WalledOffRegionsAreSeparateComponents) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  // A closed pen of walls around (5, 5).
  testing::AddBoxObject(builder, PartLabel::kWall, {5, 0, 3}, {4.2f, 2, 0.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {5, 0, 7}, {4.2f, 2, 0.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {3, 0, 5}, {0.2f, 2, 4.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {7, 0, 5}, {0.2f, 2, 4.2f});
  const scenes::Scene scene = std::move(builder).Finish();
  const CollisionWorld world(scene);
  const WalkableMap map(scene, world);
  ASSERT_TRUE(map.IsWalkable({5, 5}));
  ASSERT_TRUE(map.IsWalkable({-5, -5}));
  EXPECT_NE(map.Component({5, 5}), map.Component({-5, -5}));
  EXPECT_EQ(map.largest_component(), map.Component({-5, -5}));
  EXPECT_NEAR(map.ComponentArea(map.Component({5, 5})), 3.3 * 3.3, 1.0);
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const auto p = map.Sample(rng, map.Component({5, 5}));
    ASSERT_TRUE(p);
    EXPECT_EQ(map.Component(*p), map.Component({5, 5}));
  }
  const auto nearest = map.Nearest({5, 3}, 1.0);
  ASSERT_TRUE(nearest);
  EXPECT_TRUE(map.IsWalkable(*nearest));
}

TEST(WalkableMap, NoWalkableGroundIsAClearError) {
  auto builder = testing::FlatGroundBuilder(2.0f);
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 0, 0}, {5, 3, 5});
  const scenes::Scene scene = std::move(builder).Finish();
  const CollisionWorld world(scene);
  try {
    WalkableMap map(scene, world);
    ADD_FAILURE() << "a fully covered ground was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no walkable ground"), std::string::npos) << e.what();
  }
  WalkableMapOptions options;
  options.radius_m = std::nan("");
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace futureloc::sim
