// A top-down grid over a scene: the ground height in every cell, whether a
// person could stand there (ground with nothing between step height and head
// clearance above it), and the highest surface below the plan cut, for maps.
//
// Each triangle is clipped against each cell's vertical column (Sutherland-
// Hodgman against four planes), so vertical walls and thin poles are caught
// exactly, whatever their orientation. An object instance occupies, in each
// column, the interval between its lowest and highest surface there, so a
// closed solid blocks its whole footprint and an overhang blocks nothing below;
// except that an instance reaching under the floor whose first surface above
// it faces down (a building merged into one mesh: a slab's underside, then the
// ceiling) occupies the column from that surface up (docs/scenes.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "scenes/scene.h"

namespace futureloc::scenes {

struct GroundGridOptions {
  double cell_m = 0.1;
  // Surfaces up to this height above the ground do not block (kerbs, rugs).
  double step_height_m = 0.2;
  // Surfaces that reach below this height above the ground block (head clearance).
  double clearance_height_m = 1.9;
  // Plan cut for maps: surfaces entirely above it (canopies, roofs) are drawn as cover.
  double plan_cut_m = 2.2;
  double margin_m = 0.5;
  // Throws InputError naming the option.
  void Check() const;
};

enum class CellState : uint8_t { kNoGround = 0, kFree = 1, kBlocked = 2 };

struct GroundGrid {
  float x0 = 0, z0 = 0, cell = 0.1f;  // (x0, z0) is the corner of cell (0, 0)
  int cols = 0, rows = 0;
  std::vector<float> ground_height;  // NaN where there is no ground
  std::vector<uint32_t> ground_material;
  std::vector<uint8_t> state;          // CellState
  std::vector<float> top_height;       // highest surface below the plan cut (-inf if none)
  std::vector<uint8_t> top_label;      // its PartLabel
  std::vector<float> obstacle_height;  // height above ground of the tallest blocking surface
  std::vector<uint8_t> covered;        // something above the plan cut (canopy, roof)

  size_t Index(int c, int r) const { return static_cast<size_t>(r) * cols + c; }
  Eigen::Vector2f CellCenter(int c, int r) const { return {x0 + (c + 0.5f) * cell, z0 + (r + 0.5f) * cell}; }
  // False when (x, z) is outside the grid.
  bool CellOf(float x, float z, int& c, int& r) const;
  bool IsFree(float x, float z) const;
  double FreeArea() const;    // m^2 of ground a person could stand on
  double GroundArea() const;  // m^2 of ground cells
};

GroundGrid RasterizeGround(const Scene& scene, const GroundGridOptions& options = {});

}  // namespace futureloc::scenes
