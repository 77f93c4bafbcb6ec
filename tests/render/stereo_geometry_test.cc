// The rendered pair is a rectified stereo pair with the configured baseline:
// OpenCV's StereoSGBM disparity agrees with f * B / Z from the exact depth.
// The thresholds are checked to fail for a wrong baseline and for a pair
// that is two rows out of rectification.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/opencv_bridge.h"
#include "scenes/families.h"
#include "tests/test_utility/render_helpers.h"

namespace futureloc::render {
namespace {

struct DisparityAgreement {
  double median_error = 0.0;    // pixels
  double bad_pixel_rate = 0.0;  // |error| > 1 px among compared pixels
  size_t compared = 0;
};

cv::Mat Sgbm(const ImageRgb8& left, const ImageRgb8& right, int row_shift = 0) {
  cv::Mat l, r;
  cv::cvtColor(AsMat(left), l, cv::COLOR_RGB2GRAY);
  cv::cvtColor(AsMat(right), r, cv::COLOR_RGB2GRAY);
  if (row_shift != 0) {
    const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 0, 0, 1, row_shift);
    cv::warpAffine(r, r, shift, r.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  }
  auto sgbm = cv::StereoSGBM::create(0, 96, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disparity16;
  sgbm->compute(l, r, disparity16);
  cv::Mat disparity;
  disparity16.convertTo(disparity, CV_32F, 1.0 / 16.0);
  return disparity;
}

DisparityAgreement Compare(const cv::Mat& disparity, const StereoFrame& frame, double baseline) {
  std::vector<double> errors;
  const double fb = frame.camera.fx * baseline;
  for (int v = 0; v < disparity.rows; ++v)
    for (int u = 100; u < disparity.cols; ++u) {  // the left band has no match in the right image
      const float d = disparity.at<float>(v, u);
      const float z = frame.left_depth.at(u, v);
      if (d <= 0.0f || z <= 0.0f) continue;
      errors.push_back(d - fb / z);
    }
  DisparityAgreement a;
  a.compared = errors.size();
  if (errors.empty()) return a;
  std::vector<double> magnitudes;
  for (double e : errors) magnitudes.push_back(std::abs(e));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + magnitudes.size() / 2, magnitudes.end());
  a.median_error = magnitudes[magnitudes.size() / 2];
  a.bad_pixel_rate =
      static_cast<double>(std::count_if(magnitudes.begin(), magnitudes.end(), [](double m) { return m > 1.0; })) /
      magnitudes.size();
  return a;
}

// The thresholds: a rectified pair with the right baseline must do better.
constexpr double kMaxMedianError = 0.35;  // pixels
constexpr double kMaxBadPixelRate = 0.20;

TEST(StereoGeometry, SgbmAgreesWithExactDepth) {
  for (const char* family : {"grocery", "street"}) {
    const scenes::Scene scene = scenes::MakeScene(family, 4);
    StereoRenderer renderer(testing::SmallRig(640, 480));
    renderer.SetScene(scene);
    const Rigid3 pose = std::string(family) == "grocery" ? testing::CameraAt(-3.7, 1.65, -6, 0, 12)
                                                         : testing::CameraAt(0, 1.65, 6.5, 90, 12);
    const StereoFrame frame = renderer.Render(pose);
    const cv::Mat disparity = Sgbm(frame.left, frame.right);
    const DisparityAgreement right = Compare(disparity, frame, frame.baseline_m);
    ::testing::Test::RecordProperty(std::string(family) + "_median_px", std::to_string(right.median_error));
    ::testing::Test::RecordProperty(std::string(family) + "_bad_rate", std::to_string(right.bad_pixel_rate));
    std::printf("%s: SGBM vs f*B/Z over %zu pixels: median |error| %.3f px, bad (>1 px) %.1f%%\n", family,
                right.compared, right.median_error, 100.0 * right.bad_pixel_rate);
    EXPECT_GT(right.compared, 100000u) << family;
    EXPECT_LT(right.median_error, kMaxMedianError) << family;
    EXPECT_LT(right.bad_pixel_rate, kMaxBadPixelRate) << family;

    // The same thresholds reject a baseline 20% off and a pair 2 rows out of rectification.
    const DisparityAgreement wrong_baseline = Compare(disparity, frame, 1.2 * frame.baseline_m);
    EXPECT_TRUE(wrong_baseline.median_error > kMaxMedianError || wrong_baseline.bad_pixel_rate > kMaxBadPixelRate)
        << family << ": a 20% baseline error would pass";
    const DisparityAgreement unrectified = Compare(Sgbm(frame.left, frame.right, 2), frame, frame.baseline_m);
    EXPECT_TRUE(unrectified.median_error > kMaxMedianError || unrectified.bad_pixel_rate > kMaxBadPixelRate)
        << family << ": a 2-row rectification error would pass (median " << unrectified.median_error << ", bad "
        << unrectified.bad_pixel_rate << ")";
  }
}

}  // namespace
}  // namespace futureloc::render
