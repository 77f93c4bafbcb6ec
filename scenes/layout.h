// Layout helpers shared by the procedural families: footprints and a placer
// that keeps clutter from overlapping or blocking reserved paths, walls with
// openings, a ground painter, and a palette of procedural materials.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/random.h"
#include "scenes/builder.h"

namespace futureloc::scenes {

// An oriented rectangle on the ground plane.
struct Footprint {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();  // (x, z)
  Eigen::Vector2f half = Eigen::Vector2f::Zero();    // half sizes along its local x and z
  float yaw = 0.0f;

  static Footprint AxisAligned(float x0, float z0, float x1, float z1);
  bool Overlaps(const Footprint& other, float clearance) const;
  bool Contains(const Eigen::Vector2f& point) const;
};

// Rejection placement with a bounded number of attempts.
class Placer {
 public:
  // Reserved areas (walking paths, doorways) that nothing may be placed on.
  void Reserve(const Footprint& area) { reserved_.push_back(area); }
  // Registers an already-built object so later placements avoid it.
  void Occupy(const Footprint& area) { occupied_.push_back(area); }
  // True (and the footprint is occupied) when it overlaps nothing within `clearance`.
  bool TryPlace(const Footprint& candidate, float clearance);
  bool Free(const Footprint& candidate, float clearance) const;

 private:
  std::vector<Footprint> reserved_;
  std::vector<Footprint> occupied_;
};

struct Opening {
  float offset = 0.0f;  // centre of the opening, distance along the wall from its start
  float width = 1.0f;
  float top = 2.1f;   // top of the opening above the wall's base; >= wall height means no lintel
  float sill = 0.0f;  // bottom of the opening (0 for a door)
};

// Adds a straight wall from a to b (ground points (x, z)) as box segments
// around the openings. Openings must not overlap and must lie within the wall.
void AddWall(ObjectBuilder& object, uint32_t material, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float height,
             float thickness, std::vector<Opening> openings = {}, float base = 0.0f);

// Paints ground materials on a grid and emits them as merged rectangles, so
// different surfaces (lawn, path, road) share no coplanar overlaps.
class GroundPainter {
 public:
  GroundPainter(float x0, float z0, float x1, float z1, float cell, uint32_t default_material);
  void PaintRect(float x0, float z0, float x1, float z1, uint32_t material);
  void PaintSegment(const Eigen::Vector2f& a, const Eigen::Vector2f& b, float width, uint32_t material);
  void PaintDisc(const Eigen::Vector2f& center, float radius, uint32_t material);
  // The material painted at (x, z); the default material outside the grid.
  uint32_t MaterialAt(float x, float z) const;
  // One ground object (instance) per material.
  void Emit(SceneBuilder& builder, const std::string& name) const;

 private:
  float x0_, z0_, cell_;
  uint32_t default_material_;
  int cols_, rows_;
  std::vector<uint32_t> cells_;
};

// A palette of procedural materials with per-scene colour jitter.
class MaterialPalette {
 public:
  MaterialPalette(SceneBuilder& builder, Rng& rng) : builder_(builder), rng_(rng) {}
  // Adds a material whose colours are jittered by `jitter` (0..1) around a and b.
  uint32_t Add(const std::string& name, TexturePattern pattern, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
               float scale_m, float jitter = 0.08f);

 private:
  SceneBuilder& builder_;
  Rng& rng_;
};

// Parameters every family shares, taken from its options.
struct CommonParams {
  float density = 1.0f;       // multiplies the number of clutter objects
  float height_scale = 1.0f;  // multiplies obstacle and prop heights
  float size = 1.0f;          // multiplies the layout's extent
};

}  // namespace futureloc::scenes
