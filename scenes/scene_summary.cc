#include "scenes/scene_summary.h"

#include <algorithm>

#include <fmt/format.h>

namespace futureloc::scenes {

namespace {
// "room 3, doorway 2" in first-appearance order.
std::string CountByKind(const std::vector<DerivedDestination>& derived) {
  std::vector<std::pair<std::string, size_t>> counts;
  for (const DerivedDestination& d : derived) {
    auto it = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == d.kind; });
    if (it == counts.end())
      counts.emplace_back(d.kind, 1);
    else
      ++it->second;
  }
  std::string text;
  for (const auto& [kind, count] : counts) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", kind, count);
  return text;
}

// Per level, whether it holds ground triangles of the scene (walkers walk it).
std::vector<bool> WalkedLevels(const Scene& scene, const WalkableLevels& levels) {
  std::vector<bool> walked(levels.levels.size(), false);
  for (size_t m = 0; m < scene.meshes.size() && m < levels.triangle_level.size(); ++m)
    if (scene.meshes[m].label == PartLabel::kGround)
      for (const int level : levels.triangle_level[m])
        if (level >= 0) walked[static_cast<size_t>(level)] = true;
  return walked;
}
}  // namespace

nlohmann::ordered_json SceneSummaryJson(const Scene& scene, const GroundGrid& grid, const std::string& file,
                                        double cell_m, const std::vector<DerivedDestination>& derived,
                                        const WalkableLevels* levels) {
  const SceneStats stats = ComputeStats(scene);
  const Eigen::Vector3f lo = stats.bounds.min(), hi = stats.bounds.max();
  nlohmann::ordered_json j;
  j["file"] = file;
  j["family"] = scene.info.family;
  j["seed"] = scene.info.seed;
  j["environment"] = std::string(EnvironmentName(scene.info.environment));
  j["bounds_min"] = {lo.x(), lo.y(), lo.z()};
  j["bounds_max"] = {hi.x(), hi.y(), hi.z()};
  j["triangles"] = stats.triangles;
  for (int l = 1; l < kNumPartLabels; ++l)
    j["triangles_by_label"][std::string(LabelName(static_cast<PartLabel>(l)))] = stats.triangles_by_label[l];
  j["instances"] = stats.instances;
  j["ground_area_m2"] = grid.GroundArea();
  j["walkable_area_m2"] = grid.FreeArea();
  j["grid_cell_m"] = cell_m;
  for (int k = 0; k < kNumPoiKinds; ++k)
    if (stats.pois_by_kind[k])
      j["points_of_interest"][std::string(PoiKindName(static_cast<PoiKind>(k)))] = stats.pois_by_kind[k];
  if (!derived.empty()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const DerivedDestination& d : derived)
      list.push_back({{"kind", d.kind}, {"position", {d.position.x(), d.position.y(), d.position.z()}}});
    j["derived_destinations"] = list;
  }
  if (levels) {
    const std::vector<bool> walked = WalkedLevels(scene, *levels);
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (size_t k = 0; k < levels->levels.size(); ++k) {
      const WalkableLevel& level = levels->levels[k];
      list.push_back({{"height_m", level.height_m},
                      {"area_m2", level.area_m2},
                      {"covered_share", level.covered_share},
                      {"component", level.component},
                      {"walked", walked[k]},
                      {"bounds_min", {level.bounds.min().x(), level.bounds.min().y()}},
                      {"bounds_max", {level.bounds.max().x(), level.bounds.max().y()}}});
    }
    j["levels"] = list;
    j["levels_cell_m"] = levels->cell_m;
  }
  return j;
}

std::string SceneSummaryText(const Scene& scene, const GroundGrid& grid, const std::string& file, double cell_m,
                             const std::vector<DerivedDestination>& derived, const WalkableLevels* levels) {
  const SceneStats stats = ComputeStats(scene);
  const Eigen::Vector3f lo = stats.bounds.min(), hi = stats.bounds.max();
  std::string by_label, pois;
  for (int l = 1; l < kNumPartLabels; ++l)
    if (stats.triangles_by_label[l])
      by_label += fmt::format("{}{} {}", by_label.empty() ? "" : ", ", LabelName(static_cast<PartLabel>(l)),
                              stats.triangles_by_label[l]);
  for (int k = 0; k < kNumPoiKinds; ++k)
    if (stats.pois_by_kind[k])
      pois += fmt::format("{}{} {}", pois.empty() ? "" : ", ", PoiKindName(static_cast<PoiKind>(k)), stats.pois_by_kind[k]);
  std::string out;
  out += fmt::format("file:        {}\n", file);
  out += fmt::format("family:      {} ({}), seed {}\n", scene.info.family, EnvironmentName(scene.info.environment),
                     scene.info.seed);
  out += fmt::format("bounds:      x [{:.2f}, {:.2f}]  y [{:.2f}, {:.2f}]  z [{:.2f}, {:.2f}] m ({:.1f} x {:.1f} x {:.1f} m)\n",
                     lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z());
  out += fmt::format("triangles:   {} ({})\n", stats.triangles, by_label);
  out += fmt::format("objects:     {} instances, {} meshes, {} materials\n", stats.instances, scene.meshes.size(),
                     scene.materials.size());
  out += fmt::format("walkable:    {:.1f} m^2 of {:.1f} m^2 ground ({:.1f}%) at {:.2f} m cells\n", grid.FreeArea(),
                     grid.GroundArea(), 100.0 * grid.FreeArea() / std::max(grid.GroundArea(), 1e-9), cell_m);
  out += fmt::format("destinations: {}{}{}{}\n", scene.pois.size(), pois.empty() ? "" : " (", pois, pois.empty() ? "" : ")");
  if (!derived.empty()) {
    out += fmt::format("derived from the walkable map: {} ({})\n", derived.size(), CountByKind(derived));
    for (const DerivedDestination& d : derived)
      out += fmt::format("  {:<12} {:8.2f} {:7.2f} {:8.2f}\n", d.kind, d.position.x(), d.position.y(), d.position.z());
  }
  if (levels) {
    const std::vector<bool> walked = WalkedLevels(scene, *levels);
    out += fmt::format(
        "levels:      {} ({} joined sets; walkers walk those marked *){}\n", levels->levels.size(), levels->components,
        levels->cell_m > 0.1 + 1e-9 ? fmt::format("; sampled at {:.2f} m cells for the scene's size", levels->cell_m)
                                    : std::string());
    for (size_t k = 0; k < levels->levels.size(); ++k) {
      const WalkableLevel& level = levels->levels[k];
      out += fmt::format("  {} {:2}  height {:7.2f} m  {:9.1f} m^2  covered {:3.0f}%  joined set {}\n",
                         walked[k] ? '*' : ' ', k, level.height_m, level.area_m2, 100.0 * level.covered_share,
                         level.component);
    }
  }
  return out;
}

}  // namespace futureloc::scenes
