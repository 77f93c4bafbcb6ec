#include "core/geometry.h"

namespace futureloc {

Eigen::Matrix3d WorldFromCameraRotation(double yaw, double pitch, double roll) {
  // Build the camera axes in the world: forward f (z_cam), right r (x_cam),
  // down d (y_cam). With zero pitch and roll, f is the heading direction,
  // down is -Y, and right = down x forward (OpenCV: x = y cross z).
  const Eigen::Vector3d heading = HeadingDirection(yaw);
  const Eigen::Vector3d up(0.0, 1.0, 0.0);
  // Pitch down: rotate forward towards -Y.
  const Eigen::Vector3d forward = std::cos(pitch) * heading - std::sin(pitch) * up;
  const Eigen::Vector3d down0 = -(std::cos(pitch) * up + std::sin(pitch) * heading);
  const Eigen::Vector3d right0 = down0.cross(forward);
  // Roll about the optical axis: positive roll turns the image clockwise for
  // the wearer, i.e. the camera's right axis tips down.
  const Eigen::Vector3d right = std::cos(roll) * right0 + std::sin(roll) * down0;
  const Eigen::Vector3d down = std::cos(roll) * down0 - std::sin(roll) * right0;
  Eigen::Matrix3d world_from_camera;
  world_from_camera.col(0) = right;
  world_from_camera.col(1) = down;
  world_from_camera.col(2) = forward;
  return world_from_camera;
}

}  // namespace futureloc
