#include "corpus/external_scene.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_lines.h"
#include "core/file_io.h"
#include "core/log.h"
#include "corpus/layout.h"

namespace futureloc::corpus {
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxDestinations = 10000;

// The file's XXH3-64, checked against `expected` when that is given.
std::string CheckedChecksum(const fs::path& file, size_t max_bytes, const std::string& expected) {
  std::string checksum = BytesChecksum(ReadFileBytes(file, max_bytes));
  if (!expected.empty() && checksum != expected)
    throw InputError(file.string(), fmt::format("its content changed (XXH3 {}, the corpus was started from {}); "
                                                "restore the file or generate a new corpus",
                                                checksum, expected));
  return checksum;
}

}  // namespace

scenes::LoadOptions ExternalLoadOptions(const ExternalScene& scene) {
  scenes::LoadOptions options;
  options.up = scene.up == "z" ? scenes::UpAxis::kZ : scenes::UpAxis::kY;
  options.unit_scale = scene.unit_scale;
  options.ground_pattern = scene.ground_pattern;
  options.door_pattern = scene.door_pattern;
  options.walk_level = scene.level;
  options.environment = scene.environment == "outdoor" ? scenes::Environment::kOutdoor : scenes::Environment::kIndoor;
  return options;
}

std::vector<scenes::PointOfInterest> ReadDestinationsFile(const fs::path& path) {
  const std::string source = path.string();
  const nlohmann::json list = ReadYamlOrJson(path, "destinations file");
  if (!list.is_array() || list.empty())
    throw InputError(source,
                     "must be a non-empty list of destinations ([x, y, z] or {position: [x, y, z], kind: room})");
  if (list.size() > kMaxDestinations)
    throw InputError(source, fmt::format("lists {} destinations, more than {}", list.size(), kMaxDestinations));
  std::vector<scenes::PointOfInterest> pois;
  for (size_t i = 0; i < list.size(); ++i) {
    const nlohmann::json& item = list[i];
    const auto fail = [&](const std::string& problem) {
      throw InputError(source, fmt::format("destination {}: {}", i, problem));
    };
    scenes::PointOfInterest poi;
    poi.kind = scenes::PoiKind::kRoom;
    const nlohmann::json* position = &item;
    if (item.is_object()) {
      for (const auto& field : item.items())
        if (field.key() != "position" && field.key() != "kind")
          fail(fmt::format("unknown key '{}' (known: position, kind)", field.key()));
      if (!item.contains("position")) fail("has no position");
      position = &item["position"];
      if (item.contains("kind")) {
        const auto kind =
            item["kind"].is_string() ? scenes::ParsePoiKind(item["kind"].get<std::string>()) : std::nullopt;
        if (!kind)
          fail(fmt::format("kind {} is not a point of interest kind (room, seat, exit, ...)", JsonForMessage(item["kind"])));
        poi.kind = kind.value_or(scenes::PoiKind::kRoom);
      }
    }
    if (!position->is_array() || position->size() != 3) fail("a position must be [x, y, z]");
    for (int k = 0; k < 3; ++k) {
      const nlohmann::json& v = (*position)[static_cast<size_t>(k)];
      if (!v.is_number() || !std::isfinite(v.get<double>()) || std::abs(v.get<double>()) > scenes::kMaxSceneExtentM)
        fail(fmt::format("coordinate {} must be a finite number within {} m", JsonForMessage(v), scenes::kMaxSceneExtentM));
      poi.position[k] = v.get<float>();
    }
    pois.push_back(poi);
  }
  return pois;
}

scenes::Scene LoadExternalScene(const ExternalScene& entry) {
  try {
    const scenes::LoadOptions options = ExternalLoadOptions(entry);
    CheckedChecksum(entry.file, options.max_file_bytes, entry.xxh3);
    scenes::Scene scene = scenes::LoadScene(entry.file, options);
    if (!entry.destinations.empty()) {
      CheckedChecksum(entry.destinations, size_t{1} << 20, entry.destinations_xxh3);
      scene.pois = ReadDestinationsFile(entry.destinations);
    }
    return scene;
  } catch (const InputError& e) {
    throw InputError(fmt::format("external scene '{}': {}", entry.name, e.what()));
  }
}

void CheckExternalScenes(CorpusConfig& config) {
  for (ExternalScene& entry : config.external_scenes) {
    try {
      entry.xxh3 = CheckedChecksum(entry.file, ExternalLoadOptions(entry).max_file_bytes, entry.xxh3);
      if (!entry.destinations.empty())
        entry.destinations_xxh3 = CheckedChecksum(entry.destinations, size_t{1} << 20, entry.destinations_xxh3);
    } catch (const InputError& e) {
      throw InputError(fmt::format("external scene '{}': {}", entry.name, e.what()));
    }
    const scenes::Scene scene = LoadExternalScene(entry);
    LogInfo("external scene '{}': {}: {} triangles, {} destinations{}", entry.name, entry.file.string(),
            scene.TriangleCount(), scene.pois.size(), scene.pois.empty() ? " (derived from the walkable map)" : "");
  }
}

}  // namespace futureloc::corpus
