// Golden images: a few small renders committed under tests/render/golden/
// and compared with thresholds, so that CI catches a change in what the
// renderer draws. After an intended change, refresh them with
//   FUTURELOC_UPDATE_GOLDENS=1 ctest --test-dir build -R render/golden
// and review the PNG diff in the commit.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "core/image_io.h"
#include "render/visualize.h"
#include "scenes/families.h"
#include "tests/test_utility/render_helpers.h"

namespace futureloc::render {
namespace {

struct GoldenCase {
  std::string name, family;
  uint64_t seed;
  double x, z, yaw, pitch;
  bool person;
};

std::filesystem::path GoldenDir() {
  const char* source = std::getenv("FUTURELOC_SOURCE_DIR");
  return std::filesystem::path(source ? source : ".") / "tests" / "render" / "golden";
}

// Thresholds: mean absolute difference per channel, and the share of
// channels off by more than 24 levels (room for another CPU's rounding in
// llvmpipe, not for a change of what is drawn).
constexpr double kMaxMeanDifference = 1.5;
constexpr double kMaxLargeDifferenceShare = 0.005;

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesTheCommittedImage) {
  const GoldenCase& c = GetParam();
  StereoRenderer renderer(testing::SmallRig(160, 120));
  renderer.SetScene(scenes::MakeScene(c.family, c.seed));
  std::vector<PersonInstance> people;
  if (c.person) {
    people.resize(1);
    people[0].world_from_person =
        MakeRigid(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                  Eigen::Vector3d(c.x + 4.0 * std::sin(DegToRad(c.yaw)), 0.0, c.z + 4.0 * std::cos(DegToRad(c.yaw))));
  }
  const StereoFrame frame = renderer.Render(testing::CameraAt(c.x, 1.65, c.z, c.yaw, c.pitch), people);
  // Left colour on top, depth below: one picture per case.
  Image<uint8_t> picture(160, 240, 3);
  const Image<uint8_t> depth = ColorizeDepth(frame.left_depth, 30.0f);
  std::copy(frame.left.data(), frame.left.data() + frame.left.size(), picture.data());
  std::copy(depth.data(), depth.data() + depth.size(), picture.data() + frame.left.size());
  const auto path = GoldenDir() / (c.name + ".png");
  if (std::getenv("FUTURELOC_UPDATE_GOLDENS")) {
    WritePng(path, picture);
    GTEST_SKIP() << "updated " << path;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << "missing golden " << path;
  const Image<uint8_t> golden = ReadPngRgb8(path);
  ASSERT_EQ(golden.width(), picture.width());
  ASSERT_EQ(golden.height(), picture.height());
  double sum = 0.0;
  size_t large = 0;
  for (size_t i = 0; i < picture.size(); ++i) {
    const int d = std::abs(static_cast<int>(picture.data()[i]) - static_cast<int>(golden.data()[i]));
    sum += d;
    large += d > 24;
  }
  EXPECT_LT(sum / picture.size(), kMaxMeanDifference) << c.name;
  EXPECT_LT(static_cast<double>(large) / picture.size(), kMaxLargeDifferenceShare) << c.name;
  testing::ExpectNotUniform(frame.left, 10.0, c.name.c_str());
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden,
                         ::testing::Values(GoldenCase{"mall_corridor", "mall", 1, -20, 0, 90, 10, true},
                                           GoldenCase{"street_sidewalk", "street", 3, 10, 6.5, 90, 12, false},
                                           GoldenCase{"park_path", "park", 2, 0, -26, 0, 8, true},
                                           GoldenCase{"grocery_aisle", "grocery", 1, -3.7, -6, 0, 15, false}),
                         [](const auto& test) { return test.param.name; });

}  // namespace
}  // namespace futureloc::render
