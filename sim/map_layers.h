// The layers of a walkable map (docs/sim.md, "Several storeys"): a scene
// whose ground holds one storey above another cannot be one 2D map, which
// keeps one ground height per cell. Its ground is split into layers, each a
// set of walkable levels (scenes/walkable_levels.h) no two of which lie one
// above the other, with the surfaces of no level that connect to them (a
// staircase belongs to the layers of both storeys it joins; where flights
// lie over one another, as in a stair core, each flight is a layer of its
// own, and the storeys keep only its ends). Each layer is a
// scene of its own for the ground grid: its ground, and every other ground
// surface as an obstacle (the floor above is overhead, the floor below
// underfoot, and neither blocks).
#pragma once

#include <vector>

#include "scenes/scene.h"

namespace futureloc::sim {

struct MapLayer {
  scenes::Scene scene;                // the scene with this layer's ground only
  std::vector<double> level_heights;  // of the levels it holds, lowest first (none: a flight's own layer)
  std::vector<int> level_components;  // their joined sets (scenes::WalkableLevel::component)
};

// The layers of `scene`, the storeys' lowest first, then the flights' own
// (where flights stack); empty when its ground fits one 2D map
// (no ground surface lies more than `clearance_m` above another where they
// overlap): then the scene is walked as it is. A person `clearance_m` tall
// cannot walk under a floor lower than that, so such floors share a layer.
std::vector<MapLayer> SplitGroundIntoLayers(const scenes::Scene& scene, double clearance_m, double step_height_m);

}  // namespace futureloc::sim
