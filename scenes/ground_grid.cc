#include "scenes/ground_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::scenes {
namespace {

// Clips a convex polygon against the half-space axis-coordinate {>=,<=} value.
void ClipAxis(std::vector<Eigen::Vector3f>& polygon, std::vector<Eigen::Vector3f>& scratch, int axis, float value,
              bool keep_greater) {
  scratch.clear();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& a = polygon[i];
    const Eigen::Vector3f& b = polygon[(i + 1) % n];
    const float da = keep_greater ? a[axis] - value : value - a[axis];
    const float db = keep_greater ? b[axis] - value : value - b[axis];
    if (da >= 0.0f) scratch.push_back(a);
    if ((da >= 0.0f) != (db >= 0.0f)) {
      const float t = da / (da - db);
      scratch.push_back(a + t * (b - a));
    }
  }
  polygon.swap(scratch);
}

}  // namespace

void GroundGridOptions::Check() const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(cell_m) || cell_m < 0.01 || cell_m > 5.0)
    throw InputError("ground grid options", fmt::format("cell size {} m must lie in [0.01, 5]", cell_m));
  if (!std::isfinite(step_height_m) || step_height_m < 0.0 || !positive(clearance_height_m) ||
      clearance_height_m <= step_height_m)
    throw InputError("ground grid options", "need 0 <= step height < clearance height");
  if (!positive(plan_cut_m) || !std::isfinite(margin_m) || margin_m < 0.0)
    throw InputError("ground grid options", "plan cut must be positive and margin non-negative");
}

bool GroundGrid::CellOf(float x, float z, int& c, int& r) const {
  c = static_cast<int>(std::floor((x - x0) / cell));
  r = static_cast<int>(std::floor((z - z0) / cell));
  return c >= 0 && r >= 0 && c < cols && r < rows;
}

bool GroundGrid::IsFree(float x, float z) const {
  int c = 0, r = 0;
  return CellOf(x, z, c, r) && state[Index(c, r)] == static_cast<uint8_t>(CellState::kFree);
}

double GroundGrid::FreeArea() const {
  return static_cast<double>(std::count(state.begin(), state.end(), static_cast<uint8_t>(CellState::kFree))) * cell *
         cell;
}

double GroundGrid::GroundArea() const {
  return static_cast<double>(std::count_if(state.begin(), state.end(),
                                           [](uint8_t s) { return s != static_cast<uint8_t>(CellState::kNoGround); })) *
         cell * cell;
}

GroundGrid RasterizeGround(const Scene& scene, const GroundGridOptions& options) {
  options.Check();
  Eigen::AlignedBox3f ground_box;
  for (const Mesh& mesh : scene.meshes)
    if (mesh.label == PartLabel::kGround)
      for (const Eigen::Vector3f& p : mesh.positions) ground_box.extend(p);
  FL_CHECK_MSG(!ground_box.isEmpty(), "RasterizeGround needs a validated scene with ground");
  GroundGrid grid;
  grid.cell = static_cast<float>(options.cell_m);
  const float margin = static_cast<float>(options.margin_m);
  grid.x0 = ground_box.min().x() - margin;
  grid.z0 = ground_box.min().z() - margin;
  const double cols = std::ceil((ground_box.max().x() + margin - grid.x0) / grid.cell);
  const double rows = std::ceil((ground_box.max().z() + margin - grid.z0) / grid.cell);
  if (cols * rows > 4e8)
    throw InputError(fmt::format("the ground spans {:.0f} x {:.0f} cells at {} m, too many for a ground grid", cols,
                                 rows, options.cell_m));
  grid.cols = static_cast<int>(cols);
  grid.rows = static_cast<int>(rows);
  const size_t n = static_cast<size_t>(grid.cols) * grid.rows;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  grid.ground_height.assign(n, kNaN);
  grid.ground_material.assign(n, 0);
  grid.state.assign(n, static_cast<uint8_t>(CellState::kNoGround));
  grid.top_height.assign(n, -std::numeric_limits<float>::infinity());
  grid.top_label.assign(n, static_cast<uint8_t>(PartLabel::kUnknown));
  grid.obstacle_height.assign(n, 0.0f);
  grid.covered.assign(n, 0);

  const auto cell_range = [&](float lo, float hi, float origin, int count, int& first, int& last) {
    first = std::max(0, static_cast<int>(std::floor((lo - origin) / grid.cell)));
    last = std::min(count - 1, static_cast<int>(std::floor((hi - origin) / grid.cell)));
  };

  // Pass 1: ground height at cell centres (highest ground triangle over the centre).
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.label != PartLabel::kGround) continue;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
      const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
      const float det = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
      if (std::abs(det) < 1e-9f) continue;  // seen edge-on from above
      int c0, c1, r0, r1;
      cell_range(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}), grid.x0, grid.cols, c0, c1);
      cell_range(std::min({a.z(), b.z(), c.z()}), std::max({a.z(), b.z(), c.z()}), grid.z0, grid.rows, r0, r1);
      for (int r = r0; r <= r1; ++r)
        for (int col = c0; col <= c1; ++col) {
          const Eigen::Vector2f p = grid.CellCenter(col, r);
          const float u = ((p.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (p.y() - a.z())) / det;
          const float v = ((b.x() - a.x()) * (p.y() - a.z()) - (p.x() - a.x()) * (b.z() - a.z())) / det;
          if (u < -1e-6f || v < -1e-6f || u + v > 1.0f + 1e-6f) continue;
          const float y = a.y() + u * (b.y() - a.y()) + v * (c.y() - a.y());
          const size_t i = grid.Index(col, r);
          if (std::isnan(grid.ground_height[i]) || y > grid.ground_height[i]) {
            grid.ground_height[i] = y;
            grid.ground_material[i] = mesh.material;
          }
        }
    }
  }
  // The reference level for cells without ground (for the plan cut).
  const float base_level = ground_box.min().y();
  for (size_t i = 0; i < n; ++i)
    if (!std::isnan(grid.ground_height[i])) {
      grid.state[i] = static_cast<uint8_t>(CellState::kFree);
      grid.top_height[i] = grid.ground_height[i];
      grid.top_label[i] = static_cast<uint8_t>(PartLabel::kGround);
    }

  // Pass 2: everything else, one object instance at a time. An instance
  // occupies, in each column, the interval from the lowest to the highest of
  // its surfaces there: a closed box blocks its whole footprint (its column
  // meets only its bottom and top faces), while a lintel or a roof leaves
  // the space below free. Except where an instance reaches below the ground
  // and above it and its first surface above the ground (past the step)
  // faces down: a building merged into one mesh, whose slab's underside lies
  // below the floor and whose ceiling above it. There the instance occupies
  // the interval from that surface up, so the storey between is free; where
  // the first surface above faces up or sideways (the top of a column
  // standing through the slab, a wall), from the lowest as before.
  const float step = static_cast<float>(options.step_height_m);
  const float clearance = static_cast<float>(options.clearance_height_m);
  const float cut = static_cast<float>(options.plan_cut_m);
  std::map<uint32_t, std::vector<const Mesh*>> instances;
  for (const Mesh& mesh : scene.meshes)
    if (mesh.label != PartLabel::kGround && mesh.label != PartLabel::kCeiling && mesh.label != PartLabel::kAgent)
      instances[mesh.instance_id].push_back(&mesh);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  std::vector<float> lo(n, kInf), hi(n, -kInf);
  // Per column: the lowest surface of the instance above the ground's step
  // height, and whether it faces down (0: up or sideways, or none).
  std::vector<float> above(n, kInf);
  std::vector<uint8_t> above_faces_down(n, 0);
  constexpr float kBelowGroundM = 0.05f;  // an instance this far below the ground reaches under the floor
  std::vector<size_t> touched;
  std::vector<Eigen::Vector3f> polygon, scratch;
  for (const auto& [instance, meshes] : instances) {
    touched.clear();
    for (const Mesh* mesh : meshes) {
      for (size_t t = 0; t < mesh->triangle_count(); ++t) {
        const Eigen::Vector3f& a = mesh->positions[mesh->indices[3 * t]];
        const Eigen::Vector3f& b = mesh->positions[mesh->indices[3 * t + 1]];
        const Eigen::Vector3f& c = mesh->positions[mesh->indices[3 * t + 2]];
        // Counter-clockwise seen from the side a face faces (glTF's and the
        // families' winding): down-facing within about 78 degrees of straight down.
        const Eigen::Vector3f normal = (b - a).cross(c - a);
        const bool faces_down = normal.y() < -0.2f * normal.norm();
        int c0, c1, r0, r1;
        cell_range(std::min({a.x(), b.x(), c.x()}), std::max({a.x(), b.x(), c.x()}), grid.x0, grid.cols, c0, c1);
        cell_range(std::min({a.z(), b.z(), c.z()}), std::max({a.z(), b.z(), c.z()}), grid.z0, grid.rows, r0, r1);
        for (int r = r0; r <= r1; ++r)
          for (int col = c0; col <= c1; ++col) {
            const float cx0 = grid.x0 + col * grid.cell, cz0 = grid.z0 + r * grid.cell;
            polygon = {a, b, c};
            ClipAxis(polygon, scratch, 0, cx0, true);
            if (!polygon.empty()) ClipAxis(polygon, scratch, 0, cx0 + grid.cell, false);
            if (!polygon.empty()) ClipAxis(polygon, scratch, 2, cz0, true);
            if (!polygon.empty()) ClipAxis(polygon, scratch, 2, cz0 + grid.cell, false);
            if (polygon.empty()) continue;
            const size_t i = grid.Index(col, r);
            if (lo[i] == kInf) touched.push_back(i);
            float low = kInf, high = -kInf;
            for (const Eigen::Vector3f& p : polygon) {
              low = std::min(low, p.y());
              high = std::max(high, p.y());
            }
            lo[i] = std::min(lo[i], low);
            hi[i] = std::max(hi[i], high);
            const float ground_here = grid.ground_height[i];  // NaN without ground: the comparison fails
            if (high > ground_here + step) {
              // A wall or a riser counts from its foot (from the step, when
              // it stands on the floor: the instance blocks from the floor).
              // At equal heights the surface facing down wins: a tread's
              // riser and underside meet at its lower edge, and a ceiling
              // modelled two-sided is still a ceiling.
              const float from = std::max(low, ground_here + step);
              if (from < above[i] || (from == above[i] && faces_down)) {
                above[i] = from;
                above_faces_down[i] = faces_down ? 1 : 0;
              }
            }
          }
      }
    }
    const auto label = static_cast<uint8_t>(meshes.front()->label);
    for (const size_t i : touched) {
      const bool has_ground = !std::isnan(grid.ground_height[i]);
      const float g = has_ground ? grid.ground_height[i] : base_level;
      // Reaching under the floor, with a ceiling as its first surface above
      // it: the instance starts at the ceiling (above).
      const float low = has_ground && lo[i] < g - kBelowGroundM && above_faces_down[i] ? above[i] : lo[i];
      above[i] = kInf;
      above_faces_down[i] = 0;
      if (low - g >= cut) {
        grid.covered[i] = 1;
      } else {
        const float shown = std::min(hi[i], g + cut);
        if (shown >= grid.top_height[i]) {
          grid.top_height[i] = shown;
          grid.top_label[i] = label;
        }
      }
      if (has_ground && hi[i] > g + step && low < g + clearance) {
        grid.state[i] = static_cast<uint8_t>(CellState::kBlocked);
        grid.obstacle_height[i] = std::max(grid.obstacle_height[i], hi[i] - g);
      }
      lo[i] = kInf;
      hi[i] = -kInf;
    }
  }
  return grid;
}

}  // namespace futureloc::scenes
