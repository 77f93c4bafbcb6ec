// The places a walker may head for, and what the walker sees of them when it
// chooses (docs/sim.md, "Intent"). The episode's walkers and the plausible
// futures of a corpus frame (sim/plausible_futures.h) choose from the same
// list by the same rule, so that a frame's set of futures is the behaviour
// model's, not a second one.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/destinations.h"
#include "scenes/scene.h"
#include "sim/collision_world.h"
#include "sim/walkable_map.h"

namespace futureloc::sim {

struct Destination {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // walkable (x, z)
  std::string kind;  // a scenes::PoiKind name, "random", or a map-derived kind (sim/map_destinations.h)
  scenes::DestinationMeaning meaning;
  int layer = 0;  // of the walkable map (sim/walkable_map.h)
};

// A random walkable point, or a place derived from an external mesh's map:
// passed by, rarely stopped at.
scenes::DestinationMeaning PassingMeaning();

// The scene's destinations with meaning: its points of interest with a
// positive weight in its family's table, snapped to the walkable map (within
// 1 m; the others are dropped); for a scene without points of interest, the
// places derived from its walkable map. On a map of several layers, a point
// of interest goes to the layer whose ground there is nearest its height, and
// each layer gives its own map-derived places, less those on ground another
// layer shares (a staircase's ends are not dead ends).
std::vector<Destination> SceneDestinations(const scenes::Scene& scene, const WalkableMap& map);
// The places derived from the map, as SceneDestinations gives them to a
// scene without points of interest: every layer's (sim/map_destinations.h),
// less those on ground another layer shares, with their meanings.
std::vector<Destination> MapDerivedDestinations(const WalkableMap& map);

// Whether `point` is in view for a walker at `position` looking along
// `look_yaw` (radians, atan2(x, z)) with its eyes at `eye_height` (world y):
// within `half_angle` of the look direction, and a ray from the eyes to 1 m
// above the point's ground is not blocked (so that the way there starts
// straight ahead).
bool DestinationInView(const CollisionWorld& world, const WalkableMap& map, const Eigen::Vector2d& position,
                       double look_yaw, double eye_height, double half_angle, const Eigen::Vector2d& point);

}  // namespace futureloc::sim
