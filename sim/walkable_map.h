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
//
// A scene with one storey above another is several such maps, its layers
// (sim/map_layers.h, docs/sim.md "Several storeys"): the map itself is layer
// 0, the lowest, and every query without a layer asks it; layer(k) is the
// others'. Where two layers share walkable ground at the same height (the
// middle of a staircase) a portal joins them, and regions are the components
// portals join: a place can be reached from another in the same region.
#pragma once

#include <Eigen/Core>
#include <memory>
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

// A place on the layered map: (x, z) on a layer.
struct MapPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  int layer = 0;
};

// Where two layers meet: a walkable cell centre both hold at the same ground
// height, the one nearest the middle of the ground they share there.
struct LayerPortal {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double ground_m = 0.0;
  int layer_a = 0, component_a = -1;  // layer_a < layer_b
  int layer_b = 0, component_b = -1;
  size_t shared_cells = 0;
};

class WalkableMap {
 public:
  // Throws InputError when the scene has no walkable ground at all.
  WalkableMap(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMapOptions& options = {});
  ~WalkableMap();
  WalkableMap(WalkableMap&&) noexcept;
  WalkableMap& operator=(WalkableMap&&) noexcept;

  // The layers, lowest first (then the own layers of flights stacked over
  // one another, sim/map_layers.h): 1 for a scene without storeys over each other.
  int layer_count() const { return 1 + static_cast<int>(upper_layers_.size()); }
  // Layer k (0: this map). Throws std::out_of_range for another k.
  const WalkableMap& layer(int k) const;
  // The mean heights of the walkable levels layer k holds (empty for a map
  // of one layer, and for a flight's own layer).
  const std::vector<double>& layer_level_heights(int k) const;
  // The layer a person whose feet are at `feet` stands on: among the layers
  // walkable under (x, z) with their ground within 0.1 m of the feet, the
  // one with a level nearest the feet's height (so that halfway up a
  // staircase the nearer storey); 0 when none is.
  int LayerAt(const Eigen::Vector3d& feet) const;
  const std::vector<LayerPortal>& portals() const { return portals_; }
  // The region of a layer's component (-1 for a component < 0): with one
  // layer, the component itself.
  int Region(int layer, int component) const;
  int Region(const MapPoint& p) const { return Region(p.layer, layer(p.layer).Component(p.point)); }
  int region_count() const { return static_cast<int>(region_components_.size()); }
  int largest_region() const { return largest_region_; }
  // A walkable cell centre of `region` drawn uniformly by area (over its
  // layers' cells; with one layer, the same draw as Sample(rng, region)).
  std::optional<MapPoint> SampleRegion(Rng& rng, int region) const;
  // Walkable area over every layer, ground two layers share counted once.
  double TotalWalkableArea() const;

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
  struct OneLayer {};
  WalkableMap(OneLayer, const scenes::Scene& scene, const CollisionWorld& world, const WalkableMapOptions& options);
  void Build(const scenes::Scene& scene, const CollisionWorld& world);
  void JoinLayers(const CollisionWorld* world);
  Eigen::Vector2d CentreOfCell(
      size_t i) const;  // of grid cell i (row-major)  // world: to check portals (none for one layer)

  WalkableMapOptions options_;
  scenes::GroundGrid grid_;
  std::vector<float> clearance_;
  std::vector<int> component_;
  std::vector<size_t> component_cells_;
  std::vector<size_t> walkable_cells_;
  std::vector<std::vector<size_t>> cells_by_component_;
  int largest_component_ = -1;
  size_t bullet_checks_ = 0;
  // Layers 1 and up, with the level heights of every layer, the portals and
  // the regions: (layer, component) pairs by region, and each layer's
  // components' regions.
  std::vector<std::unique_ptr<WalkableMap>> upper_layers_;
  std::vector<std::vector<double>> level_heights_;
  std::vector<LayerPortal> portals_;
  std::vector<std::vector<std::pair<int, int>>> region_components_;
  std::vector<std::vector<int>> region_of_component_;
  int largest_region_ = -1;
  size_t shared_cells_ = 0;

  bool CellOf(const Eigen::Vector2d& p, int& c, int& r) const;
};

}  // namespace futureloc::sim
