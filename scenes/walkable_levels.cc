#include "scenes/walkable_levels.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::scenes {

namespace {

// The rasterisation is capped at this many row steps, as the samples are at
// WalkableLevelOptions::max_samples: the cell grows for larger scenes (a
// square kilometre of terrain at 0.1 m would be a hundred million samples),
// so memory and time stay bounded whatever the mesh.
constexpr double kMaxRowSteps = 1e8;
// Only samples of near-horizontal triangles chain into a level: a ramp's do
// not (however gentle, chained neighbour to neighbour it would merge the
// storeys it joins), nor a stair's nosing.
constexpr double kFlatSlopeDeg = 3.0;

struct Sample {
  int64_t cell = 0;  // row * cols + col
  float height = 0.0f;
  uint32_t mesh = 0, triangle = 0;
  bool flat = false;  // from a near-horizontal triangle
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
  double x0 = 0, z0 = 0, cell = 0.1;
  int64_t cols = 0, rows = 0;
};

struct Triangle {
  Eigen::Vector3d a, b, c, normal;  // normal: (b - a) x (c - a), twice the area long
};

Triangle TriangleOf(const Mesh& mesh, size_t t) {
  Triangle tri;
  tri.a = mesh.positions[mesh.indices[3 * t]].cast<double>();
  tri.b = mesh.positions[mesh.indices[3 * t + 1]].cast<double>();
  tri.c = mesh.positions[mesh.indices[3 * t + 2]].cast<double>();
  tri.normal = (tri.b - tri.a).cross(tri.c - tri.a);
  return tri;
}

// Samples of one non-vertical triangle at the centres of the cells it
// covers, row by row (work in proportion to its rows and its cells, not its
// bounding box), each at the triangle's height there.
template <typename Visit>
void RasterizeTriangle(const Grid& grid, const Triangle& tri, Visit visit) {
  const double min_z = std::min({tri.a.z(), tri.b.z(), tri.c.z()}), max_z = std::max({tri.a.z(), tri.b.z(), tri.c.z()});
  const auto r0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil((min_z - grid.z0) / grid.cell - 0.5)));
  const auto r1 = std::min(grid.rows - 1, static_cast<int64_t>(std::floor((max_z - grid.z0) / grid.cell - 0.5)));
  const std::array<const Eigen::Vector3d*, 3> corners = {&tri.a, &tri.b, &tri.c};
  for (int64_t r = r0; r <= r1; ++r) {
    const double z = grid.z0 + (static_cast<double>(r) + 0.5) * grid.cell;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector3d& p = *corners[e];
      const Eigen::Vector3d& q = *corners[(e + 1) % 3];
      if ((p.z() - z) * (q.z() - z) > 0.0) continue;  // the edge does not reach this row
      if (p.z() == q.z()) {
        lo = std::min({lo, p.x(), q.x()});
        hi = std::max({hi, p.x(), q.x()});
      } else {
        const double x = p.x() + (z - p.z()) / (q.z() - p.z()) * (q.x() - p.x());
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    if (!(lo <= hi)) continue;
    const auto c0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil((lo - grid.x0) / grid.cell - 0.5)));
    const auto c1 = std::min(grid.cols - 1, static_cast<int64_t>(std::floor((hi - grid.x0) / grid.cell - 0.5)));
    for (int64_t col = c0; col <= c1; ++col) {
      const double x = grid.x0 + (static_cast<double>(col) + 0.5) * grid.cell;
      // The triangle's plane: n . (p - a) = 0 solved for y.
      const double y =
          tri.a.y() - (tri.normal.x() * (x - tri.a.x()) + tri.normal.z() * (z - tri.a.z())) / tri.normal.y();
      visit(r * grid.cols + col, static_cast<float>(y));
    }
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

// The reach of a surface of no level that reaches more than two levels:
// one of several flights that meet beside a floor without crossing it (the
// top of one ramp of a switchback core lies beside the foot of the next, so
// the bits spread from flight to flight up the whole core). It joins the two
// storeys around it: the highest level at or below its lowest point and the
// lowest at or above its highest (each within the step height).
uint64_t StoreysAround(const Mesh& mesh, size_t triangle, uint64_t reached, const std::vector<WalkableLevel>& levels,
                       double step_height_m) {
  float low = std::numeric_limits<float>::infinity(), high = -low;
  for (int k = 0; k < 3; ++k) {
    const float y = mesh.positions[mesh.indices[3 * triangle + k]].y();
    low = std::min(low, y);
    high = std::max(high, y);
  }
  int below = -1, above = -1;
  for (uint64_t bits = reached; bits != 0; bits &= bits - 1) {
    const int k = std::countr_zero(bits);
    const double height = levels[static_cast<size_t>(k)].height_m;
    if (height <= low + step_height_m && (below < 0 || height > levels[static_cast<size_t>(below)].height_m)) below = k;
    if (height >= high - step_height_m && (above < 0 || height < levels[static_cast<size_t>(above)].height_m))
      above = k;
  }
  return below >= 0 && above >= 0 ? (uint64_t{1} << below) | (uint64_t{1} << above) : reached;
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
  if (!std::isfinite(max_samples) || max_samples < 1e3 || max_samples > 1e9)
    throw InputError("walkable level options", fmt::format("sample cap {} must lie in [1e3, 1e9]", max_samples));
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
  result.triangle_covered.resize(meshes.size());
  result.triangle_reach.resize(meshes.size());
  for (size_t m = 0; m < meshes.size(); ++m) {
    result.triangle_level[m].assign(meshes[m]->triangle_count(), -1);
    result.triangle_covered[m].assign(meshes[m]->triangle_count(), 0);
    result.triangle_reach[m].assign(meshes[m]->triangle_count(), 0);
  }

  // Upward triangles no steeper than the slope limit are floors (or ramps);
  // every non-vertical one can cover a floor. The grid spans the floors.
  const double cos_slope = std::cos(options.max_slope_deg * M_PI / 180.0);
  const double cos_flat = std::cos(kFlatSlopeDeg * M_PI / 180.0);
  const auto is_floor = [&](const Triangle& tri) {
    const double norm = tri.normal.norm();
    return norm > 0.0 && tri.normal.y() >= cos_slope * norm;
  };
  const auto is_cover = [](const Triangle& tri) {
    const double norm = tri.normal.norm();
    return norm > 0.0 && std::abs(tri.normal.y()) >= 0.1 * norm;  // walls cover nothing
  };
  Eigen::AlignedBox2d extent;
  double projected_area = 0.0, row_extent = 0.0, triangles = 0.0;
  for (const Mesh* mesh : meshes)
    for (size_t t = 0; t < mesh->triangle_count(); ++t) {
      const Triangle tri = TriangleOf(*mesh, t);
      if (!is_cover(tri)) continue;
      projected_area += 0.5 * std::abs(tri.normal.y());
      row_extent += std::max({tri.a.z(), tri.b.z(), tri.c.z()}) - std::min({tri.a.z(), tri.b.z(), tri.c.z()});
      triangles += 1.0;
      if (is_floor(tri))
        for (const Eigen::Vector3d* p : {&tri.a, &tri.b, &tri.c}) extent.extend(Eigen::Vector2d(p->x(), p->z()));
    }
  if (extent.isEmpty()) return result;

  Grid grid;
  grid.cell = std::max({options.cell_m, std::sqrt(projected_area / options.max_samples),
                        row_extent / std::max(1.0, kMaxRowSteps - triangles)});
  result.cell_m = grid.cell;
  grid.x0 = extent.min().x() - grid.cell;
  grid.z0 = extent.min().y() - grid.cell;
  grid.cols = static_cast<int64_t>(std::ceil((extent.max().x() - grid.x0) / grid.cell)) + 1;
  grid.rows = static_cast<int64_t>(std::ceil((extent.max().y() - grid.z0) / grid.cell)) + 1;

  std::vector<Sample> raw;
  for (size_t m = 0; m < meshes.size(); ++m)
    for (size_t t = 0; t < meshes[m]->triangle_count(); ++t) {
      const Triangle tri = TriangleOf(*meshes[m], t);
      if (!is_floor(tri)) continue;
      const bool flat = tri.normal.y() >= cos_flat * tri.normal.norm();
      RasterizeTriangle(grid, tri, [&](int64_t cell, float height) {
        raw.push_back({cell, height, static_cast<uint32_t>(m), static_cast<uint32_t>(t), flat});
      });
    }
  const auto by_cell = [](const Sample& x, const Sample& y) {
    return std::tie(x.cell, x.height, x.mesh, x.triangle) < std::tie(y.cell, y.height, y.mesh, y.triangle);
  };
  std::sort(raw.begin(), raw.end(), by_cell);
  // Coincident surfaces (a rug on a floor, overlapping slabs) are one sample.
  std::vector<Sample> floor;
  std::vector<uint32_t> merged_into(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!floor.empty() && floor.back().cell == raw[i].cell &&
        raw[i].height - floor.back().height < options.flat_tolerance_m) {
      merged_into[i] = static_cast<uint32_t>(floor.size() - 1);
      floor.back().flat = floor.back().flat || raw[i].flat;
      continue;
    }
    merged_into[i] = static_cast<uint32_t>(floor.size());
    floor.push_back(raw[i]);
  }
  // Cover, only where there is floor to cover.
  std::vector<Sample> cover;
  for (size_t m = 0; m < meshes.size(); ++m)
    for (size_t t = 0; t < meshes[m]->triangle_count(); ++t) {
      const Triangle tri = TriangleOf(*meshes[m], t);
      if (!is_cover(tri)) continue;
      RasterizeTriangle(grid, tri, [&](int64_t cell, float height) {
        const auto [first, last] = CellRange(floor, cell);
        if (first < last) cover.push_back({cell, height, static_cast<uint32_t>(m), static_cast<uint32_t>(t), false});
      });
    }
  std::sort(cover.begin(), cover.end(), by_cell);
  // Covered: the first surface above (past the floor's own thickness of
  // merged samples) lies between head height and a storey above. Terrain
  // under a slab is not covered floor: the slab is right above it.
  std::vector<uint8_t> covered(floor.size(), 0);
  for (size_t i = 0; i < floor.size(); ++i) {
    const auto [first, last] = CellRange(cover, floor[i].cell);
    for (size_t j = first; j < last; ++j) {
      const double above = cover[j].height - floor[i].height;
      if (above <= options.flat_tolerance_m) continue;
      covered[i] = above > options.cover_min_m && above <= options.cover_max_m;
      break;
    }
  }

  // Join neighbours: by the step height (walkable components) and, between
  // flat samples, by the flat tolerance (levels). Right and lower neighbours
  // cover every pair once; a row's last cell has no right neighbour.
  DisjointSets steps(floor.size()), flats(floor.size());
  for (size_t i = 0; i < floor.size(); ++i) {
    const int64_t col = floor[i].cell % grid.cols;
    for (const int64_t neighbour : {col + 1 < grid.cols ? floor[i].cell + 1 : -1, floor[i].cell + grid.cols}) {
      if (neighbour < 0) continue;
      const auto [first, last] = CellRange(floor, neighbour);
      for (size_t j = first; j < last; ++j) {
        const float rise = std::abs(floor[j].height - floor[i].height);
        if (rise <= options.step_height_m) steps.Join(static_cast<uint32_t>(i), static_cast<uint32_t>(j));
        if (floor[i].flat && floor[j].flat && rise < options.flat_tolerance_m)
          flats.Join(static_cast<uint32_t>(i), static_cast<uint32_t>(j));
      }
    }
  }

  // Flat regions large enough are levels.
  const double cell_area = grid.cell * grid.cell;
  struct Region {
    double samples = 0, height_sum = 0, covered = 0;
    Eigen::AlignedBox2f bounds;
  };
  std::vector<Region> regions(floor.size());
  for (size_t i = 0; i < floor.size(); ++i) {
    if (!floor[i].flat) continue;
    Region& region = regions[flats.Find(static_cast<uint32_t>(i))];
    region.samples += 1;
    region.height_sum += floor[i].height;
    region.covered += covered[i];
    const int64_t col = floor[i].cell % grid.cols, row = floor[i].cell / grid.cols;
    region.bounds.extend(Eigen::Vector2f(static_cast<float>(grid.x0 + (static_cast<double>(col) + 0.5) * grid.cell),
                                         static_cast<float>(grid.z0 + (static_cast<double>(row) + 0.5) * grid.cell)));
  }
  std::vector<uint32_t> level_roots;
  for (size_t i = 0; i < floor.size(); ++i)
    if (floor[i].flat && flats.Find(static_cast<uint32_t>(i)) == i &&
        regions[i].samples * cell_area >= options.min_level_area_m2)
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
  // What the samples of no level connect to: each level's bit spreads from
  // its samples through neighbours of no level within the step height (not
  // into another level), so that a staircase's samples carry the bits of the
  // storeys at its two ends. A sample's bits only grow, and there are at most
  // 64 of them, so the work list ends.
  std::vector<int> sample_level(floor.size());
  std::vector<uint64_t> reach(floor.size(), 0);
  std::vector<uint32_t> work;
  for (size_t i = 0; i < floor.size(); ++i) {
    sample_level[i] = floor[i].flat ? level_of_root[flats.Find(static_cast<uint32_t>(i))] : -1;
    if (sample_level[i] >= 0 && sample_level[i] < 64) {
      reach[i] = uint64_t{1} << sample_level[i];
      work.push_back(static_cast<uint32_t>(i));
    }
  }
  while (!work.empty()) {
    const uint32_t i = work.back();
    work.pop_back();
    const int64_t col = floor[i].cell % grid.cols;
    for (const int64_t neighbour : {col + 1 < grid.cols ? floor[i].cell + 1 : -1, col > 0 ? floor[i].cell - 1 : -1,
                                    floor[i].cell + grid.cols, floor[i].cell - grid.cols}) {
      if (neighbour < 0) continue;
      const auto [first, last] = CellRange(floor, neighbour);
      for (size_t j = first; j < last; ++j) {
        if (sample_level[j] >= 0 || std::abs(floor[j].height - floor[i].height) > options.step_height_m) continue;
        if ((reach[j] | reach[i]) == reach[j]) continue;
        reach[j] |= reach[i];
        work.push_back(static_cast<uint32_t>(j));
      }
    }
  }

  // Each triangle's level: that of most of its samples (merged samples
  // count as their survivor's; ties go to the lower level); covered when
  // most of its samples are.
  struct Vote {
    uint32_t mesh, triangle;
    int level;
    uint8_t covered;
    uint64_t reach;
  };
  std::vector<Vote> votes;
  votes.reserve(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    const uint32_t survivor = merged_into[i];
    votes.push_back({raw[i].mesh, raw[i].triangle, sample_level[survivor], covered[survivor], reach[survivor]});
  }
  std::sort(votes.begin(), votes.end(), [](const Vote& x, const Vote& y) {
    return std::tie(x.mesh, x.triangle, x.level) < std::tie(y.mesh, y.triangle, y.level);
  });
  for (size_t i = 0; i < votes.size();) {
    size_t end = i, covered_count = 0, best_count = 0;
    int best = -1;
    uint64_t reached = 0;
    while (end < votes.size() && votes[end].mesh == votes[i].mesh && votes[end].triangle == votes[i].triangle) {
      size_t run = end;
      while (run < votes.size() && votes[run].mesh == votes[i].mesh && votes[run].triangle == votes[i].triangle &&
             votes[run].level == votes[end].level) {
        covered_count += votes[run].covered;
        if (votes[run].level < 0) reached |= votes[run].reach;
        ++run;
      }
      // Levels come in increasing order: a tie keeps the lower; "no level" (-1) counts like any.
      if (run - end > best_count) {
        best_count = run - end;
        best = votes[end].level;
      }
      end = run;
    }
    result.triangle_level[votes[i].mesh][votes[i].triangle] = best;
    result.triangle_covered[votes[i].mesh][votes[i].triangle] = 2 * covered_count >= end - i ? 1 : 0;
    if (best < 0)
      result.triangle_reach[votes[i].mesh][votes[i].triangle] =
          std::popcount(reached) <= 2
              ? reached
              : StoreysAround(*meshes[votes[i].mesh], votes[i].triangle, reached, result.levels, options.step_height_m);
    i = end;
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
