// Walking a building of several storeys (docs/sim.md, "Several storeys"):
// the two-storey house the tests write themselves
// (tests/test_utility/two_storey_house.h) is a map of two layers joined on
// its staircase; a plan from one floor to the other climbs the stairs; one
// walk reaches both floors without ever leaving the ground.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "scenes/scene_io.h"
#include "sim/destination_choice.h"
#include "sim/planner.h"
#include "sim/plausible_futures.h"
#include "tests/sim/sim_setup.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/two_storey_house.h"

namespace futureloc::sim {
namespace {

// The staircase: 14 treads of 0.28 m from x = -3.5, across z in [-3.8, -2.8].
constexpr double kStairX0 = -3.5, kStairX1 = -3.5 + 14 * 0.28, kStairZ0 = -3.8, kStairZ1 = -2.8;
bool OnStairs(double x, double z) {
  return x > kStairX0 - 0.05 && x < kStairX1 + 0.05 && z > kStairZ0 - 0.05 && z < kStairZ1 + 0.05;
}
bool InHouse(double x, double z) { return std::abs(x) < 5.0 && std::abs(z) < 4.0; }

SimSetup House(const testing::HouseOptions& house = {}) {
  const auto path = testing::ScratchDir() / "house.gltf";
  testing::WriteTwoStoreyHouse(path, house);
  scenes::LoadOptions options;
  options.environment = scenes::Environment::kIndoor;
  return SimSetup(scenes::LoadScene(path, options));
}

TEST(Storeys, TheHouseIsTwoLayersJoinedOnItsStairs) {
  const SimSetup s = House();
  const WalkableMap& map = *s.map;
  ASSERT_EQ(map.layer_count(), 2);
  EXPECT_NEAR(map.layer(0).GroundHeight({-2.0, 1.0}), 0.15, 1e-3);
  EXPECT_NEAR(map.layer(1).GroundHeight({-2.0, 1.0}), 3.0, 1e-3);
  EXPECT_TRUE(map.layer(0).IsWalkable({-2.0, 1.0}));
  EXPECT_TRUE(map.layer(1).IsWalkable({-2.0, 1.0}));
  EXPECT_EQ(map.LayerAt({-2.0, 0.15, 1.0}), 0);
  EXPECT_EQ(map.LayerAt({-2.0, 3.0, 1.0}), 1);
  // One portal, on the stairs, partway up.
  ASSERT_EQ(map.portals().size(), 1u);
  const LayerPortal& portal = map.portals().front();
  EXPECT_TRUE(OnStairs(portal.point.x(), portal.point.y())) << portal.point.transpose();
  EXPECT_GT(portal.ground_m, 0.5);
  EXPECT_LT(portal.ground_m, 2.5);
  EXPECT_EQ(map.Region(MapPoint{{-2.0, 1.0}, 0}), map.Region(MapPoint{{-2.0, 1.0}, 1}));
  EXPECT_EQ(map.region_count(), 1);
  // Nobody walks off the open side of the stairs: neither the tread next to
  // the drop nor the floor below it is walkable; half a metre away the floor is.
  EXPECT_FALSE(map.layer(0).IsWalkable({-1.5, -2.6}));
  EXPECT_FALSE(map.layer(0).IsWalkable({-1.5, -2.95}));
  EXPECT_TRUE(map.layer(0).IsWalkable({-1.5, -2.2}));
  // Ground the two layers share (the middle of the stairs) counts once.
  EXPECT_LT(map.TotalWalkableArea(), map.layer(0).WalkableArea() + map.layer(1).WalkableArea());

  // Without stairs the indoor default is the ground floor alone: one layer.
  testing::HouseOptions no_stairs;
  no_stairs.stairs = false;
  EXPECT_EQ(House(no_stairs).map->layer_count(), 1);
}

// A house whose floors and stairs are one ground mesh (as an export that
// merges by material gives them) is layered the same way: one layer's
// other floors must not become one obstacle filling the storeys between.
TEST(Storeys, FloorsInOneGroundMeshAreLayeredToo) {
  testing::HouseOptions three;
  three.upper_storeys = 2;
  const auto path = testing::ScratchDir() / "house.gltf";
  testing::WriteTwoStoreyHouse(path, three);
  scenes::LoadOptions options;
  options.environment = scenes::Environment::kIndoor;
  scenes::Scene scene = scenes::LoadScene(path, options);
  scenes::Mesh ground;
  std::vector<scenes::Mesh> others;
  for (scenes::Mesh& mesh : scene.meshes) {
    if (mesh.label != scenes::PartLabel::kGround) {
      others.push_back(std::move(mesh));
      continue;
    }
    if (ground.positions.empty()) {
      ground.name = "ground";
      ground.label = mesh.label;
      ground.instance_id = mesh.instance_id;
      ground.material = mesh.material;
    }
    const auto base = static_cast<uint32_t>(ground.positions.size());
    ground.positions.insert(ground.positions.end(), mesh.positions.begin(), mesh.positions.end());
    for (const uint32_t index : mesh.indices) ground.indices.push_back(base + index);
  }
  scene.meshes = std::move(others);
  scene.meshes.push_back(std::move(ground));
  const SimSetup s(std::move(scene));
  ASSERT_EQ(s.map->layer_count(), 3);
  EXPECT_EQ(s.map->region_count(), 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(s.map->layer(k).IsWalkable({2.0, -1.0})) << "layer " << k;
    EXPECT_NEAR(s.map->layer(k).GroundHeight({2.0, -1.0}), k == 0 ? 0.15 : 3.0 * k, 1e-3) << "layer " << k;
  }
  const Planner planner(*s.map, *s.world);
  PlanOptions plan_options;
  plan_options.seed = 4;
  const PlanResult plan = planner.Plan(MapPoint{{2.0, -1.0}, 0}, MapPoint{{2.0, -1.0}, 2}, plan_options);
  ASSERT_TRUE(plan.solved()) << plan.message;
  EXPECT_EQ(plan.layers.back(), 2);
}

// Along a plan, every 5 cm, the ground under the walker rises or falls by
// at most a riser; returns the heights.
std::vector<double> GroundAlong(const WalkableMap& map, const PlanResult& plan) {
  std::vector<double> heights;
  for (size_t i = 0; i + 1 < plan.path.size(); ++i) {
    const Eigen::Vector2d a = plan.path[i], b = plan.path[i + 1];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
      // A segment is walked on the layer of its end (a portal's point is the way in).
      const double ground = map.layer(plan.layers[i + 1]).GroundHeight(p);
      EXPECT_TRUE(std::isfinite(ground)) << p.transpose();
      if (!heights.empty()) EXPECT_LE(std::abs(ground - heights.back()), 0.2) << "a jump at " << p.transpose();
      heights.push_back(ground);
    }
  }
  return heights;
}

// A house whose every part is one mesh (an export merged by material, a
// scan): the rest of the mesh beside its floors is one obstacle instance,
// from the ground floor slab's underside below the floor to the roof. The
// ground grid frees the storeys between (its first surface above each floor
// is a ceiling, facing down), so both floors are walked as in the house of
// separate meshes; walls and the stairs' sides still block.
TEST(Storeys, AHouseMergedIntoOneMeshWalksBothFloors) {
  testing::HouseOptions merged;
  merged.one_mesh = true;
  const SimSetup s = House(merged);
  const SimSetup separate = House();
  ASSERT_EQ(s.map->layer_count(), 2);
  // The stairs join the floors; the bedroom, behind its closed door, is a region of its own.
  EXPECT_EQ(s.map->Region(MapPoint{{-2.0, 1.0}, 0}), s.map->Region(MapPoint{{-2.0, 1.0}, 1}));
  EXPECT_NE(s.map->Region(MapPoint{{-2.0, 1.0}, 0}), s.map->Region(MapPoint{{2.0, 2.0}, 0}));
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(s.map->layer(k).IsWalkable({-2.0, 1.0})) << "layer " << k;
    EXPECT_NEAR(s.map->layer(k).GroundHeight({-2.0, 1.0}), k == 0 ? 0.15 : 3.0, 1e-3) << "layer " << k;
    // Walls block as before: the north wall, and the wall between the living room and the bedroom.
    EXPECT_FALSE(s.map->layer(k).IsWalkable({-2.0, 3.9})) << "layer " << k;
    // Within a few per cent of the area the separate meshes give (its doors stay closed: no door
    // names to match in one mesh).
    EXPECT_GT(s.map->layer(k).WalkableArea(), 0.8 * separate.map->layer(k).WalkableArea()) << "layer " << k;
    EXPECT_LT(s.map->layer(k).WalkableArea(), 1.02 * separate.map->layer(k).WalkableArea()) << "layer " << k;
  }
  EXPECT_FALSE(s.map->layer(0).IsWalkable({0.1, 2.0})) << "the bedroom's west wall";
  const Planner planner(*s.map, *s.world);
  PlanOptions options;
  options.seed = 6;
  const PlanResult plan = planner.Plan(MapPoint{{-2.0, 1.0}, 0}, MapPoint{{-2.0, 1.0}, 1}, options);
  ASSERT_TRUE(plan.solved()) << plan.message;
  const std::vector<double> heights = GroundAlong(*s.map, plan);
  EXPECT_NEAR(heights.back(), 3.0, 1e-3);
}

TEST(Storeys, APlanFromOneFloorToTheOtherClimbsTheStairs) {
  const SimSetup s = House();
  const Planner planner(*s.map, *s.world);
  PlanOptions options;
  options.seed = 3;
  const MapPoint living{{-2.0, 1.0}, 0}, upstairs{{2.0, 2.0}, 1};
  for (const auto& [from, to] : {std::pair{living, upstairs}, std::pair{upstairs, living}}) {
    const PlanResult plan = planner.Plan(from, to, options);
    ASSERT_TRUE(plan.solved()) << plan.message;
    ASSERT_EQ(plan.layers.size(), plan.path.size());
    EXPECT_EQ(plan.layers.front(), from.layer);
    EXPECT_EQ(plan.layers.back(), to.layer);
    int changes = 0;
    for (size_t i = 1; i < plan.layers.size(); ++i) changes += plan.layers[i] != plan.layers[i - 1];
    EXPECT_EQ(changes, 1);
    const std::vector<double> heights = GroundAlong(*s.map, plan);
    EXPECT_NEAR(heights.front(), from.layer == 0 ? 0.15 : 3.0, 1e-3);
    EXPECT_NEAR(heights.back(), to.layer == 0 ? 0.15 : 3.0, 1e-3);
    EXPECT_NEAR(plan.length_m, PathLength(plan.path), 1e-9);
  }
  // Within one layer it is the layer's own plan.
  const PlanResult same = planner.Plan(MapPoint{{-2.0, 1.0}, 1}, MapPoint{{2.0, 2.0}, 1}, options);
  ASSERT_TRUE(same.solved()) << same.message;
  for (const int layer : same.layers) EXPECT_EQ(layer, 1);
  // A goal in the air (the stairwell beside the foot of the stairs, on the
  // first floor) is refused as such.
  const PlanResult hole = planner.Plan(living, MapPoint{{-4.2, -3.3}, 1}, options);
  EXPECT_FALSE(hole.solved());
  EXPECT_EQ(hole.status, PlanStatus::kInvalidGoal) << hole.message;
  const PlanResult no_layer = planner.Plan(living, MapPoint{{2.0, 2.0}, 5}, options);
  EXPECT_EQ(no_layer.status, PlanStatus::kInvalidGoal);
}

// The longest time (s) the feet spend between the floors in one go.
double LongestOnStairsS(const std::vector<Eigen::Vector3d>& feet, double rate_hz) {
  size_t run = 0, longest = 0;
  for (const Eigen::Vector3d& p : feet) {
    const bool between = !(std::abs(p.y() - 0.15) < 1e-3 || std::abs(p.y() - 3.0) < 1e-3);
    run = between ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return static_cast<double>(longest) / rate_hz;
}

TEST(Storeys, OneWalkReachesBothFloorsAndNeverLeavesTheGround) {
  const SimSetup s = House();
  EpisodeOptions options;
  options.seed = 11;
  options.duration_s = 600.0;
  options.crowd = 3;
  const Episode e = s.Run(options);
  ASSERT_EQ(e.frame_count(), 18001u) << "the walk ended early";
  EXPECT_EQ(e.planning_failures, 0);
  size_t ground_floor = 0, first_floor = 0, stairs = 0;
  const auto check_track = [&](const std::vector<Eigen::Vector3d>& feet, const std::string& who) {
    for (size_t i = 0; i < feet.size(); ++i) {
      const Eigen::Vector3d& p = feet[i];
      ASSERT_TRUE(InHouse(p.x(), p.z())) << who << " frame " << i << ": " << p.transpose();
      const bool on_floor = std::abs(p.y() - 0.15) < 1e-3 || std::abs(p.y() - 3.0) < 1e-3;
      ASSERT_TRUE(on_floor || OnStairs(p.x(), p.z())) << who << " frame " << i << ": in the air at " << p.transpose();
      if (i > 0) ASSERT_LE(std::abs(p.y() - feet[i - 1].y()), 0.2) << who << " frame " << i << ": a jump";
    }
  };
  check_track(e.feet, "the wearer");
  for (size_t k = 0; k < e.crowd.size(); ++k) check_track(e.crowd[k].feet, "crowd member " + std::to_string(k));
  for (const Eigen::Vector3d& p : e.feet) {
    if (std::abs(p.y() - 0.15) < 1e-3)
      ++ground_floor;
    else if (std::abs(p.y() - 3.0) < 1e-3)
      ++first_floor;
    else
      ++stairs;
  }
  EXPECT_GT(ground_floor, 300u) << "frames on the ground floor";
  EXPECT_GT(first_floor, 300u) << "frames on the first floor";
  EXPECT_GT(stairs, 30u) << "frames on the stairs";
  // Nobody is stuck on the stairs: a standoff there (no room to pass) is
  // resolved by turning back the other way, not by turning back into the
  // other for good.
  EXPECT_LT(LongestOnStairsS(e.feet, e.rate_hz), 20.0);
  EpisodeOptions two = options;
  two.seed = 0;
  two.duration_s = 120.0;
  two.crowd = 2;
  EXPECT_LT(LongestOnStairsS(s.Run(two).feet, two.rate_hz), 20.0) << "seed 0, crowd of 2";
  // The same seed gives the same walk.
  EXPECT_EQ(EpisodeToJson(s.Run(options)), EpisodeToJson(e));
}

// A 300 s walk with three others: it runs to its end, and no plan fails
// (walkers who stop on the stairs can stand where a plan may not start:
// sim/episode.cc, PlanFromHere).
Episode WalkOf300s(const SimSetup& s, uint64_t seed) {
  EpisodeOptions walk;
  walk.seed = seed;
  walk.duration_s = 300.0;
  walk.crowd = 3;
  Episode e = s.Run(walk);
  EXPECT_EQ(e.frame_count(), 9001u) << "seed " << seed;
  EXPECT_EQ(e.planning_failures, 0) << "seed " << seed;
  return e;
}

// Four storeys, each flight beside the stairwell of the one below: four
// layers, three portals, and a plan from the ground floor to the top floor
// goes up every flight.
TEST(Storeys, APlanClimbsEveryFlightOfAFourStoreyHouse) {
  testing::HouseOptions tall;
  tall.upper_storeys = 3;
  const SimSetup s = House(tall);
  ASSERT_EQ(s.map->layer_count(), 4);
  EXPECT_EQ(s.map->portals().size(), 3u);
  EXPECT_EQ(s.map->region_count(), 1);
  const Planner planner(*s.map, *s.world);
  PlanOptions options;
  options.seed = 5;
  const PlanResult plan = planner.Plan(MapPoint{{2.0, 1.0}, 0}, MapPoint{{2.0, 1.0}, 3}, options);
  ASSERT_TRUE(plan.solved()) << plan.message;
  int changes = 0;
  for (size_t i = 1; i < plan.layers.size(); ++i) changes += plan.layers[i] != plan.layers[i - 1];
  EXPECT_EQ(changes, 3);
  const std::vector<double> heights = GroundAlong(*s.map, plan);
  EXPECT_NEAR(heights.front(), 0.15, 1e-3);
  EXPECT_NEAR(heights.back(), 9.0, 1e-3);
  // Walkers keep walking there: no run of failed legs ends an episode early
  // (walkers who stop on the stairs can stand where a plan may not start:
  // sim/episode.cc, PlanFromHere), and a walk goes up and down the flights.
  for (const uint64_t seed : {0, 1, 2}) {
    const Episode e = WalkOf300s(s, seed);
    std::set<long> floors;
    for (const Eigen::Vector3d& p : e.feet)
      if (std::abs(p.y() - 0.15) < 1e-3 || std::abs(std::remainder(p.y(), 3.0)) < 1e-3)
        floors.insert(std::lround(p.y() / 3.0));
    EXPECT_GE(floors.size(), 3u) << "seed " << seed << ": floors reached in 300 s";
  }
}

// Plausible futures walk the building too: from the foot of the stairs,
// looking up them, the set holds a future that climbs them to a place on the
// first floor and one that stays on the ground floor at the same (x, z),
// told apart by their layers; every point lies where a person can stand on
// its layer, and the ground rises by at most three risers between two points
// (0.55 m apart: two treads, and a cell of the grid's heights either side).
TEST(Storeys, PlausibleFuturesTakeTheStairs) {
  const SimSetup s = House();
  const std::vector<Destination> destinations = {{{2.0, 2.0}, "upstairs", PassingMeaning(), 1},
                                                 {{2.0, 2.0}, "downstairs", PassingMeaning(), 0}};
  const PlausibleFuturePlanner planner(*s.world, *s.map, destinations, EpisodeOptions{});
  WearerState state;
  state.position = {-4.0, -3.3};
  state.look_yaw = M_PI / 2;  // east, up the flight
  state.body_yaw = M_PI / 2;
  state.speed_mps = 1.0;
  state.preferred_speed_mps = 1.1;
  state.layer = 0;
  PlausibleFutureOptions options;
  options.random_destinations = 0;
  const std::vector<Eigen::Vector2d> still(30, state.position);  // 15 s at 2 Hz
  const std::vector<PlannedFuture> set = planner.Futures(state, still, 2.0, 3, options);
  const PlannedFuture* up = nullptr;
  const PlannedFuture* down = nullptr;
  for (const PlannedFuture& f : set) {
    ASSERT_EQ(f.layers.size(), f.points.size()) << f.destination;
    if (f.destination == "upstairs") up = &f;
    if (f.destination == "downstairs") down = &f;
    double ground = s.map->layer(0).GroundHeight(state.position);
    for (size_t i = 0; i < f.points.size(); ++i) {
      const WalkableMap& on = s.map->layer(f.layers[i]);
      EXPECT_TRUE(on.IsWalkable(f.points[i])) << f.destination << " point " << i << " on layer " << f.layers[i];
      EXPECT_LE(std::abs(on.GroundHeight(f.points[i]) - ground), 0.6) << f.destination << " point " << i;
      ground = on.GroundHeight(f.points[i]);
    }
  }
  ASSERT_NE(up, nullptr);
  ASSERT_NE(down, nullptr);
  EXPECT_EQ(up->layers.back(), 1);
  EXPECT_NEAR(s.map->layer(1).GroundHeight(up->points.back()), 3.0, 1e-3);
  for (const int layer : down->layers) EXPECT_EQ(layer, 0);
  EXPECT_NE(up->route_class, down->route_class);
  EXPECT_NEAR(up->weight, down->weight, 1e-9);
  // The set repeats, and a true future given on its layers stays first, as given.
  const std::vector<PlannedFuture> again = planner.Futures(state, up->points, 2.0, 3, options, up->layers);
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again.front().destination, "true");
  EXPECT_EQ(again.front().layers, up->layers);
  EXPECT_EQ(again.size(), 2u) << "the planned climb merges into the true one";
  EXPECT_THROW(planner.Futures(state, still, 2.0, 3, options, std::vector<int>(30, 7)), InputError);
}

// A stair core (tests/test_utility/two_storey_house.h, stair_core): dog-leg
// flights stacked storey over storey, as most buildings of three storeys or
// more have them. Each flight is a layer of its own, joined at its foot to
// the storey below and at its top to the storey above (sim/map_layers.h);
// every storey joins the next, a plan climbs every flight, and walks reach
// every floor. Six storeys join as three do: the portals do not shrink with
// the storeys (a cut of each flight between its two storeys' layers did, and
// joined none beyond four).
bool InCore(double x, double z) { return x > -3.45 && x < -0.19 && z > -3.85 && z < -1.55; }
// The switchback ramp's core (HouseOptions::ramps), from its foot to its half-landing.
bool InRampCore(double x, double z) { return x > -3.65 && x < 4.45 && z > -3.85 && z < -1.55; }

// A core of `upper` + 1 storeys: 2 upper + 1 layers joined by 2 upper
// portals in the core, one region; the feet on the first half-landing
// (`half_landing`, x and z) are on the first flight's layer; a plan from the
// ground floor to the top climbs onto each flight and off it, never a riser
// at once.
void ExpectTheCoreJoinsEveryStorey(testing::HouseOptions core, int upper, const Eigen::Vector2d& half_landing,
                                   bool (*in_core)(double, double)) {
  core.upper_storeys = upper;
  const SimSetup s = House(core);
  const std::string storeys = std::to_string(upper + 1) + " storeys";
  ASSERT_EQ(s.map->layer_count(), 2 * upper + 1) << storeys << " and " << upper << " flights";
  EXPECT_EQ(s.map->portals().size(), static_cast<size_t>(2 * upper)) << storeys;
  EXPECT_EQ(s.map->region_count(), 1) << storeys;
  for (const LayerPortal& portal : s.map->portals()) {
    EXPECT_TRUE(in_core(portal.point.x(), portal.point.y())) << portal.point.transpose();
  }
  // On a flight, between its ends, the feet are on the flight's own layer;
  // at a floor, on the storey's.
  EXPECT_EQ(s.map->LayerAt({half_landing.x(), 1.575, half_landing.y()}), upper + 1)
      << storeys << ": the first half-landing";
  EXPECT_EQ(s.map->LayerAt({-4.2, 3.0, -2.0}), 1) << storeys << ": the first floor's landing";
  const Planner planner(*s.map, *s.world);
  PlanOptions options;
  options.seed = 2;
  const PlanResult plan = planner.Plan(MapPoint{{2.0, 1.0}, 0}, MapPoint{{2.0, 1.0}, upper}, options);
  ASSERT_TRUE(plan.solved()) << storeys << ": " << plan.message;
  int changes = 0;
  for (size_t i = 1; i < plan.layers.size(); ++i) changes += plan.layers[i] != plan.layers[i - 1];
  EXPECT_EQ(changes, 2 * upper) << storeys << ": onto each flight and off it";
  const std::vector<double> heights = GroundAlong(*s.map, plan);
  EXPECT_NEAR(heights.front(), 0.15, 1e-3);
  EXPECT_NEAR(heights.back(), 3.0 * upper, 1e-3);
}

TEST(Storeys, AStairCoreOfStackedFlightsJoinsEveryStorey) {
  testing::HouseOptions stairs;
  stairs.stair_core = true;
  for (const int upper : {2, 3, 5}) {
    SCOPED_TRACE(std::to_string(upper + 1) + " storeys of dog-leg stairs");
    ExpectTheCoreJoinsEveryStorey(stairs, upper, {-0.8, -2.7}, InCore);
  }
  testing::HouseOptions core;
  core.stair_core = true;
  core.upper_storeys = 2;
  const SimSetup s = House(core);
  // Nobody stands for good: a crowd member that had stepped aside beside
  // the top flight's head stood wedged at the edge of the free space for
  // 250 s (seed 3) before walkers could work their way back to their path
  // (sim/episode.cc, PlaceAtOffset). Stays at destinations are far shorter.
  const auto longest_still_s = [](const std::vector<Eigen::Vector3d>& feet, double rate_hz) {
    size_t run = 0, longest = 0;
    for (size_t i = 1; i < feet.size(); ++i) {
      run = (feet[i] - feet[i - 1]).norm() < 1e-4 ? run + 1 : 0;
      longest = std::max(longest, run);
    }
    return static_cast<double>(longest) / rate_hz;
  };
  for (const uint64_t seed : {1, 3}) {
    const Episode e = WalkOf300s(s, seed);
    std::set<long> floors;
    for (size_t i = 0; i < e.feet.size(); ++i) {
      const Eigen::Vector3d& p = e.feet[i];
      const bool on_floor = std::abs(p.y() - 0.15) < 1e-3 || std::abs(std::remainder(p.y(), 3.0)) < 1e-3;
      if (on_floor) floors.insert(std::lround(p.y() / 3.0));
      ASSERT_TRUE(InHouse(p.x(), p.z())) << "seed " << seed << " frame " << i << ": " << p.transpose();
      ASSERT_TRUE(on_floor || InCore(p.x(), p.z()))
          << "seed " << seed << " frame " << i << ": in the air at " << p.transpose();
      if (i > 0) ASSERT_LE(std::abs(p.y() - e.feet[i - 1].y()), 0.2) << "seed " << seed << " frame " << i;
    }
    EXPECT_EQ(floors.size(), 3u) << "seed " << seed << ": floors reached in 300 s";
    EXPECT_LT(longest_still_s(e.feet, e.rate_hz), 60.0) << "seed " << seed << ": the wearer";
    for (size_t k = 0; k < e.crowd.size(); ++k)
      EXPECT_LT(longest_still_s(e.crowd[k].feet, e.rate_hz), 60.0) << "seed " << seed << ": crowd member " << k;
  }
}

// A switchback ramp core: each half of a storey's rise is one sloped plane
// (two triangles), stacked storey over storey as the dog-leg flights are. A
// ramp's plane is compared where the two overlap, not by its triangles' end
// heights, so stacked ramps become layers of their own as flights of treads
// do; the storeys keep their ends, clipped across the slope.
TEST(Storeys, ASwitchbackRampCoreJoinsEveryStoreyToo) {
  testing::HouseOptions ramps;
  ramps.stair_core = true;
  ramps.ramps = true;
  for (const int upper : {2, 4}) {
    SCOPED_TRACE(std::to_string(upper + 1) + " storeys of switchback ramps");
    ExpectTheCoreJoinsEveryStorey(ramps, upper, {3.8, -2.7}, InRampCore);
  }
  ramps.upper_storeys = 2;
  const SimSetup s = House(ramps);
  const Episode e = WalkOf300s(s, 1);
  std::set<long> floors;
  for (size_t i = 0; i < e.feet.size(); ++i) {
    const Eigen::Vector3d& p = e.feet[i];
    const bool on_floor = std::abs(p.y() - 0.15) < 1e-3 || std::abs(std::remainder(p.y(), 3.0)) < 1e-3;
    if (on_floor) floors.insert(std::lround(p.y() / 3.0));
    ASSERT_TRUE(on_floor || InRampCore(p.x(), p.z())) << "frame " << i << ": in the air at " << p.transpose();
    if (i > 0) ASSERT_LE(std::abs(p.y() - e.feet[i - 1].y()), 0.2) << "frame " << i;
  }
  EXPECT_EQ(floors.size(), 3u) << "floors reached in 300 s";
}

}  // namespace
}  // namespace futureloc::sim
