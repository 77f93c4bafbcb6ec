// Every level a person could walk in a mesh: each storey's floor, the
// terrain, platforms, and which of them stairs or ramps join
// (docs/scenes.md, "Levels").
//
// A layered height field in the manner of navigation-mesh builders: every
// upward surface no steeper than the slope limit is sampled at the centres
// of a grid's cells, so that one column can hold several surfaces (a ground
// floor, the floor above it, a stair tread between). Neighbouring samples
// whose heights differ by at most the step height are joined (a stair's
// risers, a ramp's incline): the joined sets are the walkable components. A
// level is a flat region, neighbouring samples of near-horizontal surfaces
// (within 3 degrees) within a few centimetres of each other, of at least a
// minimum area; stair treads and table tops are too small to be levels, and
// a ramp joins levels without merging them. A level is covered where
// something lies above it between head height and a storey's height above
// that: a building's floors are covered, terrain is not. The field holds at
// most four million samples: larger scenes are sampled at a larger cell.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "scenes/scene.h"

namespace futureloc::scenes {

struct WalkableLevelOptions {
  double cell_m = 0.1;
  double max_slope_deg = 15.0;     // steeper surfaces are walls, not floors or ramps
  double step_height_m = 0.2;      // the largest rise a person steps up (stair risers are 0.15 to 0.2 m)
  double flat_tolerance_m = 0.05;  // neighbours of one level differ by less than this
  double min_level_area_m2 = 4.0;
  // Cover: a surface between these heights above a level's sample.
  double cover_min_m = 1.9, cover_max_m = 8.0;
  // The height field holds at most this many samples (floor and cover): the
  // cell grows beyond cell_m for larger scenes.
  double max_samples = 4e6;
  // Throws InputError naming the option.
  void Check() const;
};

struct WalkableLevel {
  double height_m = 0.0;  // area-weighted mean height of its samples
  double area_m2 = 0.0;
  double covered_share = 0.0;  // of its area, with something above it (a storey above, a roof)
  // Levels with the same component are joined by stairs or ramps; components
  // are numbered from 0 in level order, and a component without a level
  // (a lone table top) has none.
  int component = 0;
  Eigen::AlignedBox2f bounds;  // (x, z) extent
};

struct WalkableLevels {
  std::vector<WalkableLevel> levels;  // lowest first
  int components = 0;                 // walkable components holding at least one level
  // Per mesh and triangle of the input: the level the triangle lies on, -1
  // for none (too steep, too small, or a step between levels).
  std::vector<std::vector<int>> triangle_level;
  // Per mesh and triangle: 1 when most of its samples are covered.
  std::vector<std::vector<uint8_t>> triangle_covered;
  // Per mesh and triangle of no level: the levels it connects to, bit k for
  // level k (the first 64 levels): those reached from it through samples of
  // no level within the step height of each other (a stair's treads reach
  // the two storeys they join; a lone table top reaches none). Where
  // flights meet beside a floor (a switchback ramp), a flight's bits are
  // those of the two storeys around its heights, not of every floor the
  // flights reach. 0 for the triangles of a level.
  std::vector<std::vector<uint64_t>> triangle_reach;
  // The cell the height field used: options.cell_m, or larger for a scene
  // too large to sample at it (then stairs with treads shallower than a cell
  // may no longer join the storeys).
  double cell_m = 0.0;

  bool Joined(size_t a, size_t b) const { return levels.at(a).component == levels.at(b).component; }
};

// The levels of `meshes` (world coordinates, Y up).
WalkableLevels FindWalkableLevels(const std::vector<const Mesh*>& meshes, const WalkableLevelOptions& options = {});
WalkableLevels FindWalkableLevels(const Scene& scene, const WalkableLevelOptions& options = {});

}  // namespace futureloc::scenes
