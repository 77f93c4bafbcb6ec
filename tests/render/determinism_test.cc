// The same scene, pose and options give byte-identical images: twice in one
// renderer, in a new renderer, with 1 or 2 llvmpipe threads (LP_NUM_THREADS),
// and on both backends. Sensor noise repeats for the same seed and frame.
#include <gtest/gtest.h>

#include "core/file_io.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::render {
namespace {

void ExpectSameFrame(const StereoFrame& a, const StereoFrame& b) {
  EXPECT_TRUE(a.left == b.left);
  EXPECT_TRUE(a.right == b.right);
  EXPECT_TRUE(a.left_depth == b.left_depth);
  EXPECT_TRUE(a.left_labels == b.left_labels);
}

TEST(Determinism, SamePoseSameBytes) {
  const scenes::Scene scene = scenes::MakeScene("office", 2);
  const Rigid3 pose = testing::CameraAt(-8, 1.7, 0, 90, 10);
  std::vector<PersonInstance> people(1);
  people[0].world_from_person = MakeRigid(Eigen::Matrix3d::Identity(), Eigen::Vector3d(-4, 0, 0.5));
  StereoRenderer renderer(testing::SmallRig());
  renderer.SetScene(scene);
  const StereoFrame first = renderer.Render(pose, people);
  ExpectSameFrame(first, renderer.Render(pose, people));
  StereoRenderer another(testing::SmallRig());
  another.SetScene(scene);
  ExpectSameFrame(first, another.Render(pose, people));
  testing::ExpectNotUniform(first.left, 10.0, "left image");
  // A different pose gives a different image.
  EXPECT_FALSE(first.left == renderer.Render(testing::CameraAt(-8, 1.7, 0, 80, 10), people).left);
}

TEST(Determinism, NoiseRepeatsForTheSameSeedAndFrame) {
  const scenes::Scene scene = scenes::MakeScene("campus", 1);
  RendererOptions options = testing::SmallRig();
  options.imaging.noise_sigma = 3.0;
  options.imaging.noise_seed = 9;
  StereoRenderer renderer(options);
  renderer.SetScene(scene);
  const Rigid3 pose = testing::CameraAt(0, 1.6, -20, 0, 8);
  const StereoFrame a = renderer.Render(pose, {}, 4);
  EXPECT_TRUE(a.left == renderer.Render(pose, {}, 4).left);
  EXPECT_FALSE(a.left == renderer.Render(pose, {}, 5).left) << "noise must change from frame to frame";
  options.imaging.noise_seed = 10;
  StereoRenderer other_seed(options);
  other_seed.SetScene(scene);
  EXPECT_FALSE(a.left == other_seed.Render(pose, {}, 4).left);
  // Noise does not touch depth or labels.
  EXPECT_TRUE(a.left_depth == other_seed.Render(pose, {}, 4).left_depth);
}

TEST(Determinism, ThreadCountAndBackendDoNotChangeTheBytes) {
  const auto dir = testing::ScratchDir();
  scenes::SaveScene(scenes::MakeScene("street", 5), dir / "street.glb");
  const auto render = [&](const std::string& name, const std::string& gl, const std::string& threads) {
    const auto result = testing::RunFutureloc({"-q",       "render",  "--scene", (dir / "street.glb").string(),
                                               "--at",     "0,6.5",   "--yaw",   "90",
                                               "--pitch",  "10",      "--size",  "320x240",
                                               "--noise",  "2",       "--gl",    gl,
                                               "--person", "6,6,270", "-o",      (dir / name).string()},
                                              {"LP_NUM_THREADS=" + threads});
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return ReadFileBytes(dir / name / "left.png", size_t{1} << 30) +
           ReadFileBytes(dir / name / "depth.npy", size_t{1} << 30) +
           ReadFileBytes(dir / name / "labels.npy", size_t{1} << 30);
  };
  const std::string one_thread = render("t1", "osmesa", "1");
  EXPECT_EQ(one_thread, render("t2", "osmesa", "2")) << "LP_NUM_THREADS=2 changed the images";
  if (GlBackendCompiled(GlBackend::kEgl)) {
    EXPECT_EQ(one_thread, render("egl", "egl", "1")) << "EGL differs from OSMesa";
  }
}

}  // namespace
}  // namespace futureloc::render
