// futureloc scene make | info | map | families
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/json_text.h"
#include "core/log.h"
#include "scenes/families.h"
#include "scenes/ground_grid.h"
#include "scenes/overhead_map.h"
#include "scenes/scene_io.h"
#include "scenes/scene_summary.h"
#include "scenes/walkable_levels.h"
#include "sim/collision_world.h"
#include "sim/destination_choice.h"
#include "sim/walkable_map.h"

namespace futureloc::app {
namespace {

using namespace futureloc::scenes;

struct MakeFlags {
  std::string family;
  uint64_t seed = 0;
  std::vector<std::string> sets;
  std::string output;
  std::string map;
};

struct InfoFlags {
  std::string file;
  bool json = false;
  double cell = 0.1;
  double step_height = 0.2;  // scenes::WalkableLevelOptions::step_height_m
  LoadFlags load;
};

struct MapFlags {
  std::string file;
  std::string output;
  double cell = 0.1;
  bool no_pois = false;
  LoadFlags load;
};

FamilyOptions ParseSets(const std::vector<std::string>& sets) {
  FamilyOptions options;
  for (const std::string& text : sets) {
    try {
      const auto [name, value] = ParseOptionAssignment(text);
      options[name] = value;
    } catch (const InputError& e) {
      throw UsageError(std::string("--set ") + e.what());
    }
  }
  return options;
}

GroundGrid GridFor(const Scene& scene, double cell) {
  GroundGridOptions options;
  options.cell_m = cell;
  try {
    options.Check();
  } catch (const InputError& e) {
    throw UsageError(std::string("--cell: ") + e.what());  // names the flag, unlike CheckAsUsage
  }
  return RasterizeGround(scene, options);
}

void RunMake(const MakeFlags& flags) {
  RequireExtension(flags.output, ".glb,.obj", "output");
  if (!FindFamily(flags.family)) {
    std::string known;
    for (const FamilyInfo& f : Families()) known += (known.empty() ? "" : ", ") + f.name;
    throw UsageError(fmt::format("unknown family '{}' (known: {})", flags.family, known));
  }
  FamilyOptions options = ParseSets(flags.sets);
  Scene scene;
  try {
    scene = MakeScene(flags.family, flags.seed, options);
  } catch (const InputError& e) {
    throw UsageError(e.what());  // a bad --set value is a usage error
  }
  PrepareOutputFile(flags.output);
  SaveScene(scene, flags.output);
  LogInfo("wrote {}: {} family, seed {}, {} triangles, {} meshes, {} points of interest", flags.output, flags.family,
          flags.seed, scene.TriangleCount(), scene.meshes.size(), scene.pois.size());
  if (!flags.map.empty()) {
    RequireExtension(flags.map, ".png", "map");
    PrepareOutputFile(flags.map);
    WritePng(flags.map, RenderOverheadMap(scene, GridFor(scene, 0.1)));
    LogInfo("wrote {}", flags.map);
  }
}

// What walkers use in a scene without points of interest (sim/map_destinations.h), on every layer.
std::vector<DerivedDestination> DerivedDestinations(const Scene& scene) {
  if (!scene.pois.empty()) return {};
  const sim::CollisionWorld world(scene);
  const sim::WalkableMap map(scene, world);
  std::vector<DerivedDestination> derived;
  for (const sim::Destination& d : sim::MapDerivedDestinations(map))
    derived.push_back({d.kind, Eigen::Vector3f(static_cast<float>(d.point.x()),
                                               static_cast<float>(map.layer(d.layer).GroundHeight(d.point)),
                                               static_cast<float>(d.point.y()))});
  return derived;
}

void RunInfo(const InfoFlags& flags) {
  const Scene scene = LoadScene(flags.file, flags.load.ToOptions());
  const GroundGrid grid = GridFor(scene, flags.cell);
  const std::vector<DerivedDestination> derived = DerivedDestinations(scene);
  WalkableLevelOptions level_options;
  level_options.step_height_m = flags.step_height;
  const WalkableLevels levels = FindWalkableLevels(scene, level_options);
  if (flags.json)
    PrintJson(SceneSummaryJson(scene, grid, flags.file, flags.cell, derived, &levels), 2);
  else
    std::fputs(SceneSummaryText(scene, grid, flags.file, flags.cell, derived, &levels).c_str(), stdout);
}

void RunMap(const MapFlags& flags) {
  RequireExtension(flags.output, ".png", "output");
  const Scene scene = LoadScene(flags.file, flags.load.ToOptions());
  OverheadStyle style;
  style.draw_pois = !flags.no_pois;
  const Image<uint8_t> image = RenderOverheadMap(scene, GridFor(scene, flags.cell), style);
  PrepareOutputFile(flags.output);
  WritePng(flags.output, image);
  LogInfo("wrote {} ({}x{})", flags.output, image.width(), image.height());
}

void RunFamilies(bool verbose) {
  for (const FamilyInfo& family : Families()) {
    std::printf("%-10s %-8s %s\n", family.name.c_str(), std::string(EnvironmentName(family.environment)).c_str(),
                family.description.c_str());
    if (!verbose) continue;
    std::vector<ParamSpec> specs = family.params;
    specs.insert(specs.end(), CommonParamSpecs().begin(), CommonParamSpecs().end());
    for (const ParamSpec& spec : specs)
      std::printf("    --set %s=%g   [%g, %g]%s  %s\n", spec.name.c_str(), spec.default_value, spec.min_value,
                  spec.max_value, spec.integer ? " integer" : "", spec.description.c_str());
  }
}

}  // namespace

void RegisterSceneCommands(CLI::App& app, Action& action) {
  CLI::App* scene = app.add_subcommand("scene", "make, inspect and draw scenes");
  scene->require_subcommand(1);

  auto make = std::make_shared<MakeFlags>();
  CLI::App* make_cmd = scene->add_subcommand("make", "generate a procedural scene and write it as .glb or .obj");
  make_cmd->add_option("--family", make->family, "scene family (see `futureloc scene families`)")->required();
  make_cmd->add_option("--seed", make->seed, "random seed (any 64-bit integer, 0 included)")
      ->check(kSeed)
      ->capture_default_str();
  make_cmd->add_option("--set", make->sets,
                       "family option name=value (repeatable; `scene families --verbose` lists them)");
  make_cmd->add_option("-o,--output", make->output, "output file, .glb or .obj")->required();
  make_cmd->add_option("--map", make->map, "also write an overhead map PNG");
  make_cmd->callback([make, &action] { action = [make] { RunMake(*make); }; });

  auto info = std::make_shared<InfoFlags>();
  CLI::App* info_cmd = scene->add_subcommand("info", "print bounds, triangle counts by label and walkable area");
  info_cmd->add_option("file", info->file, "scene or mesh file (anything assimp reads)")->required();
  info_cmd->add_flag("--json", info->json, "print JSON instead of text");
  info_cmd->add_option("--cell", info->cell, "ground grid cell size, m")->capture_default_str();
  info_cmd
      ->add_option("--step-height", info->step_height,
                   "levels are joined where neighbouring floor surfaces differ by at most this (stairs, kerbs), m")
      ->check(CLI::Range(0.01, 2.0))
      ->capture_default_str();
  AddLoadFlags(info_cmd, info->load);
  info_cmd->callback([info, &action] { action = [info] { RunInfo(*info); }; });

  auto map = std::make_shared<MapFlags>();
  CLI::App* map_cmd = scene->add_subcommand("map", "draw an overhead map of a scene as PNG");
  map_cmd->add_option("file", map->file, "scene or mesh file")->required();
  map_cmd->add_option("-o,--output", map->output, "output PNG")->required();
  map_cmd->add_option("--cell", map->cell, "metres per pixel")->capture_default_str();
  map_cmd->add_flag("--no-pois", map->no_pois, "do not draw points of interest");
  AddLoadFlags(map_cmd, map->load);
  map_cmd->callback([map, &action] { action = [map] { RunMap(*map); }; });

  auto verbose = std::make_shared<bool>(false);
  CLI::App* families = scene->add_subcommand("families", "list the procedural families (one per line)");
  families->add_flag("--verbose", *verbose, "also list each family's options");
  families->callback([verbose, &action] { action = [verbose] { RunFamilies(*verbose); }; });
}

}  // namespace futureloc::app
