// Levels of a building the tests write themselves (a two-storey house as a
// BIM tool exports it, tests/test_utility/two_storey_house.h): every floor
// found with its area, the stairs joining the storeys, the indoor default
// walking the house's floors and stairs rather than the terrain around it, and
// door leaves left out as open.
#include "scenes/walkable_levels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "scenes/ground_grid.h"
#include "scenes/scene_io.h"
#include "scenes/scene_summary.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/two_storey_house.h"

namespace futureloc::scenes {
namespace {

// The house as a user would load it; `door_pattern` unset takes the default.
Scene LoadHouse(const testing::HouseOptions& house, Environment environment,
                const std::optional<std::string>& door_pattern = std::nullopt) {
  const auto path = testing::ScratchDir() / "house.gltf";
  testing::WriteTwoStoreyHouse(path, house);
  LoadOptions options;
  options.environment = environment;
  options.door_pattern = door_pattern;
  return LoadScene(path, options);
}

// The level nearest to `height`.
const WalkableLevel& LevelAt(const WalkableLevels& levels, double height) {
  EXPECT_FALSE(levels.levels.empty());
  return *std::min_element(levels.levels.begin(), levels.levels.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.height_m - height) < std::abs(b.height_m - height);
  });
}

size_t LevelIndex(const WalkableLevels& levels, double height) {
  return static_cast<size_t>(&LevelAt(levels, height) - levels.levels.data());
}

TEST(WalkableLevels, EveryFloorOfTheHouseIsALevelWithItsArea) {
  const Scene scene = LoadHouse({}, Environment::kIndoor);
  const WalkableLevels levels = FindWalkableLevels(scene);
  // Terrain, ground floor, first floor, roof; lowest first.
  ASSERT_EQ(levels.levels.size(), 4u);
  EXPECT_TRUE(std::is_sorted(levels.levels.begin(), levels.levels.end(),
                             [](const auto& a, const auto& b) { return a.height_m < b.height_m; }));
  const double heights[] = {0.0, 0.15, 3.0, 6.0};
  for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(levels.levels[k].height_m, heights[k], 0.01) << k;
  // Areas to a cell's rim (0.1 m cells): the terrain plate, the house's 80 m^2
  // and the first floor without its 4.3 x 1.2 m stairwell.
  EXPECT_NEAR(levels.levels[0].area_m2, 900.0, 900.0 * 0.02);
  EXPECT_NEAR(levels.levels[1].area_m2, 80.0, 80.0 * 0.03);
  EXPECT_NEAR(levels.levels[2].area_m2, 80.0 - 5.02 * 1.2, 80.0 * 0.03);
  EXPECT_NEAR(levels.levels[3].area_m2, 80.0, 80.0 * 0.03);
  // Floors are covered, terrain and roof are open to the sky.
  EXPECT_LT(levels.levels[0].covered_share, 0.15);
  EXPECT_GT(levels.levels[1].covered_share, 0.95);
  EXPECT_GT(levels.levels[2].covered_share, 0.95);
  EXPECT_EQ(levels.levels[3].covered_share, 0.0);
}

TEST(WalkableLevels, StairsJoinTheStoreysAndNothingJoinsTheRoof) {
  const WalkableLevels with = FindWalkableLevels(LoadHouse({}, Environment::kIndoor));
  const size_t ground = LevelIndex(with, 0.15), first = LevelIndex(with, 3.0), roof = LevelIndex(with, 6.0);
  EXPECT_TRUE(with.Joined(ground, first));
  EXPECT_FALSE(with.Joined(first, roof));
  // A 0.15 m step up from the terrain is walkable too.
  EXPECT_TRUE(with.Joined(LevelIndex(with, 0.0), ground));

  testing::HouseOptions no_stairs;
  no_stairs.stairs = false;
  const WalkableLevels without = FindWalkableLevels(LoadHouse(no_stairs, Environment::kIndoor));
  EXPECT_FALSE(without.Joined(LevelIndex(without, 0.15), LevelIndex(without, 3.0)));

  // Risers higher than the step height do not join.
  WalkableLevelOptions short_steps;
  short_steps.step_height_m = 0.15;
  const WalkableLevels strict = FindWalkableLevels(LoadHouse({}, Environment::kIndoor), short_steps);
  EXPECT_FALSE(strict.Joined(LevelIndex(strict, 0.15), LevelIndex(strict, 3.0)));
}

// The area of the scene's ground triangles (those labelled ground) whose
// centres lie in [low, high) m.
double GroundAreaBetween(const Scene& scene, double low, double high) {
  double area = 0.0;
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.label != PartLabel::kGround) continue;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
      const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
      const double y = (a.y() + b.y() + c.y()) / 3.0;
      if (y >= low && y < high) area += 0.5 * (b - a).cross(c - a).norm();
    }
  }
  return area;
}

TEST(WalkableLevels, AnIndoorSceneWalksItsBuildingNotTheTerrain) {
  // Indoor: the house's floors and the stairs between them, not the 900 m^2
  // terrain and not the roof.
  const Scene house = LoadHouse({}, Environment::kIndoor);
  EXPECT_NEAR(GroundAreaBetween(house, 0.1, 0.2), 80.0, 80.0 * 0.03) << "the ground floor";
  EXPECT_NEAR(GroundAreaBetween(house, 2.95, 3.05), 80.0 - 5.02 * 1.2, 80.0 * 0.03) << "the first floor";
  EXPECT_NEAR(GroundAreaBetween(house, 0.2, 2.95), 14 * 0.28 * 1.0, 0.01) << "the 14 treads";
  EXPECT_EQ(GroundAreaBetween(house, -1.0, 0.1), 0.0) << "the terrain";
  EXPECT_EQ(GroundAreaBetween(house, 3.05, 100.0), 0.0) << "the roof";
  const GroundGrid indoor = RasterizeGround(house);
  EXPECT_NEAR(indoor.GroundArea(), 80.0, 80.0 * 0.03) << "the house's footprint";
  EXPECT_TRUE(std::isnan(indoor.ground_height[0])) << "no ground at the terrain's corner";
  // Without stairs the storeys are not joined: the ground floor alone.
  testing::HouseOptions no_stairs;
  no_stairs.stairs = false;
  const Scene apart = LoadHouse(no_stairs, Environment::kIndoor);
  EXPECT_NEAR(GroundAreaBetween(apart, 0.1, 0.2), 80.0, 80.0 * 0.03);
  EXPECT_EQ(GroundAreaBetween(apart, 0.2, 100.0), 0.0);
  int c = 0, r = 0;
  const GroundGrid ground_floor = RasterizeGround(apart);
  ASSERT_TRUE(ground_floor.CellOf(-2.0f, 1.0f, c, r));
  EXPECT_NEAR(ground_floor.ground_height[ground_floor.Index(c, r)], 0.15, 1e-3);
  // Outdoor (and indoor scenes with no covered level): the lowest large level, the terrain.
  const GroundGrid outdoor = RasterizeGround(LoadHouse({}, Environment::kOutdoor));
  EXPECT_GT(outdoor.GroundArea(), 850.0);
}

TEST(WalkableLevels, ANamedLevelIsWalkedInsteadOfTheAutomaticChoice) {
  const auto path = testing::ScratchDir() / "house.gltf";
  testing::WriteTwoStoreyHouse(path);
  LoadOptions options;
  options.environment = Environment::kIndoor;
  options.walk_level = 2;  // terrain, ground floor, first floor, roof
  const GroundGrid first = RasterizeGround(LoadScene(path, options));
  EXPECT_NEAR(first.GroundArea(), 80.0 - 5.02 * 1.2, 80.0 * 0.03);
  int c = 0, r = 0;
  ASSERT_TRUE(first.CellOf(-2.0f, 1.0f, c, r));
  EXPECT_NEAR(first.ground_height[first.Index(c, r)], 3.0, 1e-3);
  ASSERT_TRUE(first.CellOf(-2.0f, -3.3f, c, r));
  EXPECT_TRUE(std::isnan(first.ground_height[first.Index(c, r)])) << "the stairwell has no floor";
  // Outdoors too: the roof.
  options.environment = Environment::kOutdoor;
  options.walk_level = 3;
  const GroundGrid roof = RasterizeGround(LoadScene(path, options));
  ASSERT_TRUE(roof.CellOf(0.0f, 0.0f, c, r));
  EXPECT_NEAR(roof.ground_height[roof.Index(c, r)], 6.0, 1e-3);
  // A level that does not exist is refused, naming the file and the levels there are.
  options.walk_level = 4;
  try {
    LoadScene(path, options);
    ADD_FAILURE() << "level 4 of 4 accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find("has 4 walkable levels at 0.00 m, 0.15 m, 3.00 m, 6.00 m"), std::string::npos) << message;
  }
  options.walk_level = 1;
  options.ground_pattern = "slab";
  EXPECT_THROW(LoadScene(path, options), InputError);
}

TEST(WalkableLevels, DoorLeavesAreLeftOutUnlessThePatternIsEmpty) {
  const auto has = [](const Scene& scene, const std::string& name) {
    return std::any_of(scene.meshes.begin(), scene.meshes.end(), [&](const Mesh& m) { return m.name == name; });
  };
  const Scene open = LoadHouse({}, Environment::kIndoor);
  EXPECT_FALSE(has(open, "Door_Front"));
  EXPECT_FALSE(has(open, "Door_Bedroom"));
  EXPECT_TRUE(has(open, "Walls_Level0"));
  const Scene closed = LoadHouse({}, Environment::kIndoor, "");
  EXPECT_TRUE(has(closed, "Door_Front"));
  EXPECT_TRUE(has(closed, "Door_Bedroom"));
  // A pattern that takes every mesh, or that does not parse, is refused in one line.
  EXPECT_THROW(LoadHouse({}, Environment::kIndoor, "."), InputError);
  EXPECT_THROW(LoadHouse({}, Environment::kIndoor, "(door"), InputError);
}

TEST(WalkableLevels, SceneInfoReportsEveryLevel) {
  const Scene scene = LoadHouse({}, Environment::kIndoor);
  const WalkableLevels levels = FindWalkableLevels(scene);
  const nlohmann::ordered_json info = SceneSummaryJson(scene, RasterizeGround(scene), "house.gltf", 0.1, {}, &levels);
  ASSERT_EQ(info["levels"].size(), 4u);
  EXPECT_NEAR(info["levels"][1]["area_m2"].get<double>(), 80.0, 80.0 * 0.03);
  // The floors are walked; the terrain and the roof are not.
  EXPECT_FALSE(info["levels"][0]["walked"].get<bool>());
  EXPECT_TRUE(info["levels"][1]["walked"].get<bool>());
  EXPECT_TRUE(info["levels"][2]["walked"].get<bool>());
  EXPECT_FALSE(info["levels"][3]["walked"].get<bool>());
  EXPECT_EQ(info["levels"][1]["component"], info["levels"][2]["component"]);
  const std::string text = SceneSummaryText(scene, RasterizeGround(scene), "house.gltf", 0.1, {}, &levels);
  EXPECT_NE(text.find("levels:      4"), std::string::npos) << text;
}

// An OBJ of named quads: each "o name" with its corners (counter-clockwise seen from where it faces).
std::string QuadsObj(const std::vector<std::pair<std::string, std::array<Eigen::Vector3f, 4>>>& quads) {
  std::string obj;
  int base = 1;
  for (const auto& [name, corners] : quads) {
    obj += "o " + name + "\n";
    for (const Eigen::Vector3f& p : corners)
      obj += "v " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    obj += "f " + std::to_string(base) + " " + std::to_string(base + 1) + " " + std::to_string(base + 2) + "\n";
    obj += "f " + std::to_string(base) + " " + std::to_string(base + 2) + " " + std::to_string(base + 3) + "\n";
    base += 4;
  }
  return obj;
}

// An upward quad over x in [x0, x1], z in [0, 10], rising from y0 to y1 along x.
std::pair<std::string, std::array<Eigen::Vector3f, 4>> Deck(const std::string& name, float x0, float x1, float y0,
                                                            float y1) {
  return {name,
          {Eigen::Vector3f(x0, y0, 0), Eigen::Vector3f(x0, y0, 10), Eigen::Vector3f(x1, y1, 10),
           Eigen::Vector3f(x1, y1, 0)}};
}

TEST(WalkableLevels, ARampJoinsTwoLevelsWithoutMergingThem) {
  // Two decks 1 m apart joined by a 10-degree ramp (5.67 m long): chained
  // neighbour to neighbour, the ramp's samples would make one level of all.
  const auto path = testing::ScratchDir() / "decks.obj";
  const float ramp = 1.0f / std::tan(10.0f * static_cast<float>(M_PI) / 180.0f);
  testing::WriteTextFile(path, QuadsObj({Deck("Lower", 0, 10, 0, 0), Deck("Ramp", 10, 10 + ramp, 0, 1),
                                         Deck("Upper", 10 + ramp, 20 + ramp, 1, 1)}));
  const WalkableLevels levels = FindWalkableLevels(LoadScene(path));
  ASSERT_EQ(levels.levels.size(), 2u);
  EXPECT_NEAR(levels.levels[0].height_m, 0.0, 1e-3);
  EXPECT_NEAR(levels.levels[1].height_m, 1.0, 1e-3);
  EXPECT_NEAR(levels.levels[0].area_m2, 100.0, 3.0);
  EXPECT_TRUE(levels.Joined(0, 1)) << "the ramp rises 1.8 cm per cell, well within a step";
}

// A switchback ramp core of four storeys (HouseOptions::ramps): the top of
// each ramp lies beside the foot of the next, so every ramp is reached from
// every floor through the others. Each ramp triangle joins the two storeys
// around its heights, as a stair's treads do, and no others.
TEST(WalkableLevels, EachRampOfASwitchbackCoreJoinsTheStoreysAroundIt) {
  testing::HouseOptions core;
  core.stair_core = true;
  core.ramps = true;
  core.upper_storeys = 3;
  const Scene scene = LoadHouse(core, Environment::kIndoor);
  const WalkableLevels levels = FindWalkableLevels(scene);
  std::vector<const Mesh*> meshes;
  for (const Mesh& mesh : scene.meshes) meshes.push_back(&mesh);
  const std::vector<double> floors = {0.15, 3.0, 6.0, 9.0};
  size_t ramp_triangles = 0;
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (meshes[m]->name.find("Ramp_Level") == std::string::npos) continue;
    for (size_t t = 0; t < meshes[m]->triangle_count(); ++t) {
      const uint64_t reach = levels.triangle_reach[m][t];
      if (levels.triangle_level[m][t] >= 0 || reach == 0) continue;  // the half-landing's slab, its sides
      ++ramp_triangles;
      float low = 1e9f, high = -1e9f;
      for (int k = 0; k < 3; ++k) {
        low = std::min(low, meshes[m]->positions[meshes[m]->indices[3 * t + k]].y());
        high = std::max(high, meshes[m]->positions[meshes[m]->indices[3 * t + k]].y());
      }
      // The storey it belongs to: the floor at or below its middle.
      const double middle = 0.5 * (low + high);
      size_t storey = 0;
      while (storey + 1 < floors.size() && floors[storey + 1] <= middle) ++storey;
      const uint64_t expected =
          (uint64_t{1} << LevelIndex(levels, floors[storey])) | (uint64_t{1} << LevelIndex(levels, floors[storey + 1]));
      EXPECT_EQ(reach, expected) << meshes[m]->name << " triangle " << t << " at " << low << " to " << high << " m";
    }
  }
  EXPECT_GE(ramp_triangles, 12u) << "three storeys of two ramps (two triangles each) at least";
  for (size_t k = 0; k + 1 < floors.size(); ++k)
    EXPECT_TRUE(levels.Joined(LevelIndex(levels, floors[k]), LevelIndex(levels, floors[k + 1])));
}

TEST(WalkableLevels, ALongSliverAndAHugeTerrainStayCheap) {
  // A floor and a sliver 28 km long and half a metre wide, diagonal: its
  // bounding box is 4e10 cells of 0.1 m, its rows 2e5, its area 5,000 m^2.
  // The rasterisation walks rows, so this takes a moment, not hours.
  const auto dir = testing::ScratchDir();
  std::string sliver = QuadsObj({Deck("Floor", 0, 10, 0, 0)});
  sliver += "o Sliver\nv -10000 0.5 -10000\nv 10000 0.5 10000.5\nv 10000 0.5 10001\nf 5 6 7\n";
  testing::WriteTextFile(dir / "sliver.obj", sliver);
  const WalkableLevels thin = FindWalkableLevels(LoadScene(dir / "sliver.obj"));
  EXPECT_NEAR(thin.cell_m, 0.1, 1e-9);
  ASSERT_FALSE(thin.levels.empty());
  EXPECT_NEAR(thin.levels[0].area_m2, 100.0, 3.0);
  // A 1 x 1 km terrain with the cap at 10^5 samples: the cell grows to about
  // 3.2 m and the level keeps its area.
  testing::WriteTextFile(dir / "terrain.obj",
                         QuadsObj({{"Terrain",
                                    {Eigen::Vector3f(-500, 0, -500), Eigen::Vector3f(-500, 0, 500),
                                     Eigen::Vector3f(500, 0, 500), Eigen::Vector3f(500, 0, -500)}}}));
  WalkableLevelOptions capped;
  capped.max_samples = 1e5;
  const WalkableLevels terrain = FindWalkableLevels(LoadScene(dir / "terrain.obj"), capped);
  EXPECT_NEAR(terrain.cell_m, std::sqrt(1e6 / 1e5), 1e-6);
  ASSERT_EQ(terrain.levels.size(), 1u);
  EXPECT_NEAR(terrain.levels[0].area_m2, 1e6, 1e6 * 0.02);
}

TEST(WalkableLevels, DoorsStayOutdoorsAndThePatternReadsNamesOneByOne) {
  const auto has = [](const Scene& scene, const std::string& name) {
    return std::any_of(scene.meshes.begin(), scene.meshes.end(), [&](const Mesh& m) { return m.name == name; });
  };
  // Outdoors the default keeps doors (a street's parked cars keep theirs).
  EXPECT_TRUE(has(LoadHouse({}, Environment::kOutdoor), "Door_Front"));
  // An OBJ's root node is named after the file: a file named for a door
  // frame neither refuses the import nor spares its doors.
  const auto path = testing::ScratchDir() / "door_frame_demo.obj";
  testing::WriteTextFile(path, QuadsObj({Deck("Floor", 0, 10, 0, 0),
                                         {"Door_01",
                                          {Eigen::Vector3f(5, 0, 5), Eigen::Vector3f(6, 0, 5), Eigen::Vector3f(6, 2, 5),
                                           Eigen::Vector3f(5, 2, 5)}},
                                         {"DoorFrame_01",
                                          {Eigen::Vector3f(5, 2, 5), Eigen::Vector3f(6, 2, 5),
                                           Eigen::Vector3f(6, 2.2f, 5), Eigen::Vector3f(5, 2.2f, 5)}}}));
  LoadOptions indoor;
  indoor.environment = Environment::kIndoor;
  const Scene scene = LoadScene(path, indoor);
  EXPECT_FALSE(has(scene, "Door_01"));
  EXPECT_TRUE(has(scene, "DoorFrame_01"));
  EXPECT_TRUE(has(scene, "Floor"));
}

TEST(WalkableLevels, BadOptionsAreRefused) {
  WalkableLevelOptions options;
  options.step_height_m = -1.0;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.max_slope_deg = std::nan("");
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.cover_min_m = 9.0;
  EXPECT_THROW(options.Check(), InputError);
}

}  // namespace
}  // namespace futureloc::scenes
