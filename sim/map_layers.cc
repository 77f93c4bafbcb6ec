#include "sim/map_layers.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "core/log.h"
#include "scenes/walkable_levels.h"

namespace futureloc::sim {

namespace {

using Polygon = std::vector<Eigen::Vector3f>;

// The part of a convex polygon below (keep_below) or above the height `cut`
// (Sutherland-Hodgman against one horizontal plane), with or without what
// lies at it: a tread at the cut goes to one side only.
Polygon ClipAtHeight(const Polygon& polygon, float cut, bool keep_below, bool with_cut) {
  const auto inside = [&](const Eigen::Vector3f& p) {
    return keep_below ? (with_cut ? p.y() <= cut : p.y() < cut) : (with_cut ? p.y() >= cut : p.y() > cut);
  };
  Polygon out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector3f &a = polygon[(i + polygon.size() - 1) % polygon.size()], &b = polygon[i];
    if (inside(a) != inside(b)) out.push_back(a + (b - a) * ((cut - a.y()) / (b.y() - a.y())));
    if (inside(b)) out.push_back(b);
  }
  return out;
}

// A triangle as it is, or a clipped polygon fanned into triangles (those of
// no area left out: a vertex on the cut gives the clip a repeated point).
void AppendPolygon(const Polygon& polygon, scenes::Mesh* mesh, bool clipped) {
  for (size_t k = 1; k + 1 < polygon.size(); ++k) {
    if (clipped && (polygon[k] - polygon[0]).cross(polygon[k + 1] - polygon[0]).squaredNorm() < 1e-14f) continue;
    for (const Eigen::Vector3f* p : {&polygon[0], &polygon[k], &polygon[k + 1]}) {
      mesh->indices.push_back(static_cast<uint32_t>(mesh->positions.size()));
      mesh->positions.push_back(*p);
    }
  }
}

// A surface of no level that joins levels of layers `lo` < `hi` (a flight
// of stairs, a ramp), where flights stack over one another (a stair core, a
// spiral stair): the storey between two stacked flights would hold the top
// of the one below and the foot of the one above, one over the other. Each
// flight then becomes a layer of its own (`chain`), whole, and the storeys'
// layers keep only its ends: the lower storey's up to kFlightEnd of its rise,
// the upper's from 1 - kFlightEnd. The top of one flight and the foot of the
// next lie beside each other, not over each other (the ends of a dog-leg's
// two flights, a straight flight's two ends, a spiral's turn below and above
// its landing), and each end is a band both the storey and the flight hold:
// their portal, of a size that does not shrink with the storeys.
constexpr double kFlightEnd = 0.35;
struct FlightCut {
  int lo = -1, hi = -1;
  int chain = -1;  // the flight's own layer, counted after the storeys'
};

// The flights (surfaces of no level joining layers lo < hi, as (lo, hi))
// that lie over another one layer holds, more than `clearance_m` apart in
// height where they overlap (flights stacked in a stair core): a layer's 2D
// grid would keep only the upper, so they become layers of their own
// (FlightCut). Heights are compared on the two triangles' planes at the
// middle of their overlap, so that sloped plates (a ramp of one triangle
// per storey) count as treads do. Triangles are bucketed by (x, z) extent.
std::set<std::pair<int, int>> StackedFlights(const std::vector<const scenes::Mesh*>& ground,
                                             const std::vector<std::vector<uint32_t>>& triangle_layers,
                                             size_t layer_count, double clearance_m) {
  struct Extent {
    Eigen::AlignedBox2f plan;
    Eigen::Vector3f corner[3];
    float low, high;
    std::pair<int, int> flight;
  };
  // The height of the triangle's plane at (x, z) = p, when p lies on it.
  const auto height_at = [](const Extent& e, const Eigen::Vector2f& p) -> std::optional<float> {
    const Eigen::Vector3f &a = e.corner[0], &b = e.corner[1], &c = e.corner[2];
    const float det = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
    if (std::abs(det) < 1e-9f) return std::nullopt;  // vertical
    const float u = ((p.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (p.y() - a.z())) / det;
    const float v = ((b.x() - a.x()) * (p.y() - a.z()) - (p.x() - a.x()) * (b.z() - a.z())) / det;
    if (u < -1e-3f || v < -1e-3f || u + v > 1.001f) return std::nullopt;
    return a.y() + u * (b.y() - a.y()) + v * (c.y() - a.y());
  };
  constexpr float kBucket = 0.5f, kShrink = 0.01f;
  std::set<std::pair<int, int>> stacked;
  for (size_t l = 0; l < layer_count; ++l) {
    std::vector<Extent> extents;
    for (size_t g = 0; g < ground.size(); ++g)
      for (size_t t = 0; t < triangle_layers[g].size(); ++t) {
        const uint32_t reached = triangle_layers[g][t];
        if ((reached >> l & 1u) == 0 || std::popcount(reached) != 2) continue;
        Extent e{Eigen::AlignedBox2f(),
                 {},
                 std::numeric_limits<float>::infinity(),
                 -std::numeric_limits<float>::infinity(),
                 {std::countr_zero(reached), 31 - std::countl_zero(reached)}};
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3f& p = ground[g]->positions[ground[g]->indices[3 * t + k]];
          e.corner[k] = p;
          e.plan.extend(Eigen::Vector2f(p.x(), p.z()));
          e.low = std::min(e.low, p.y());
          e.high = std::max(e.high, p.y());
        }
        e.plan.min().array() += kShrink;
        e.plan.max().array() -= kShrink;
        if (!e.plan.isEmpty()) extents.push_back(e);
      }
    std::map<std::pair<long, long>, std::vector<size_t>> buckets;
    for (size_t i = 0; i < extents.size(); ++i) {
      const Eigen::AlignedBox2f& b = extents[i].plan;
      for (long x = std::lround(std::floor(b.min().x() / kBucket)); x <= std::lround(std::floor(b.max().x() / kBucket));
           ++x)
        for (long z = std::lround(std::floor(b.min().y() / kBucket));
             z <= std::lround(std::floor(b.max().y() / kBucket)); ++z)
          buckets[{x, z}].push_back(i);
    }
    for (const auto& [key, members] : buckets) {
      // Most buckets hold one flight's few treads, within less than a
      // storey's height: nothing in them lies a storey over anything else.
      float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
      for (const size_t i : members) {
        lowest = std::min(lowest, extents[i].low);
        highest = std::max(highest, extents[i].high);
      }
      if (!(highest - lowest > clearance_m)) continue;
      for (size_t a = 0; a < members.size(); ++a)
        for (size_t b = a + 1; b < members.size(); ++b) {
          const Extent &x = extents[members[a]], &y = extents[members[b]];
          if (!x.plan.intersects(y.plan)) continue;
          const Eigen::Vector2f middle = x.plan.intersection(y.plan).center();
          const auto hx = height_at(x, middle), hy = height_at(y, middle);
          if (hx && hy && std::abs(*hx - *hy) > clearance_m) {
            stacked.insert(x.flight);
            stacked.insert(y.flight);
          }
        }
    }
  }
  return stacked;
}

}  // namespace

std::vector<MapLayer> SplitGroundIntoLayers(const scenes::Scene& scene, double clearance_m, double step_height_m) {
  // Cheap first: ground spanning less than a person's height is one layer
  // (every procedural family, most scanned interiors).
  float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
  std::vector<const scenes::Mesh*> ground;
  std::vector<size_t> ground_index;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    const scenes::Mesh& mesh = scene.meshes[m];
    if (mesh.label != scenes::PartLabel::kGround) continue;
    ground.push_back(&mesh);
    ground_index.push_back(m);
    for (const Eigen::Vector3f& p : mesh.positions) {
      lowest = std::min(lowest, p.y());
      highest = std::max(highest, p.y());
    }
  }
  if (ground.empty() || !(highest - lowest > clearance_m)) return {};

  scenes::WalkableLevelOptions options;
  options.step_height_m = step_height_m;
  const scenes::WalkableLevels levels = scenes::FindWalkableLevels(ground, options);
  const size_t n = levels.levels.size();
  if (n < 2) return {};
  if (n > 64) {
    LogWarning("scene '{}': {} walkable levels, more than the 64 the layered map reads; walked as one layer",
               scene.info.family, n);
    return {};
  }
  // Levels into layers, lowest first: a level joins the first layer none of
  // whose levels it overlaps (extents) at more than the clearance apart.
  const auto conflict = [&](size_t a, size_t b) {
    const scenes::WalkableLevel &x = levels.levels[a], &y = levels.levels[b];
    return std::abs(x.height_m - y.height_m) > clearance_m && x.bounds.intersects(y.bounds);
  };
  std::vector<std::vector<size_t>> layer_levels;
  std::vector<int> layer_of_level(n, -1);
  for (size_t k = 0; k < n; ++k) {
    for (size_t l = 0; l < layer_levels.size() && layer_of_level[k] < 0; ++l)
      if (std::none_of(layer_levels[l].begin(), layer_levels[l].end(), [&](size_t j) { return conflict(k, j); })) {
        layer_levels[l].push_back(k);
        layer_of_level[k] = static_cast<int>(l);
      }
    if (layer_of_level[k] < 0) {
      layer_of_level[k] = static_cast<int>(layer_levels.size());
      layer_levels.push_back({k});
    }
  }
  if (layer_levels.size() < 2) return {};
  // Each layer is a ground grid and a walkable map of its own, and the
  // portals compare every two: a bound on both (a 16-storey building).
  constexpr size_t kMaxLayers = 16;
  if (layer_levels.size() > kMaxLayers) {
    LogWarning(
        "scene '{}': {} layers of walkable levels over each other, more than the {} a walkable map holds; "
        "walked as one layer",
        scene.info.family, layer_levels.size(), kMaxLayers);
    return {};
  }

  // Surfaces of no level: the layers whose levels they reach, and where
  // flights stack, the flights' own layers.
  std::vector<std::vector<uint32_t>> triangle_layers(ground.size());
  for (size_t g = 0; g < ground.size(); ++g) {
    triangle_layers[g].assign(ground[g]->triangle_count(), 0);
    for (size_t t = 0; t < ground[g]->triangle_count(); ++t)
      for (uint64_t reach = levels.triangle_reach[g][t]; reach != 0; reach &= reach - 1)
        triangle_layers[g][t] |= 1u << layer_of_level[static_cast<size_t>(std::countr_zero(reach))];
  }
  const size_t storey_layers = layer_levels.size();
  std::vector<std::vector<FlightCut>> cuts(ground.size());
  std::map<std::pair<int, int>, int> chain_of;          // (lo, hi) -> the flight's layer, after the storeys'
  std::vector<std::pair<double, double>> chain_floors;  // each flight's (lower, upper) floor height
  if (const std::set<std::pair<int, int>> stacked = StackedFlights(ground, triangle_layers, storey_layers, clearance_m);
      !stacked.empty()) {
    for (size_t g = 0; g < ground.size(); ++g) {
      cuts[g].resize(ground[g]->triangle_count());
      for (size_t t = 0; t < ground[g]->triangle_count(); ++t) {
        const uint32_t reached = triangle_layers[g][t];
        if (std::popcount(reached) != 2) continue;
        const std::pair<int, int> flight{std::countr_zero(reached), 31 - std::countl_zero(reached)};
        if (!stacked.contains(flight)) continue;  // other stairs stay in both storeys' layers
        FlightCut& cut = cuts[g][t];
        cut.lo = flight.first;
        cut.hi = flight.second;
        // Its rise: from the highest floor it reaches in the lower layer to
        // the lowest it reaches in the upper.
        double floor_lo = -std::numeric_limits<double>::infinity(), floor_hi = -floor_lo;
        for (uint64_t reach = levels.triangle_reach[g][t]; reach != 0; reach &= reach - 1) {
          const auto k = static_cast<size_t>(std::countr_zero(reach));
          if (layer_of_level[k] == cut.lo) floor_lo = std::max(floor_lo, levels.levels[k].height_m);
          if (layer_of_level[k] == cut.hi) floor_hi = std::min(floor_hi, levels.levels[k].height_m);
        }
        if (!(floor_hi > floor_lo)) {
          cut = FlightCut{};
          continue;
        }
        const auto [it, added] = chain_of.try_emplace({cut.lo, cut.hi}, static_cast<int>(chain_of.size()));
        if (added) chain_floors.emplace_back(floor_lo, floor_hi);
        cut.chain = it->second;
      }
    }
    if (storey_layers + chain_of.size() > kMaxLayers) {
      LogWarning(
          "scene '{}': flights stacked over one another between {} storeys need {} layers, more than the {} a "
          "walkable map holds; the storeys they join stay apart",
          scene.info.family, storey_layers, storey_layers + chain_of.size(), kMaxLayers);
      cuts.assign(ground.size(), {});
      chain_of.clear();
    } else {
      LogDebug("scene '{}': flights stack over one another; {} flights become layers of their own", scene.info.family,
               chain_of.size());
    }
  }
  const size_t layer_total = storey_layers + chain_of.size();

  uint32_t next_instance = 0;
  for (const scenes::Mesh& mesh : scene.meshes)
    if (mesh.label != scenes::PartLabel::kAgent) next_instance = std::max(next_instance, mesh.instance_id + 1);
  std::vector<MapLayer> layers(layer_total);
  for (size_t l = 0; l < layers.size(); ++l) {
    // A flight's own layer holds no level: only its flight.
    const int chain = l < storey_layers ? -1 : static_cast<int>(l - storey_layers);
    static const std::vector<size_t> kNoLevels;
    uint64_t bits = 0;
    for (const size_t k : chain < 0 ? layer_levels[l] : kNoLevels) {
      bits |= uint64_t{1} << k;
      layers[l].level_heights.push_back(levels.levels[k].height_m);
      layers[l].level_components.push_back(levels.levels[k].component);
    }
    scenes::Scene& layer = layers[l].scene;
    layer.info = scene.info;
    layer.materials = scene.materials;
    layer.pois = scene.pois;
    std::vector<uint8_t> is_ground_mesh(scene.meshes.size(), 0);
    for (const size_t m : ground_index) is_ground_mesh[m] = 1;
    for (size_t m = 0; m < scene.meshes.size(); ++m)
      if (!is_ground_mesh[m]) layer.meshes.push_back(scene.meshes[m]);
    // Each ground mesh: its triangles of this layer stay ground (a level of
    // the layer, or of no level and connecting to one; what connects to no
    // level stays in the lowest layer), the rest become an obstacle.
    // An obstacle instance fills each column from its lowest surface to its
    // highest (scenes/ground_grid.h), so the other layers' ground becomes one
    // obstacle per level (or per set of levels a surface of no level
    // connects), never one per mesh: a mesh holding three floors would
    // otherwise fill the storey between them.
    for (size_t g = 0; g < ground.size(); ++g) {
      const scenes::Mesh& mesh = *ground[g];
      scenes::Mesh walked;
      walked.name = mesh.name;
      walked.material = mesh.material;
      walked.label = scenes::PartLabel::kGround;
      walked.instance_id = mesh.instance_id;
      std::map<std::pair<int, uint64_t>, scenes::Mesh> elsewhere;
      for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        const int on = levels.triangle_level[g][t];
        const uint64_t reach = levels.triangle_reach[g][t];
        const auto obstacle = [&]() {
          auto [it, added] = elsewhere.try_emplace({on, on >= 0 ? 0 : reach});
          if (added) {
            it->second.name = mesh.name;
            it->second.material = mesh.material;
            it->second.label = scenes::PartLabel::kObstacle;
            it->second.instance_id = next_instance++;
          }
          return &it->second;
        };
        const Polygon triangle = {mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                                  mesh.positions[mesh.indices[3 * t + 2]]};
        const FlightCut* cut = cuts[g].empty() || cuts[g][t].lo < 0 ? nullptr : &cuts[g][t];
        if (cut != nullptr && cut->chain == chain) {
          AppendPolygon(triangle, &walked, false);  // the flight's own layer
          continue;
        }
        if (cut != nullptr && (cut->lo == static_cast<int>(l) || cut->hi == static_cast<int>(l))) {
          // A stacked flight's end: this storey's part is ground, the rest an obstacle.
          const bool lower = cut->lo == static_cast<int>(l);
          // The lower storey holds the flight up to kFlightEnd of its rise, the upper from 1 - kFlightEnd.
          const auto [floor_lo, floor_hi] = chain_floors[static_cast<size_t>(cut->chain)];
          const auto height = static_cast<float>(lower ? floor_lo + kFlightEnd * (floor_hi - floor_lo)
                                                       : floor_hi - kFlightEnd * (floor_hi - floor_lo));
          AppendPolygon(ClipAtHeight(triangle, height, lower, true), &walked, true);
          if (const Polygon rest = ClipAtHeight(triangle, height, !lower, false); rest.size() >= 3)
            AppendPolygon(rest, obstacle(), true);
          continue;
        }
        const bool here = on >= 0 ? layer_of_level[static_cast<size_t>(on)] == static_cast<int>(l)
                                  : cut == nullptr && ((reach & bits) != 0 || (reach == 0 && l == 0));
        // (A flight's own layer: `bits` is 0, so it holds nothing else.)
        AppendPolygon(triangle, here ? &walked : obstacle(), false);
      }
      if (walked.triangle_count() > 0) layer.meshes.push_back(std::move(walked));
      for (auto& [key, part] : elsewhere)
        if (part.triangle_count() > 0) layer.meshes.push_back(std::move(part));
    }
  }
  return layers;
}

}  // namespace futureloc::sim
