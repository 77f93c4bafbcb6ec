#include "predictor/ego_frame.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::predictor {

EgoFrame EgoFrame::FromGroundPlane(const GroundPlaneModel& plane) {
  const Eigen::Vector3d& up = plane.normal_camera;
  if (!up.allFinite() || std::abs(up.norm() - 1.0) > 1e-6 || !std::isfinite(plane.eye_height) || plane.eye_height <= 0.0)
    throw InputError("ground plane", fmt::format("normal ({}, {}, {}) and eye height {} do not define a ground below "
                                                 "the camera", up.x(), up.y(), up.z(), plane.eye_height));
  // Z: the optical axis projected on the ground. When the camera looks
  // straight down that projection vanishes; the image's up direction (-y)
  // projected on the ground is then the forward direction.
  const Eigen::Vector3d optical_axis(0.0, 0.0, 1.0);
  Eigen::Vector3d forward = optical_axis - optical_axis.dot(up) * up;
  if (forward.norm() < 1e-6) {
    const Eigen::Vector3d image_up(0.0, -1.0, 0.0);
    forward = image_up - image_up.dot(up) * up;
  }
  forward.normalize();
  const Eigen::Vector3d left = up.cross(forward);  // X = Y x Z
  EgoFrame frame;
  frame.camera_from_ego.linear().col(0) = left;
  frame.camera_from_ego.linear().col(1) = up;
  frame.camera_from_ego.linear().col(2) = forward;
  frame.camera_from_ego.translation() = -plane.eye_height * up;  // the feet, below the eye
  frame.eye_height = plane.eye_height;
  // The optical axis has height component up.z: looking down makes it negative.
  frame.pitch = std::asin(std::clamp(-up.z(), -1.0, 1.0));
  // The image x axis has height component up.x; tipped down is negative.
  frame.roll = std::atan2(-up.x(), -up.y());
  return frame;
}

GroundPlaneModel EgoFrame::Plane() const {
  GroundPlaneModel plane;
  plane.normal_camera = camera_from_ego.linear().col(1);
  plane.eye_height = eye_height;
  return plane;
}

}  // namespace futureloc::predictor
