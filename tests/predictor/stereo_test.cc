// Both matchers on a synthetic rectified pair with exact depth: a textured
// ray-cast box world seen by two cameras 0.1 m apart.
#include "predictor/stereo.h"

#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/geometry.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::predictor {
namespace {

constexpr double kBaseline = 0.1;

struct Pair {
  PinholeCamera camera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);
  ImageRgb8 left, right;
  DepthImage depth;
};

Pair MakePair(uint64_t seed) {
  Pair pair;
  const testing::BoxWorld world = testing::RandomBoxWorld(seed, 10);
  const Rigid3 world_from_left = testing::CameraPose(Eigen::Vector3d(0.0, 1.6, 0.0), 0.0, DegToRad(15.0), 0.0);
  Rigid3 world_from_right = world_from_left;
  world_from_right.translation() += world_from_left.linear() * Eigen::Vector3d(kBaseline, 0.0, 0.0);
  pair.left = world.RenderTexture(pair.camera, world_from_left);
  pair.right = world.RenderTexture(pair.camera, world_from_right);
  pair.depth = world.RenderDepth(pair.camera, world_from_left);
  return pair;
}

struct Score {
  double density = 0.0;        // valid estimates over pixels with a true disparity in range
  double median_error = 0.0;   // pixels
  double bad_rate = 0.0;       // |error| > 1 px, over valid estimates
  double median_relative_depth_error = 0.0;
};

Score Evaluate(const Pair& pair, const Image<float>& disparity, int max_disparity) {
  std::vector<double> errors, relative;
  int in_range = 0, bad = 0;
  const double fb = pair.camera.fx * kBaseline;
  const DepthImage estimated = DisparityToDepth(disparity, pair.camera.fx, kBaseline);
  for (int y = 0; y < pair.depth.height(); ++y)
    for (int x = max_disparity; x < pair.depth.width(); ++x) {  // the left band has no match in the right image
      const float z = pair.depth.at(x, y);
      if (z <= 0.0f) continue;
      const double truth = fb / z;
      if (truth >= max_disparity - 1 || truth < 1.0) continue;
      ++in_range;
      const float d = disparity.at(x, y);
      if (d <= 0.0f) continue;
      const double e = std::abs(d - truth);
      errors.push_back(e);
      relative.push_back(std::abs(estimated.at(x, y) - z) / z);
      if (e > 1.0) ++bad;
    }
  Score s;
  if (errors.empty()) return s;
  s.density = static_cast<double>(errors.size()) / in_range;
  std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(errors.size() / 2), errors.end());
  s.median_error = errors[errors.size() / 2];
  std::nth_element(relative.begin(), relative.begin() + static_cast<std::ptrdiff_t>(relative.size() / 2), relative.end());
  s.median_relative_depth_error = relative[relative.size() / 2];
  s.bad_rate = static_cast<double>(bad) / static_cast<double>(errors.size());
  return s;
}

class StereoMatchers : public ::testing::TestWithParam<StereoMatcher> {};

TEST_P(StereoMatchers, RecoverTheDepthOfASyntheticTexturedPair) {
  StereoOptions options;
  options.matcher = GetParam();
  for (uint64_t seed : {11, 12}) {
    const Pair pair = MakePair(seed);
    const Image<float> disparity = ComputeDisparity(pair.left, pair.right, options);
    ASSERT_EQ(disparity.width(), 640);
    const Score s = Evaluate(pair, disparity, 96);
    std::printf("%s seed %d: density %.3f, median error %.3f px, bad (>1 px) %.3f, median relative depth error %.4f\n",
                std::string(StereoMatcherName(GetParam())).c_str(), static_cast<int>(seed), s.density,
                s.median_error, s.bad_rate, s.median_relative_depth_error);
    EXPECT_GT(s.density, 0.75);
    EXPECT_LT(s.median_error, 0.35);
    EXPECT_LT(s.bad_rate, 0.08);
    EXPECT_LT(s.median_relative_depth_error, 0.03);
  }
}

// A wrong baseline or an unrectified pair must show: shift the right image
// vertically by 3 rows and the matchers lose the scene.
TEST_P(StereoMatchers, AnUnrectifiedPairFails) {
  StereoOptions options;
  options.matcher = GetParam();
  const Pair pair = MakePair(11);
  ImageRgb8 shifted = pair.right;
  for (int y = 0; y < shifted.height(); ++y)
    for (int x = 0; x < shifted.width(); ++x)
      for (int c = 0; c < 3; ++c) shifted.at(x, y, c) = pair.right.at(x, std::min(y + 3, shifted.height() - 1), c);
  const Score s = Evaluate(pair, ComputeDisparity(pair.left, shifted, options), 96);
  EXPECT_TRUE(s.density < 0.75 || s.bad_rate > 0.08 || s.median_error > 0.35)
      << s.density << " " << s.bad_rate << " " << s.median_error;
}

INSTANTIATE_TEST_SUITE_P(Both, StereoMatchers, ::testing::Values(StereoMatcher::kSgbm, StereoMatcher::kDp),
                         [](const auto& info) { return std::string(StereoMatcherName(info.param)); });

TEST(Stereo, RejectsMismatchedPairsAndOptions) {
  StereoOptions options;
  EXPECT_THROW(ComputeDisparity(ImageRgb8(640, 480, 3), ImageRgb8(320, 240, 3), options), InputError);
  EXPECT_THROW(ComputeDisparity(ImageRgb8(), ImageRgb8(), options), InputError);
  EXPECT_THROW(ComputeDisparity(ImageRgb8(64, 48, 3), ImageRgb8(64, 48, 3), options), InputError);  // too small
  options.sgbm.num_disparities = 50;
  EXPECT_THROW(ComputeDisparity(ImageRgb8(640, 480, 3), ImageRgb8(640, 480, 3), options), InputError);
  options.matcher = StereoMatcher::kDp;
  options.dp.levels = 9;
  EXPECT_THROW(ComputeDisparity(ImageRgb8(640, 480, 3), ImageRgb8(640, 480, 3), options), InputError);
  EXPECT_THROW(DisparityToDepth(Image<float>(4, 4, 1, 1.0f), 320.0, 0.0), InputError);
  EXPECT_EQ(ParseStereoMatcher("dp"), StereoMatcher::kDp);
  EXPECT_FALSE(ParseStereoMatcher("bm").has_value());
}

TEST(Stereo, DisparityToDepthIsFBOverD) {
  Image<float> disparity(3, 1, 1, 0.0f);
  disparity.at(0, 0) = 32.0f;
  disparity.at(1, 0) = 0.0f;
  disparity.at(2, 0) = NAN;
  const DepthImage depth = DisparityToDepth(disparity, 320.0, 0.1);
  EXPECT_FLOAT_EQ(depth.at(0, 0), 1.0f);
  EXPECT_EQ(depth.at(1, 0), 0.0f);
  EXPECT_EQ(depth.at(2, 0), 0.0f);
}

}  // namespace
}  // namespace futureloc::predictor
