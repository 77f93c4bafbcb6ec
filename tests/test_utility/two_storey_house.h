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
};

// The .gltf text.
std::string TwoStoreyHouseGltf(const HouseOptions& options = {});
// Writes it to `path` (.gltf).
void WriteTwoStoreyHouse(const std::filesystem::path& path, const HouseOptions& options = {});

}  // namespace futureloc::testing
