// Shared by the render tests: a renderer for small frames and guards.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.h"
#include "core/image.h"
#include "render/stereo_renderer.h"

namespace futureloc::testing {

inline render::RendererOptions SmallRig(int width = 320, int height = 240, double fov_deg = 90.0) {
  render::RendererOptions options;
  options.rig.width = width;
  options.rig.height = height;
  options.rig.horizontal_fov_deg = fov_deg;
  return options;
}

// A camera at (x, eye_height, z) with heading and pitch in degrees.
inline Rigid3 CameraAt(double x, double eye_height, double z, double yaw_deg, double pitch_deg, double roll_deg = 0.0) {
  return MakeRigid(WorldFromCameraRotation(DegToRad(yaw_deg), DegToRad(pitch_deg), DegToRad(roll_deg)),
                   Eigen::Vector3d(x, eye_height, z));
}

// Not blank: the standard deviation over the image is well above zero.
template <typename T>
void ExpectNotUniform(const Image<T>& image, double min_stddev, const char* what) {
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < image.size(); ++i) {
    const double v = static_cast<double>(image.data()[i]);
    sum += v;
    sum2 += v * v;
  }
  const double n = static_cast<double>(image.size());
  const double stddev = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
  EXPECT_GT(stddev, min_stddev) << what << " is (nearly) uniform";
}

}  // namespace futureloc::testing
