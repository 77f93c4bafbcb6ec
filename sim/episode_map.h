// An overhead picture of an episode: the scene map with the wearer's path
// (coloured by time), the crowd's paths, the destinations and the start.
#pragma once

#include "core/image.h"
#include "scenes/ground_grid.h"
#include "scenes/scene.h"
#include "sim/episode.h"

namespace futureloc::sim {

Image<uint8_t> RenderEpisodeMap(const scenes::Scene& scene, const scenes::GroundGrid& grid, const Episode& episode);

}  // namespace futureloc::sim
