#include "scenes/scene.h"

#include <array>
#include <charconv>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::scenes {
namespace {

constexpr std::array<std::string_view, kNumPartLabels> kLabelNames = {"unknown", "ground", "wall",   "obstacle",
                                                                      "prop",    "agent",  "ceiling"};
constexpr std::array<std::string_view, kNumTexturePatterns> kPatternNames = {
    "noise",  "tiles",   "bricks",  "planks",   "grass", "gravel", "asphalt",
    "fabric", "stripes", "foliage", "concrete", "metal", "cloth"};
constexpr std::array<std::string_view, kNumPoiKinds> kPoiNames = {
    "shop_door", "shop_interior", "aisle_end",       "exit", "entrance", "seat",
    "bus_stop",  "corner",        "behind_occluder", "room", "counter",  "display"};

template <typename Enum, size_t N>
std::optional<Enum> ParseName(const std::array<std::string_view, N>& names, std::string_view name) {
  for (size_t i = 0; i < N; ++i)
    if (names[i] == name) return static_cast<Enum>(i);
  return std::nullopt;
}

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

std::optional<float> ParseFloat(std::string_view text) {
  float value = 0.0f;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<Eigen::Vector3f> ParseColor(std::string_view text) {
  const auto parts = Split(text, ',');
  if (parts.size() != 3) return std::nullopt;
  Eigen::Vector3f color;
  for (int i = 0; i < 3; ++i) {
    const auto value = ParseFloat(parts[i]);
    if (!value || *value < 0.0f || *value > 1.0f) return std::nullopt;
    color[i] = *value;
  }
  return color;
}

}  // namespace

std::string_view LabelName(PartLabel label) {
  const auto index = static_cast<size_t>(label);
  return index < kLabelNames.size() ? kLabelNames[index] : "invalid";
}
std::optional<PartLabel> ParseLabel(std::string_view name) { return ParseName<PartLabel>(kLabelNames, name); }

std::string_view PatternName(TexturePattern pattern) {
  const auto index = static_cast<size_t>(pattern);
  return index < kPatternNames.size() ? kPatternNames[index] : "invalid";
}
std::optional<TexturePattern> ParsePattern(std::string_view name) {
  return ParseName<TexturePattern>(kPatternNames, name);
}

std::string_view PoiKindName(PoiKind kind) {
  const auto index = static_cast<size_t>(kind);
  return index < kPoiNames.size() ? kPoiNames[index] : "invalid";
}
std::optional<PoiKind> ParsePoiKind(std::string_view name) { return ParseName<PoiKind>(kPoiNames, name); }

std::string_view EnvironmentName(Environment environment) {
  switch (environment) {
    case Environment::kIndoor:
      return "indoor";
    case Environment::kOutdoor:
      return "outdoor";
    default:
      return "unknown";
  }
}

size_t Scene::TriangleCount() const {
  size_t count = 0;
  for (const Mesh& mesh : meshes) count += mesh.triangle_count();
  return count;
}

Eigen::AlignedBox3f Scene::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const Mesh& mesh : meshes)
    for (const Eigen::Vector3f& p : mesh.positions) box.extend(p);
  return box;
}

void ValidateScene(const Scene& scene, std::string_view source) {
  if (scene.meshes.empty()) throw InputError(source, "the scene has no meshes");
  if (scene.materials.empty()) throw InputError(source, "the scene has no materials");
  size_t triangles = 0;
  size_t ground_triangles = 0;
  for (const Mesh& mesh : scene.meshes) {
    const std::string where = fmt::format("mesh '{}'", mesh.name);
    if (static_cast<int>(mesh.label) >= kNumPartLabels || mesh.label == PartLabel::kUnknown)
      throw InputError(source, where + " has no valid part label");
    if (mesh.instance_id == 0) throw InputError(source, where + " has instance id 0 (ids start at 1)");
    if (mesh.instance_id >= kAgentInstanceBase)
      throw InputError(source, fmt::format("{} has instance id {}, beyond the {} a scene may use", where,
                                           mesh.instance_id, kAgentInstanceBase - 1));
    if (mesh.material >= scene.materials.size())
      throw InputError(source,
                       fmt::format("{} refers to material {} of {}", where, mesh.material, scene.materials.size()));
    if (mesh.indices.size() % 3 != 0)
      throw InputError(source, where + " has an index count that is not a multiple of 3");
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const Eigen::Vector3f& p = mesh.positions[v];
      if (!p.allFinite()) throw InputError(source, fmt::format("{}: vertex {} is not finite", where, v));
      if (p.cwiseAbs().maxCoeff() > kMaxSceneExtentM)
        throw InputError(source, fmt::format("{}: vertex {} lies {:.3g} m from the origin, beyond the {:.0f} m limit "
                                             "(wrong unit scale?)",
                                             where, v, p.cwiseAbs().maxCoeff(), kMaxSceneExtentM));
    }
    for (size_t i = 0; i < mesh.indices.size(); ++i) {
      if (mesh.indices[i] >= mesh.positions.size())
        throw InputError(source, fmt::format("{}: index {} = {} is out of range ({} vertices)", where, i,
                                             mesh.indices[i], mesh.positions.size()));
    }
    triangles += mesh.triangle_count();
    if (mesh.label == PartLabel::kGround) ground_triangles += mesh.triangle_count();
  }
  if (triangles == 0) throw InputError(source, "the scene has zero triangles");
  if (triangles > kMaxSceneTriangles)
    throw InputError(
        source, fmt::format("the scene has {} triangles, more than the limit of {}", triangles, kMaxSceneTriangles));
  if (ground_triangles == 0) throw InputError(source, "no walkable ground: no mesh is labelled ground");
  for (const Material& material : scene.materials) {
    if (static_cast<int>(material.pattern) >= kNumTexturePatterns)
      throw InputError(source, fmt::format("material '{}' has an invalid pattern", material.name));
    if (!material.color_a.allFinite() || !material.color_b.allFinite() || !std::isfinite(material.scale_m) ||
        material.scale_m <= 0.0f)
      throw InputError(source,
                       fmt::format("material '{}' has non-finite colours or a non-positive scale", material.name));
  }
  for (const PointOfInterest& poi : scene.pois)
    if (!poi.position.allFinite()) throw InputError(source, "a point of interest is not finite");
}

SceneStats ComputeStats(const Scene& scene) {
  SceneStats stats;
  stats.bounds = scene.Bounds();
  std::set<uint32_t> instances;
  for (const Mesh& mesh : scene.meshes) {
    stats.triangles += mesh.triangle_count();
    stats.triangles_by_label[static_cast<size_t>(mesh.label)] += mesh.triangle_count();
    instances.insert(mesh.instance_id);
  }
  stats.instances = instances.size();
  for (const PointOfInterest& poi : scene.pois) stats.pois_by_kind[static_cast<size_t>(poi.kind)]++;
  return stats;
}

std::string EncodeMaterialName(const Material& m) {
  return fmt::format("fl1|{}|{}|{:.9g}|{}|{:.9g},{:.9g},{:.9g}|{:.9g},{:.9g},{:.9g}", m.name, PatternName(m.pattern),
                     m.scale_m, m.seed, m.color_a.x(), m.color_a.y(), m.color_a.z(), m.color_b.x(), m.color_b.y(),
                     m.color_b.z());
}

std::optional<Material> DecodeMaterialName(std::string_view encoded) {
  const auto parts = Split(encoded, '|');
  if (parts.size() != 7 || parts[0] != "fl1") return std::nullopt;
  Material material;
  material.name = std::string(parts[1]);
  const auto pattern = ParsePattern(parts[2]);
  const auto scale = ParseFloat(parts[3]);
  uint32_t seed = 0;
  const auto seed_result = std::from_chars(parts[4].data(), parts[4].data() + parts[4].size(), seed);
  const auto a = ParseColor(parts[5]);
  const auto b = ParseColor(parts[6]);
  if (!pattern || !scale || *scale <= 0.0f || seed_result.ec != std::errc() ||
      seed_result.ptr != parts[4].data() + parts[4].size() || !a || !b)
    return std::nullopt;
  material.pattern = *pattern;
  material.scale_m = *scale;
  material.seed = seed;
  material.color_a = *a;
  material.color_b = *b;
  return material;
}

}  // namespace futureloc::scenes
