#include "scenes/walkable_levels.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::scenes {

namespace {

// The height field is capped at this many samples: a cell grows for larger
// scenes (a square kilometre of terrain at 0.1 m would be a hundred million).
constexpr double kMaxSamples = 4e6;

struct Sample {
  int64_t cell = 0;  // row * cols + col
  float height = 0.0f;
  uint32_t mesh = 0, triangle = 0;
};

struct DisjointSets {
  std::vector<uint32_t> parent;
  explicit DisjointSets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t Find(uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  // The smaller root wins, so that the result does not depend on the order of joins.
  void Join(uint32_t a, uint32_t b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

struct Grid {
  float x0 = 0, z0 = 0, cell = 0.1f;
  int64_t cols = 0, rows = 0;
};

// Samples of one triangle at the centres of the cells it covers (one at its
// centroid's cell when it covers no centre: a narrow tread still counts).
template <typename Visit>
void RasterizeTriangle(const Grid& grid, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                       Visit visit) {
  const float min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
  const float min_z = std::min({a.z(), b.z(), c.z()}), max_z = std::max({a.z(), b.z(), c.z()});
  const auto col_of = [&](float x) { return static_cast<int64_t>(std::floor((x - grid.x0) / grid.cell)); };
  const auto row_of = [&](float z) { return static_cast<int64_t>(std::floor((z - grid.z0) / grid.cell)); };
  const int64_t c0 = std::max<int64_t>(0, col_of(min_x)), c1 = std::min(grid.cols - 1, col_of(max_x));
  const int64_t r0 = std::max<int64_t>(0, row_of(min_z)), r1 = std::min(grid.rows - 1, row_of(max_z));
  const double area2 =
      (double(b.x()) - a.x()) * (double(c.z()) - a.z()) - (double(c.x()) - a.x()) * (double(b.z()) - a.z());
  bool any = false;
  if (std::abs(area2) > 1e-12) {
    for (int64_t r = r0; r <= r1; ++r)
      for (int64_t col = c0; col <= c1; ++col) {
        const double x = grid.x0 + (col + 0.5) * grid.cell, z = grid.z0 + (r + 0.5) * grid.cell;
        // Barycentric coordinates in the (x, z) plane.
        const double wb = ((x - a.x()) * (double(c.z()) - a.z()) - (double(c.x()) - a.x()) * (z - a.z())) / area2;
        const double wc = ((double(b.x()) - a.x()) * (z - a.z()) - (x - a.x()) * (double(b.z()) - a.z())) / area2;
        const double wa = 1.0 - wb - wc;
        if (wa < -1e-9 || wb < -1e-9 || wc < -1e-9) continue;
        visit(r * grid.cols + col, static_cast<float>(wa * a.y() + wb * b.y() + wc * c.y()));
        any = true;
      }
  }
  if (!any) {
    const Eigen::Vector3f centroid = (a + b + c) / 3.0f;
    const int64_t col = col_of(centroid.x()), r = row_of(centroid.z());
    if (col >= 0 && col < grid.cols && r >= 0 && r < grid.rows) visit(r * grid.cols + col, centroid.y());
  }
}

// The samples of a cell: [first, last) in `samples` sorted by cell.
std::pair<size_t, size_t> CellRange(const std::vector<Sample>& samples, int64_t cell) {
  const auto lo =
      std::lower_bound(samples.begin(), samples.end(), cell, [](const Sample& s, int64_t key) { return s.cell < key; });
  auto hi = lo;
  while (hi != samples.end() && hi->cell == cell) ++hi;
  return {static_cast<size_t>(lo - samples.begin()), static_cast<size_t>(hi - samples.begin())};
}

}  // namespace

void WalkableLevelOptions::Check() const {
  const auto positive = [](double v, double max, const char* name) {
    if (!std::isfinite(v) || v <= 0.0 || v > max)
      throw InputError("walkable level options", fmt::format("{} {} must lie in (0, {}]", name, v, max));
  };
  positive(cell_m, 10.0, "cell");
  positive(step_height_m, 2.0, "step height");
  positive(flat_tolerance_m, 1.0, "flat tolerance");
  positive(min_level_area_m2, 1e6, "minimum level area");
  positive(cover_max_m, 100.0, "cover height");
  if (!std::isfinite(max_slope_deg) || max_slope_deg < 0.0 || max_slope_deg > 60.0)
    throw InputError("walkable level options",
                     fmt::format("slope limit {} must lie in [0, 60] degrees", max_slope_deg));
  if (!std::isfinite(cover_min_m) || cover_min_m < 0.0 || cover_min_m >= cover_max_m)
    throw InputError("walkable level options", "cover heights must satisfy 0 <= min < max");
}

WalkableLevels FindWalkableLevels(const std::vector<const Mesh*>& meshes, const WalkableLevelOptions& options) {
  options.Check();
  WalkableLevels result;
  result.triangle_level.resize(meshes.size());
  for (size_t m = 0; m < meshes.size(); ++m) result.triangle_level[m].assign(meshes[m]->triangle_count(), -1);

  // Upward triangles no steeper than the slope limit; every non-vertical one can cover a level.
  const float cos_slope = static_cast<float>(std::cos(options.max_slope_deg * M_PI / 180.0));
  Eigen::AlignedBox2f extent;
  double up_area = 0.0;
  for (const Mesh* mesh : meshes)
    for (size_t t = 0; t < mesh->triangle_count(); ++t) {
      const Eigen::Vector3f& a = mesh->positions[mesh->indices[3 * t]];
      const Eigen::Vector3f& b = mesh->positions[mesh->indices[3 * t + 1]];
      const Eigen::Vector3f& c = mesh->positions[mesh->indices[3 * t + 2]];
      const Eigen::Vector3f n = (b - a).cross(c - a);
      const float norm = n.norm();
      if (norm <= 0.0f || n.y() < cos_slope * norm) continue;
      up_area += 0.5 * std::abs(n.y());
      for (const Eigen::Vector3f* p : {&a, &b, &c}) extent.extend(Eigen::Vector2f(p->x(), p->z()));
    }
  if (extent.isEmpty()) return result;

  Grid grid;
  grid.cell = static_cast<float>(std::max(options.cell_m, std::sqrt(up_area / kMaxSamples)));
  grid.x0 = extent.min().x() - grid.cell;
  grid.z0 = extent.min().y() - grid.cell;
  grid.cols = static_cast<int64_t>(std::ceil((extent.max().x() - grid.x0) / grid.cell)) + 1;
  grid.rows = static_cast<int64_t>(std::ceil((extent.max().y() - grid.z0) / grid.cell)) + 1;

  std::vector<Sample> floor, cover;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const Mesh& mesh = *meshes[m];
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
      const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
      const Eigen::Vector3f n = (b - a).cross(c - a);
      const float norm = n.norm();
      if (norm <= 0.0f || std::abs(n.y()) < 0.1f * norm) continue;  // walls cover nothing
      const bool up = n.y() >= cos_slope * norm;
      RasterizeTriangle(grid, a, b, c, [&](int64_t cell, float height) {
        cover.push_back({cell, height, static_cast<uint32_t>(m), static_cast<uint32_t>(t)});
        if (up) floor.push_back({cell, height, static_cast<uint32_t>(m), static_cast<uint32_t>(t)});
      });
    }
  }
  const auto by_cell = [](const Sample& x, const Sample& y) {
    return std::tie(x.cell, x.height, x.mesh, x.triangle) < std::tie(y.cell, y.height, y.mesh, y.triangle);
  };
  std::sort(floor.begin(), floor.end(), by_cell);
  std::sort(cover.begin(), cover.end(), by_cell);
  // Coincident surfaces (a rug on a floor, overlapping slabs) are one sample.
  const std::vector<Sample> raw = std::move(floor);
  std::vector<uint32_t> merged_into(raw.size());
  floor.clear();
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!floor.empty() && floor.back().cell == raw[i].cell &&
        raw[i].height - floor.back().height < options.flat_tolerance_m) {
      merged_into[i] = static_cast<uint32_t>(floor.size() - 1);
      continue;
    }
    merged_into[i] = static_cast<uint32_t>(floor.size());
    floor.push_back(raw[i]);
  }

  // Join neighbours: by the step height (walkable components) and by the
  // flat tolerance (levels). Right and lower neighbours cover every pair once.
  DisjointSets steps(floor.size()), flats(floor.size());
  for (size_t i = 0; i < floor.size(); ++i) {
    const int64_t col = floor[i].cell % grid.cols;
    for (const int64_t neighbour : {col + 1 < grid.cols ? floor[i].cell + 1 : -1, floor[i].cell + grid.cols}) {
      if (neighbour < 0) continue;
      const auto [first, last] = CellRange(floor, neighbour);
      for (size_t j = first; j < last; ++j) {
        const float rise = std::abs(floor[j].height - floor[i].height);
        if (rise <= options.step_height_m) steps.Join(static_cast<uint32_t>(i), static_cast<uint32_t>(j));
        if (rise < options.flat_tolerance_m) flats.Join(static_cast<uint32_t>(i), static_cast<uint32_t>(j));
      }
    }
  }

  // Flat regions large enough are levels.
  const double cell_area = double(grid.cell) * grid.cell;
  struct Region {
    double samples = 0, height_sum = 0, covered = 0;
    Eigen::AlignedBox2f bounds;
  };
  std::vector<Region> regions(floor.size());
  for (size_t i = 0; i < floor.size(); ++i) {
    Region& region = regions[flats.Find(static_cast<uint32_t>(i))];
    region.samples += 1;
    region.height_sum += floor[i].height;
    const int64_t col = floor[i].cell % grid.cols, row = floor[i].cell / grid.cols;
    region.bounds.extend(Eigen::Vector2f(grid.x0 + (col + 0.5f) * grid.cell, grid.z0 + (row + 0.5f) * grid.cell));
    const auto [first, last] = CellRange(cover, floor[i].cell);
    for (size_t j = first; j < last; ++j) {
      const double above = cover[j].height - floor[i].height;
      if (above > options.cover_min_m && above <= options.cover_max_m) {
        region.covered += 1;
        break;
      }
    }
  }
  std::vector<uint32_t> level_roots;
  for (size_t i = 0; i < floor.size(); ++i)
    if (flats.Find(static_cast<uint32_t>(i)) == i && regions[i].samples * cell_area >= options.min_level_area_m2)
      level_roots.push_back(static_cast<uint32_t>(i));
  std::sort(level_roots.begin(), level_roots.end(), [&](uint32_t x, uint32_t y) {
    const double hx = regions[x].height_sum / regions[x].samples, hy = regions[y].height_sum / regions[y].samples;
    return std::tie(hx, x) < std::tie(hy, y);
  });
  std::vector<int> level_of_root(floor.size(), -1);
  std::vector<int64_t> component_of_root(floor.size(), -1);
  for (size_t k = 0; k < level_roots.size(); ++k) {
    const uint32_t root = level_roots[k];
    const Region& region = regions[root];
    WalkableLevel level;
    level.height_m = region.height_sum / region.samples;
    level.area_m2 = region.samples * cell_area;
    level.covered_share = region.covered / region.samples;
    level.bounds = region.bounds;
    const uint32_t component = steps.Find(root);
    if (component_of_root[component] < 0) component_of_root[component] = result.components++;
    level.component = static_cast<int>(component_of_root[component]);
    level_of_root[root] = static_cast<int>(k);
    result.levels.push_back(level);
  }
  // Each triangle's level: that of most of its samples (merged samples
  // count as their survivor's); ties go to the lower level.
  std::map<std::pair<uint32_t, uint32_t>, std::map<int, int>> level_votes;
  for (size_t i = 0; i < raw.size(); ++i) {
    const int level = level_of_root[flats.Find(merged_into[i])];
    if (level >= 0) ++level_votes[{raw[i].mesh, raw[i].triangle}][level];
  }
  for (const auto& [triangle, counts] : level_votes) {
    const auto best = std::max_element(counts.begin(), counts.end(), [](const auto& x, const auto& y) {
      return x.second < y.second || (x.second == y.second && x.first > y.first);
    });
    result.triangle_level[triangle.first][triangle.second] = best->first;
  }
  return result;
}

WalkableLevels FindWalkableLevels(const Scene& scene, const WalkableLevelOptions& options) {
  std::vector<const Mesh*> meshes;
  meshes.reserve(scene.meshes.size());
  for (const Mesh& mesh : scene.meshes) meshes.push_back(&mesh);
  return FindWalkableLevels(meshes, options);
}

}  // namespace futureloc::scenes
