#include "tests/test_utility/two_storey_house.h"

#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace futureloc::testing {

namespace {

using Point = Eigen::Vector3f;

struct NamedMesh {
  std::string name;
  std::vector<Point> positions;
  std::vector<uint32_t> indices;

  // A quad (a, b, c, d) counter-clockwise seen from the side it faces.
  void Quad(const Point& a, const Point& b, const Point& c, const Point& d) {
    const auto base = static_cast<uint32_t>(positions.size());
    positions.insert(positions.end(), {a, b, c, d});
    indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  // A horizontal rectangle facing up (or down) at height y.
  void Horizontal(float x0, float x1, float z0, float z1, float y, bool up = true) {
    if (up)
      Quad({x0, y, z0}, {x0, y, z1}, {x1, y, z1}, {x1, y, z0});
    else
      Quad({x0, y, z0}, {x1, y, z0}, {x1, y, z1}, {x0, y, z1});
  }
  // The four sides of a box, without top and bottom (walls, risers).
  void Sides(float x0, float x1, float y0, float y1, float z0, float z1) {
    Quad({x0, y0, z0}, {x0, y1, z0}, {x1, y1, z0}, {x1, y0, z0});  // faces -z
    Quad({x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}, {x0, y0, z1});  // faces +z
    Quad({x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}, {x0, y0, z0});  // faces -x
    Quad({x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1});  // faces +x
  }
  // A closed slab whose bottom and top run straight from (bottom0, top0) at
  // x0 to (bottom1, top1) at x1 (sloped: a ramp): top up, bottom down, sides.
  void SlopedSlab(float x0, float x1, float z0, float z1, float bottom0, float top0, float bottom1, float top1) {
    Quad({x0, top0, z0}, {x0, top0, z1}, {x1, top1, z1}, {x1, top1, z0});              // top
    Quad({x0, bottom0, z0}, {x1, bottom1, z0}, {x1, bottom1, z1}, {x0, bottom0, z1});  // bottom
    Quad({x0, bottom0, z0}, {x0, top0, z0}, {x1, top1, z0}, {x1, bottom1, z0});        // faces -z
    Quad({x1, bottom1, z1}, {x1, top1, z1}, {x0, top0, z1}, {x0, bottom0, z1});        // faces +z
    Quad({x0, bottom0, z1}, {x0, top0, z1}, {x0, top0, z0}, {x0, bottom0, z0});        // faces -x
    Quad({x1, bottom1, z0}, {x1, top1, z0}, {x1, top1, z1}, {x1, bottom1, z1});        // faces +x
  }
  // A closed slab: top up, bottom down, sides.
  void Slab(float x0, float x1, float z0, float z1, float bottom, float top) {
    SlopedSlab(x0, x1, z0, z1, bottom, top, bottom, top);
  }
};

std::string Base64(const std::string& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += alphabet[(v >> s) & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// HouseOptions::stair_core: the two flights of one storey, from `floor_top`
// to `slab_top`, and the spine wall between them.
void DogLegStairs(float floor_top, float slab_top, const std::string& level, std::vector<NamedMesh>* meshes) {
  constexpr float kMaxRise = 0.19f, kGoing = 0.28f, kFoot = -3.4f, kLandingDepth = 1.2f;
  constexpr float kSouthZ0 = -3.8f, kSpineZ = -2.7f, kNorthZ1 = -1.6f;
  // An even number of risers of at most kMaxRise, half to the half-landing.
  int risers = static_cast<int>(std::ceil((slab_top - floor_top) / kMaxRise - 1e-4f));
  risers += risers % 2;
  const float rise = (slab_top - floor_top) / static_cast<float>(risers);
  const int treads = risers / 2 - 1;  // per flight
  const float landing_x0 = kFoot + treads * kGoing, landing_y = floor_top + (treads + 1) * rise;
  NamedMesh stairs{"Stair_Level" + level};
  const auto tread = [&](float x0, float x1, float z0, float z1, float top) {
    stairs.Horizontal(x0, x1, z0, z1, top);
    stairs.Horizontal(x0, x1, z0, z1, top - rise, false);
    stairs.Sides(x0, x1, top - rise, top, z0, z1);
  };
  for (int k = 1; k <= treads; ++k)
    tread(kFoot + (k - 1) * kGoing, kFoot + k * kGoing, kSouthZ0, kSpineZ, floor_top + k * rise);
  tread(landing_x0, landing_x0 + kLandingDepth, kSouthZ0, kNorthZ1, landing_y);
  for (int k = 1; k <= treads; ++k)
    tread(landing_x0 - k * kGoing, landing_x0 - (k - 1) * kGoing, kSpineZ, kNorthZ1, landing_y + k * rise);
  meshes->push_back(stairs);
  NamedMesh spine{"Wall_StairCore_Level" + level};
  spine.Sides(kFoot, landing_x0, floor_top, slab_top - 0.15f, kSpineZ - 0.02f, kSpineZ + 0.02f);
  meshes->push_back(spine);
}

// HouseOptions::ramps: the switchback ramp of one storey, from `floor_top`
// to `slab_top`, and the spine wall between its two halves.
void SwitchbackRamp(float floor_top, float slab_top, const std::string& level, std::vector<NamedMesh>* meshes) {
  constexpr float kFoot = -3.6f, kLandingX0 = 3.2f, kLandingX1 = 4.4f, kThickness = 0.15f;
  constexpr float kSouthZ0 = -3.8f, kSpineZ = -2.7f, kNorthZ1 = -1.6f;
  const float half = 0.5f * (floor_top + slab_top);
  NamedMesh ramp{"Ramp_Level" + level};
  ramp.SlopedSlab(kFoot, kLandingX0, kSouthZ0, kSpineZ, floor_top - kThickness, floor_top, half - kThickness, half);
  ramp.Slab(kLandingX0, kLandingX1, kSouthZ0, kNorthZ1, half - kThickness, half);
  ramp.SlopedSlab(kFoot, kLandingX0, kSpineZ, kNorthZ1, slab_top - kThickness, slab_top, half - kThickness, half);
  meshes->push_back(ramp);
  NamedMesh spine{"Wall_RampCore_Level" + level};
  spine.Sides(kFoot, kLandingX0, floor_top, slab_top - 0.15f, kSpineZ - 0.02f, kSpineZ + 0.02f);
  meshes->push_back(spine);
}

std::vector<NamedMesh> HouseMeshes(const HouseOptions& options) {
  constexpr float kStorey = 3.0f, kSlab = 0.15f, kMaxRise = 0.19f, kGoing = 0.28f;
  constexpr float kStairX0 = -3.5f;  // a landing of 1.3 m at the foot of each flight
  std::vector<NamedMesh> meshes;
  NamedMesh terrain{"Terrain"};
  terrain.Horizontal(-15, 15, -15, 15, 0.0f);
  meshes.push_back(terrain);
  NamedMesh ground{"Slab_GroundFloor"};
  ground.Slab(-5, 5, -4, 4, 0.0f, kSlab);
  meshes.push_back(ground);

  const float wall = 0.2f;
  for (int storey = 0; storey <= options.upper_storeys; ++storey) {
    const float floor_top = storey == 0 ? kSlab : storey * kStorey;
    const float ceiling = (storey + 1) * kStorey - kSlab;
    const std::string level = std::to_string(storey);
    const float slab_top = (storey + 1) * kStorey;
    // Risers of at most kMaxRise: 14 treads from the ground floor, 15 from the others.
    const int treads = static_cast<int>(std::ceil((slab_top - floor_top) / kMaxRise - 1e-4f)) - 1;
    const float stair_x1 = kStairX0 + treads * kGoing;
    // Flights alternate between the south and the north wall, so that each
    // stands on the floor beside the stairwell of the one below.
    const float stair_z0 = storey % 2 == 0 ? -3.8f : 2.6f, stair_z1 = stair_z0 + 1.0f;
    NamedMesh walls{"Walls_Level" + level};
    // North, west and east walls; the south wall has the front door on the ground floor.
    walls.Sides(-5, 5, floor_top, ceiling, 4 - wall, 4);
    walls.Sides(-5, -5 + wall, floor_top, ceiling, -4, 4);
    walls.Sides(5 - wall, 5, floor_top, ceiling, -4, 4);
    if (storey == 0) {
      walls.Sides(-5, 1, floor_top, ceiling, -4, -4 + wall);
      walls.Sides(2, 5, floor_top, ceiling, -4, -4 + wall);
      walls.Sides(1, 2, 2.2f, ceiling, -4, -4 + wall);  // lintel
      // The bedroom: closed by a wall at z = 0 (door at x in [3, 4]) and one at x = 0.
      walls.Sides(0, 3, floor_top, ceiling, 0, wall);
      walls.Sides(4, 5, floor_top, ceiling, 0, wall);
      walls.Sides(3, 4, 2.2f, ceiling, 0, wall);
      walls.Sides(0, wall, floor_top, ceiling, wall, 4);
    } else {
      walls.Sides(-5, 5, floor_top, ceiling, -4, -4 + wall);
    }
    meshes.push_back(walls);
    if (storey == 0 && options.doors) {
      NamedMesh front{"Door_Front"};
      front.Sides(1, 2, floor_top, 2.2f, -3.93f, -3.87f);
      meshes.push_back(front);
      NamedMesh bedroom{"Door_Bedroom"};
      bedroom.Sides(3, 4, floor_top, 2.2f, 0.07f, 0.13f);
      meshes.push_back(bedroom);
    }
    // The slab above: the next floor (with its stairwell over this storey's stairs) or the roof.
    const bool roof = storey == options.upper_storeys;
    NamedMesh slab{roof ? "Roof" : "Slab_Level" + std::to_string(storey + 1)};
    if (options.stair_core && options.stairs) {
      if (!roof && options.ramps) {
        SwitchbackRamp(floor_top, slab_top, level, &meshes);
        // Around the core's well, x in [-3.6, 4.8] (to the east wall), z in [-3.9, -1.5].
        slab.Slab(-5, 5, -1.5f, 4, slab_top - kSlab, slab_top);
        slab.Slab(-5, 5, -4, -3.9f, slab_top - kSlab, slab_top);
        slab.Slab(-5, -3.6f, -3.9f, -1.5f, slab_top - kSlab, slab_top);
        slab.Slab(4.8f, 5, -3.9f, -1.5f, slab_top - kSlab, slab_top);
      } else if (!roof) {
        DogLegStairs(floor_top, slab_top, level, &meshes);
        // Around the core's well, x in [-3.4, -0.14], z in [-3.9, -1.5].
        slab.Slab(-5, 5, -1.5f, 4, slab_top - kSlab, slab_top);
        slab.Slab(-5, 5, -4, -3.9f, slab_top - kSlab, slab_top);
        slab.Slab(-5, -3.4f, -3.9f, -1.5f, slab_top - kSlab, slab_top);
        slab.Slab(-0.14f, 5, -3.9f, -1.5f, slab_top - kSlab, slab_top);
      } else {
        slab.Slab(-5, 5, -4, 4, slab_top - kSlab, slab_top);
      }
      meshes.push_back(slab);
      continue;
    }
    if (roof || !options.stairs) {
      slab.Slab(-5, 5, -4, 4, slab_top - kSlab, slab_top);
    } else {
      // Around the stairwell x in [-4.6, stair_x1], z in [stair_z0 - 0.1, stair_z1 + 0.1].
      const float hole_z0 = stair_z0 - 0.1f, hole_z1 = stair_z1 + 0.1f;
      slab.Slab(-5, 5, hole_z1, 4, slab_top - kSlab, slab_top);
      slab.Slab(-5, 5, -4, hole_z0, slab_top - kSlab, slab_top);
      slab.Slab(stair_x1, 5, hole_z0, hole_z1, slab_top - kSlab, slab_top);
      slab.Slab(-5, -4.6f, hole_z0, hole_z1, slab_top - kSlab, slab_top);
    }
    meshes.push_back(slab);
    if (!roof && options.stairs) {
      NamedMesh stairs{"Stair_Level" + level};
      for (int k = 1; k <= treads; ++k) {
        const float x0 = kStairX0 + (k - 1) * kGoing, x1 = x0 + kGoing;
        const float top = floor_top + k * (slab_top - floor_top) / (treads + 1);
        stairs.Horizontal(x0, x1, stair_z0, stair_z1, top);
        stairs.Sides(x0, x1, floor_top, top, stair_z0, stair_z1);
      }
      meshes.push_back(stairs);
    }
  }
  return meshes;
}

}  // namespace

std::string TwoStoreyHouseGltf(const HouseOptions& options) {
  std::vector<NamedMesh> meshes = HouseMeshes(options);
  if (options.one_mesh) {
    NamedMesh building{"Building"};
    for (const NamedMesh& mesh : meshes) {
      const auto base = static_cast<uint32_t>(building.positions.size());
      building.positions.insert(building.positions.end(), mesh.positions.begin(), mesh.positions.end());
      for (const uint32_t index : mesh.indices) building.indices.push_back(base + index);
    }
    meshes = {building};
  }
  std::string buffer;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array(),
                 gltf_meshes = nlohmann::json::array(), nodes = nlohmann::json::array(),
                 roots = nlohmann::json::array();
  for (const NamedMesh& mesh : meshes) {
    Eigen::Vector3f lo = mesh.positions.front(), hi = lo;
    const size_t position_offset = buffer.size();
    for (const Point& p : mesh.positions) {
      buffer.append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const size_t index_offset = buffer.size();
    buffer.append(reinterpret_cast<const char*>(mesh.indices.data()), mesh.indices.size() * sizeof(uint32_t));
    const size_t view = views.size();
    views.push_back({{"buffer", 0},
                     {"byteOffset", position_offset},
                     {"byteLength", index_offset - position_offset},
                     {"target", 34962}});
    views.push_back(
        {{"buffer", 0}, {"byteOffset", index_offset}, {"byteLength", buffer.size() - index_offset}, {"target", 34963}});
    const size_t accessor = accessors.size();
    accessors.push_back({{"bufferView", view},
                         {"componentType", 5126},
                         {"count", mesh.positions.size()},
                         {"type", "VEC3"},
                         {"min", {lo.x(), lo.y(), lo.z()}},
                         {"max", {hi.x(), hi.y(), hi.z()}}});
    accessors.push_back(
        {{"bufferView", view + 1}, {"componentType", 5125}, {"count", mesh.indices.size()}, {"type", "SCALAR"}});
    gltf_meshes.push_back(
        {{"name", mesh.name}, {"primitives", {{{"attributes", {{"POSITION", accessor}}}, {"indices", accessor + 1}}}}});
    roots.push_back(nodes.size());
    nodes.push_back({{"name", mesh.name}, {"mesh", gltf_meshes.size() - 1}});
  }
  nlohmann::json gltf = {
      {"asset", {{"version", "2.0"}, {"generator", "futureloc tests: two-storey house"}}},
      {"scene", 0},
      {"scenes", {{{"name", "House"}, {"nodes", roots}}}},
      {"nodes", nodes},
      {"meshes", gltf_meshes},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers",
       {{{"byteLength", buffer.size()}, {"uri", "data:application/octet-stream;base64," + Base64(buffer)}}}}};
  return gltf.dump(1);
}

void WriteTwoStoreyHouse(const std::filesystem::path& path, const HouseOptions& options) {
  std::ofstream out(path, std::ios::binary);
  out << TwoStoreyHouseGltf(options);
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace futureloc::testing
