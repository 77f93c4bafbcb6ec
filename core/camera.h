// Pinhole intrinsics in OpenCV's convention: pixel (u, v) = (fx x/z + cx,
// fy y/z + cy) for a camera-frame point (x, y, z); pixel centres are at
// integer coordinates, the image spans [-0.5, width - 0.5).
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace futureloc {

struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;

  // Square pixels, principal point at the centre, horizontal field of view in degrees.
  static PinholeCamera FromHorizontalFov(int width, int height, double horizontal_fov_deg);

  // Throws InputError("<source>: ...") when sizes are not positive or larger
  // than kMaxImageSide, or focal lengths / principal point are not finite or
  // not positive.
  void Check(std::string_view source = "intrinsics") const;

  double HorizontalFovDeg() const;
  double VerticalFovDeg() const;

  Eigen::Vector2d Project(const Eigen::Vector3d& point_camera) const {
    return {fx * point_camera.x() / point_camera.z() + cx, fy * point_camera.y() / point_camera.z() + cy};
  }
  // The camera-frame point at pixel (u, v) whose depth along the optical axis is `depth`.
  Eigen::Vector3d Unproject(double u, double v, double depth) const {
    return {(u - cx) / fx * depth, (v - cy) / fy * depth, depth};
  }
  bool InImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width - 0.5 && pixel.y() < height - 0.5;
  }
  // The same camera for an image scaled by `factor` (e.g. 0.5 for a half-size pyramid level).
  PinholeCamera Scaled(double factor) const;

  bool operator==(const PinholeCamera&) const = default;
};

// Largest image side futureloc accepts anywhere (images, renders, intrinsics).
inline constexpr int kMaxImageSide = 16384;

}  // namespace futureloc
