// A world of axis-aligned boxes on the ground plane y = 0, ray-cast exactly:
// depth images, textured stereo pairs and walked trajectories with known
// answers, for the predictor's tests and benchmarks (which must not depend
// on scenes/ or render/).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"

namespace futureloc::testing {

struct Box {
  Eigen::Vector3d min, max;  // world, Y up
};

struct BoxWorld {
  std::vector<Box> boxes;
  bool ground = true;  // the plane y = 0, infinite

  // Distance along the unit ray to the first surface, or +inf. `hit_box`
  // gets the box index, -1 for the ground.
  double Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, int* hit_box = nullptr) const;

  // Depth along the optical axis (0 where the ray meets nothing).
  DepthImage RenderDepth(const PinholeCamera& camera, const Rigid3& world_from_camera) const;
  // A textured image: value noise of the hit point's world coordinates, so
  // both views of a stereo pair see the same surface texture.
  ImageRgb8 RenderTexture(const PinholeCamera& camera, const Rigid3& world_from_camera) const;
  // Height of the first surface on the segment from `from` to `to` (world),
  // stopping `stop_short` before `to`; negative when the segment is clear.
  double FirstHitHeight(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double stop_short = 0.02) const;
};

// A camera pose: eye at (x, eye_height, z) with the given yaw, pitch and roll
// (core/geometry.h conventions), radians.
Rigid3 CameraPose(const Eigen::Vector3d& eye, double yaw, double pitch, double roll);

// Random boxes for training sets: `count` boxes with centres 2 to 18 m from
// the origin in front (z > 0), widths 0.3 to 3 m, heights 0.3 to 2.5 m.
BoxWorld RandomBoxWorld(uint64_t seed, int count);

}  // namespace futureloc::testing

namespace futureloc::testing {

// A walked future in the ego frame: F points at `rate_hz`, starting at the
// feet and heading near the gaze, with a preferred speed, smooth turns and
// sometimes a pause, as x_1 z_1 ... x_F z_F.
Eigen::VectorXd SyntheticWalk(uint64_t seed, int points, double rate_hz);

// The path through waypoints (ego x, z, starting at the origin) walked at
// `speed`, sampled at rate_hz; stays at the last waypoint once reached.
Eigen::VectorXd WalkThrough(const std::vector<Eigen::Vector2d>& waypoints, double speed, int points, double rate_hz);

}  // namespace futureloc::testing
