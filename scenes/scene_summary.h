// What `futureloc scene info` reports about a scene: its bounds, triangles
// by part label, instances, ground and walkable area, and destinations, as
// JSON or as aligned text lines.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/ground_grid.h"
#include "scenes/scene.h"
#include "scenes/walkable_levels.h"

namespace futureloc::scenes {

// A destination the scene does not hold but walkers will use: derived from
// the walkable map when the scene has no points of interest (sim/ derives
// them; scenes/ only reports them).
struct DerivedDestination {
  std::string kind;  // "room", "doorway", "corridor_end"
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
};

// `file` is the name the scene was read from; `grid` its ground grid at
// `cell_m`; `derived` the destinations derived from its walkable map (listed
// one by one); `levels` its walkable levels (FindWalkableLevels on `scene`),
// each listed with its height, area, cover, component and whether walkers
// walk it (it holds the scene's ground).
nlohmann::ordered_json SceneSummaryJson(const Scene& scene, const GroundGrid& grid, const std::string& file,
                                        double cell_m, const std::vector<DerivedDestination>& derived = {},
                                        const WalkableLevels* levels = nullptr);
std::string SceneSummaryText(const Scene& scene, const GroundGrid& grid, const std::string& file, double cell_m,
                             const std::vector<DerivedDestination>& derived = {},
                             const WalkableLevels* levels = nullptr);

}  // namespace futureloc::scenes
