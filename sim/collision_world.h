// The Bullet collision world of a scene: the static triangles in a BVH (the
// ground apart from everything else), people as capsules, and the queries
// sim/ and eval/ need: is a standing person here free of obstacles, and what
// does a ray from the eye hit first.
//
// Everything that enters is checked first: Bullet's asserts are compiled out
// in release builds, so NaN poses or degenerate triangles would otherwise pass
// silently (docs/reliability.md).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

#include "scenes/scene.h"

namespace futureloc::sim {

struct RayHit {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
  double fraction = 0.0;    // along the segment, in [0, 1]
  uint32_t label_code = 0;  // scenes::EncodeLabel of what was hit
};

// A person in the world: a vertical capsule standing on `feet`.
struct AgentCapsule {
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();
  double radius = 0.25;
  double height = 1.75;
  uint32_t instance_id = scenes::kAgentInstanceBase;
};

class CollisionWorld {
 public:
  // Builds the world; degenerate triangles are skipped. Throws InputError for
  // an invalid scene.
  explicit CollisionWorld(const scenes::Scene& scene);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // True when a vertical capsule of `radius`, spanning from `step_height`
  // above `feet` to `height` above it, touches no static obstacle (the ground
  // is ignored; so is anything below the step height, such as a kerb).
  bool CapsuleFree(const Eigen::Vector3d& feet, double radius, double height, double step_height = 0.2) const;

  // The first thing the segment from `from` to `to` hits: static geometry
  // (ground included) and the agents set with SetAgents. Throws InputError
  // for non-finite points.
  std::optional<RayHit> CastRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // Replaces the dynamic agents (people at this instant).
  void SetAgents(const std::vector<AgentCapsule>& agents);

  size_t static_triangles() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace futureloc::sim
