// Bad options and poses are refused with a clear error; a context that cannot
// be created says so; a camera inside geometry is not rendered as if it were fine.
#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/synthetic_scenes.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::render {
namespace {

TEST(RenderBadInput, ImpossibleRigsAreRefused) {
  // The constructor is what is tested; the object is meant to die at once.
  const auto refused = [](const RendererOptions& options) {
    EXPECT_THROW(StereoRenderer{options}, InputError);  // cppcheck-suppress unusedScopedObject
  };
  for (std::pair<int, int> size : {std::pair{0, 480}, {640, -1}, {20000, 480}, {640, 17000}}) {
    RendererOptions o = testing::SmallRig(size.first, size.second);
    refused(o);
  }
  RendererOptions o = testing::SmallRig();
  o.rig.horizontal_fov_deg = std::nan("");
  refused(o);
  o = testing::SmallRig();
  o.rig.baseline_m = 0.0;
  refused(o);
  o = testing::SmallRig();
  o.rig.baseline_m = -0.1;
  refused(o);
  o = testing::SmallRig();
  o.imaging.noise_sigma = -1.0;
  refused(o);
  o = testing::SmallRig();
  o.imaging.vignetting = 2.0;
  refused(o);
  o = testing::SmallRig();
  PinholeCamera camera = PinholeCamera::FromHorizontalFov(320, 240, 60);
  camera.fx = 0.0;
  o.rig.intrinsics = camera;
  refused(o);
}

TEST(RenderBadInput, NonFinitePosesAreRefused) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  StereoRenderer renderer(testing::SmallRig());
  renderer.SetScene(std::move(builder).Finish());
  Rigid3 pose = testing::CameraAt(0, 1.6, 0, 0, 0);
  pose.translation().x() = std::nan("");
  EXPECT_THROW(renderer.Render(pose), InputError);
  pose = testing::CameraAt(0, 1.6, 0, 0, 0);
  pose.linear() *= 1.5;  // not a rotation
  EXPECT_THROW(renderer.Render(pose), InputError);
  std::vector<PersonInstance> people(1);
  people[0].height_m = std::nanf("");
  EXPECT_THROW(renderer.Render(testing::CameraAt(0, 1.6, 0, 0, 0), people), InputError);
}

TEST(RenderBadInput, CameraInsideGeometryIsRefused) {
  auto builder = testing::FlatGroundBuilder(10.0f);
  testing::AddBoxObject(builder, scenes::PartLabel::kObstacle, {0, 0, 0}, {3, 3, 3});
  StereoRenderer renderer(testing::SmallRig());
  renderer.SetScene(std::move(builder).Finish());
  try {
    renderer.Render(testing::CameraAt(0, 1.5, 0, 30, 0));
    ADD_FAILURE() << "a camera inside a box was rendered";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inside geometry"), std::string::npos) << e.what();
  }
  // Just outside the box, looking at it, is fine.
  EXPECT_NO_THROW(renderer.Render(testing::CameraAt(0, 1.5, -3, 0, 0)));
}

TEST(RenderBadInput, CommandLineErrorsAreOneLine) {
  const auto dir = testing::ScratchDir();
  scenes::SaveScene(scenes::MakeScene("office", 1), dir / "office.glb");
  const std::string scene = (dir / "office.glb").string(), out = (dir / "out").string();
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> env;
    int exit_code;
  };
  const std::vector<Case> cases = {
      {{"render", "--scene", scene, "--at", "0,0", "--gl", "vulkan", "-o", out}, {}, 2},
      {{"render", "--scene", scene, "--at", "0,0", "--size", "0x480", "-o", out}, {}, 2},
      {{"render", "--scene", scene, "--at", "0", "-o", out}, {}, 2},
      {{"render", "--scene", scene, "--at", "nan,0", "-o", out}, {}, 2},
      {{"render", "--scene", scene, "--at", "500,500", "-o", out}, {}, 1},  // no ground there
      {{"render", "--scene", (dir / "missing.glb").string(), "--at", "0,0", "-o", out}, {}, 1},
      // A context that cannot be created: Mesa told to offer only OpenGL 3.0.
      {{"render", "--scene", scene, "--at", "0,0", "--gl", "osmesa", "-o", out}, {"MESA_GL_VERSION_OVERRIDE=3.0"}, 1},
      {{"render", "--scene", scene, "--at", "0,0", "--gl", "egl", "-o", out}, {"MESA_GL_VERSION_OVERRIDE=3.0"}, 1},
  };
  for (const Case& c : cases) {
    const auto result = testing::RunFutureloc(c.args, c.env);
    EXPECT_FALSE(result.signaled) << c.args[4];
    EXPECT_EQ(result.exit_code, c.exit_code) << c.args[4] << ": " << result.err;
    EXPECT_EQ(testing::Lines(result.err).size(), 1u) << result.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "left.png"));
}

}  // namespace
}  // namespace futureloc::render
