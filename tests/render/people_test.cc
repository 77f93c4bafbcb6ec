// People are drawn at their poses with their own label codes, a human
// shape at the right height, and clothes that differ between people.
#include <gtest/gtest.h>

#include "scenes/person.h"
#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::render {
namespace {

TEST(People, DrawnWithTheirLabelsAtTheirHeight) {
  auto builder = testing::FlatGroundBuilder(20.0f);
  const scenes::Scene scene = std::move(builder).Finish();
  StereoRenderer renderer(testing::SmallRig(320, 240, 70.0));
  renderer.SetScene(scene);
  std::vector<PersonInstance> people(2);
  people[0].world_from_person = MakeRigid(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-0.8, 0, 5));
  people[0].height_m = 1.85f;
  people[0].instance_id = scenes::kAgentInstanceBase + 1;
  people[0].appearance = 1;
  people[1].world_from_person = MakeRigid(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.8, 0, 5));
  people[1].height_m = 1.55f;
  people[1].instance_id = scenes::kAgentInstanceBase + 2;
  people[1].appearance = 2;
  const Rigid3 pose = testing::CameraAt(0, 1.0, 0, 0, 0);
  const StereoFrame frame = renderer.Render(pose, people);
  for (const PersonInstance& person : people) {
    const uint32_t code = scenes::EncodeLabel(scenes::PartLabel::kAgent, person.instance_id);
    int pixels = 0;
    double top = -1.0;
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 320; ++u) {
        if (frame.left_labels.at(u, v) != code) continue;
        ++pixels;
        const Eigen::Vector3d world = pose * frame.camera.Unproject(u, v, frame.left_depth.at(u, v));
        top = std::max(top, world.y());
      }
    EXPECT_GT(pixels, 1000) << person.instance_id;
    // The highest point seen is the top of the head, within a pixel's size at 5 m.
    EXPECT_NEAR(top, person.height_m, 0.05) << person.instance_id;
  }
  // Different appearance, different clothes: compare the shirts' colours.
  const auto shirt = [&](double x) {
    const Eigen::Vector2d pixel = frame.camera.Project(pose.inverse() * Eigen::Vector3d(x, 1.15, 4.88));
    const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
    return Eigen::Vector3i(frame.left.at(u, v, 0), frame.left.at(u, v, 1), frame.left.at(u, v, 2));
  };
  EXPECT_GT((shirt(-0.8) - shirt(0.8)).cwiseAbs().sum(), 30);
}

TEST(People, TemplateIsAPersonShape) {
  const auto meshes = scenes::PersonTemplate();
  Eigen::AlignedBox3f box;
  for (const auto& m : meshes) {
    EXPECT_LT(m.material, static_cast<uint32_t>(scenes::kNumPersonSlots));
    for (const auto& p : m.positions) box.extend(p);
  }
  EXPECT_NEAR(box.max().y(), scenes::kPersonTemplateHeight, 0.02);
  EXPECT_NEAR(box.min().y(), 0.0f, 1e-6);
  EXPECT_LT(box.sizes().x(), 2 * scenes::kPersonShoulderHalfWidth + 0.1f);
  EXPECT_LT(box.sizes().z(), 0.45f);
}

}  // namespace
}  // namespace futureloc::render
