// What every family generator starts from: its seeded RNG, a builder, a
// material palette, the prop materials and a placer.
#pragma once

#include <cmath>
#include <string>

#include "core/random.h"
#include "scenes/builder.h"
#include "scenes/families.h"
#include "scenes/layout.h"
#include "scenes/props.h"

namespace futureloc::scenes {

class FamilyKit {
 public:
  FamilyKit(const std::string& family, uint64_t seed, Environment environment, const FamilyParams& params)
      : rng(Rng::Derive(seed, "scene/" + family)),
        builder(family, seed, environment),
        palette(builder, rng),
        props(MakePropMaterials(palette)),
        common(params.Common()),
        ctx{builder, props, rng, common.height_scale} {}

  float U(float low, float high) { return static_cast<float>(rng.Uniform(low, high)); }
  // base * density, rounded stochastically so that fractional densities count.
  int Count(double base) {
    const double n = base * common.density;
    const double whole = std::floor(n);
    return static_cast<int>(whole) + (rng.Bernoulli(n - whole) ? 1 : 0);
  }
  // A ceiling slab (label ceiling) over [x0, x1] x [z0, z1] with its underside at `height`.
  void Ceiling(uint32_t material, float x0, float z0, float x1, float z1, float height) {
    auto o = builder.NewObject(PartLabel::kCeiling, "ceiling");
    o.Box(material, {0.5f * (x0 + x1), height, 0.5f * (z0 + z1)}, {x1 - x0, 0.15f, z1 - z0});
  }
  // Tries to place a footprint drawn by `make(x, z, yaw)` at random positions
  // in [x0, x1] x [z0, z1]; `build` adds the object once a free spot is found.
  // Returns false after `attempts` failures (bounded, never loops forever).
  template <typename Build>
  bool Scatter(float x0, float z0, float x1, float z1, float width, float depth, float clearance, bool random_yaw,
               Build build, int attempts = 30) {
    for (int a = 0; a < attempts; ++a) {
      const float x = U(x0, x1), z = U(z0, z1);
      const float yaw = random_yaw ? U(0.0f, 6.2831853f) : 0.0f;
      Footprint f;
      f.center = {x, z};
      f.half = {0.5f * width, 0.5f * depth};
      f.yaw = yaw;
      if (!placer.Free(f, clearance)) continue;
      placer.Occupy(build(x, z, yaw));
      return true;
    }
    return false;
  }
  Scene Finish() { return std::move(builder).Finish(); }

  Rng rng;
  SceneBuilder builder;
  MaterialPalette palette;
  PropMaterials props;
  CommonParams common;
  PropContext ctx;
  Placer placer;
};

}  // namespace futureloc::scenes
