// The scene model: labelled triangle meshes in a Y-up world, in metres.
//
// Every mesh belongs to one object instance (instance_id > 0) and has one
// part label and one material. Materials carry the parameters of a
// procedural texture that render/ evaluates in world space, so meshes need no
// texture coordinates. Points of interest are destinations that the
// generators know about (shop doors, aisle ends, seats...); sim/ plans walks
// between them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace futureloc::scenes {

enum class PartLabel : uint8_t {
  kUnknown = 0,
  kGround = 1,    // walkable surface
  kWall = 2,      // walls, building facades, partitions
  kObstacle = 3,  // static obstacles: shelves, furniture, cars, trees, columns
  kProp = 4,      // small objects: benches, bins, boxes, lamps
  kAgent = 5,     // people (the crowd, drawn by render/ at per-frame poses)
  kCeiling = 6,   // overhead structure that never blocks walking
};
inline constexpr int kNumPartLabels = 7;

std::string_view LabelName(PartLabel label);
std::optional<PartLabel> ParseLabel(std::string_view name);

enum class TexturePattern : uint8_t {
  kNoise = 0,      // multi-octave value noise between two colours
  kTiles = 1,      // square tiles with grout and per-tile shade
  kBricks = 2,     // running-bond bricks
  kPlanks = 3,     // wood planks with grain
  kGrass = 4,      // fine green noise with blades
  kGravel = 5,     // speckles
  kAsphalt = 6,    // dark fine noise with aggregate
  kFabric = 7,     // woven
  kStripes = 8,    // stripes (road markings, awnings)
  kFoliage = 9,    // blotchy leaves
  kConcrete = 10,  // noise with pores and stains
  kMetal = 11,     // brushed
  kCloth = 12,     // clothing (agents)
};
inline constexpr int kNumTexturePatterns = 13;
std::string_view PatternName(TexturePattern pattern);
std::optional<TexturePattern> ParsePattern(std::string_view name);

struct Material {
  std::string name;
  TexturePattern pattern = TexturePattern::kNoise;
  Eigen::Vector3f color_a{0.5f, 0.5f, 0.5f};  // linear RGB in [0, 1]
  Eigen::Vector3f color_b{0.3f, 0.3f, 0.3f};
  float scale_m = 0.5f;  // size of the pattern's main feature, metres
  uint32_t seed = 0;     // varies the noise between materials

  bool operator==(const Material&) const = default;
};

struct Mesh {
  std::string name;
  PartLabel label = PartLabel::kUnknown;
  uint32_t instance_id = 0;  // > 0; 0 means "no object" in label images
  uint32_t material = 0;     // index into Scene::materials
  std::vector<Eigen::Vector3f> positions;
  std::vector<uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

  size_t triangle_count() const { return indices.size() / 3; }
  bool operator==(const Mesh&) const = default;
};

enum class PoiKind : uint8_t {
  kShopDoor = 0,
  kShopInterior,
  kAisleEnd,
  kExit,
  kEntrance,
  kSeat,
  kBusStop,
  kCorner,
  kBehindOccluder,
  kRoom,
  kCounter,
  kDisplay,
};
inline constexpr int kNumPoiKinds = 12;
std::string_view PoiKindName(PoiKind kind);
std::optional<PoiKind> ParsePoiKind(std::string_view name);

struct PointOfInterest {
  PoiKind kind = PoiKind::kCorner;
  Eigen::Vector3f position = Eigen::Vector3f::Zero();  // on the ground
  bool operator==(const PointOfInterest&) const = default;
};

enum class Environment : uint8_t { kUnknown = 0, kIndoor, kOutdoor };
std::string_view EnvironmentName(Environment environment);

struct SceneInfo {
  std::string family = "external";  // generator family, or "external"
  uint64_t seed = 0;
  Environment environment = Environment::kUnknown;
  bool operator==(const SceneInfo&) const = default;
};

struct Scene {
  SceneInfo info;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<PointOfInterest> pois;

  bool indoor() const { return info.environment == Environment::kIndoor; }
  size_t TriangleCount() const;
  Eigen::AlignedBox3f Bounds() const;
  bool operator==(const Scene&) const = default;
};

// Label images pack a part label and an instance id into 32 bits:
// bits 24-31 the PartLabel, bits 0-23 the instance id. 0 is "nothing" (sky, background).
inline constexpr uint32_t kMaxInstanceId = (1u << 24) - 1;
// People drawn at per-frame poses get instance ids from here up, so they never
// collide with a scene's own objects.
inline constexpr uint32_t kAgentInstanceBase = 1u << 23;
inline constexpr uint32_t EncodeLabel(PartLabel label, uint32_t instance_id) {
  return (static_cast<uint32_t>(label) << 24) | (instance_id & kMaxInstanceId);
}
inline constexpr PartLabel LabelOf(uint32_t code) { return static_cast<PartLabel>(code >> 24); }
inline constexpr uint32_t InstanceOf(uint32_t code) { return code & kMaxInstanceId; }

// Limits on what futureloc accepts as a scene (docs/scenes.md).
inline constexpr double kMaxSceneExtentM = 20000.0;  // 20 km
inline constexpr size_t kMaxSceneTriangles = 20'000'000;

// Checks every invariant (finite coordinates within kMaxSceneExtentM, indices
// in range, at least one triangle, at least one ground triangle, valid
// materials and labels, instance ids > 0). Throws InputError("<source>: ...").
void ValidateScene(const Scene& scene, std::string_view source);

struct SceneStats {
  Eigen::AlignedBox3f bounds;
  size_t triangles = 0;
  size_t triangles_by_label[kNumPartLabels] = {};
  size_t instances = 0;
  size_t pois_by_kind[kNumPoiKinds] = {};
};
SceneStats ComputeStats(const Scene& scene);

// Material names in exported files: "fl1|name|pattern|scale|seed|r,g,b|r,g,b"
// (floats with 9 significant digits, so they round-trip exactly).
std::string EncodeMaterialName(const Material& material);
std::optional<Material> DecodeMaterialName(std::string_view encoded);

}  // namespace futureloc::scenes
