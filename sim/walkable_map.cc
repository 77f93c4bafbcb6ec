#include "sim/walkable_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "sim/map_layers.h"

namespace futureloc::sim {
namespace {

// Squared Euclidean distance transform along one line (Felzenszwalb and
// Huttenlocher's lower envelope of parabolas): out[q] = min_p (q - p)^2 + f[p].
// "No obstacle" is a large finite value, which the envelope handles without
// special cases.
void DistanceTransform1D(const std::vector<double>& f, std::vector<double>& out, std::vector<int>& v,
                         std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  const auto intersect = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  for (int q = 1; q < n; ++q) {
    double s = intersect(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    out[q] = static_cast<double>(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

}  // namespace

void WalkableMapOptions::Check() const {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(cell_m, 0.02, 1.0))
    throw InputError("walkable map options", fmt::format("cell {} m must lie in [0.02, 1]", cell_m));
  if (bad(radius_m, 0.05, 2.0))
    throw InputError("walkable map options", fmt::format("radius {} m must lie in [0.05, 2]", radius_m));
  if (bad(margin_m, 0.0, 0.5))
    throw InputError("walkable map options", fmt::format("margin {} m must lie in [0, 0.5]", margin_m));
  if (bad(height_m, 0.5, 3.0))
    throw InputError("walkable map options", fmt::format("height {} m must lie in [0.5, 3]", height_m));
  if (bad(step_height_m, 0.0, 0.5) || height_m <= step_height_m + 2 * radius_m)
    throw InputError("walkable map options", "step height must lie in [0, 0.5] m and below the capsule");
}

WalkableMap::WalkableMap(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMapOptions& options)
    : options_(options) {
  options_.Check();
  std::vector<MapLayer> layers = SplitGroundIntoLayers(scene, options_.height_m, options_.step_height_m);
  if (layers.empty()) {
    Build(scene, world);
  } else {
    Build(layers[0].scene, world);
    level_heights_.push_back(std::move(layers[0].level_heights));
    std::vector<std::vector<int>> joined_sets = {layers[0].level_components};
    for (size_t k = 1; k < layers.size(); ++k) {
      // A layer where nobody can stand (floors too cluttered, too small for
      // the capsule) is left out; the others are walked.
      try {
        upper_layers_.push_back(
            std::unique_ptr<WalkableMap>(new WalkableMap(OneLayer{}, layers[k].scene, world, options_)));
        level_heights_.push_back(std::move(layers[k].level_heights));
        joined_sets.push_back(layers[k].level_components);
      } catch (const InputError& e) {
        if (layers[k].level_heights.empty())
          LogWarning("scene '{}': a flight of stairs is left out: {}", scene.info.family, e.what());
        else
          LogWarning("scene '{}': the storey at {:.2f} m is left out: {}", scene.info.family,
                     layers[k].level_heights.front(), e.what());
      }
    }
    JoinLayers(&world);
    // Floors the level finder joins (stairs a person can climb) that the
    // layers do not: say so, since walkers then stay on their side. Stairs
    // too narrow to stand on where the layers meet do this, and flights
    // stacked over one another in more storeys than the cut between layers
    // leaves room for (sim/map_layers.cc, FlightCut; docs/sim.md).
    for (int a = 0; a < layer_count(); ++a)
      for (int b = a + 1; b < layer_count(); ++b) {
        const auto& sets_a = joined_sets[static_cast<size_t>(a)];
        const auto& sets_b = joined_sets[static_cast<size_t>(b)];
        const bool joined = std::any_of(sets_a.begin(), sets_a.end(), [&](int set) {
          return std::find(sets_b.begin(), sets_b.end(), set) != sets_b.end();
        });
        const int region_a = Region(a, layer(a).largest_component()),
                  region_b = Region(b, layer(b).largest_component());
        if (joined && region_a != region_b)
          LogWarning(
              "scene '{}': the floors at {:.2f} m and {:.2f} m are joined by stairs or ramps that the walkable map "
              "cannot walk (nowhere to stand on both layers where they meet); walkers stay on either side",
              scene.info.family, level_heights_[static_cast<size_t>(a)].front(),
              level_heights_[static_cast<size_t>(b)].front());
      }
    return;
  }
  JoinLayers(&world);
}

WalkableMap::WalkableMap(OneLayer, const scenes::Scene& scene, const CollisionWorld& world,
                         const WalkableMapOptions& options)
    : options_(options) {
  Build(scene, world);
  JoinLayers(nullptr);  // one layer: each component its own region
}

WalkableMap::~WalkableMap() = default;
WalkableMap::WalkableMap(WalkableMap&&) noexcept = default;
WalkableMap& WalkableMap::operator=(WalkableMap&&) noexcept = default;

void WalkableMap::Build(const scenes::Scene& scene, const CollisionWorld& world) {
  scenes::GroundGridOptions grid_options;
  grid_options.cell_m = options_.cell_m;
  grid_options.step_height_m = options_.step_height_m;
  grid_options.clearance_height_m = options_.height_m;
  grid_options.margin_m = std::max(0.5, 2.0 * options_.radius_m);
  grid_ = scenes::RasterizeGround(scene, grid_options);
  const int cols = grid_.cols, rows = grid_.rows;
  const size_t n = static_cast<size_t>(cols) * rows;
  // Two distance transforms (in cells, between cell centres): to the nearest
  // blocked cell, and to the nearest cell without ground.
  constexpr double kFar = 1e20;  // squared cells: "none"
  const auto transform = [&](auto is_target) {
    std::vector<double> squared(n);
    for (size_t i = 0; i < n; ++i) squared[i] = is_target(i) ? 0.0 : kFar;
    const int longest = std::max(cols, rows);
    std::vector<double> line(static_cast<size_t>(longest)), out(static_cast<size_t>(longest)),
        z(static_cast<size_t>(longest) + 1);
    std::vector<int> v(static_cast<size_t>(longest));
    line.resize(static_cast<size_t>(rows));
    out.resize(static_cast<size_t>(rows));
    for (int c = 0; c < cols; ++c) {
      for (int r = 0; r < rows; ++r) line[r] = squared[grid_.Index(c, r)];
      DistanceTransform1D(line, out, v, z);
      for (int r = 0; r < rows; ++r) squared[grid_.Index(c, r)] = out[r];
    }
    line.resize(static_cast<size_t>(cols));
    out.resize(static_cast<size_t>(cols));
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) line[c] = squared[grid_.Index(c, r)];
      DistanceTransform1D(line, out, v, z);
      for (int c = 0; c < cols; ++c) squared[grid_.Index(c, r)] = out[c];
    }
    return squared;
  };
  const std::vector<double> to_blocked =
      transform([&](size_t i) { return grid_.state[i] != static_cast<uint8_t>(scenes::CellState::kFree); });
  // The ground's edge: cells without ground, and both sides of a drop (a
  // neighbour's ground more than a step higher or lower: the side of a
  // staircase, the edge of a gallery), so that nobody walks off it.
  std::vector<uint8_t> edge(n, 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const size_t i = grid_.Index(c, r);
      if (grid_.state[i] == static_cast<uint8_t>(scenes::CellState::kNoGround)) {
        edge[i] = 1;
        continue;
      }
      for (const auto& [dc, dr] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (c + dc >= cols || r + dr >= rows) continue;
        const size_t j = grid_.Index(c + dc, r + dr);
        if (grid_.state[j] == static_cast<uint8_t>(scenes::CellState::kNoGround)) continue;
        if (std::abs(grid_.ground_height[j] - grid_.ground_height[i]) > options_.step_height_m + 1e-3)
          edge[i] = edge[j] = 1;
      }
    }
  const std::vector<double> to_edge = transform([&](size_t i) { return edge[i] != 0; });
  // Clearance in metres, conservative: an obstacle may lie anywhere in its
  // cell, up to half a diagonal from the centre.
  clearance_.resize(n);
  const float half_diagonal = static_cast<float>(0.5 * std::sqrt(2.0) * grid_.cell);
  for (size_t i = 0; i < n; ++i)
    clearance_[i] = to_blocked[i] >= 0.5 * kFar
                        ? 1e6f
                        : std::max(0.0f, static_cast<float>(std::sqrt(to_blocked[i])) * grid_.cell - half_diagonal);
  // Walkable where the ground reaches a radius all round (the edge of the
  // ground lies on a cell boundary, so the grid is exact there) and the
  // clearance to obstacles clears the radius. In a band around the radius,
  // Bullet decides: a capsule test at the cell centre.
  const float radius = static_cast<float>(options_.radius_m + options_.margin_m);
  const float band = static_cast<float>(1.5 * grid_.cell);
  std::vector<uint8_t> walkable(n, 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const size_t i = grid_.Index(c, r);
      if (grid_.state[i] != static_cast<uint8_t>(scenes::CellState::kFree)) continue;
      if (static_cast<float>(std::sqrt(to_edge[i]) - 0.5) * grid_.cell < radius) continue;
      const float clearance = clearance_[i];
      if (clearance >= radius + band || !options_.verify_with_bullet) {
        walkable[i] = clearance >= radius;
      } else if (clearance + 2.0f * half_diagonal >= radius - band) {
        const Eigen::Vector2f p = grid_.CellCenter(c, r);
        ++bullet_checks_;
        walkable[i] = world.CapsuleFree({p.x(), grid_.ground_height[i], p.y()}, radius, options_.height_m,
                                        options_.step_height_m);
      }
    }
  // Connected components (4-neighbour), with their sizes.
  component_.assign(n, -1);
  std::vector<size_t> stack;
  for (size_t start = 0; start < n; ++start) {
    if (!walkable[start] || component_[start] >= 0) continue;
    const int id = static_cast<int>(component_cells_.size());
    component_cells_.push_back(0);
    cells_by_component_.emplace_back();
    stack.push_back(start);
    component_[start] = id;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      ++component_cells_[static_cast<size_t>(id)];
      walkable_cells_.push_back(i);
      cells_by_component_[static_cast<size_t>(id)].push_back(i);
      const int c = static_cast<int>(i % static_cast<size_t>(cols)),
                r = static_cast<int>(i / static_cast<size_t>(cols));
      const int neighbours[4][2] = {{c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
      for (const auto& nb : neighbours) {
        if (nb[0] < 0 || nb[1] < 0 || nb[0] >= cols || nb[1] >= rows) continue;
        const size_t j = grid_.Index(nb[0], nb[1]);
        if (walkable[j] && component_[j] < 0) {
          component_[j] = id;
          stack.push_back(j);
        }
      }
    }
  }
  if (component_cells_.empty())
    throw InputError(
        fmt::format("scene '{}' (seed {}): no walkable ground: no place where a person of radius {} m "
                    "and height {} m can stand",
                    scene.info.family, scene.info.seed, options_.radius_m + options_.margin_m, options_.height_m));
  largest_component_ =
      static_cast<int>(std::max_element(component_cells_.begin(), component_cells_.end()) - component_cells_.begin());
  std::sort(walkable_cells_.begin(), walkable_cells_.end());
  for (auto& cells : cells_by_component_) std::sort(cells.begin(), cells.end());
}

bool WalkableMap::CellOf(const Eigen::Vector2d& p, int& c, int& r) const {
  if (!p.allFinite()) return false;
  return grid_.CellOf(static_cast<float>(p.x()), static_cast<float>(p.y()), c, r);
}

bool WalkableMap::IsWalkable(const Eigen::Vector2d& p) const {
  int c = 0, r = 0;
  return CellOf(p, c, r) && component_[grid_.Index(c, r)] >= 0;
}

int WalkableMap::Component(const Eigen::Vector2d& p) const {
  int c = 0, r = 0;
  return CellOf(p, c, r) ? component_[grid_.Index(c, r)] : -1;
}

double WalkableMap::Clearance(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return 0.0;
  const double fx = (p.x() - grid_.x0) / grid_.cell - 0.5, fz = (p.y() - grid_.z0) / grid_.cell - 0.5;
  const int c0 = static_cast<int>(std::floor(fx)), r0 = static_cast<int>(std::floor(fz));
  if (c0 < 0 || r0 < 0 || c0 + 1 >= grid_.cols || r0 + 1 >= grid_.rows) return 0.0;
  const double tx = fx - c0, tz = fz - r0;
  const auto at = [&](int c, int r) { return static_cast<double>(clearance_[grid_.Index(c, r)]); };
  return (1 - tz) * ((1 - tx) * at(c0, r0) + tx * at(c0 + 1, r0)) +
         tz * ((1 - tx) * at(c0, r0 + 1) + tx * at(c0 + 1, r0 + 1));
}

double WalkableMap::GroundHeight(const Eigen::Vector2d& p) const {
  int c = 0, r = 0;
  return CellOf(p, c, r) ? grid_.ground_height[grid_.Index(c, r)] : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector2d WalkableMap::CentreOfCell(size_t i) const {
  const Eigen::Vector2f centre = grid_.CellCenter(static_cast<int>(i % static_cast<size_t>(grid_.cols)),
                                                  static_cast<int>(i / static_cast<size_t>(grid_.cols)));
  return {centre.x(), centre.y()};
}

Eigen::Vector2d WalkableMap::WalkableCellCenter(size_t k) const { return CentreOfCell(walkable_cells_.at(k)); }

double WalkableMap::WalkableArea() const {
  return static_cast<double>(walkable_cells_.size()) * grid_.cell * grid_.cell;
}

double WalkableMap::ComponentArea(int component) const {
  if (component < 0 || component >= static_cast<int>(component_cells_.size())) return 0.0;
  return static_cast<double>(component_cells_[static_cast<size_t>(component)]) * grid_.cell * grid_.cell;
}

std::optional<Eigen::Vector2d> WalkableMap::Sample(Rng& rng, int component) const {
  if (component >= static_cast<int>(cells_by_component_.size())) return std::nullopt;
  const std::vector<size_t>& cells =
      component < 0 ? walkable_cells_ : cells_by_component_[static_cast<size_t>(component)];
  if (cells.empty()) return std::nullopt;
  const size_t i = cells[rng.UniformInt(static_cast<uint64_t>(cells.size()))];
  const int c = static_cast<int>(i % static_cast<size_t>(grid_.cols)),
            r = static_cast<int>(i / static_cast<size_t>(grid_.cols));
  const Eigen::Vector2f centre = grid_.CellCenter(c, r);
  return Eigen::Vector2d(centre.x(), centre.y());
}

std::optional<Eigen::Vector2d> WalkableMap::Nearest(const Eigen::Vector2d& p, double max_distance) const {
  int c0 = 0, r0 = 0;
  if (!p.allFinite()) return std::nullopt;
  c0 = static_cast<int>(std::floor((p.x() - grid_.x0) / grid_.cell));
  r0 = static_cast<int>(std::floor((p.y() - grid_.z0) / grid_.cell));
  const int reach = static_cast<int>(std::ceil(max_distance / grid_.cell));
  double best = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector2d> found;
  for (int r = std::max(0, r0 - reach); r <= std::min(grid_.rows - 1, r0 + reach); ++r)
    for (int c = std::max(0, c0 - reach); c <= std::min(grid_.cols - 1, c0 + reach); ++c) {
      if (component_[grid_.Index(c, r)] < 0) continue;
      const Eigen::Vector2f centre = grid_.CellCenter(c, r);
      const double d = (Eigen::Vector2d(centre.x(), centre.y()) - p).norm();
      if (d <= max_distance && d < best) {
        best = d;
        found = Eigen::Vector2d(centre.x(), centre.y());
      }
    }
  return found;
}

const WalkableMap& WalkableMap::layer(int k) const {
  if (k == 0) return *this;
  if (k < 0 || k > static_cast<int>(upper_layers_.size()))
    throw std::out_of_range(fmt::format("walkable map layer {} of {}", k, layer_count()));
  return *upper_layers_[static_cast<size_t>(k - 1)];
}

const std::vector<double>& WalkableMap::layer_level_heights(int k) const {
  static const std::vector<double> kNone;
  return k >= 0 && k < static_cast<int>(level_heights_.size()) ? level_heights_[static_cast<size_t>(k)] : kNone;
}

int WalkableMap::LayerAt(const Eigen::Vector3d& feet) const {
  if (upper_layers_.empty()) return 0;
  const Eigen::Vector2d p(feet.x(), feet.z());
  int best = -1, fallback = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < layer_count(); ++k) {
    const double ground = layer(k).GroundHeight(p);
    if (!(std::abs(ground - feet.y()) <= 0.1)) continue;
    if (layer_level_heights(k).empty() && fallback < 0) fallback = k;  // a flight's own layer
    for (const double height : layer_level_heights(k))
      if (std::abs(height - feet.y()) < best_distance) {
        best_distance = std::abs(height - feet.y());
        best = k;
      }
  }
  // A storey where one holds the feet; else the flight of stairs they stand on.
  return best >= 0 ? best : std::max(fallback, 0);
}

int WalkableMap::Region(int layer_index, int component) const {
  if (component < 0 || layer_index < 0 || layer_index >= static_cast<int>(region_of_component_.size())) return -1;
  const std::vector<int>& regions = region_of_component_[static_cast<size_t>(layer_index)];
  return component < static_cast<int>(regions.size()) ? regions[static_cast<size_t>(component)] : -1;
}

std::optional<MapPoint> WalkableMap::SampleRegion(Rng& rng, int region) const {
  if (region < 0 || region >= region_count()) return std::nullopt;
  const auto& members = region_components_[static_cast<size_t>(region)];
  if (members.size() == 1) {
    const auto [k, component] = members.front();
    const auto p = layer(k).Sample(rng, component);
    if (!p) return std::nullopt;
    return MapPoint{*p, k};
  }
  size_t total = 0;
  for (const auto& [k, component] : members)
    total += layer(k).cells_by_component_[static_cast<size_t>(component)].size();
  if (total == 0) return std::nullopt;
  size_t pick = rng.UniformInt(static_cast<uint64_t>(total));
  for (const auto& [k, component] : members) {
    const WalkableMap& map = layer(k);
    const std::vector<size_t>& cells = map.cells_by_component_[static_cast<size_t>(component)];
    if (pick >= cells.size()) {
      pick -= cells.size();
      continue;
    }
    return MapPoint{map.CentreOfCell(cells[pick]), k};
  }
  return std::nullopt;
}

double WalkableMap::TotalWalkableArea() const {
  double area = 0.0;
  for (int k = 0; k < layer_count(); ++k) area += layer(k).WalkableArea();
  return area - static_cast<double>(shared_cells_) * grid_.cell * grid_.cell;
}

// Portals between every two layers and the regions they make. With one
// layer, every component is its own region.
void WalkableMap::JoinLayers(const CollisionWorld* world) {
  const int layers = layer_count();
  // Union-find over (layer, component), numbered layer by layer.
  std::vector<int> first(static_cast<size_t>(layers) + 1, 0);
  for (int k = 0; k < layers; ++k)
    first[static_cast<size_t>(k) + 1] =
        first[static_cast<size_t>(k)] + static_cast<int>(layer(k).component_cells_.size());
  std::vector<int> parent(static_cast<size_t>(first.back()));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int a) {
    while (parent[static_cast<size_t>(a)] != a)
      a = parent[static_cast<size_t>(a)] = parent[static_cast<size_t>(parent[static_cast<size_t>(a)])];
    return a;
  };
  for (int a = 0; a < layers; ++a)
    for (int b = a + 1; b < layers; ++b) {
      const WalkableMap &map_a = layer(a), &map_b = layer(b);
      // Shared cells of map_a's grid, grouped by 4-neighbour connection (and
      // the two components they join).
      const scenes::GroundGrid& grid = map_a.grid_;
      std::vector<int> shared(grid.state.size(), -1);  // component of map_b, or -1
      for (const size_t i : map_a.walkable_cells_) {
        const Eigen::Vector2d p = map_a.CentreOfCell(i);
        const int component_b = map_b.Component(p);
        if (component_b >= 0 && std::abs(map_b.GroundHeight(p) - grid.ground_height[i]) < 0.05) {
          shared[i] = component_b;
          ++shared_cells_;
        }
      }
      std::vector<uint8_t> seen(grid.state.size(), 0);
      for (const size_t start : map_a.walkable_cells_) {
        if (shared[start] < 0 || seen[start]) continue;
        std::vector<size_t> group = {start}, stack = {start};
        seen[start] = 1;
        const int component_a = map_a.component_[start], component_b = shared[start];
        while (!stack.empty()) {
          const size_t i = stack.back();
          stack.pop_back();
          const int c = static_cast<int>(i % static_cast<size_t>(grid.cols)),
                    r = static_cast<int>(i / static_cast<size_t>(grid.cols));
          for (const auto& [nc, nr] :
               {std::pair{c - 1, r}, std::pair{c + 1, r}, std::pair{c, r - 1}, std::pair{c, r + 1}}) {
            if (nc < 0 || nr < 0 || nc >= grid.cols || nr >= grid.rows) continue;
            const size_t j = grid.Index(nc, nr);
            if (seen[j] || shared[j] != component_b || map_a.component_[j] != component_a) continue;
            seen[j] = 1;
            group.push_back(j);
            stack.push_back(j);
          }
        }
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        const auto centre_of = [&](size_t i) { return map_a.CentreOfCell(i); };
        for (const size_t i : group) mean += centre_of(i);
        mean /= static_cast<double>(group.size());
        // The portal: the cell nearest the middle where a person can stand
        // on both layers as the planner judges it (the margin over the
        // radius, Bullet where the clearance is marginal), so that every
        // stretch of a plan can end and start there.
        std::sort(group.begin(), group.end(), [&](size_t x, size_t y) {
          const double dx = (centre_of(x) - mean).squaredNorm(), dy = (centre_of(y) - mean).squaredNorm();
          return dx < dy || (dx == dy && x < y);
        });
        const double radius = options_.radius_m + options_.margin_m;
        const auto free_on = [&](const WalkableMap& map, const Eigen::Vector2d& p) {
          if (map.Clearance(p) - radius >= 2.0 * options_.cell_m) return true;
          return world != nullptr && world->CapsuleFree({p.x(), map.GroundHeight(p), p.y()}, radius, options_.height_m,
                                                        options_.step_height_m);
        };
        const auto chosen = std::find_if(group.begin(), group.end(), [&](size_t i) {
          return free_on(map_a, centre_of(i)) && free_on(map_b, centre_of(i));
        });
        if (chosen == group.end()) continue;  // nowhere to stand on both: no portal here
        const size_t best = *chosen;
        LayerPortal portal;
        portal.point = centre_of(best);
        portal.ground_m = grid.ground_height[best];
        portal.layer_a = a;
        portal.component_a = component_a;
        portal.layer_b = b;
        portal.component_b = component_b;
        portal.shared_cells = group.size();
        portals_.push_back(portal);
        const int x = find(first[static_cast<size_t>(a)] + component_a),
                  y = find(first[static_cast<size_t>(b)] + component_b);
        if (x != y) parent[static_cast<size_t>(std::max(x, y))] = std::min(x, y);
      }
    }
  // Regions numbered by their first (layer, component).
  std::vector<int> region_of_root(parent.size(), -1);
  region_of_component_.assign(static_cast<size_t>(layers), {});
  std::vector<size_t> region_cells;
  for (int k = 0; k < layers; ++k)
    for (int c = 0; c < static_cast<int>(layer(k).component_cells_.size()); ++c) {
      const int root = find(first[static_cast<size_t>(k)] + c);
      if (region_of_root[static_cast<size_t>(root)] < 0) {
        region_of_root[static_cast<size_t>(root)] = static_cast<int>(region_components_.size());
        region_components_.emplace_back();
        region_cells.push_back(0);
      }
      const int region = region_of_root[static_cast<size_t>(root)];
      region_of_component_[static_cast<size_t>(k)].push_back(region);
      region_components_[static_cast<size_t>(region)].emplace_back(k, c);
      region_cells[static_cast<size_t>(region)] += layer(k).component_cells_[static_cast<size_t>(c)];
    }
  largest_region_ =
      region_cells.empty()
          ? -1
          : static_cast<int>(std::max_element(region_cells.begin(), region_cells.end()) - region_cells.begin());
}

}  // namespace futureloc::sim
