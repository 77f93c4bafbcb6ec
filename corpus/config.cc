#include "corpus/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <optional>
#include <regex>
#include <variant>

#include <fmt/format.h>

#include "core/error.h"
#include "core/json_lines.h"
#include "core/file_io.h"
#include "core/random.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "sim/behaviour.h"

namespace futureloc::corpus {
namespace {

// One entry of the schema: a key, its type and range, and where it lives.
struct Field {
  const char* key;
  std::variant<uint64_t CorpusConfig::*, int CorpusConfig::*, double CorpusConfig::*, std::string CorpusConfig::*>
      member;
  double min, max;                   // numbers: the closed range
  std::vector<std::string> choices;  // strings: the allowed values
  const char* description;
};

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      {"seed",
       &CorpusConfig::seed,
       0,
       1.8446744073709552e19,
       {},
       "corpus seed: every scene, walker and noise draw derives from it"},
      {"walkers_per_scene", &CorpusConfig::walkers_per_scene, 1, 1000, {}, "camera wearers (episodes) per scene"},
      {"duration_s",
       &CorpusConfig::duration_s,
       16,
       86400,
       {},
       "seconds each wearer walks (frames need 15 s of future)"},
      {"sample_rate_hz",
       &CorpusConfig::sample_rate_hz,
       0.1,
       30,
       {},
       "corpus frames per second of walking; 30 / rate must be an integer"},
      {"crowd_density", &CorpusConfig::crowd_density, 0, 100, {}, "other pedestrians per 1000 m^2 of walkable ground"},
      {"crowd_max", &CorpusConfig::crowd_max, 0, 200, {}, "largest crowd in one scene"},
      {"futures_count",
       &CorpusConfig::futures_count,
       0,
       64,
       {},
       "plausible futures kept per frame, the true one included (0: none)"},
      {"futures_min_separation_m",
       &CorpusConfig::futures_min_separation_m,
       0.1,
       20,
       {},
       "two kept futures are at least this far apart somewhere on the horizon, metres"},
      {"futures_random_destinations",
       &CorpusConfig::futures_random_destinations,
       0,
       32,
       {},
       "random walkable points standing in for the walker's random destinations, per side (in view, out of view)"},
      {"occluder_density",
       &CorpusConfig::occluder_density,
       0,
       4,
       {},
       "multiplies every family's clutter (its density option)"},
      {"occluder_height",
       &CorpusConfig::occluder_height,
       0.25,
       3,
       {},
       "multiplies the height of obstacles and props (height_scale)"},
      {"width", &CorpusConfig::width, 64, 4096, {}, "image width, pixels"},
      {"height", &CorpusConfig::height, 48, 4096, {}, "image height, pixels"},
      {"horizontal_fov_deg", &CorpusConfig::horizontal_fov_deg, 20, 150, {}, "horizontal field of view, degrees"},
      {"baseline_m", &CorpusConfig::baseline_m, 0.01, 1.0, {}, "stereo baseline, metres (the paper's rig: 0.10)"},
      {"noise_sigma", &CorpusConfig::noise_sigma, 0, 20, {}, "Gaussian sensor noise, 8-bit levels"},
      {"matcher", &CorpusConfig::matcher, 0, 0, {"sgbm", "dp"}, "stereo matcher for the estimated depth"},
      {"num_disparities",
       &CorpusConfig::num_disparities,
       16,
       512,
       {},
       "stereo search range, pixels (a multiple of 16)"},
      {"png_compression", &CorpusConfig::png_compression, 0, 9, {}, "zlib level of the PNG files"},
  };
  return fields;
}

std::vector<std::string> FamilyNames() {
  std::vector<std::string> names;
  for (const scenes::FamilyInfo& family : scenes::Families()) names.push_back(family.name);
  return names;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

bool IsSceneName(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// A name for units from a file's stem: lower case, other characters as '_'.
std::string SceneNameFromStem(const std::filesystem::path& file) {
  std::string name;
  for (const char c : file.stem().string()) {
    const char lower = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    name += ((lower >= 'a' && lower <= 'z') || (lower >= '0' && lower <= '9')) ? lower : '_';
  }
  return name.substr(0, 32);
}

std::filesystem::path ResolvePath(const std::string& text, const std::filesystem::path& relative_to) {
  std::filesystem::path path(text);
  if (path.is_relative() && !relative_to.empty()) path = relative_to / path;
  return std::filesystem::absolute(path).lexically_normal();
}

const std::vector<std::string>& ExternalSceneKeys() {
  static const std::vector<std::string> keys = {"file",           "name",         "up",    "unit_scale",
                                                "ground_pattern", "door_pattern", "level", "environment",
                                                "destinations",   "weight",       "xxh3",  "destinations_xxh3"};
  return keys;
}

bool IsChecksumText(const std::string& text) {
  return text.size() == 16 &&
         std::all_of(text.begin(), text.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

// One entry of `external_scenes`; `where` is "external_scenes[i]".
ExternalScene ExternalSceneFromJson(const nlohmann::json& value, const std::string& source, const std::string& where,
                                    const std::filesystem::path& relative_to) {
  const auto fail = [&](const std::string& key, const std::string& problem) {
    throw InputError(
        source, key.empty() ? fmt::format("{}: {}", where, problem) : fmt::format("{}.{}: {}", where, key, problem));
  };
  if (!value.is_object()) fail("", "must be a mapping with at least 'file' and 'environment'");
  for (const auto& item : value.items())
    if (std::find(ExternalSceneKeys().begin(), ExternalSceneKeys().end(), item.key()) == ExternalSceneKeys().end())
      fail(item.key(), fmt::format("unknown key (known: {})", JoinNames(ExternalSceneKeys())));
  const auto text = [&](const char* key) -> std::optional<std::string> {
    if (!value.contains(key)) return std::nullopt;
    if (!value[key].is_string()) fail(key, "must be a string");
    return value[key].get<std::string>();
  };
  ExternalScene scene;
  const std::string file = text("file").value_or("");
  if (file.empty()) fail("file", "is required: the mesh file (relative paths start at the config's directory)");
  scene.file = ResolvePath(file, relative_to);
  const std::string extension = [&] {
    std::string e = scene.file.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
  }();
  const std::vector<std::string>& formats = scenes::ImportFormats();
  if (std::find(formats.begin(), formats.end(), extension) == formats.end())
    fail("file", fmt::format("{}: unsupported mesh format '{}' (futureloc reads {})", scene.file.string(), extension,
                             JoinNames(formats)));
  scene.name = text("name").value_or(SceneNameFromStem(scene.file));
  if (!IsSceneName(scene.name))
    fail("name", fmt::format("'{}' must be 1 to 32 of a-z, 0-9 and _ (it names the units)", scene.name));
  const std::vector<std::string> families = FamilyNames();
  if (std::find(families.begin(), families.end(), scene.name) != families.end())
    fail("name", fmt::format("'{}' is a family's name; give the scene another name", scene.name));
  scene.up = text("up").value_or("y");
  if (scene.up != "y" && scene.up != "z") fail("up", fmt::format("must be 'y' or 'z', not '{}'", scene.up));
  if (value.contains("unit_scale")) {
    const nlohmann::json& v = value["unit_scale"];
    if (!v.is_number() || !(v.get<double>() > 0.0 && v.get<double>() <= 1e4))
      fail("unit_scale", fmt::format("must be a number in (0, 1e4], not {}", JsonForMessage(v)));
    scene.unit_scale = v.get<double>();
  }
  scene.ground_pattern = text("ground_pattern").value_or("");
  if (!scene.ground_pattern.empty()) {
    try {
      std::regex(scene.ground_pattern, std::regex::ECMAScript | std::regex::icase);
    } catch (const std::regex_error&) {
      fail("ground_pattern", fmt::format("'{}' is not a valid regular expression", scene.ground_pattern));
    }
  }
  scene.door_pattern = text("door_pattern");
  if (scene.door_pattern && !scene.door_pattern->empty()) {
    if (scene.door_pattern->size() > 1000) fail("door_pattern", "is longer than 1000 characters");
    try {
      std::regex(*scene.door_pattern, std::regex::ECMAScript | std::regex::icase);
    } catch (const std::regex_error&) {
      fail("door_pattern", fmt::format("'{}' is not a valid regular expression", *scene.door_pattern));
    }
  }
  if (value.contains("level")) {
    const nlohmann::json& v = value["level"];
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 10000)
      fail("level", fmt::format("must be a level's index from 0 (`scene info` lists them), not {}", JsonForMessage(v)));
    scene.level = static_cast<int>(v.get<int64_t>());
    if (!scene.ground_pattern.empty()) fail("level", "and ground_pattern exclude each other");
  }
  const std::string environment = text("environment").value_or("");
  if (environment != "indoor" && environment != "outdoor")
    fail("environment", environment.empty() ? "is required: 'indoor' or 'outdoor'"
                                            : fmt::format("must be 'indoor' or 'outdoor', not '{}'", environment));
  scene.environment = environment;
  if (const auto destinations = text("destinations"); destinations && !destinations->empty())
    scene.destinations = ResolvePath(*destinations, relative_to);
  if (value.contains("weight")) {
    const nlohmann::json& v = value["weight"];
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1000)
      fail("weight", fmt::format("must be an integer from 1 to 1000 (units in this scene), not {}", JsonForMessage(v)));
    scene.weight = v.get<int>();
  }
  for (const char* key : {"xxh3", "destinations_xxh3"}) {
    const std::string checksum = text(key).value_or("");
    if (!checksum.empty() && !IsChecksumText(checksum)) fail(key, "must be 16 lower-case hex digits (XXH3-64)");
    (std::string(key) == "xxh3" ? scene.xxh3 : scene.destinations_xxh3) = checksum;
  }
  if (!scene.destinations_xxh3.empty() && scene.destinations.empty())
    fail("destinations_xxh3", "given without a destinations file");
  return scene;
}

// YAML to JSON, keeping quoted scalars as strings and reading plain ones as
// integers, numbers, booleans or strings, in that order.
nlohmann::json YamlToJson(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Sequence: {
      nlohmann::json array = nlohmann::json::array();
      for (const YAML::Node& item : node) array.push_back(YamlToJson(item));
      return array;
    }
    case YAML::NodeType::Map: {
      nlohmann::json object = nlohmann::json::object();
      for (const auto& item : node) object[item.first.as<std::string>()] = YamlToJson(item.second);
      return object;
    }
    case YAML::NodeType::Scalar:
      break;
  }
  const std::string& text = node.Scalar();
  if (node.Tag() == "!") return text;  // quoted
  if (text == "true" || text == "false") return text == "true";
  if (text.empty()) return text;
  try {
    size_t used = 0;
    const long long value = std::stoll(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  return text;
}

}  // namespace

nlohmann::json ExternalSceneToJson(const ExternalScene& scene) {
  nlohmann::json out = {{"name", scene.name},
                        {"file", scene.file.generic_string()},
                        {"up", scene.up},
                        {"unit_scale", scene.unit_scale},
                        {"ground_pattern", scene.ground_pattern},
                        {"environment", scene.environment},
                        {"weight", scene.weight},
                        {"xxh3", scene.xxh3}};
  if (scene.door_pattern) out["door_pattern"] = *scene.door_pattern;
  if (scene.level >= 0) out["level"] = scene.level;
  if (!scene.destinations.empty()) {
    out["destinations"] = scene.destinations.generic_string();
    out["destinations_xxh3"] = scene.destinations_xxh3;
  }
  return out;
}

sim::PlausibleFutureOptions CorpusConfig::Futures() const {
  sim::PlausibleFutureOptions options;
  options.count = futures_count;
  options.min_separation_m = futures_min_separation_m;
  options.random_destinations = futures_random_destinations;
  return options;
}

nlohmann::json CorpusConfig::ToJson() const {
  nlohmann::json out;  // keys sorted: a fixed order, so corpus.json's bytes are fixed
  out["format"] = "futureloc-corpus-config";
  out["version"] = 1;
  nlohmann::json scene_counts = nlohmann::json::object();
  for (const std::string& family : FamilyNames())
    if (const auto it = scenes.find(family); it != scenes.end() && it->second > 0) scene_counts[family] = it->second;
  out["scenes"] = scene_counts;
  out["mode"] = mode == CorpusMode::kFull ? "full" : "features";
  out["behaviour"] = sim::BehaviourToJson(behaviour);
  // Only when there are any: the corpus.json of a corpus without them keeps its bytes.
  if (!external_scenes.empty()) {
    nlohmann::json list = nlohmann::json::array();
    for (const ExternalScene& scene : external_scenes) list.push_back(ExternalSceneToJson(scene));
    out["external_scenes"] = list;
  }
  for (const Field& field : Fields()) {
    std::visit([&](auto member) { out[field.key] = this->*member; }, field.member);
  }
  return out;
}

std::vector<std::string> CorpusPresetNames() { return {"tiny", "demo", "paper"}; }

CorpusConfig CorpusPreset(const std::string& name) {
  CorpusConfig c;
  if (name == "tiny") {
    // Two indoor and two outdoor scenes, one short walk each: 44 frames, so
    // that evaluation can train on one scene of each and test on the other.
    c.scenes = {{"office", 1}, {"grocery", 1}, {"street", 1}, {"park", 1}};
    c.duration_s = 20.0;
    c.sample_rate_hz = 2.0;
  } else if (name == "demo") {
    // Every family once, a minute of walking each.
    for (const std::string& family : FamilyNames()) c.scenes[family] = 1;
    c.duration_s = 60.0;
    c.sample_rate_hz = 2.0;
  } else if (name == "paper") {
    // EgoMotion: 21 scenes, 55,933 frames, 7.7 hours, indoor and outdoor.
    // 11 indoor and 10 outdoor scenes, 4 walkers of 345 s each: 21 x 4 x
    // (345 - 15) x 2 = 55,440 frames, 8.05 hours of walking.
    c.scenes = {{"mall", 3},   {"grocery", 3}, {"showroom", 2}, {"office", 3},
                {"campus", 3}, {"park", 2},    {"street", 3},   {"busstop", 2}};
    c.walkers_per_scene = 4;
    c.duration_s = 345.0;
    c.sample_rate_hz = 2.0;
    c.mode = CorpusMode::kFeatures;
  } else {
    throw UsageError(fmt::format("unknown preset '{}' (choose {})", name, JoinNames(CorpusPresetNames())));
  }
  return c;
}

CorpusConfig CorpusConfigFromJson(const nlohmann::json& json, const std::string& source, const CorpusConfig& base,
                                  const std::filesystem::path& relative_to) {
  const auto fail = [&](const std::string& key, const std::string& problem) {
    throw InputError(source, key.empty() ? problem : key + ": " + problem);
  };
  if (!json.is_object()) fail("", "a corpus config must be a mapping of keys to values");
  CorpusConfig config = base;
  for (const auto& item : json.items()) {
    // Plain references: clang 14 cannot capture structured bindings in lambdas.
    const std::string& key = item.key();
    const nlohmann::json& value = item.value();
    if (key == "format" || key == "version") continue;  // written by ToJson
    if (key == "scenes") {
      if (!value.is_object()) fail(key, "must map family names to scene counts, e.g. {mall: 2, street: 1}");
      config.scenes.clear();
      const std::vector<std::string> families = FamilyNames();
      for (const auto& [family, count] : value.items()) {
        if (std::find(families.begin(), families.end(), family) == families.end())
          fail(key, fmt::format("unknown family '{}' (families: {})", family, JoinNames(families)));
        if (!count.is_number_integer() || count.get<long long>() < 0 || count.get<long long>() > 1000)
          fail(fmt::format("{}.{}", key, family), "must be an integer from 0 to 1000");
        config.scenes[family] = count.get<int>();
      }
      continue;
    }
    if (key == "external_scenes") {
      if (!value.is_array()) fail(key, "must be a list of scenes, each with at least 'file' and 'environment'");
      if (value.size() > 1000) fail(key, "lists more than 1000 scenes");
      config.external_scenes.clear();
      for (size_t i = 0; i < value.size(); ++i)
        config.external_scenes.push_back(
            ExternalSceneFromJson(value[i], source, fmt::format("{}[{}]", key, i), relative_to));
      continue;
    }
    if (key == "behaviour") {
      config.behaviour = sim::BehaviourFromJson(value, source + ": behaviour", config.behaviour);
      continue;
    }
    if (key == "mode") {
      if (!value.is_string() || (value != "full" && value != "features"))
        fail(key, "must be 'full' (images and features) or 'features' (no images)");
      config.mode = value == "full" ? CorpusMode::kFull : CorpusMode::kFeatures;
      continue;
    }
    const auto field = std::find_if(Fields().begin(), Fields().end(), [&](const Field& f) { return key == f.key; });
    if (field == Fields().end()) {
      std::vector<std::string> known = {"scenes", "external_scenes", "mode", "behaviour"};
      for (const Field& f : Fields()) known.push_back(f.key);
      fail(key, fmt::format("unknown key (known: {})", JoinNames(known)));
    }
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(config.*member)>;
          if constexpr (std::is_same_v<T, std::string>) {
            if (!value.is_string()) fail(key, "must be a string");
            const std::string text = value.get<std::string>();
            if (std::find(field->choices.begin(), field->choices.end(), text) == field->choices.end())
              fail(key, fmt::format("must be one of {}, not '{}'", JoinNames(field->choices), text));
            config.*member = text;
          } else {
            if (!value.is_number()) fail(key, "must be a number");
            const double number = value.get<double>();
            if (std::is_integral_v<T> && !value.is_number_integer()) fail(key, "must be an integer");
            if (!(number >= field->min && number <= field->max))
              fail(key, fmt::format("must be from {} to {}, not {}", field->min, field->max, JsonForMessage(value)));
            if constexpr (std::is_same_v<T, uint64_t>) {
              if (!value.is_number_unsigned() && value.get<long long>() < 0) fail(key, "must not be negative");
              config.*member = value.get<uint64_t>();
            } else {
              config.*member = value.get<T>();
            }
          }
        },
        field->member);
  }
  // Relations between fields.
  const double steps = 30.0 / config.sample_rate_hz;
  if (std::abs(steps - std::round(steps)) > 1e-9)
    fail("sample_rate_hz",
         fmt::format("30 / {} is not an integer (the simulation runs at 30 Hz)", config.sample_rate_hz));
  if (config.num_disparities % 16 != 0) fail("num_disparities", "must be a multiple of 16");
  if (config.num_disparities >= config.width) fail("num_disparities", "must be smaller than the image width");
  for (size_t i = 0; i < config.external_scenes.size(); ++i) {
    ExternalScene& scene = config.external_scenes[i];
    if (scene.weight == 0) scene.weight = config.walkers_per_scene;
    for (size_t j = 0; j < i; ++j)
      if (config.external_scenes[j].name == scene.name)
        fail(fmt::format("external_scenes[{}].name", i),
             fmt::format("'{}' is also the name of external_scenes[{}] (names must differ)", scene.name, j));
  }
  int total = static_cast<int>(config.external_scenes.size());
  for (const auto& [family, count] : config.scenes) total += count;
  if (total == 0) fail("scenes", "the corpus has no scenes (no family scenes and no external_scenes)");
  return config;
}

nlohmann::json ReadYamlOrJson(const std::filesystem::path& path, const std::string& what) {
  const std::string source = path.string();
  const std::string text = ReadFileBytes(path, size_t{1} << 20);
  const std::string extension = path.extension().string();
  if (extension == ".json") {
    nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
    if (json.is_discarded()) throw InputError(source, "not valid JSON");
    return json;
  }
  if (extension == ".yaml" || extension == ".yml") {
    try {
      return YamlToJson(YAML::Load(text));
    } catch (const YAML::Exception& e) {
      throw InputError(source, fmt::format("not valid YAML (line {}: {})", e.mark.line + 1, e.msg));
    }
  }
  throw InputError(source, fmt::format("a {} must be .yaml, .yml or .json", what));
}

CorpusConfig ReadCorpusConfig(const std::filesystem::path& path, const CorpusConfig& base) {
  return CorpusConfigFromJson(ReadYamlOrJson(path, "corpus config"), path.string(), base,
                              std::filesystem::absolute(path).parent_path());
}

sim::EpisodeOptions ReadBehaviourFile(const std::filesystem::path& path, const sim::EpisodeOptions& base) {
  return sim::BehaviourFromJson(ReadYamlOrJson(path, "behaviour file"), path.string(), base);
}

nlohmann::json CorpusConfigSchema() {
  nlohmann::json properties = nlohmann::json::object();
  properties["scenes"] = {{"type", "object"},
                          {"description", "scenes per family"},
                          {"propertyNames", {{"enum", FamilyNames()}}},
                          {"additionalProperties", {{"type", "integer"}, {"minimum", 0}, {"maximum", 1000}}}};
  properties["mode"] = {{"enum", {"full", "features"}},
                        {"description", "full: images and features; features: no images"}};
  properties["behaviour"] = sim::BehaviourSchema();
  properties["external_scenes"] = {
      {"type", "array"},
      {"maxItems", 1000},
      {"description", "meshes from outside (docs/dataset.md, \"External scenes\"), after the families in unit order"},
      {"items",
       {{"type", "object"},
        {"additionalProperties", false},
        {"required", {"file", "environment"}},
        {"properties",
         {{"file",
           {{"type", "string"}, {"description", "mesh file; a relative path starts at the config's directory"}}},
          {"name",
           {{"type", "string"},
            {"pattern", "^[a-z0-9_]{1,32}$"},
            {"description", "names the units; default: the file's stem"}}},
          {"up", {{"enum", {"y", "z"}}, {"description", "the file's up axis"}}},
          {"unit_scale",
           {{"type", "number"},
            {"exclusiveMinimum", 0},
            {"maximum", 1e4},
            {"description", "multiplies every coordinate"}}},
          {"ground_pattern",
           {{"type", "string"},
            {"description", "regex on node, mesh and material names marking the walkable ground; empty: detected"}}},
          {"door_pattern",
           {{"type", "string"},
            {"maxLength", 1000},
            {"description",
             "regex on node, ancestor, mesh and material names marking door leaves, left out as if "
             "open; empty: doors stay closed; default: door leaves indoors, none outdoors"}}},
          {"level",
           {{"type", "integer"},
            {"minimum", 0},
            {"maximum", 10000},
            {"description",
             "the walkable level to walk (scene info's index, lowest first); default: the building's "
             "floor indoors, the terrain outdoors"}}},
          {"environment", {{"enum", {"indoor", "outdoor"}}}},
          {"destinations",
           {{"type", "string"},
            {"description", "JSON or YAML list of destinations; default: derived from the walkable map"}}},
          {"weight",
           {{"type", "integer"},
            {"minimum", 1},
            {"maximum", 1000},
            {"description", "units (walks) in this scene; default walkers_per_scene"}}},
          {"xxh3",
           {{"type", "string"},
            {"pattern", "^([0-9a-f]{16})?$"},
            {"description", "the file's XXH3-64, hex: written by generate, checked when given"}}},
          {"destinations_xxh3", {{"type", "string"}, {"pattern", "^([0-9a-f]{16})?$"}}}}}}}};
  for (const Field& field : Fields()) {
    nlohmann::json p = {{"description", field.description}};
    std::visit(
        [&](auto member) {
          using T = std::remove_reference_t<decltype(std::declval<CorpusConfig>().*member)>;
          if constexpr (std::is_same_v<T, std::string>) {
            p["enum"] = field.choices;
          } else {
            p["type"] = std::is_integral_v<T> ? "integer" : "number";
            p["minimum"] = field.min;
            p["maximum"] = field.max;
          }
        },
        field.member);
    properties[field.key] = p;
  }
  properties["format"] = {{"const", "futureloc-corpus-config"}};
  properties["version"] = {{"const", 1}};
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "futureloc corpus config"},
          {"type", "object"},
          {"additionalProperties", false},
          {"properties", properties}};
}

std::string CorpusUnit::name() const { return fmt::format("{:04d}-{}-s{:02d}-w{:02d}", index, family, scene, walker); }
std::string CorpusUnit::scene_name() const { return fmt::format("{}-s{:02d}", family, scene); }

std::vector<CorpusUnit> CorpusUnits(const CorpusConfig& config) {
  std::vector<CorpusUnit> units;
  for (const std::string& family : FamilyNames()) {
    const auto it = config.scenes.find(family);
    if (it == config.scenes.end()) continue;
    for (int s = 0; s < it->second; ++s) {
      const uint64_t scene_seed = MixSeed(config.seed, HashString(fmt::format("scene/{}/{}", family, s)));
      for (int w = 0; w < config.walkers_per_scene; ++w) {
        CorpusUnit unit;
        unit.index = units.size();
        unit.family = family;
        unit.scene = s;
        unit.walker = w;
        unit.scene_seed = scene_seed;
        unit.walker_seed = MixSeed(config.seed, HashString(fmt::format("walker/{}/{}/{}", family, s, w)));
        units.push_back(unit);
      }
    }
  }
  for (size_t e = 0; e < config.external_scenes.size(); ++e) {
    const ExternalScene& external = config.external_scenes[e];
    const uint64_t scene_seed = MixSeed(config.seed, HashString("external/" + external.name));
    for (int w = 0; w < external.weight; ++w) {
      CorpusUnit unit;
      unit.index = units.size();
      unit.family = external.name;
      unit.external = static_cast<int>(e);
      unit.walker = w;
      unit.scene_seed = scene_seed;
      unit.walker_seed = MixSeed(config.seed, HashString(fmt::format("walker/external/{}/{}", external.name, w)));
      units.push_back(unit);
    }
  }
  return units;
}

std::vector<CorpusUnit> ShardUnits(const std::vector<CorpusUnit>& units, int shard, int num_shards) {
  FL_CHECK(num_shards >= 1 && shard >= 0 && shard < num_shards);
  std::vector<CorpusUnit> mine;
  for (const CorpusUnit& unit : units)
    if (unit.index % static_cast<size_t>(num_shards) == static_cast<size_t>(shard)) mine.push_back(unit);
  return mine;
}

}  // namespace futureloc::corpus
