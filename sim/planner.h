// Planning a person's ground path with OMPL (R^2), checked against the
// walkable map and Bullet.
//
// Strict about outcomes: only an exact solution is a path. Invalid start or
// goal, unreachable goals, timeouts, approximate solutions and paths that fail
// the final Bullet re-check come back as a status with a reason, never as a
// path. Runs repeat: each query draws from its own seed, terminates on an
// iteration budget (the wall-clock limit is only a safety net), and is
// simplified and smoothed with futureloc's RNG (OMPL's PathSimplifier draws
// from a private one). PRM* builds its roadmap in a second thread against the
// clock, so its paths do not repeat; RRTConnect (the default) and RRT* do.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/collision_world.h"
#include "sim/walkable_map.h"

namespace futureloc::sim {

// kPrmStar builds its roadmap in a second thread against the clock, so its
// paths do not repeat; kLazyPrmStar (lazy collision checking, in the calling
// thread) is the repeatable PRM*.
enum class PlannerKind { kRrtConnect, kRrtStar, kPrmStar, kLazyPrmStar };
std::string_view PlannerName(PlannerKind kind);
std::optional<PlannerKind> ParsePlanner(std::string_view name);

enum class PlanStatus {
  kSolved,
  kInvalidStart,  // the start is off walkable ground or inside an obstacle
  kInvalidGoal,
  kUnreachable,         // start and goal lie in different walkable regions
  kTimeout,             // no exact solution within the budget
  kApproximate,         // OMPL found only an approximate solution: a failure
  kVerificationFailed,  // the final Bullet re-check found a collision
};
std::string_view PlanStatusName(PlanStatus status);

struct PlanOptions {
  PlannerKind planner = PlannerKind::kRrtConnect;
  int max_iterations = 100000;       // the budget that decides termination (repeatable)
  int optimize_iterations = 300;     // RRT*: iterations spent improving after the first solution
  double time_limit_s = 5.0;         // safety net only
  double check_resolution_m = 0.05;  // motion validation step
  double range_m = 3.0;              // RRT extension length
  bool simplify = true;              // shortcut with futureloc's RNG
  bool smooth = true;                // corner cutting, each cut checked
  uint64_t seed = 0;

  void Check() const;  // throws InputError("plan options: ...")
};

struct PlanResult {
  PlanStatus status = PlanStatus::kTimeout;
  std::string message;                // why, when not solved
  std::vector<Eigen::Vector2d> path;  // ground points (x, z), start to goal; empty unless solved
  // The layer of each path point (Plan with MapPoints): a portal's point is
  // its way in, the next point already the layer beyond.
  std::vector<int> layers;
  double length_m = 0.0;
  double seconds = 0.0;
  size_t validity_checks = 0;
  bool solved() const { return status == PlanStatus::kSolved; }
};

// Must run before any OMPL random generator exists (ompl::RNG::setSeed works
// only then); the Planner calls it. Also routes OMPL's messages to futureloc's log.
void InitializeOmpl(uint64_t seed = 0);

class Planner {
 public:
  Planner(const WalkableMap& map, const CollisionWorld& world);
  ~Planner();
  // On the map's layer 0.
  PlanResult Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, const PlanOptions& options) const;
  // Across layers (docs/sim.md, "Several storeys"): within one layer's
  // component as above; else through the portals, by the shortest chain of
  // straight-line distances between them, planning each layer's stretch in
  // turn (the first with the options' seed, each next one with a seed
  // derived from it). Fails as the stretch that fails, or kUnreachable when
  // the two lie in different regions.
  PlanResult Plan(const MapPoint& start, const MapPoint& goal, const PlanOptions& options) const;

  // True when a person can stand at p with the map's margin: walkable map, and
  // Bullet where the map's clearance is marginal. Thread-safe.
  bool IsFree(const Eigen::Vector2d& p) const;
  bool IsFree(const Eigen::Vector2d& p, int layer) const { return ForLayer(layer).IsFree(p); }
  // The planner of layer k (0: this one).
  const Planner& ForLayer(int k) const;
  bool SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double resolution) const;
  // The final check: Bullet capsule tests of the bare radius every
  // `resolution` metres along the path.
  bool VerifyWithBullet(const std::vector<Eigen::Vector2d>& path, double resolution, std::string* why) const;

 private:
  const WalkableMap& map_;
  const CollisionWorld& world_;
  std::vector<std::unique_ptr<Planner>> upper_layers_;
};

double PathLength(const std::vector<Eigen::Vector2d>& path);

}  // namespace futureloc::sim
