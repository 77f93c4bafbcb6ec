#include "tests/test_utility/box_world.h"

#include <algorithm>
#include <cmath>

#include "core/random.h"

namespace futureloc::testing {
namespace {

// Slab test; returns the entry distance or +inf.
double IntersectBox(const Box& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d(a)) < 1e-15) {
      if (o(a) < box.min(a) || o(a) > box.max(a)) return std::numeric_limits<double>::infinity();
      continue;
    }
    double t0 = (box.min(a) - o(a)) / d(a), t1 = (box.max(a) - o(a)) / d(a);
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::numeric_limits<double>::infinity();
  }
  return t_near;
}

uint32_t Hash(int64_t x, int64_t y, int64_t z) {
  uint64_t h = static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^ static_cast<uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL ^
               static_cast<uint64_t>(z) * 0x165667B19E3779F9ULL;
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ULL;
  h ^= h >> 32;
  return static_cast<uint32_t>(h);
}

// Trilinear value noise in [0, 1].
double ValueNoise(const Eigen::Vector3d& p) {
  const Eigen::Vector3d f = p.array().floor();
  const Eigen::Vector3d t = p - f;
  const auto ix = static_cast<int64_t>(f.x()), iy = static_cast<int64_t>(f.y()), iz = static_cast<int64_t>(f.z());
  double value = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? t.x() : 1 - t.x()) * (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
    value += w * (Hash(ix + dx, iy + dy, iz + dz) & 0xFFFF) / 65535.0;
  }
  return value;
}

}  // namespace

double BoxWorld::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, int* hit_box) const {
  double best = std::numeric_limits<double>::infinity();
  int best_box = -2;
  if (ground && direction.y() < -1e-12 && origin.y() > 0.0) {
    best = -origin.y() / direction.y();
    best_box = -1;
  }
  for (size_t b = 0; b < boxes.size(); ++b) {
    const double t = IntersectBox(boxes[b], origin, direction);
    if (t < best) {
      best = t;
      best_box = static_cast<int>(b);
    }
  }
  if (hit_box) *hit_box = best_box;
  return best;
}

DepthImage BoxWorld::RenderDepth(const PinholeCamera& camera, const Rigid3& world_from_camera) const {
  DepthImage depth(camera.width, camera.height, 1, 0.0f);
  const Eigen::Vector3d origin = world_from_camera.translation();
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray_camera = camera.Unproject(u, v, 1.0);  // z = 1
      const Eigen::Vector3d direction = (world_from_camera.linear() * ray_camera).normalized();
      const double t = Cast(origin, direction);
      if (std::isfinite(t)) depth.at(u, v) = static_cast<float>(t / ray_camera.norm());  // along the optical axis
    }
  return depth;
}

ImageRgb8 BoxWorld::RenderTexture(const PinholeCamera& camera, const Rigid3& world_from_camera) const {
  ImageRgb8 image(camera.width, camera.height, 3, 0);
  const Eigen::Vector3d origin = world_from_camera.translation();
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d direction = (world_from_camera.linear() * camera.Unproject(u, v, 1.0)).normalized();
      int hit = -2;
      const double t = Cast(origin, direction, &hit);
      double value = 0.55;  // sky
      if (std::isfinite(t)) {
        const Eigen::Vector3d p = origin + t * direction;
        value = 0.6 * ValueNoise(p * 12.0) + 0.4 * ValueNoise(p * 3.0);
        if (hit >= 0) value = 0.15 + 0.8 * value;
      }
      const auto g = static_cast<uint8_t>(std::clamp(value * 255.0, 0.0, 255.0));
      image.at(u, v, 0) = g;
      image.at(u, v, 1) = g;
      image.at(u, v, 2) = static_cast<uint8_t>(std::clamp(value * 230.0 + 20.0, 0.0, 255.0));
    }
  return image;
}

double BoxWorld::FirstHitHeight(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double stop_short) const {
  const Eigen::Vector3d segment = to - from;
  const double length = segment.norm();
  const Eigen::Vector3d direction = segment / length;
  double best = length - stop_short;
  bool hit = false;
  for (const Box& box : boxes) {
    const double t = IntersectBox(box, from, direction);
    if (t < best) {
      best = t;
      hit = true;
    }
  }
  return hit ? (from + best * direction).y() : -1.0;
}

Rigid3 CameraPose(const Eigen::Vector3d& eye, double yaw, double pitch, double roll) {
  return MakeRigid(WorldFromCameraRotation(yaw, pitch, roll), eye);
}

BoxWorld RandomBoxWorld(uint64_t seed, int count) {
  Rng rng = Rng::Derive(seed, "box_world");
  BoxWorld world;
  for (int i = 0; i < count; ++i) {
    const double distance = rng.Uniform(2.0, 18.0), angle = rng.Uniform(-1.2, 1.2);
    const double cx = distance * std::sin(angle), cz = distance * std::cos(angle);
    const double wx = rng.Uniform(0.3, 3.0), wz = rng.Uniform(0.3, 3.0), h = rng.Uniform(0.3, 2.5);
    world.boxes.push_back({Eigen::Vector3d(cx - wx / 2, 0.0, cz - wz / 2), Eigen::Vector3d(cx + wx / 2, h, cz + wz / 2)});
  }
  return world;
}

}  // namespace futureloc::testing

namespace futureloc::testing {

Eigen::VectorXd SyntheticWalk(uint64_t seed, int points, double rate_hz) {
  Rng rng = Rng::Derive(seed, "walk");
  const double dt = 1.0 / rate_hz;
  double speed_preferred = rng.Uniform(0.9, 1.5);
  double heading = rng.Normal(0.0, 0.15);  // radians from the gaze; + turns left (+x)
  double turn_rate = rng.Normal(0.0, 0.08);
  double pause_left = rng.Bernoulli(0.15) ? rng.Uniform(1.0, 4.0) : 0.0;
  Eigen::VectorXd walk(2 * points);
  Eigen::Vector2d position(0.0, 0.0);
  // Integrate at 10x the output rate for smooth paths.
  const int sub = 10;
  int out = 0;
  double speed = speed_preferred;
  for (int step = 1; step <= points * sub; ++step) {
    const double h = dt / sub;
    if (rng.Bernoulli(h / 4.0)) turn_rate = rng.Normal(0.0, 0.15);  // a new turn every ~4 s
    if (pause_left > 0.0) {
      pause_left -= h;
      speed = std::max(0.0, speed - 2.0 * h);
    } else {
      speed = std::min(speed_preferred, speed + 1.0 * h);
    }
    heading += turn_rate * h;
    position += speed * h * Eigen::Vector2d(std::sin(heading), std::cos(heading));
    if (step % sub == 0) {
      walk(2 * out) = position.x();
      walk(2 * out + 1) = position.y();
      ++out;
    }
  }
  return walk;
}

Eigen::VectorXd WalkThrough(const std::vector<Eigen::Vector2d>& waypoints, double speed, int points, double rate_hz) {
  Eigen::VectorXd walk(2 * points);
  std::vector<Eigen::Vector2d> path = {Eigen::Vector2d::Zero()};
  path.insert(path.end(), waypoints.begin(), waypoints.end());
  for (int i = 0; i < points; ++i) {
    double travelled = speed * (i + 1) / rate_hz;
    Eigen::Vector2d p = path.back();
    for (size_t s = 1; s < path.size(); ++s) {
      const double length = (path[s] - path[s - 1]).norm();
      if (travelled <= length) {
        p = path[s - 1] + (path[s] - path[s - 1]) * (travelled / length);
        break;
      }
      travelled -= length;
    }
    walk(2 * i) = p.x();
    walk(2 * i + 1) = p.y();
  }
  return walk;
}

}  // namespace futureloc::testing
