// The ground grid on constructed scenes with known answers.
#include "scenes/ground_grid.h"

#include <gtest/gtest.h>

#include "core/error.h"

#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::scenes {
namespace {

TEST(GroundGrid, BoxFootprintIsBlockedAndTheRestIsFree) {
  auto builder = testing::FlatGroundBuilder(5.0f);  // 10 x 10 m
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 0, 0}, {2, 1, 2});
  const Scene scene = std::move(builder).Finish();
  GroundGridOptions options;
  options.margin_m = 0.0;
  const GroundGrid grid = RasterizeGround(scene, options);
  EXPECT_NEAR(grid.GroundArea(), 100.0, 1e-3);
  // The box covers 2 x 2 m; cells it only touches on their edge count as blocked.
  EXPECT_NEAR(grid.FreeArea(), 96.0, 0.5);
  EXPECT_FALSE(grid.IsFree(0.0f, 0.0f));
  EXPECT_FALSE(grid.IsFree(0.95f, -0.95f));
  EXPECT_TRUE(grid.IsFree(1.2f, 0.0f));
  EXPECT_TRUE(grid.IsFree(4.9f, 4.9f));
  int c = 0, r = 0;
  ASSERT_TRUE(grid.CellOf(0.0f, 0.0f, c, r));
  EXPECT_NEAR(grid.obstacle_height[grid.Index(c, r)], 1.0f, 1e-5);
}

TEST(GroundGrid, HeightBandsDecideWhatBlocks) {
  auto builder = testing::FlatGroundBuilder(5.0f);
  testing::AddBoxObject(builder, PartLabel::kProp, {-3, 0, 0}, {1, 0.05f, 1});       // a rug: below step height
  testing::AddBoxObject(builder, PartLabel::kObstacle, {3, 2.5f, 0}, {1, 0.5f, 1});  // a canopy at 2.5-3 m
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 1.5f, 3}, {1, 1, 1});     // a sign at 1.5-2.5 m: head height
  const Scene scene = std::move(builder).Finish();
  const GroundGrid grid = RasterizeGround(scene);
  EXPECT_TRUE(grid.IsFree(-3, 0)) << "a 5 cm rug does not block";
  EXPECT_TRUE(grid.IsFree(3, 0)) << "a canopy above head clearance does not block";
  EXPECT_FALSE(grid.IsFree(0, 3)) << "something at head height blocks";
  int c = 0, r = 0;
  ASSERT_TRUE(grid.CellOf(3, 0, c, r));
  EXPECT_TRUE(grid.covered[grid.Index(c, r)]);
}

TEST(GroundGrid, ThinDiagonalWallAndPoleAreCaught) {
  auto builder = testing::FlatGroundBuilder(5.0f);
  auto wall = builder.NewObject(PartLabel::kWall, "wall");
  wall.Box(1, {0, 0, 0}, {6.0f, 2.5f, 0.02f}, static_cast<float>(M_PI / 4));  // 2 cm thick, at 45 degrees
  auto pole = builder.NewObject(PartLabel::kProp, "pole");
  pole.Cylinder(2, {3.5f, 0, -3.5f}, 0.03f, 3.0f, 8);
  const Scene scene = std::move(builder).Finish();
  const GroundGrid grid = RasterizeGround(scene);
  // Along the wall every point is blocked, so no straight line can cross it.
  for (int step = 0; step <= 112; ++step) {
    const float t = -2.8f + 0.05f * static_cast<float>(step);
    const float x = t * std::cos(static_cast<float>(M_PI / 4)), z = -t * std::sin(static_cast<float>(M_PI / 4));
    EXPECT_FALSE(grid.IsFree(x, z)) << "gap in the wall at t=" << t;
  }
  EXPECT_FALSE(grid.IsFree(3.5f, -3.5f)) << "the pole's cell";
  EXPECT_TRUE(grid.IsFree(3.8f, -3.2f));
}

TEST(GroundGrid, RaisedGroundHeightIsInterpolated) {
  scenes::SceneBuilder builder("test", 0, Environment::kOutdoor);
  builder.AddMaterial({"g", TexturePattern::kNoise, {0.5f, 0.5f, 0.5f}, {0.3f, 0.3f, 0.3f}, 0.5f, 0});
  auto ground = builder.NewObject(PartLabel::kGround, "platform");
  ground.HorizontalRect(0, -2, -2, 2, 2, 0.5f);
  const GroundGrid grid = RasterizeGround(std::move(builder).Finish());
  int c = 0, r = 0;
  ASSERT_TRUE(grid.CellOf(0.05f, 0.05f, c, r));
  EXPECT_FLOAT_EQ(grid.ground_height[grid.Index(c, r)], 0.5f);
  EXPECT_THROW(RasterizeGround(Scene{}, GroundGridOptions{0.0}), Error);
}

}  // namespace
}  // namespace futureloc::scenes
