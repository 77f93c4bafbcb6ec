#include "core/camera.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc {

PinholeCamera PinholeCamera::FromHorizontalFov(int width, int height, double horizontal_fov_deg) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = 0.5 * width / std::tan(0.5 * horizontal_fov_deg * M_PI / 180.0);
  camera.fy = camera.fx;
  camera.cx = 0.5 * width - 0.5;
  camera.cy = 0.5 * height - 0.5;
  return camera;
}

void PinholeCamera::Check(std::string_view source) const {
  if (width <= 0 || height <= 0)
    throw InputError(source, fmt::format("image size {}x{} is not positive", width, height));
  if (width > kMaxImageSide || height > kMaxImageSide)
    throw InputError(source, fmt::format("image size {}x{} exceeds the maximum side {}", width, height, kMaxImageSide));
  if (!std::isfinite(fx) || !std::isfinite(fy) || fx <= 0.0 || fy <= 0.0)
    throw InputError(source, fmt::format("focal lengths fx={} fy={} must be finite and positive", fx, fy));
  if (!std::isfinite(cx) || !std::isfinite(cy))
    throw InputError(source, fmt::format("principal point ({}, {}) is not finite", cx, cy));
  // A principal point far outside the image is almost always a unit error
  // (for example intrinsics of a 1280x960 camera given for a 640x480 image).
  if (cx < -0.5 * width || cx > 1.5 * width || cy < -0.5 * height || cy > 1.5 * height)
    throw InputError(source,
                     fmt::format("principal point ({}, {}) lies far outside the {}x{} image", cx, cy, width, height));
  const double fov = HorizontalFovDeg();
  if (fov < 1.0 || fov > 179.0)
    throw InputError(source,
                     fmt::format("horizontal field of view {:.3g} deg is impossible for a pinhole camera", fov));
}

double PinholeCamera::HorizontalFovDeg() const { return 2.0 * std::atan(0.5 * width / fx) * 180.0 / M_PI; }
double PinholeCamera::VerticalFovDeg() const { return 2.0 * std::atan(0.5 * height / fy) * 180.0 / M_PI; }

PinholeCamera PinholeCamera::Scaled(double factor) const {
  PinholeCamera scaled;
  scaled.width = static_cast<int>(std::lround(width * factor));
  scaled.height = static_cast<int>(std::lround(height * factor));
  scaled.fx = fx * factor;
  scaled.fy = fy * factor;
  // Pixel centres at integers: a pixel edge at -0.5 stays at -0.5.
  scaled.cx = (cx + 0.5) * factor - 0.5;
  scaled.cy = (cy + 0.5) * factor - 0.5;
  return scaled;
}

}  // namespace futureloc
