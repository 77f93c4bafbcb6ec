// Depth is exact: a plane at a known distance renders to that depth, and
// back-projecting the depth image reproduces the scene's points.
#include <gtest/gtest.h>

#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::render {
namespace {

using scenes::PartLabel;

TEST(Depth, FrontoParallelPlaneAtKnownDistance) {
  for (float distance : {2.0f, 5.0f, 17.0f}) {
    // A wall facing the camera, which looks along +Z from z = 0.
    auto one = testing::FlatGroundBuilder(50.0f);
    testing::AddBoxObject(one, PartLabel::kWall, {0, -5, distance + 0.5f}, {60, 30, 1});
    const scenes::Scene scene = std::move(one).Finish();
    RendererOptions options = testing::SmallRig();
    options.right_depth = true;
    StereoRenderer renderer(options);
    renderer.SetScene(scene);
    const StereoFrame frame = renderer.Render(testing::CameraAt(0, 1.6, 0, 0, 0));
    double worst = 0.0;
    int on_wall = 0;
    for (int v = 0; v < frame.left_depth.height(); ++v)
      for (int u = 0; u < frame.left_depth.width(); ++u) {
        if (scenes::LabelOf(frame.left_labels.at(u, v)) != PartLabel::kWall) continue;
        ++on_wall;
        worst = std::max(worst, std::abs(static_cast<double>(frame.left_depth.at(u, v)) - distance) / distance);
        const float right = frame.right_depth.at(u, v);
        if (right > 0) worst = std::max(worst, std::abs(right - distance) / static_cast<double>(distance));
      }
    EXPECT_GT(on_wall, frame.left_depth.width() * frame.left_depth.height() / 4) << distance;
    EXPECT_LT(worst, 1e-4) << "wall at " << distance << " m";
  }
}

TEST(Depth, BackProjectionReproducesScenePoints) {
  // A camera pitched down over flat ground with a box: every ground pixel
  // back-projects to y = 0, every pixel on the box's front face to its z.
  auto builder = testing::FlatGroundBuilder(30.0f);
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0.5f, 0, 5.5f}, {2, 1.2f, 1});  // front face at z = 5
  const scenes::Scene scene = std::move(builder).Finish();
  StereoRenderer renderer(testing::SmallRig(640, 480));
  renderer.SetScene(scene);
  const Rigid3 world_from_camera = testing::CameraAt(0, 1.7, 0, 0, 15);
  const StereoFrame frame = renderer.Render(world_from_camera);
  double worst_ground = 0.0, worst_box = 0.0;
  int ground = 0, box = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const float z = frame.left_depth.at(u, v);
      if (z <= 0) continue;
      const Eigen::Vector3d world = world_from_camera * frame.camera.Unproject(u, v, z);
      const uint32_t code = frame.left_labels.at(u, v);
      const double range = (world - world_from_camera.translation()).norm();
      if (range > 5.5) continue;  // the bound is 1 mm at 5 m
      if (scenes::LabelOf(code) == PartLabel::kGround) {
        worst_ground = std::max(worst_ground, std::abs(world.y()));
        ++ground;
      } else if (scenes::LabelOf(code) == PartLabel::kObstacle && std::abs(world.z() - 5.0) < 0.05 &&
                 std::abs(world.x() - 0.5) < 0.95 && world.y() > 0.05 && world.y() < 1.15) {
        worst_box = std::max(worst_box, std::abs(world.z() - 5.0));
        ++box;
      }
    }
  EXPECT_GT(ground, 10000);
  EXPECT_GT(box, 500);
  EXPECT_LT(worst_ground, 1e-3) << "metres, ground points within 5.5 m";
  EXPECT_LT(worst_box, 1e-3) << "metres, the box's front face at 5 m";
}

TEST(Depth, SkyHasNoDepth) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  const scenes::Scene scene = std::move(builder).Finish();
  StereoRenderer renderer(testing::SmallRig());
  renderer.SetScene(scene);
  const StereoFrame frame = renderer.Render(testing::CameraAt(0, 1.6, 0, 0, 0));
  // Above the horizon: sky, depth 0 and label 0; below: ground.
  EXPECT_EQ(frame.left_depth.at(160, 10), 0.0f);
  EXPECT_EQ(frame.left_labels.at(160, 10), 0u);
  EXPECT_GT(frame.left_depth.at(160, 230), 0.0f);
  testing::ExpectNotUniform(frame.left, 5.0, "left image");
}

}  // namespace
}  // namespace futureloc::render
