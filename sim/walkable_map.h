// Where a person can stand: ground reachable by a person-sized capsule,
// clear of obstacles, on a 2D grid (docs/sim.md).
//
// Built in three steps: the scene's ground grid (scenes/ground_grid.h) marks
// cells with ground and nothing in the way; an exact Euclidean distance
// transform gives each cell's clearance to the nearest blocked cell; cells
// whose clearance is within a band of the person's radius are then settled
// by a Bullet capsule test, so that the boundary of the walkable region is
// exact where it matters. Connected components tell which places can reach
// which.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/image.h"
#include "core/random.h"
#include "scenes/ground_grid.h"
#include "sim/collision_world.h"

namespace futureloc::sim {

struct WalkableMapOptions {
  double cell_m = 0.1;     // grid resolution
  double radius_m = 0.25;  // the person's capsule
  // Walkable means the capsule clears obstacles by this much more, so that a
  // planned path checked every few centimetres still clears them everywhere.
  double margin_m = 0.03;
  double height_m = 1.8;
  double step_height_m = 0.2;  // kerbs and rugs do not block
  bool verify_with_bullet = true;

  void Check() const;  // throws InputError("walkable map options: ...")
};

class WalkableMap {
 public:
  // Throws InputError when the scene has no walkable ground at all.
  WalkableMap(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMapOptions& options = {});

  const WalkableMapOptions& options() const { return options_; }
  const scenes::GroundGrid& grid() const { return grid_; }

  bool IsWalkable(const Eigen::Vector2d& p) const;
  // Distance (m) from p to the nearest blocked cell (bilinear between cells); 0 outside the grid.
  double Clearance(const Eigen::Vector2d& p) const;
  // Ground height under p (NaN where there is none).
  double GroundHeight(const Eigen::Vector2d& p) const;
  // Connected component of walkable cells (-1 where not walkable).
  int Component(const Eigen::Vector2d& p) const;
  int largest_component() const { return largest_component_; }
  double WalkableArea() const;
  double ComponentArea(int component) const;

  // A walkable cell centre drawn uniformly by area from `component` (any when
  // < 0); nullopt for a component that does not exist.
  std::optional<Eigen::Vector2d> Sample(Rng& rng, int component = -1) const;
  // The walkable point nearest to p within max_distance (cell centres), if any.
  std::optional<Eigen::Vector2d> Nearest(const Eigen::Vector2d& p, double max_distance) const;

  // The walkable cells, in a fixed order (for samplers).
  size_t walkable_cell_count() const { return walkable_cells_.size(); }
  Eigen::Vector2d WalkableCellCenter(size_t k) const;

  Eigen::Vector2d min_corner() const { return {grid_.x0, grid_.z0}; }
  Eigen::Vector2d max_corner() const {
    return {grid_.x0 + grid_.cols * grid_.cell, grid_.z0 + grid_.rows * grid_.cell};
  }
  size_t bullet_checks() const { return bullet_checks_; }

 private:
  WalkableMapOptions options_;
  scenes::GroundGrid grid_;
  std::vector<float> clearance_;
  std::vector<int> component_;
  std::vector<size_t> component_cells_;
  std::vector<size_t> walkable_cells_;
  std::vector<std::vector<size_t>> cells_by_component_;
  int largest_component_ = -1;
  size_t bullet_checks_ = 0;

  bool CellOf(const Eigen::Vector2d& p, int& c, int& r) const;
};

}  // namespace futureloc::sim
