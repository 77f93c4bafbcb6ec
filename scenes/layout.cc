#include "scenes/layout.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/error.h"

namespace futureloc::scenes {
namespace {

Eigen::Vector2f Axis(float yaw, int which) {
  // Local x and z axes of a footprint rotated by yaw about +Y (see ObjectBuilder::ToWorld).
  const float c = std::cos(yaw), s = std::sin(yaw);
  return which == 0 ? Eigen::Vector2f(c, -s) : Eigen::Vector2f(s, c);
}

float ProjectedRadius(const Footprint& f, const Eigen::Vector2f& axis) {
  return f.half.x() * std::abs(Axis(f.yaw, 0).dot(axis)) + f.half.y() * std::abs(Axis(f.yaw, 1).dot(axis));
}

}  // namespace

Footprint Footprint::AxisAligned(float x0, float z0, float x1, float z1) {
  Footprint f;
  f.center = {0.5f * (x0 + x1), 0.5f * (z0 + z1)};
  f.half = {0.5f * std::abs(x1 - x0), 0.5f * std::abs(z1 - z0)};
  return f;
}

bool Footprint::Overlaps(const Footprint& other, float clearance) const {
  // Separating axis test on the four face normals, with the clearance added
  // to the separation needed.
  const Eigen::Vector2f d = other.center - center;
  for (const Footprint* f : {this, &other}) {
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2f axis = Axis(f->yaw, k);
      if (std::abs(d.dot(axis)) > ProjectedRadius(*this, axis) + ProjectedRadius(other, axis) + clearance) return false;
    }
  }
  return true;
}

bool Footprint::Contains(const Eigen::Vector2f& point) const {
  const Eigen::Vector2f d = point - center;
  return std::abs(d.dot(Axis(yaw, 0))) <= half.x() && std::abs(d.dot(Axis(yaw, 1))) <= half.y();
}

bool Placer::Free(const Footprint& candidate, float clearance) const {
  for (const Footprint& f : reserved_)
    if (candidate.Overlaps(f, 0.0f)) return false;
  for (const Footprint& f : occupied_)
    if (candidate.Overlaps(f, clearance)) return false;
  return true;
}

bool Placer::TryPlace(const Footprint& candidate, float clearance) {
  if (!Free(candidate, clearance)) return false;
  occupied_.push_back(candidate);
  return true;
}

void AddWall(ObjectBuilder& object, uint32_t material, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float height,
             float thickness, std::vector<Opening> openings, float base) {
  const Eigen::Vector2f along = b - a;
  const float length = along.norm();
  FL_CHECK(length > 1e-3f && height > 0.0f && thickness > 0.0f);
  const Eigen::Vector2f dir = along / length;
  // Box yaw so that its local x runs along the wall: local x maps to (cos, -sin).
  const float yaw = std::atan2(-dir.y(), dir.x());
  std::sort(openings.begin(), openings.end(), [](const Opening& l, const Opening& r) { return l.offset < r.offset; });
  const auto segment = [&](float s0, float s1, float y0, float y1) {
    if (s1 - s0 < 1e-3f || y1 - y0 < 1e-3f) return;
    const Eigen::Vector2f mid = a + dir * (0.5f * (s0 + s1));
    object.Box(material, {mid.x(), base + y0, mid.y()}, {s1 - s0, y1 - y0, thickness}, yaw);
  };
  float cursor = 0.0f;
  for (const Opening& o : openings) {
    const float s0 = std::clamp(o.offset - 0.5f * o.width, 0.0f, length);
    const float s1 = std::clamp(o.offset + 0.5f * o.width, 0.0f, length);
    FL_CHECK(s0 >= cursor - 1e-4f);
    segment(cursor, s0, 0.0f, height);
    segment(s0, s1, 0.0f, std::min(o.sill, height));   // below a window
    segment(s0, s1, std::min(o.top, height), height);  // lintel
    cursor = s1;
  }
  segment(cursor, length, 0.0f, height);
}

GroundPainter::GroundPainter(float x0, float z0, float x1, float z1, float cell, uint32_t default_material)
    : x0_(x0), z0_(z0), cell_(cell), default_material_(default_material) {
  FL_CHECK(x1 > x0 && z1 > z0 && cell > 0.0f);
  cols_ = static_cast<int>(std::ceil((x1 - x0) / cell - 1e-4f));
  rows_ = static_cast<int>(std::ceil((z1 - z0) / cell - 1e-4f));
  cells_.assign(static_cast<size_t>(cols_) * rows_, default_material);
}

void GroundPainter::PaintRect(float x0, float z0, float x1, float z1, uint32_t material) {
  for (int r = 0; r < rows_; ++r) {
    const float z = z0_ + (r + 0.5f) * cell_;
    if (z < z0 || z > z1) continue;
    for (int c = 0; c < cols_; ++c) {
      const float x = x0_ + (c + 0.5f) * cell_;
      if (x >= x0 && x <= x1) cells_[static_cast<size_t>(r) * cols_ + c] = material;
    }
  }
}

void GroundPainter::PaintSegment(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float width, uint32_t material) {
  const Eigen::Vector2f ab = b - a;
  const float length2 = std::max(ab.squaredNorm(), 1e-9f);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const Eigen::Vector2f p(x0_ + (c + 0.5f) * cell_, z0_ + (r + 0.5f) * cell_);
      const float t = std::clamp((p - a).dot(ab) / length2, 0.0f, 1.0f);
      if ((a + t * ab - p).norm() <= 0.5f * width) cells_[static_cast<size_t>(r) * cols_ + c] = material;
    }
}

uint32_t GroundPainter::MaterialAt(float x, float z) const {
  const int c = static_cast<int>(std::floor((x - x0_) / cell_));
  const int r = static_cast<int>(std::floor((z - z0_) / cell_));
  if (c < 0 || r < 0 || c >= cols_ || r >= rows_) return default_material_;
  return cells_[static_cast<size_t>(r) * cols_ + c];
}

void GroundPainter::PaintDisc(const Eigen::Vector2f& center, float radius, uint32_t material) {
  PaintSegment(center, center, 2.0f * radius, material);
}

void GroundPainter::Emit(SceneBuilder& builder, const std::string& name) const {
  // Greedy meshing: runs along x in each row, then merge identical runs of
  // consecutive rows into one rectangle.
  struct Run {
    int c0, c1, r0, r1;
    uint32_t material;
  };
  std::vector<Run> open, done;
  for (int r = 0; r < rows_; ++r) {
    std::vector<Run> row_runs;
    for (int c = 0; c < cols_;) {
      const uint32_t m = cells_[static_cast<size_t>(r) * cols_ + c];
      int end = c + 1;
      while (end < cols_ && cells_[static_cast<size_t>(r) * cols_ + end] == m) ++end;
      row_runs.push_back({c, end, r, r + 1, m});
      c = end;
    }
    std::vector<Run> next_open;
    for (Run& run : row_runs) {
      auto it = std::find_if(open.begin(), open.end(), [&](const Run& o) {
        return o.c0 == run.c0 && o.c1 == run.c1 && o.material == run.material;
      });
      if (it != open.end()) {
        it->r1 = r + 1;
        next_open.push_back(*it);
        open.erase(it);
      } else {
        next_open.push_back(run);
      }
    }
    done.insert(done.end(), open.begin(), open.end());
    open = std::move(next_open);
  }
  done.insert(done.end(), open.begin(), open.end());
  std::sort(done.begin(), done.end(), [](const Run& a, const Run& b) {
    return std::tie(a.material, a.r0, a.c0) < std::tie(b.material, b.r0, b.c0);
  });
  // One instance per material, so a label image tells surfaces apart.
  std::map<uint32_t, ObjectBuilder> objects;
  for (const Run& run : done) {
    auto it = objects.find(run.material);
    if (it == objects.end()) it = objects.emplace(run.material, builder.NewObject(PartLabel::kGround, name)).first;
    it->second.HorizontalRect(run.material, x0_ + run.c0 * cell_, z0_ + run.r0 * cell_, x0_ + run.c1 * cell_,
                              z0_ + run.r1 * cell_, 0.0f);
  }
}

uint32_t MaterialPalette::Add(const std::string& name, TexturePattern pattern, const Eigen::Vector3f& a,
                              const Eigen::Vector3f& b, float scale_m, float jitter) {
  Material m;
  m.name = name;
  m.pattern = pattern;
  const auto jittered = [&](const Eigen::Vector3f& c) {
    const float shade = static_cast<float>(rng_.Uniform(-jitter, jitter));
    Eigen::Vector3f out;
    for (int i = 0; i < 3; ++i)
      out[i] = std::clamp(c[i] + shade + static_cast<float>(rng_.Uniform(-0.3 * jitter, 0.3 * jitter)), 0.02f, 0.98f);
    return out;
  };
  m.color_a = jittered(a);
  m.color_b = jittered(b);
  m.scale_m = scale_m * static_cast<float>(rng_.Uniform(0.85, 1.15));
  m.seed = static_cast<uint32_t>(rng_.NextU64() & 0xFFFFFFu);
  return builder_.AddMaterial(std::move(m));
}

}  // namespace futureloc::scenes
