// The corpus configuration of `futureloc generate` (docs/dataset.md): which
// scenes, walkers, crowds, durations, camera and stereo options. Read from
// YAML or JSON and validated against one schema table, which also prints as
// a JSON Schema (`futureloc corpus schema`), so the documentation and the
// checks cannot drift apart.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scenes/scene_io.h"

#include "sim/episode.h"
#include "sim/plausible_futures.h"

namespace futureloc::corpus {

enum class CorpusMode { kFull, kFeatures };

// A mesh of the user's (glTF, OBJ, PLY, IFC, anything scenes::LoadScene
// reads) that gets units beside the procedural families (docs/dataset.md,
// "External scenes"). Its units are named after `name`, as a family's are.
struct ExternalScene {
  std::string name;                    // [a-z0-9_], not a family's name; default: the file's stem
  std::filesystem::path file;          // absolute (a config's relative path is resolved against the config's directory)
  std::string up = "y";                // the file's up axis: "y" or "z"
  double unit_scale = 1.0;             // multiplies every coordinate (0.001 for millimetres)
  std::string ground_pattern;          // regex on node, mesh and material names; empty: detect the ground
  // Regex on node paths, mesh and material names: door leaves, left out as if
  // open (scenes::LoadOptions::door_pattern); empty: doors stay as modelled.
  std::optional<std::string> door_pattern;  // unset: door leaves indoors, none outdoors
  // The walkable level to walk (scenes::LoadOptions::walk_level); -1: automatic.
  int level = -1;
  std::string environment;             // "indoor" or "outdoor" (the records' environment, the splits' mix)
  std::filesystem::path destinations;  // optional JSON/YAML list of destinations; empty: derived from the map
  int weight = 0;                      // units (walks) in this scene; 0 while parsing means walkers_per_scene
  // XXH3-64 of the mesh file's and the destinations file's bytes, hex. Filled
  // by CheckExternalScenes before generation and stored in corpus.json, so
  // that verify and --resume notice a changed file; a config may give them to
  // pin a file's content.
  std::string xxh3, destinations_xxh3;
};

struct CorpusConfig {
  uint64_t seed = 1;
  // Scenes per family, in the order of scenes::Families().
  std::map<std::string, int> scenes;
  int walkers_per_scene = 1;
  double duration_s = 60.0;       // per walker
  double sample_rate_hz = 2.0;    // corpus frames per second of walking (the sim runs at 30 Hz)
  double crowd_density = 4.0;     // other pedestrians per 1,000 m^2 of walkable ground
  double occluder_density = 1.0;  // every family's `density` (clutter: furniture, props, vegetation)
  double occluder_height = 1.0;   // every family's `height_scale` (obstacles and props)
  int crowd_max = 40;
  CorpusMode mode = CorpusMode::kFull;
  // Camera (the paper's rig, halved).
  int width = 640, height = 480;
  double horizontal_fov_deg = 90.0;
  double baseline_m = 0.10;
  double noise_sigma = 1.0;  // 8-bit levels
  // Stereo stage.
  std::string matcher = "sgbm";
  int num_disparities = 96;
  int png_compression = 1;  // zlib level 0-9
  // The walkers' behaviour (sim/behaviour.h: intent, speed, gaze, head); the
  // seed, duration, rate and crowd come from the fields above.
  sim::EpisodeOptions behaviour;
  // Plausible futures per frame (sim/plausible_futures.h): how many to keep
  // (0: none), how far apart, and how many random walkable points stand in
  // for the walker's random destinations on each side.
  int futures_count = 8;
  double futures_min_separation_m = 1.0;
  int futures_random_destinations = 4;
  sim::PlausibleFutureOptions Futures() const;
  // Meshes from outside, after the families in the unit order.
  std::vector<ExternalScene> external_scenes;

  // The canonical JSON (every field, fixed key order): stored as the
  // corpus's corpus.json and compared on --resume and merge.
  nlohmann::json ToJson() const;
};

// An entry as corpus.json stores it (every key; paths absolute).
nlohmann::json ExternalSceneToJson(const ExternalScene& scene);

// The presets: tiny (tests, CI), demo (the README's main job), paper (the
// EgoMotion dataset's size and indoor/outdoor mix).
std::vector<std::string> CorpusPresetNames();
CorpusConfig CorpusPreset(const std::string& name);  // throws UsageError for an unknown name

// Parses a config (YAML or JSON by extension; keys left out keep the values
// of `base`, e.g. a preset). Throws InputError("<file>: <key>: <problem>")
// for unknown keys, wrong types and impossible values. External scenes'
// relative paths are resolved against `relative_to` (the config file's
// directory; the working directory when empty). Their files are not read
// here: CheckExternalScenes (corpus/external_scene.h) does that.
CorpusConfig ReadCorpusConfig(const std::filesystem::path& path, const CorpusConfig& base);
CorpusConfig CorpusConfigFromJson(const nlohmann::json& json, const std::string& source, const CorpusConfig& base,
                                  const std::filesystem::path& relative_to = {});

// A YAML or JSON file (by extension) as JSON, at most 1 MiB; `what` names it
// in errors ("a <what> must be .yaml, .yml or .json").
nlohmann::json ReadYamlOrJson(const std::filesystem::path& path, const std::string& what);

// A behaviour file for `futureloc simulate --behaviour` (YAML or JSON by
// extension, the keys of the config's `behaviour` section). Throws
// InputError("<file>: <key>: <problem>").
sim::EpisodeOptions ReadBehaviourFile(const std::filesystem::path& path, const sim::EpisodeOptions& base);

// The schema as JSON Schema (draft 2020-12).
nlohmann::json CorpusConfigSchema();

// One walker's episode in one scene: the unit of work, of sharding and of
// storage (episodes/<name>/).
struct CorpusUnit {
  size_t index = 0;    // position in the corpus's unit list
  std::string family;  // a family's name, or an external scene's
  int external = -1;   // index into CorpusConfig::external_scenes; -1 for a procedural scene
  int scene = 0;
  int walker = 0;
  uint64_t scene_seed = 0;
  uint64_t walker_seed = 0;
  std::string name() const;        // "0003-mall-s00-w01"
  std::string scene_name() const;  // "mall-s00"
};

// Every unit of the corpus, in a fixed order (family order, scene, walker;
// then the external scenes in config order, walker).
std::vector<CorpusUnit> CorpusUnits(const CorpusConfig& config);

// The units of shard `shard` of `num_shards`: index % num_shards == shard.
std::vector<CorpusUnit> ShardUnits(const std::vector<CorpusUnit>& units, int shard, int num_shards);

}  // namespace futureloc::corpus
