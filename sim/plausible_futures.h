// Every future a wearer could plausibly walk from one instant, not only the
// one it walked (docs/sim.md, "Plausible futures"; issue 19).
//
// The set is the behaviour model's own: the destinations the walker chooses
// from (sim/destination_choice.h), weighted by the probabilities with which
// the episode's walker would choose each one from where the wearer stands and
// looks (the intent's ahead probability, the meaning's weights, the share of
// random walkable points), each walked along a shortest route on the walkable
// map with the walker's speed profile (sim/motion.h) for the horizon.
// Futures that stay within `min_separation_m` of each other over the whole
// horizon are merged; the rest are grouped into homotopy classes around the
// obstacles of the walkable map. The recorded true future is always one of
// them.
//
// Routes come from one Dijkstra search per frame on the walkable map
// (8-connected, at twice the map's cell, over every layer of the map and
// through its portals, so that on a map of several storeys a future goes up
// or down the stairs as the walker would) from the wearer's position: a
// shortest-path tree reaches every destination at once, where one OMPL query
// per destination costs 2 to 170 times as much (docs/performance.md gives
// the figures). Each route is then pulled taut on the walkable map at
// its own resolution, the corner cutting the episode's smoother does.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenes/scene.h"
#include "sim/collision_world.h"
#include "sim/destination_choice.h"
#include "sim/episode.h"
#include "sim/walkable_map.h"

namespace futureloc::sim {

struct PlausibleFutureOptions {
  int count = 8;                  // futures kept per frame, the true one included; 0: no set is made
  double min_separation_m = 1.0;  // two kept futures are this far apart at some point of the horizon
  // Random walkable points stand in for the walker's choice of "any walkable
  // point": this many samples on each side (in view, out of view).
  int random_destinations = 4;

  void Check() const;  // throws InputError("futures: ...")
};

// The wearer at the instant the set is made for.
struct WearerState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // (x, z)
  double look_yaw = 0.0;                               // the head's yaw (radians, atan2(x, z))
  double speed_mps = 0.0;
  double body_yaw = 0.0;     // the direction of that speed (radians, atan2(x, z))
  double depart_in_s = 0.0;  // standing at a destination: how long the stay still lasts
  double preferred_speed_mps = 1.1;
  double eye_height_m = 1.65;  // above the ground
  // Where the recorded future heads (the destination of the episode's first
  // leg not yet arrived at), when known: the true future is the realisation
  // of that choice and takes its probability.
  std::optional<Eigen::Vector2d> heading_for;
  int heading_for_layer = 0;  // the layer of the walkable map that destination lies on
  int layer = 0;              // the layer the wearer stands on (WalkableMap::LayerAt)
};

// The destination the wearer of `episode` heads for at `time_s`: that of the
// first leg it has not yet arrived at (while it stands at a destination, the
// next one, chosen on arrival); nullopt after the last.
std::optional<Eigen::Vector2d> HeadingFor(const Episode& episode, double time_s);
// How long the wearer of `episode` still stays at the destination it stands
// at at `time_s` (0 while walking, or between two legs).
double DepartureDelay(const Episode& episode, double time_s);
// The wearer of `episode` at frame `step`, with where it heads and how long
// it still stays (the state a corpus frame's set is made for); on `map`'s
// layer at its feet, when given (else layer 0).
WearerState WearerStateAt(const Episode& episode, size_t step, const WalkableMap* map = nullptr);

struct PlannedFuture {
  std::vector<Eigen::Vector2d> points;  // (x, z) at t = (i + 1) / rate, one per future point
  std::vector<int> layers;              // the layer of the walkable map of each point
  double weight = 0.0;                  // the set's weights sum to 1
  int route_class = 0;                  // 0: the true future's class
  std::string destination;              // the destination's kind; "true" for the recorded future
};

// The straight segment between the two futures' points at equal path length
// (every 0.5 m along the shorter one) crosses more than kObstacleRunM of
// ground nobody can stand on, somewhere: they pass an obstacle on different
// sides. 0.6 m is more than the two clearance bands a wall of any thickness
// has (2 x 0.28 m), and more than a chord cutting a corner reaches into one.
inline constexpr double kObstacleRunM = 0.6;
bool DifferentRoutes(const WalkableMap& map, const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& a,
                     const std::vector<Eigen::Vector2d>& b);

class PlausibleFuturePlanner {
 public:
  // `behaviour` gives the intent and the speed limits; `destinations` the
  // places to head for (SceneDestinations of the scene, on every layer).
  // Builds the coarse search graph once (a few ms per scene and layer).
  PlausibleFuturePlanner(const CollisionWorld& world, const WalkableMap& map, std::vector<Destination> destinations,
                         const EpisodeOptions& behaviour);

  // The set for `state`, whose recorded future is `true_future` (F points,
  // `rate_hz` apart): the true future first, then the others in the order
  // they were kept (heaviest first, before merging).
  // `seed` draws the random destinations. `true_layers` gives the layer of
  // each true future point (empty: the wearer's layer throughout).
  // Thread-safe.
  std::vector<PlannedFuture> Futures(const WearerState& state, const std::vector<Eigen::Vector2d>& true_future,
                                     double rate_hz, uint64_t seed, const PlausibleFutureOptions& options,
                                     const std::vector<int>& true_layers = {}) const;

  size_t node_count() const { return node_position_.size(); }

 private:
  const CollisionWorld& world_;
  const WalkableMap& map_;
  std::vector<Destination> destinations_;
  EpisodeOptions behaviour_;
  // The coarse grid of each layer of the map; its nodes are numbered from
  // `first`, row by row.
  struct LayerGraph {
    int cols = 0, rows = 0, first = 0;
    double cell = 0.2;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  };
  std::vector<LayerGraph> layers_;
  // Per coarse cell: its node's point (a walkable fine cell's centre; NaN
  // when none), its layer, and the eight neighbours it connects to (bit k).
  std::vector<Eigen::Vector2d> node_position_;
  std::vector<int> node_layer_;
  std::vector<uint8_t> edges_;
  // The nodes at a portal, each to those of the other layer there, with the
  // portal's point (where a route changes layer: walkable on both).
  std::map<int, std::vector<std::pair<int, Eigen::Vector2d>>> portal_links_;

  int NodeOf(int layer, const Eigen::Vector2d& p) const;
  bool SegmentWalkable(int layer, const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  // Pulled taut within each layer's stretch (`layers` per point); the
  // portals between the stretches stay corners. `taut_layers` gets the
  // layer of each point of the result.
  std::vector<Eigen::Vector2d> PullTaut(const std::vector<Eigen::Vector2d>& route, const std::vector<int>& layers,
                                        std::vector<int>* taut_layers) const;
  // The distance between two points of futures at one time: in the plane on
  // one layer; with their ground heights across layers (the same place on
  // shared stairs, a storey apart on two floors).
  double PointDistance(const Eigen::Vector2d& a, int layer_a, const Eigen::Vector2d& b, int layer_b) const;
  double MaxDistance(const PlannedFuture& a, const PlannedFuture& b) const;
  // DifferentRoutes across layers: also different where the two are on
  // floors more than a metre apart in height.
  bool LayeredDifferentRoutes(const Eigen::Vector2d& start, int start_layer, const PlannedFuture& a,
                              const PlannedFuture& b) const;
};

}  // namespace futureloc::sim
