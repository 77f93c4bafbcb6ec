// futureloc simulate: a camera wearer and a crowd walking through a scene.
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "app/cli.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/json_text.h"
#include "core/log.h"
#include "core/stopwatch.h"
#include "corpus/config.h"
#include "scenes/scene_io.h"
#include "sim/collision_world.h"
#include "sim/episode.h"
#include "sim/episode_map.h"
#include "sim/walkable_map.h"
#include "sim/walker_statistics.h"

namespace futureloc::app {
namespace {

struct SimulateFlags {
  std::string scene;
  uint64_t seed = 0;
  double duration = 600.0;
  double rate = 30.0;
  int crowd = 8;
  std::string planner = "rrtconnect";
  std::vector<double> camera_offset;
  std::string output;
  std::string map;
  std::string behaviour;
  std::string statistics;
  bool no_map = false;
  LoadFlags load;
};

void RunSimulate(const SimulateFlags& flags) {
  RequireExtension(flags.output, ".json", "output");
  sim::EpisodeOptions options =
      flags.behaviour.empty() ? sim::EpisodeOptions{} : corpus::ReadBehaviourFile(flags.behaviour, {});
  options.seed = flags.seed;
  options.duration_s = flags.duration;
  options.rate_hz = flags.rate;
  options.crowd = flags.crowd;
  const auto planner = sim::ParsePlanner(flags.planner);
  if (!planner)
    throw UsageError(
        fmt::format("--planner must be rrtconnect, rrtstar, prmstar or lazyprmstar, not '{}'", flags.planner));
  options.plan.planner = *planner;
  if (!flags.camera_offset.empty()) {
    if (flags.camera_offset.size() != 3) throw UsageError("--camera-offset takes dx,dy,dz (m, camera axes)");
    options.eye_from_camera.translation() =
        Eigen::Vector3d(flags.camera_offset[0], flags.camera_offset[1], flags.camera_offset[2]);
  }
  CheckAsUsage(options);
  const Stopwatch watch;
  const scenes::Scene scene = scenes::LoadScene(flags.scene, flags.load.ToOptions());
  const sim::CollisionWorld world(scene);
  const sim::WalkableMap map = [&] {
    try {
      return sim::WalkableMap(scene, world);
    } catch (const InputError& e) {
      throw InputError(flags.scene, e.what());
    }
  }();
  LogInfo("{}: {:.0f} m^2 walkable on {} layer(s), {} Bullet checks at its boundary", flags.scene,
          map.TotalWalkableArea(), map.layer_count(), map.bullet_checks());
  sim::Episode episode = sim::SimulateEpisode(scene, world, map, options);
  episode.scene_file = flags.scene;
  PrepareOutputFile(flags.output);
  sim::WriteEpisode(flags.output, episode);
  const double seconds = watch.Seconds();
  LogInfo("wrote {}: {} frames ({:.0f} s at {} Hz), {} legs, crowd of {}, {} planning failures, {:.1f} s", flags.output,
          episode.frame_count(), episode.times.empty() ? 0.0 : episode.times.back(), episode.rate_hz,
          episode.legs.size(), episode.crowd.size(), episode.planning_failures, seconds);
  if (!flags.statistics.empty()) {
    RequireExtension(flags.statistics, ".json", "statistics");
    PrepareOutputFile(flags.statistics);
    AtomicWriteFile(flags.statistics, JsonText(sim::StatisticsToJson(sim::MeasureWalkers({&episode})), 2) + "\n");
    LogInfo("wrote {}", flags.statistics);
  }
  if (!flags.no_map) {
    std::filesystem::path map_path = flags.map.empty() ? std::filesystem::path(flags.output).replace_extension(".png")
                                                       : std::filesystem::path(flags.map);
    RequireExtension(map_path, ".png", "map");
    WritePng(map_path, sim::RenderEpisodeMap(scene, map.grid(), episode));
    LogInfo("wrote {}", map_path.string());
  }
}

}  // namespace

void RegisterSimulateCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* cmd = app.add_subcommand("simulate", "walk a camera wearer and a crowd through a scene; write the episode");
  cmd->add_option("--scene", flags->scene, "scene or mesh file")->required();
  cmd->add_option("--seed", flags->seed, "episode seed")->check(kSeed)->capture_default_str();
  cmd->add_option("--duration", flags->duration, "seconds to simulate")->capture_default_str();
  cmd->add_option("--rate", flags->rate, "frames per second")->capture_default_str();
  cmd->add_option("--crowd", flags->crowd, "other pedestrians")->capture_default_str();
  cmd->add_option("--planner", flags->planner,
                  "rrtconnect, rrtstar, prmstar (fast, not repeatable) or lazyprmstar (repeatable)")
      ->capture_default_str();
  cmd->add_option("--camera-offset", flags->camera_offset,
                  "camera position relative to the eyes: dx,dy,dz (m, camera axes)")
      ->delimiter(',')  // commas like --at and --gravity; the older space-separated form still parses
      ->expected(3);
  cmd->add_option("-o,--output", flags->output, "episode file (.json)")->required();
  cmd->add_option("--map", flags->map, "overhead picture of the paths (default: the output with .png)");
  cmd->add_flag("--no-map", flags->no_map, "do not draw the overhead picture");
  cmd->add_option("--behaviour", flags->behaviour,
                  "walker behaviour file (.yaml or .json; the keys of the corpus config's behaviour section)");
  cmd->add_option(
      "--statistics", flags->statistics,
      "write the walker statistics of docs/sim.md (speed, stops, gaze lead, pitch, share in view) to this .json");
  AddLoadFlags(cmd, flags->load);
  cmd->callback([flags, &action] { action = [flags] { RunSimulate(*flags); }; });
}

}  // namespace futureloc::app
