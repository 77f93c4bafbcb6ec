#include "sim/destination_choice.h"

#include <cmath>
#include <limits>
#include <optional>

#include "core/geometry.h"
#include "sim/map_destinations.h"

namespace futureloc::sim {
namespace {

// What a destination derived from the map means (sim/map_destinations.h):
// rooms keep the passing meaning; a doorway is walked through (rarely a stop,
// briefly), a corridor's end is where one turns or looks (a short stop more
// often). No published figure gives these; they follow PassingMeaning.
scenes::DestinationMeaning MapDestinationMeaning(const std::string& kind) {
  if (kind == "doorway") return {1.0, 0.1, 1.0, 0.5};
  if (kind == "corridor_end") return {1.0, 0.3, 3.0, 0.5};
  return PassingMeaning();
}

}  // namespace

scenes::DestinationMeaning PassingMeaning() { return {1.0, 0.2, 2.0, 0.5}; }

std::vector<Destination> SceneDestinations(const scenes::Scene& scene, const WalkableMap& map) {
  std::vector<Destination> destinations;
  const scenes::DestinationTable& table = scenes::DestinationsOf(scene.info.family);
  for (const scenes::PointOfInterest& poi : scene.pois) {
    const scenes::DestinationMeaning& meaning = table[static_cast<size_t>(poi.kind)];
    if (meaning.weight <= 0.0) continue;
    const Eigen::Vector2d at(poi.position.x(), poi.position.z());
    std::optional<Eigen::Vector2d> snapped;
    int layer = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < map.layer_count(); ++k) {
      const auto candidate = map.layer(k).Nearest(at, 1.0);
      if (!candidate) continue;
      const double off =
          map.layer_count() == 1 ? 0.0 : std::abs(map.layer(k).GroundHeight(*candidate) - poi.position.y());
      if (off < nearest) {
        nearest = off;
        snapped = candidate;
        layer = k;
      }
    }
    if (snapped) destinations.push_back({*snapped, std::string(scenes::PoiKindName(poi.kind)), meaning, layer});
  }
  if (scene.pois.empty()) destinations = MapDerivedDestinations(map);
  return destinations;
}

std::vector<Destination> MapDerivedDestinations(const WalkableMap& map) {
  std::vector<Destination> destinations;
  for (int k = 0; k < map.layer_count(); ++k) {
    // A flight's own layer (sim/map_layers.h) holds no place to go to.
    if (map.layer_count() > 1 && map.layer_level_heights(k).empty()) continue;
    const WalkableMap& here = map.layer(k);
    for (const MapDestination& d : MapDestinations(here)) {
      bool shared = false;
      for (int j = 0; j < map.layer_count() && !shared; ++j)
        shared = j != k && map.layer(j).IsWalkable(d.point) &&
                 std::abs(map.layer(j).GroundHeight(d.point) - here.GroundHeight(d.point)) < 0.05;
      if (!shared) destinations.push_back({d.point, d.kind, MapDestinationMeaning(d.kind), k});
    }
  }
  return destinations;
}

bool DestinationInView(const CollisionWorld& world, const WalkableMap& map, const Eigen::Vector2d& position,
                       double look_yaw, double eye_height, double half_angle, const Eigen::Vector2d& point) {
  const Eigen::Vector2d d = point - position;
  if (std::abs(WrapAngle(std::atan2(d.x(), d.y()) - look_yaw)) > half_angle) return false;
  const Eigen::Vector3d eye(position.x(), eye_height, position.y());
  const Eigen::Vector3d there(point.x(), map.GroundHeight(point) + 1.0, point.y());
  const auto hit = world.CastRay(eye, there);
  return !hit || hit->fraction >= 0.98;
}

}  // namespace futureloc::sim
