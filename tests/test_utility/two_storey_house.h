// A two-storey house as a BIM tool would export it, written as glTF 2.0
// (a .gltf with its buffer inline) with plain names that carry no futureloc
// labels, so that loading it goes through ground detection like any user's
// file (tests/scenes/walkable_levels, tests/corpus/external_scenes, the
// levels benchmark).
//
// Y up, metres. A 30 x 30 m terrain plate at 0; the house's footprint
// x in [-5, 5], z in [-4, 4]; the ground-floor slab's top at 0.15 (a step
// up from the terrain); a straight staircase of 14 treads, 0.19 m risers and
// 0.28 m goings, along +x from x = -3.5 (a landing of 1.3 m at its foot) in
// z in [-3.8, -2.8], open on its north side, from the ground floor to the
// first floor at 3.0 through a stairwell in its slab; a flat roof at 6.0.
// Walls are open boxes (no top faces), 0.2 m thick. The front door (south
// wall, x in [1, 2]) and a bedroom door (x in [3, 4] of the wall at z = 0
// that closes the room x in [0, 5], z in [0, 4]) are leaves named
// "Door_Front" and "Door_Bedroom".
#pragma once

#include <filesystem>
#include <string>

namespace futureloc::testing {

struct HouseOptions {
  bool stairs = true;
  bool doors = true;
  // Storeys above the ground floor (each 3 m, with its own stairs up to it).
  int upper_storeys = 1;
  // Instead of straight flights on alternate walls, a stair core: dog-leg
  // stairs, stacked storey over storey, at the west end. From the storey's
  // landing (x in [-4.8, -3.4]) a flight of 7 treads climbs +x across
  // z in [-3.8, -2.7] to a half-landing (x in [-1.44, -0.24], 1.2 x 2.2 m:
  // too small to be a level), and a second climbs -x across
  // z in [-2.7, -1.6] to the next floor; a spine wall at z = -2.7 between
  // the flights. Treads are one riser deep (open below), so the floor under
  // the flights is the floor.
  bool stair_core = false;
  // With stair_core, a switchback ramp instead of the dog-leg stairs, as a
  // car park or a hospital has it: each half of a storey's rise is one
  // sloped slab 0.15 m thick (a plane of two triangles on top) of about 12
  // degrees. From the storey's landing (x in [-4.8, -3.6]) one climbs +x
  // across z in [-3.8, -2.7] to a half-landing (x in [3.2, 4.4], too small to
  // be a level), the other -x across z in [-2.7, -1.6] to the next floor; a
  // spine wall at z = -2.7 between them.
  bool ramps = false;
  // Every part in one mesh named "Building" (walls, slabs, stairs, roof,
  // doors and terrain), as an export merged by material or a scan gives it.
  bool one_mesh = false;
};

// The .gltf text.
std::string TwoStoreyHouseGltf(const HouseOptions& options = {});
// Writes it to `path` (.gltf).
void WriteTwoStoreyHouse(const std::filesystem::path& path, const HouseOptions& options = {});

}  // namespace futureloc::testing
