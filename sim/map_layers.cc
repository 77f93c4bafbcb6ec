#include "sim/map_layers.h"

#include <algorithm>
#include <limits>
#include <map>
#include <utility>

#include "core/log.h"
#include "scenes/walkable_levels.h"

namespace futureloc::sim {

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

  uint32_t next_instance = 0;
  for (const scenes::Mesh& mesh : scene.meshes)
    if (mesh.label != scenes::PartLabel::kAgent) next_instance = std::max(next_instance, mesh.instance_id + 1);
  std::vector<MapLayer> layers(layer_levels.size());
  for (size_t l = 0; l < layers.size(); ++l) {
    uint64_t bits = 0;
    for (const size_t k : layer_levels[l]) {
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
        const bool here = on >= 0 ? layer_of_level[static_cast<size_t>(on)] == static_cast<int>(l)
                                  : ((reach & bits) != 0 || (reach == 0 && l == 0));
        scenes::Mesh* target = &walked;
        if (!here) {
          auto [it, added] = elsewhere.try_emplace({on, on >= 0 ? 0 : reach});
          if (added) {
            it->second.name = mesh.name;
            it->second.material = mesh.material;
            it->second.label = scenes::PartLabel::kObstacle;
            it->second.instance_id = next_instance++;
          }
          target = &it->second;
        }
        for (int k = 0; k < 3; ++k) {
          target->indices.push_back(static_cast<uint32_t>(target->positions.size()));
          target->positions.push_back(mesh.positions[mesh.indices[3 * t + k]]);
        }
      }
      if (walked.triangle_count() > 0) layer.meshes.push_back(std::move(walked));
      for (auto& [key, part] : elsewhere) layer.meshes.push_back(std::move(part));
    }
  }
  return layers;
}

}  // namespace futureloc::sim
