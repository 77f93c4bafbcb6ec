// External scenes in corpora: a mesh the test writes as a foreign file
// (plain OBJ, Z up, millimetres: nothing futureloc's own importer could
// recognise) gets units beside a family; the config refuses bad entries and
// generation refuses missing, unreadable, hostile and changed files before any
// unit starts; the bytes do not depend on workers or shards.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/image_io.h"
#include "core/npy.h"
#include "corpus/config.h"
#include "corpus/external_scene.h"
#include "corpus/generation.h"
#include "corpus/labels.h"
#include "corpus/layout.h"
#include "corpus/maintenance.h"
#include "predictor/frame_record.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "sim/collision_world.h"
#include "sim/destination_choice.h"
#include "sim/map_destinations.h"
#include "sim/walkable_map.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/two_storey_house.h"

namespace futureloc::corpus {
namespace {
namespace fs = std::filesystem;

// The office of seed 5 as another tool would write it: one object per mesh
// under a plain name, Z up (a Y-up point (x, y, z) is (x, -z, y)), millimetres.
void WriteForeignObj(const fs::path& path) {
  const scenes::Scene scene = scenes::MakeScene("office", 5);
  std::ofstream out(path);
  size_t base = 1;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const scenes::Mesh& mesh = scene.meshes[m];
    out << "o part" << m << "\n";
    for (const Eigen::Vector3f& p : mesh.positions)
      out << fmt::format("v {:.3f} {:.3f} {:.3f}\n", 1000 * p.x(), -1000 * p.z(), 1000 * p.y());
    for (size_t t = 0; t < mesh.triangle_count(); ++t)
      out << fmt::format("f {} {} {}\n", base + mesh.indices[3 * t], base + mesh.indices[3 * t + 1],
                         base + mesh.indices[3 * t + 2]);
    base += mesh.positions.size();
  }
}

// A config file beside the mesh: one office scene and the foreign mesh with
// two units; `extra` adds keys to the external entry.
fs::path WriteConfig(const fs::path& dir, const std::string& mesh = "meshes/house.obj", const std::string& extra = "") {
  fs::path config = dir / "corpus.yaml";
  testing::WriteTextFile(config, fmt::format(R"(scenes: {{office: 1}}
duration_s: 16.5
width: 320
height: 240
num_disparities: 48
external_scenes:
  - file: {}
    up: z
    unit_scale: 0.001
    environment: indoor
    weight: 2
{})",
                                             mesh, extra));
  return config;
}

struct Fixture {
  fs::path dir, config_file;
  CorpusConfig config;
};

Fixture MakeFixture() {
  setenv("LP_NUM_THREADS", "1", 1);
  Fixture f;
  f.dir = testing::ScratchDir();
  fs::create_directories(f.dir / "meshes");
  WriteForeignObj(f.dir / "meshes" / "house.obj");
  f.config_file = WriteConfig(f.dir);
  f.config = ReadCorpusConfig(f.config_file, CorpusConfig());
  return f;
}

GenerationRequest Request(const CorpusConfig& config, const fs::path& output, int jobs = 1, int shard = 0,
                          int num_shards = 1) {
  GenerationRequest request;
  request.config = config;
  request.output = output;
  request.jobs = jobs;
  request.shard = shard;
  request.num_shards = num_shards;
  if (const char* program = std::getenv("FUTURELOC_BIN"); program && *program) request.worker_program = program;
  return request;
}

std::map<std::string, std::string> Files(const fs::path& root) { return testing::FilesUnder(root, "shards/"); }

std::string InputErrorOf(const std::function<void()>& work) {
  try {
    work();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ExternalScenes, ConfigResolvesPathsAndKeepsTheEntry) {
  const Fixture f = MakeFixture();
  ASSERT_EQ(f.config.external_scenes.size(), 1u);
  const ExternalScene& entry = f.config.external_scenes[0];
  EXPECT_EQ(entry.file, fs::absolute(f.dir / "meshes" / "house.obj").lexically_normal());
  EXPECT_EQ(entry.name, "house");
  EXPECT_EQ(entry.weight, 2);
  // Units: the office's walker, then the house's two.
  const std::vector<CorpusUnit> units = CorpusUnits(f.config);
  ASSERT_EQ(units.size(), 3u);
  EXPECT_EQ(units[1].name(), "0001-house-s00-w00");
  EXPECT_EQ(units[2].external, 0);
  EXPECT_NE(units[1].walker_seed, units[2].walker_seed);
  // corpus.json's config reads back to the same text.
  CorpusConfig checked = f.config;
  CheckExternalScenes(checked);
  EXPECT_EQ(checked.external_scenes[0].xxh3, FileChecksum(entry.file));
  EXPECT_EQ(CorpusConfigFromJson(checked.ToJson(), "corpus.json", CorpusConfig()).ToJson(), checked.ToJson());
}

TEST(ExternalScenes, BadEntriesAreRefusedInOneLineNamingTheKey) {
  const fs::path dir = testing::ScratchDir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"    colour: red\n", "external_scenes[0].colour: unknown key"},
      {"    up: x\n", "external_scenes[0].up: must be 'y' or 'z'"},
      {"    name: office\n", "external_scenes[0].name: 'office' is a family's name"},
      {"    name: Big-House\n", "external_scenes[0].name:"},
      {"    ground_pattern: \"([\"\n", "external_scenes[0].ground_pattern:"},
      {"    xxh3: nothex\n", "external_scenes[0].xxh3:"},
  };
  for (const auto& item : cases) {
    // Plain references: clang 14 cannot capture structured bindings in lambdas.
    const std::string& extra = item.first;
    const std::string& expected = item.second;
    const std::string message = InputErrorOf([&] { ReadCorpusConfig(WriteConfig(dir, "house.obj", extra), {}); });
    EXPECT_NE(message.find(expected), std::string::npos) << extra << " gave: " << message;
    EXPECT_NE(message.find("corpus.yaml"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  testing::WriteTextFile(dir / "scale.yaml",
                         "external_scenes: [{file: house.obj, environment: indoor, unit_scale: -1}]\n");
  EXPECT_NE(
      InputErrorOf([&] { ReadCorpusConfig(dir / "scale.yaml", {}); }).find("external_scenes[0].unit_scale: must be"),
      std::string::npos);
  const std::string format = InputErrorOf([&] { ReadCorpusConfig(WriteConfig(dir, "house.txt"), {}); });
  EXPECT_NE(format.find("unsupported mesh format"), std::string::npos) << format;
  testing::WriteTextFile(dir / "two.yaml", R"(scenes: {}
external_scenes:
  - {file: a/house.obj, environment: indoor}
  - {file: b/house.obj, environment: outdoor}
)");
  EXPECT_NE(InputErrorOf([&] { ReadCorpusConfig(dir / "two.yaml", {}); }).find("also the name of external_scenes[0]"),
            std::string::npos);
  testing::WriteTextFile(dir / "noenv.yaml", "external_scenes: [{file: house.obj}]\n");
  EXPECT_NE(InputErrorOf([&] { ReadCorpusConfig(dir / "noenv.yaml", {}); }).find("environment: is required"),
            std::string::npos);
}

TEST(ExternalScenes, UnitsFromAForeignMeshVerify) {
  const Fixture f = MakeFixture();
  const fs::path out = f.dir / "corpus";
  Generate(Request(f.config, out));
  const VerifyReport report = VerifyCorpus(out);
  for (const std::string& problem : report.problems) ADD_FAILURE() << problem;
  EXPECT_EQ(report.complete_units, 3u);
  // The imported house, as the corpus keeps it: in metres, Y up, with the
  // floor found as ground (the office's own floor is at y = 0).
  const scenes::Scene kept = scenes::LoadScene(out / "scenes" / "house-s00.glb");
  const scenes::SceneStats stats = scenes::ComputeStats(kept);
  const scenes::SceneStats office = scenes::ComputeStats(scenes::MakeScene("office", 5));
  EXPECT_NEAR(stats.bounds.min().y(), office.bounds.min().y(), 0.01);
  EXPECT_NEAR(stats.bounds.max().x(), office.bounds.max().x(), 0.01);
  EXPECT_GT(stats.triangles_by_label[static_cast<int>(scenes::PartLabel::kGround)], 0u);
  // Every frame of the house is indoor and walks on that floor.
  size_t house_frames = 0;
  for (const std::string& line : testing::Lines(testing::ReadTextFile(out / "manifest.jsonl"))) {
    const nlohmann::json record = nlohmann::json::parse(line);
    if (record["unit"].get<std::string>().find("-house-") == std::string::npos) continue;
    ++house_frames;
    EXPECT_EQ(record["scene"]["environment"], "indoor");
    EXPECT_EQ(record["scene"]["file"], "scenes/house-s00.glb");
    EXPECT_NEAR(record["future_world"][0][1].get<double>(), 0.0, 0.05);
  }
  EXPECT_EQ(house_frames, 2 * PlannedFrames(f.config));
  // No destinations in the file: the walks go to places derived from the map.
  const nlohmann::json episode =
      nlohmann::json::parse(testing::ReadTextFile(out / "episodes" / "0001-house-s00-w00" / "episode.json"));
  ASSERT_FALSE(episode["legs"].empty());
  for (const nlohmann::json& leg : episode["legs"])
    EXPECT_TRUE(leg["kind"] == "room" || leg["kind"] == "doorway" || leg["kind"] == "corridor_end" ||
                leg["kind"] == "random")
        << leg;
}

// A two-storey house as a BIM tool exports it (glTF, doors, stairs, a terrain
// plate around it), twice: by default, the whole house (both floors and the
// stairs), and with its first floor alone (`level: 2`, the third level from
// below after the terrain and the ground floor). Its units verify; each walk
// stays inside the house, on its floors or its stairs (the first-floor unit
// on that floor); every pixel the renderer labels ground lies on a floor or a
// tread; and the exact ground labels are those of the floor the wearer
// stands on: on either floor, the floor around the wearer is seen.
TEST(ExternalScenes, AHouseFromABimToolGivesUnitsOnEachStorey) {
  setenv("LP_NUM_THREADS", "1", 1);
  const fs::path dir = testing::ScratchDir();
  testing::WriteTwoStoreyHouse(dir / "house.gltf");
  testing::WriteTextFile(dir / "corpus.yaml", R"(scenes: {}
duration_s: 90
sample_rate_hz: 0.2
width: 320
height: 240
num_disparities: 48
external_scenes:
  - file: house.gltf
    environment: indoor
    weight: 1
  - file: house.gltf
    name: house_first_floor
    environment: indoor
    level: 2
    weight: 1
)");
  const CorpusConfig config = ReadCorpusConfig(dir / "corpus.yaml", CorpusConfig());
  Generate(Request(config, dir / "corpus"));
  const VerifyReport report = VerifyCorpus(dir / "corpus");
  for (const std::string& problem : report.problems) ADD_FAILURE() << problem;
  EXPECT_EQ(report.complete_units, 2u);
  // The staircase (tests/test_utility/two_storey_house.h) and the floors.
  const auto on_stairs = [](const Eigen::Vector3d& p) {
    return p.x() > -3.55 && p.x() < -3.5 + 14 * 0.28 + 0.05 && p.z() > -3.85 && p.z() < -2.75 && p.y() > 0.1 &&
           p.y() < 3.05;
  };
  const auto on_floor = [](const Eigen::Vector3d& p, double tolerance) {
    return std::abs(p.y() - 0.15) < tolerance || std::abs(p.y() - 3.0) < tolerance;
  };
  std::map<std::string, size_t> ground_pixels, frames;
  std::map<std::string, std::set<int>> floors_walked;
  std::map<std::string, size_t> other_floor_futures;  // alternatives that end a floor from the wearer's
  for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(dir / "corpus")) {
    const bool first_floor = r.unit->find("first_floor") != std::string::npos;
    ++frames[*r.unit];
    for (const Eigen::Vector3d& p : r.future_world) {
      if (first_floor)
        EXPECT_NEAR(p.y(), 3.0, 0.01) << r.source << ": the walk leaves its storey";
      else
        EXPECT_TRUE(on_floor(p, 0.01) || on_stairs(p))
            << r.source << ": the walk leaves the ground at " << p.transpose();
      EXPECT_TRUE(std::abs(p.x()) < 5.0 && std::abs(p.z()) < 4.0) << r.source << ": the walk leaves the house";
    }
    // The frame's other plausible futures keep to the ground too, and in the
    // whole house some go up or down the stairs to the other floor (they are
    // planned over both layers).
    if (r.plausible_futures) {
      for (size_t f = 1; f < r.plausible_futures->futures.size(); ++f) {
        const std::vector<Eigen::Vector3d>& world = r.plausible_futures->futures[f].world;
        if (world.empty()) continue;
        for (const Eigen::Vector3d& p : world)
          EXPECT_TRUE(first_floor ? std::abs(p.y() - 3.0) < 0.01 : on_floor(p, 0.01) || on_stairs(p))
              << r.source << ": plausible future " << f << " leaves the ground at " << p.transpose();
        const double start_y = r.future_world.empty() ? world.front().y() : r.future_world.front().y();
        if (std::abs(world.back().y() - start_y) > 2.5) ++other_floor_futures[*r.unit];
      }
    }
    const Image<uint8_t> parts = DecodePngGray8(testing::ReadTextFile(r.Resolve(r.labels_semantic)), r.labels_semantic);
    const Image<uint16_t> depth = DecodePngGray16(testing::ReadTextFile(r.Resolve(r.depth_exact)), r.depth_exact);
    for (int v = 0; v < parts.height(); v += 2)
      for (int u = 0; u < parts.width(); u += 2) {
        if (parts.at(u, v) != static_cast<uint8_t>(scenes::PartLabel::kGround) || depth.at(u, v) == 0) continue;
        const Eigen::Vector3d world = r.world_from_camera * r.intrinsics.Unproject(u, v, depth.at(u, v) * 0.001);
        if (first_floor)
          ASSERT_NEAR(world.y(), 3.0, 0.03) << r.source << " pixel " << u << ", " << v;
        else
          ASSERT_TRUE(on_floor(world, 0.03) || on_stairs(world)) << r.source << " pixel " << u << ", " << v;
        ++ground_pixels[*r.unit];
      }
    // The wearer's floor, where it stands on one: the exact labels around it
    // are that floor's. Labelled by the other floor's map, the first floor
    // would be hidden under its own slab (occluded), and the ground floor
    // would show no ground beyond the stairwell.
    const Eigen::Vector3d feet = r.world_from_camera.translation() - Eigen::Vector3d(0, r.wearer->eye_height_m, 0);
    if (!on_floor(feet, 0.01)) continue;
    floors_walked[*r.unit].insert(std::abs(feet.y() - 3.0) < 0.01 ? 1 : 0);
    const NpyArray labels = ReadNpy(r.Resolve(r.labels_egospace));
    ASSERT_EQ(labels.dtype, "|u1");
    size_t visible = 0, free_in_view = 0;
    for (const char code : labels.data) {
      const auto label = static_cast<GroundLabel>(static_cast<uint8_t>(code));
      visible += label == GroundLabel::kVisible;
      free_in_view += label == GroundLabel::kVisible || label == GroundLabel::kOccluded;
    }
    EXPECT_GT(visible, free_in_view / 4) << r.source << ": " << visible << " of " << free_in_view
                                         << " free cells in view are visible";
  }
  ASSERT_EQ(frames.size(), 2u);
  for (const auto& [unit, count] : frames) {
    EXPECT_EQ(count, PlannedFrames(config)) << unit;  // frames per unit
    EXPECT_GT(ground_pixels[unit], 1000u) << unit;
  }
  for (const auto& [unit, count] : frames)
    if (unit.find("first_floor") == std::string::npos)
      EXPECT_GT(other_floor_futures[unit], 0u) << unit << ": no plausible future takes the stairs";
  // The whole house's walk (75 s of frames) has frames on both floors; the first floor's on that one.
  ASSERT_EQ(floors_walked.size(), 2u);
  for (const auto& [unit, floors] : floors_walked)
    EXPECT_EQ(floors, (unit.find("first_floor") != std::string::npos ? std::set<int>{1} : std::set<int>{0, 1})) << unit;
}

TEST(ExternalScenes, SceneInfoListsTheDerivedDestinations) {
  const Fixture f = MakeFixture();
  const fs::path mesh = f.dir / "meshes" / "house.obj";
  const testing::CommandResult info = testing::RunFutureloc(
      {"-q", "scene", "info", mesh.string(), "--json", "--up", "z", "--unit-scale", "0.001", "--indoor"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json listed = nlohmann::json::parse(info.out)["derived_destinations"];
  // What the walkers of a corpus use: the same rule on the same import.
  const scenes::Scene scene = LoadExternalScene(f.config.external_scenes[0]);
  const sim::CollisionWorld world(scene);
  const sim::WalkableMap map(scene, world);
  const std::vector<sim::Destination> expected = sim::MapDerivedDestinations(map);
  ASSERT_EQ(listed.size(), expected.size());
  std::set<std::string> kinds;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(listed[i]["kind"], expected[i].kind);
    EXPECT_NEAR(listed[i]["position"][0].get<double>(), expected[i].point.x(), 1e-3);
    EXPECT_NEAR(listed[i]["position"][2].get<double>(), expected[i].point.y(), 1e-3);
    EXPECT_NEAR(listed[i]["position"][1].get<double>(), 0.0, 0.05);  // on the office's floor
    kinds.insert(expected[i].kind);
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"room", "doorway", "corridor_end"}));  // an office has all three
}

TEST(ExternalScenes, ADestinationsFileGivesTheDestinations) {
  Fixture f = MakeFixture();
  // Two seats on the office's corridor floor, in the imported (Y-up, metre) world.
  const scenes::Scene office = scenes::MakeScene("office", 5);
  std::vector<Eigen::Vector3f> seats;
  for (const scenes::PointOfInterest& poi : office.pois)
    if (seats.size() < 4) seats.push_back(poi.position);
  nlohmann::json list = nlohmann::json::array();
  for (const Eigen::Vector3f& p : seats) list.push_back({{"kind", "seat"}, {"position", {p.x(), p.y(), p.z()}}});
  testing::WriteTextFile(f.dir / "meshes" / "seats.json", list.dump());
  f.config = ReadCorpusConfig(WriteConfig(f.dir, "meshes/house.obj", "    destinations: meshes/seats.json\n"), {});
  const scenes::Scene house = LoadExternalScene(f.config.external_scenes[0]);
  ASSERT_EQ(house.pois.size(), seats.size());
  for (const scenes::PointOfInterest& poi : house.pois) EXPECT_EQ(poi.kind, scenes::PoiKind::kSeat);
  testing::WriteTextFile(f.dir / "meshes" / "seats.json", R"([[1, 2], {"position": [0, 0, 0], "kind": "sofa"}])");
  const std::string bad = InputErrorOf([&] { LoadExternalScene(f.config.external_scenes[0]); });
  EXPECT_NE(bad.find("seats.json: destination 0: a position must be [x, y, z]"), std::string::npos) << bad;
}

TEST(ExternalScenes, MissingUnreadableOrHostileFilesStopTheRunBeforeAnyUnit) {
  const Fixture f = MakeFixture();
  const fs::path meshes = f.dir / "meshes";
  fs::create_directories(meshes / "folder.obj");
  testing::WriteTextFile(meshes / "garbage.obj", "this is not a mesh\n\x01\x02\x03\n");
  // A PLY header that claims two billion vertices in a file of a few bytes.
  testing::WriteTextFile(meshes / "bomb.ply",
                         "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                         "property float y\nproperty float z\nend_header\n0000");
  for (const std::string& name : std::vector<std::string>{"absent.obj", "folder.obj", "garbage.obj", "bomb.ply"}) {
    const CorpusConfig config = ReadCorpusConfig(WriteConfig(f.dir, "meshes/" + name), {});
    const fs::path out = f.dir / ("out-" + name);
    const std::string message = InputErrorOf([&] { Generate(Request(config, out)); });
    EXPECT_NE(message.find((meshes / name).string()), std::string::npos) << name << " gave: " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(out / "corpus.json")) << name << ": the run started";
  }
}

TEST(ExternalScenes, AChangedFileIsNoticedByVerifyAndResume) {
  const Fixture f = MakeFixture();
  const fs::path out = f.dir / "corpus";
  Generate(Request(f.config, out));
  const fs::path mesh = f.dir / "meshes" / "house.obj";
  std::ofstream(mesh, std::ios::app) << "# edited\n";
  const VerifyReport report = VerifyCorpus(out);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_NE(report.problems[0].find(mesh.string() + ": external scene 'house' changed"), std::string::npos);
  GenerationRequest resume = Request(f.config, out);
  resume.resume = true;
  const std::string message = InputErrorOf([&] { Generate(resume); });
  EXPECT_NE(message.find(mesh.string() + ": its content changed"), std::string::npos) << message;
}

TEST(ExternalScenes, BytesDoNotDependOnWorkersOrShards) {
  const Fixture f = MakeFixture();
  Generate(Request(f.config, f.dir / "one"));
  Generate(Request(f.config, f.dir / "two", /*jobs=*/2));
  EXPECT_EQ(Files(f.dir / "two"), Files(f.dir / "one"));
  std::vector<fs::path> shards;
  for (int shard = 0; shard < 2; ++shard) {
    shards.push_back(f.dir / fmt::format("shard{}", shard));
    Generate(Request(f.config, shards.back(), 1, shard, 2));
  }
  EXPECT_EQ(MergeCorpora(shards, f.dir / "merged"), 3u);
  EXPECT_EQ(Files(f.dir / "merged"), Files(f.dir / "one"));
  EXPECT_TRUE(VerifyCorpus(f.dir / "merged").ok());
}

}  // namespace
}  // namespace futureloc::corpus
