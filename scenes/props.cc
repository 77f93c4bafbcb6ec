#include "scenes/props.h"

#include <algorithm>
#include <cmath>

namespace futureloc::scenes {
namespace {

using V3 = Eigen::Vector3f;

Footprint At(float x, float z, float yaw, float width, float depth) {
  Footprint f;
  f.center = {x, z};
  f.half = {0.5f * width, 0.5f * depth};
  f.yaw = yaw;
  return f;
}

float U(Rng& rng, float low, float high) { return static_cast<float>(rng.Uniform(low, high)); }

template <size_t N>
uint32_t Pick(Rng& rng, const uint32_t (&choices)[N]) {
  return choices[rng.UniformInt(N)];
}

}  // namespace

PropMaterials MakePropMaterials(MaterialPalette& p) {
  using P = TexturePattern;
  PropMaterials m;
  m.wood = p.Add("wood", P::kPlanks, {0.62f, 0.45f, 0.28f}, {0.45f, 0.30f, 0.17f}, 0.12f);
  m.dark_wood = p.Add("dark_wood", P::kPlanks, {0.35f, 0.22f, 0.13f}, {0.22f, 0.13f, 0.08f}, 0.1f);
  m.metal = p.Add("metal", P::kMetal, {0.70f, 0.72f, 0.74f}, {0.50f, 0.52f, 0.55f}, 0.2f);
  m.dark_metal = p.Add("dark_metal", P::kMetal, {0.25f, 0.27f, 0.30f}, {0.12f, 0.13f, 0.15f}, 0.2f);
  m.concrete = p.Add("concrete", P::kConcrete, {0.66f, 0.65f, 0.62f}, {0.48f, 0.47f, 0.45f}, 0.4f);
  m.stone = p.Add("stone", P::kTiles, {0.60f, 0.58f, 0.55f}, {0.40f, 0.38f, 0.36f}, 0.35f);
  m.bark = p.Add("bark", P::kNoise, {0.36f, 0.27f, 0.19f}, {0.20f, 0.14f, 0.10f}, 0.08f);
  m.foliage = p.Add("foliage", P::kFoliage, {0.30f, 0.52f, 0.22f}, {0.12f, 0.30f, 0.10f}, 0.25f);
  m.foliage_dark = p.Add("foliage_dark", P::kFoliage, {0.20f, 0.40f, 0.18f}, {0.08f, 0.22f, 0.08f}, 0.2f);
  m.hedge = p.Add("hedge", P::kFoliage, {0.24f, 0.45f, 0.20f}, {0.10f, 0.26f, 0.09f}, 0.12f);
  m.fabric[0] = p.Add("fabric_blue", P::kFabric, {0.30f, 0.40f, 0.62f}, {0.18f, 0.25f, 0.42f}, 0.05f);
  m.fabric[1] = p.Add("fabric_red", P::kFabric, {0.66f, 0.26f, 0.22f}, {0.44f, 0.15f, 0.13f}, 0.05f);
  m.fabric[2] = p.Add("fabric_grey", P::kFabric, {0.60f, 0.58f, 0.55f}, {0.38f, 0.37f, 0.35f}, 0.05f);
  m.plastic[0] = p.Add("plastic_white", P::kNoise, {0.88f, 0.88f, 0.86f}, {0.70f, 0.70f, 0.68f}, 0.15f);
  m.plastic[1] = p.Add("plastic_green", P::kNoise, {0.25f, 0.55f, 0.35f}, {0.15f, 0.38f, 0.22f}, 0.15f);
  m.plastic[2] = p.Add("plastic_yellow", P::kNoise, {0.85f, 0.72f, 0.25f}, {0.65f, 0.52f, 0.15f}, 0.15f);
  m.products[0] = p.Add("products_a", P::kStripes, {0.85f, 0.35f, 0.20f}, {0.95f, 0.85f, 0.40f}, 0.09f);
  m.products[1] = p.Add("products_b", P::kStripes, {0.20f, 0.45f, 0.80f}, {0.90f, 0.90f, 0.90f}, 0.07f);
  m.products[2] = p.Add("products_c", P::kTiles, {0.30f, 0.70f, 0.30f}, {0.95f, 0.95f, 0.60f}, 0.11f);
  m.products[3] = p.Add("products_d", P::kTiles, {0.75f, 0.20f, 0.45f}, {0.25f, 0.20f, 0.30f}, 0.08f);
  m.car_paint[0] = p.Add("paint_red", P::kMetal, {0.70f, 0.12f, 0.10f}, {0.50f, 0.08f, 0.07f}, 0.5f);
  m.car_paint[1] = p.Add("paint_blue", P::kMetal, {0.15f, 0.25f, 0.60f}, {0.10f, 0.16f, 0.40f}, 0.5f);
  m.car_paint[2] = p.Add("paint_silver", P::kMetal, {0.75f, 0.76f, 0.78f}, {0.55f, 0.56f, 0.58f}, 0.5f);
  m.car_paint[3] = p.Add("paint_black", P::kMetal, {0.15f, 0.15f, 0.16f}, {0.06f, 0.06f, 0.07f}, 0.5f);
  m.car_paint[4] = p.Add("paint_white", P::kMetal, {0.90f, 0.90f, 0.88f}, {0.72f, 0.72f, 0.70f}, 0.5f);
  m.tire = p.Add("tire", P::kNoise, {0.10f, 0.10f, 0.10f}, {0.04f, 0.04f, 0.04f}, 0.05f);
  m.glass = p.Add("glass", P::kNoise, {0.55f, 0.65f, 0.72f}, {0.35f, 0.45f, 0.52f}, 0.6f);
  return m;
}

Footprint AddBench(PropContext& c, float x, float z, float yaw) {
  const float h = c.hs;
  auto o = c.builder.NewObject(PartLabel::kProp, "bench");
  o.Place(x, z, yaw);
  o.Box(c.m.wood, V3(0, 0.40f * h, 0), V3(1.6f, 0.06f, 0.45f));
  o.Box(c.m.wood, V3(0, 0.50f * h, -0.2f), V3(1.6f, 0.35f * h, 0.05f));
  for (float sx : {-0.7f, 0.7f}) o.Box(c.m.dark_metal, V3(sx, 0, 0), V3(0.06f, 0.40f * h, 0.45f));
  return At(x, z, yaw, 1.6f, 0.5f);
}

Footprint AddTable(PropContext& c, float x, float z, float yaw, float w, float d, float height) {
  const float h = height * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "table");
  o.Place(x, z, yaw);
  o.Box(c.m.wood, V3(0, h - 0.04f, 0), V3(w, 0.04f, d));
  for (float sx : {-0.5f * w + 0.06f, 0.5f * w - 0.06f})
    for (float sz : {-0.5f * d + 0.06f, 0.5f * d - 0.06f})
      o.Box(c.m.dark_wood, V3(sx, 0, sz), V3(0.05f, h - 0.04f, 0.05f));
  return At(x, z, yaw, w, d);
}

Footprint AddChair(PropContext& c, float x, float z, float yaw) {
  const float h = c.hs;
  auto o = c.builder.NewObject(PartLabel::kProp, "chair");
  o.Place(x, z, yaw);
  const uint32_t seat = Pick(c.rng, c.m.fabric);
  o.Box(seat, V3(0, 0.42f * h, 0), V3(0.45f, 0.05f, 0.45f));
  o.Box(c.m.dark_wood, V3(0, 0.47f * h, -0.2f), V3(0.45f, 0.45f * h, 0.05f));
  for (float sx : {-0.19f, 0.19f})
    for (float sz : {-0.19f, 0.19f}) o.Box(c.m.dark_wood, V3(sx, 0, sz), V3(0.04f, 0.42f * h, 0.04f));
  return At(x, z, yaw, 0.5f, 0.5f);
}

Footprint AddSofa(PropContext& c, float x, float z, float yaw) {
  const float h = c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "sofa");
  o.Place(x, z, yaw);
  const uint32_t fabric = Pick(c.rng, c.m.fabric);
  const float w = U(c.rng, 1.8f, 2.4f);
  o.Box(fabric, V3(0, 0, 0.05f), V3(w, 0.45f * h, 0.8f));
  o.Box(fabric, V3(0, 0, -0.38f), V3(w, 0.85f * h, 0.2f));
  for (float sx : {-0.5f * w + 0.1f, 0.5f * w - 0.1f}) o.Box(fabric, V3(sx, 0, 0.05f), V3(0.2f, 0.62f * h, 0.8f));
  return At(x, z, yaw, w, 0.95f);
}

Footprint AddArmchair(PropContext& c, float x, float z, float yaw) {
  const float h = c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "armchair");
  o.Place(x, z, yaw);
  const uint32_t fabric = Pick(c.rng, c.m.fabric);
  o.Box(fabric, V3(0, 0, 0.05f), V3(0.85f, 0.45f * h, 0.75f));
  o.Box(fabric, V3(0, 0, -0.35f), V3(0.85f, 0.9f * h, 0.18f));
  return At(x, z, yaw, 0.85f, 0.9f);
}

Footprint AddBed(PropContext& c, float x, float z, float yaw) {
  const float h = c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "bed");
  o.Place(x, z, yaw);
  o.Box(c.m.dark_wood, V3(0, 0, 0), V3(1.6f, 0.3f * h, 2.05f));
  o.Box(Pick(c.rng, c.m.fabric), V3(0, 0.3f * h, 0.02f), V3(1.55f, 0.22f * h, 2.0f));
  o.Box(c.m.dark_wood, V3(0, 0, -1.05f), V3(1.7f, 1.1f * h, 0.08f));
  return At(x, z, yaw, 1.7f, 2.2f);
}

Footprint AddWardrobe(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 1.9f, 2.3f) * c.hs;
  const float w = U(c.rng, 1.0f, 2.0f);
  auto o = c.builder.NewObject(PartLabel::kObstacle, "wardrobe");
  o.Place(x, z, yaw);
  o.Box(c.rng.Bernoulli(0.5) ? c.m.wood : c.m.plastic[0], V3(0, 0, 0), V3(w, h, 0.6f));
  o.Box(c.m.dark_metal, V3(0, 0.9f * c.hs, 0.31f), V3(0.04f, 0.3f * c.hs, 0.03f));
  return At(x, z, yaw, w, 0.65f);
}

Footprint AddBookshelf(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 1.4f, 2.0f) * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "bookshelf");
  o.Place(x, z, yaw);
  o.Box(c.m.wood, V3(0, 0, -0.15f), V3(0.9f, h, 0.04f));
  for (float sx : {-0.43f, 0.43f}) o.Box(c.m.wood, V3(sx, 0, 0), V3(0.03f, h, 0.34f));
  const int shelves = std::max(2, static_cast<int>(h / 0.38f));
  for (int s = 0; s < shelves; ++s) {
    const float y = s * h / shelves;
    o.Box(c.m.wood, V3(0, y, 0), V3(0.86f, 0.03f, 0.34f));
    o.Box(Pick(c.rng, c.m.products), V3(U(c.rng, -0.15f, 0.15f), y + 0.03f, 0), V3(0.5f, 0.25f * c.hs, 0.24f));
  }
  return At(x, z, yaw, 0.9f, 0.36f);
}

Footprint AddFloorLamp(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kProp, "floor_lamp");
  o.Place(x, z, 0);
  o.Cylinder(c.m.dark_metal, V3(0, 0, 0), 0.15f, 0.03f, 10);
  o.Cylinder(c.m.dark_metal, V3(0, 0.03f, 0), 0.015f, 1.45f * c.hs, 6);
  o.Frustum(c.m.fabric[2], V3(0, 1.45f * c.hs, 0), 0.22f, 0.14f, 0.25f, 10);
  return At(x, z, 0, 0.44f, 0.44f);
}

Footprint AddDesk(PropContext& c, float x, float z, float yaw) { return AddTable(c, x, z, yaw, 1.2f, 0.6f, 0.75f); }

Footprint AddCabinet(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 1.0f, 2.0f) * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "cabinet");
  o.Place(x, z, yaw);
  o.Box(c.rng.Bernoulli(0.5) ? c.m.metal : c.m.wood, V3(0, 0, 0), V3(0.9f, h, 0.45f));
  return At(x, z, yaw, 0.9f, 0.45f);
}

Footprint AddLockers(PropContext& c, float x, float z, float yaw, float length) {
  const float h = 1.8f * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "lockers");
  o.Place(x, z, yaw);
  const uint32_t paint = Pick(c.rng, c.m.car_paint);
  const int doors = std::max(1, static_cast<int>(length / 0.4f));
  for (int d = 0; d < doors; ++d) {
    const float sx = -0.5f * length + (d + 0.5f) * length / doors;
    o.Box(paint, V3(sx, 0, 0), V3(length / doors - 0.01f, h, 0.45f));
  }
  return At(x, z, yaw, length, 0.45f);
}

Footprint AddShelfUnit(PropContext& c, float x, float z, float yaw, float length, float height, bool double_sided) {
  const float h = height * c.hs;
  const float depth = double_sided ? 1.0f : 0.5f;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "shelf");
  o.Place(x, z, yaw);
  o.Box(c.m.metal, V3(0, 0, double_sided ? 0.0f : -0.22f), V3(length, h, 0.05f));
  const int levels = std::max(2, static_cast<int>(h / 0.42f));
  const int bays = std::max(1, static_cast<int>(length / 0.9f));
  for (int side = 0; side < (double_sided ? 2 : 1); ++side) {
    const float sign = side == 0 ? 1.0f : -1.0f;
    const float zc = double_sided ? sign * 0.25f : 0.03f;
    for (int l = 0; l < levels; ++l) {
      const float y = 0.12f + l * (h - 0.15f) / levels;
      o.Box(c.m.metal, V3(0, y, zc), V3(length, 0.03f, 0.45f));
      for (int b = 0; b < bays; ++b) {
        const float bw = length / bays;
        const float fill = U(c.rng, 0.55f, 0.95f);
        const float ph = U(c.rng, 0.15f, 0.32f) * std::min(1.0f, c.hs);
        o.Box(Pick(c.rng, c.m.products), V3(-0.5f * length + (b + 0.5f) * bw, y + 0.03f, zc),
              V3(bw * fill, ph, U(c.rng, 0.25f, 0.40f)));
      }
    }
  }
  return At(x, z, yaw, length, depth);
}

Footprint AddEndCap(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 1.1f, 1.5f) * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "end_cap");
  o.Place(x, z, yaw);
  o.Box(c.m.metal, V3(0, 0, 0), V3(1.0f, 0.15f, 0.8f));
  for (int l = 0; l < 3; ++l)
    o.Box(Pick(c.rng, c.m.products), V3(0, 0.15f + l * (h - 0.15f) / 3, 0),
          V3(0.9f - 0.1f * l, (h - 0.15f) / 3 - 0.02f, 0.7f - 0.1f * l));
  return At(x, z, yaw, 1.0f, 0.8f);
}

Footprint AddCheckout(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "checkout");
  o.Place(x, z, yaw);
  o.Box(c.m.plastic[0], V3(0, 0, 0), V3(0.8f, 0.95f * c.hs, 2.2f));
  o.Box(c.m.dark_metal, V3(0, 0.95f * c.hs, 0.8f), V3(0.05f, 0.5f, 0.05f));
  o.Box(c.m.dark_metal, V3(0, 1.45f * c.hs, 0.8f), V3(0.3f, 0.25f, 0.04f));
  return At(x, z, yaw, 0.8f, 2.2f);
}

Footprint AddFreezer(PropContext& c, float x, float z, float yaw, float length, bool upright) {
  const float h = (upright ? 2.1f : 0.9f) * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, upright ? "fridge" : "freezer");
  o.Place(x, z, yaw);
  o.Box(c.m.plastic[0], V3(0, 0, 0), V3(length, h, upright ? 0.8f : 1.0f));
  const int doors = std::max(1, static_cast<int>(length / 0.75f));
  for (int d = 0; d < doors; ++d)
    o.Box(c.m.glass, V3(-0.5f * length + (d + 0.5f) * length / doors, upright ? 0.2f : h, upright ? 0.41f : 0.0f),
          V3(length / doors - 0.06f, upright ? h - 0.4f : 0.02f, upright ? 0.02f : 0.8f));
  return At(x, z, yaw, length, upright ? 0.85f : 1.0f);
}

Footprint AddPalletStack(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kProp, "pallet");
  o.Place(x, z, yaw);
  o.Box(c.m.wood, V3(0, 0, 0), V3(1.2f, 0.14f, 1.0f));
  const int layers = static_cast<int>(c.rng.UniformInt(1, 4));
  for (int l = 0; l < layers; ++l)
    o.Box(Pick(c.rng, c.m.products), V3(0, 0.14f + l * 0.3f * c.hs, 0), V3(1.15f, 0.29f * c.hs, 0.95f));
  return At(x, z, yaw, 1.2f, 1.0f);
}

Footprint AddDisplayTable(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "display_table");
  o.Place(x, z, yaw);
  o.Box(c.m.wood, V3(0, 0, 0), V3(1.6f, 0.8f * c.hs, 1.0f));
  for (int i = 0; i < 4; ++i)
    o.Box(Pick(c.rng, c.m.products), V3(-0.6f + 0.4f * i, 0.8f * c.hs, U(c.rng, -0.2f, 0.2f)),
          V3(0.3f, U(c.rng, 0.1f, 0.3f) * c.hs, 0.4f));
  return At(x, z, yaw, 1.6f, 1.0f);
}

Footprint AddClothesRack(PropContext& c, float x, float z, float yaw) {
  const float h = 1.5f * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "clothes_rack");
  o.Place(x, z, yaw);
  for (float sx : {-0.7f, 0.7f}) o.Box(c.m.metal, V3(sx, 0, 0), V3(0.03f, h, 0.03f));
  o.Box(c.m.metal, V3(0, h, 0), V3(1.45f, 0.03f, 0.03f));
  o.Box(Pick(c.rng, c.m.fabric), V3(0, 0.55f * c.hs, 0), V3(1.35f, 0.9f * c.hs, 0.45f));
  return At(x, z, yaw, 1.5f, 0.5f);
}

Footprint AddColumn(PropContext& c, float x, float z, float height, bool round) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "column");
  o.Place(x, z, 0);
  if (round)
    o.Cylinder(c.m.concrete, V3(0, 0, 0), 0.3f, height, 16);
  else
    o.Box(c.m.stone, V3(0, 0, 0), V3(0.6f, height, 0.6f));
  return At(x, z, 0, 0.6f, 0.6f);
}

Footprint AddPlanter(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "planter");
  o.Place(x, z, 0);
  const float s = U(c.rng, 0.9f, 1.4f);
  o.Box(c.m.concrete, V3(0, 0, 0), V3(s, 0.55f * c.hs, s));
  o.Ellipsoid(c.m.foliage, V3(0, 0.55f * c.hs + 0.5f * c.hs, 0), V3(0.45f * s, 0.6f * c.hs, 0.45f * s), 10, 6);
  return At(x, z, 0, s, s);
}

Footprint AddKiosk(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 2.2f, 2.8f) * c.hs;
  auto o = c.builder.NewObject(PartLabel::kObstacle, "kiosk");
  o.Place(x, z, yaw);
  const uint32_t paint = Pick(c.rng, c.m.car_paint);
  o.Box(paint, V3(0, 0, 0), V3(2.4f, 1.05f * c.hs, 1.8f));
  o.Box(Pick(c.rng, c.m.products), V3(0, 1.05f * c.hs, -0.6f), V3(2.2f, h - 1.05f * c.hs - 0.15f, 0.5f));
  for (float sx : {-1.15f, 1.15f}) o.Box(c.m.metal, V3(sx, 1.05f * c.hs, 0.85f), V3(0.06f, h - 1.05f * c.hs, 0.06f));
  o.Box(paint, V3(0, h - 0.15f, 0), V3(2.6f, 0.15f, 2.0f));
  return At(x, z, yaw, 2.6f, 2.0f);
}

Footprint AddTree(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "tree");
  o.Place(x, z, U(c.rng, 0.0f, 6.28f));
  const float trunk_r = U(c.rng, 0.12f, 0.3f);
  const float trunk_h = U(c.rng, 1.8f, 3.5f) * c.hs;
  const float crown = U(c.rng, 1.2f, 2.6f);
  o.Frustum(c.m.bark, V3(0, 0, 0), trunk_r, 0.7f * trunk_r, trunk_h + 0.4f * crown, 9);
  o.Ellipsoid(c.rng.Bernoulli(0.5) ? c.m.foliage : c.m.foliage_dark, V3(0, trunk_h + 0.8f * crown, 0),
              V3(crown, U(c.rng, 0.9f, 1.3f) * crown, crown * U(c.rng, 0.85f, 1.15f)), 12, 8);
  return At(x, z, 0, 2 * trunk_r, 2 * trunk_r);
}

Footprint AddBush(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "bush");
  o.Place(x, z, U(c.rng, 0.0f, 6.28f));
  const float r = U(c.rng, 0.4f, 1.1f);
  const float h = U(c.rng, 0.5f, 1.6f) * c.hs;
  o.Ellipsoid(c.m.hedge, V3(0, 0.5f * h, 0), V3(r, 0.5f * h, r * U(c.rng, 0.7f, 1.3f)), 10, 6);
  return At(x, z, 0, 2 * r, 2 * r);
}

Footprint AddHedge(PropContext& c, float x, float z, float yaw, float length, float height) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "hedge");
  o.Place(x, z, yaw);
  o.Box(c.m.hedge, V3(0, 0, 0), V3(length, height * c.hs, 0.8f));
  return At(x, z, yaw, length, 0.8f);
}

Footprint AddLowWall(PropContext& c, float x, float z, float yaw, float length, float height) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "low_wall");
  o.Place(x, z, yaw);
  o.Box(c.m.stone, V3(0, 0, 0), V3(length, height * c.hs, 0.35f));
  return At(x, z, yaw, length, 0.35f);
}

Footprint AddLampPost(PropContext& c, float x, float z) {
  const float h = U(c.rng, 3.8f, 5.0f);
  auto o = c.builder.NewObject(PartLabel::kProp, "lamp_post");
  o.Place(x, z, U(c.rng, 0.0f, 6.28f));
  o.Cylinder(c.m.dark_metal, V3(0, 0, 0), 0.09f, h, 8);
  o.Box(c.m.dark_metal, V3(0.25f, h, 0), V3(0.6f, 0.08f, 0.12f));
  o.Box(c.m.plastic[0], V3(0.45f, h - 0.12f, 0), V3(0.3f, 0.12f, 0.2f));
  return At(x, z, 0, 0.2f, 0.2f);
}

Footprint AddBollard(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kProp, "bollard");
  o.Place(x, z, 0);
  o.Cylinder(c.m.dark_metal, V3(0, 0, 0), 0.1f, 0.9f * c.hs, 10);
  return At(x, z, 0, 0.2f, 0.2f);
}

Footprint AddBin(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kProp, "bin");
  o.Place(x, z, 0);
  o.Cylinder(Pick(c.rng, c.m.plastic), V3(0, 0, 0), 0.28f, 0.9f * c.hs, 12);
  return At(x, z, 0, 0.56f, 0.56f);
}

Footprint AddSignPost(PropContext& c, float x, float z, float yaw) {
  const float h = U(c.rng, 2.2f, 3.0f);
  auto o = c.builder.NewObject(PartLabel::kProp, "sign");
  o.Place(x, z, yaw);
  o.Cylinder(c.m.metal, V3(0, 0, 0), 0.04f, h, 6);
  o.Box(Pick(c.rng, c.m.products), V3(0, h - 0.7f, 0.05f), V3(0.6f, 0.7f, 0.04f));
  return At(x, z, yaw, 0.6f, 0.15f);
}

Footprint AddBikeRack(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kProp, "bike_rack");
  o.Place(x, z, yaw);
  for (int i = 0; i < 4; ++i) {
    const float sx = -0.9f + 0.6f * i;
    for (float sz : {-0.3f, 0.3f}) o.Box(c.m.metal, V3(sx, 0, sz), V3(0.05f, 0.8f * c.hs, 0.05f));
    o.Box(c.m.metal, V3(sx, 0.75f * c.hs, 0), V3(0.05f, 0.05f, 0.65f));
  }
  return At(x, z, yaw, 2.0f, 0.7f);
}

Footprint AddSculpture(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "sculpture");
  o.Place(x, z, U(c.rng, 0.0f, 6.28f));
  o.Box(c.m.stone, V3(0, 0, 0), V3(1.6f, 0.6f, 1.6f));
  const float h = U(c.rng, 1.5f, 3.5f) * c.hs;
  o.Frustum(c.m.metal, V3(0, 0.6f, 0), 0.5f, 0.12f, h, 7);
  o.Box(c.m.metal, V3(0.2f, 0.6f + 0.6f * h, 0), V3(1.2f, 0.12f, 0.12f), 0.6f);
  return At(x, z, 0, 1.6f, 1.6f);
}

Footprint AddInfoPillar(PropContext& c, float x, float z) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "info_pillar");
  o.Place(x, z, U(c.rng, 0.0f, 6.28f));
  const float h = U(c.rng, 1.8f, 2.6f) * c.hs;
  o.Cylinder(c.m.dark_metal, V3(0, 0, 0), 0.5f, 0.15f, 14);
  o.Cylinder(Pick(c.rng, c.m.products), V3(0, 0.15f, 0), 0.45f, h - 0.3f, 14);
  o.Frustum(c.m.dark_metal, V3(0, h - 0.15f, 0), 0.55f, 0.2f, 0.25f, 14);
  return At(x, z, 0, 1.1f, 1.1f);
}

Footprint AddVehicle(PropContext& c, float x, float z, float yaw, VehicleKind kind) {
  // Local z is the vehicle's length. Cars have a glass cabin on the body; the others have windows in the body.
  struct Shape {
    float length, width, body, cabin, cabin_length;
    const char* name;
  };
  static constexpr Shape kShapes[] = {{4.3f, 1.8f, 0.75f, 0.6f, 2.3f, "car"},
                                      {5.2f, 2.0f, 1.6f, 0.0f, 0.0f, "van"},
                                      {7.5f, 2.4f, 2.7f, 0.0f, 0.0f, "truck"},
                                      {12.0f, 2.55f, 2.75f, 0.0f, 0.0f, "bus"}};
  const Shape& shape = kShapes[static_cast<int>(kind)];
  const float length = shape.length, width = shape.width, body = shape.body, cabin = shape.cabin;
  const float cabin_length = shape.cabin_length;
  const char* name = shape.name;
  auto o = c.builder.NewObject(PartLabel::kObstacle, name);
  o.Place(x, z, yaw);
  const uint32_t paint =
      kind == VehicleKind::kBus ? c.m.car_paint[c.rng.Bernoulli(0.5) ? 1 : 4] : Pick(c.rng, c.m.car_paint);
  const float wheel = kind == VehicleKind::kCar ? 0.32f : 0.45f;
  for (float sx : {-0.5f * width + 0.15f, 0.5f * width - 0.15f})
    for (float sz : {-0.5f * length + 0.9f, 0.5f * length - 0.9f})
      o.Box(c.m.tire, V3(sx, 0, sz), V3(0.22f, 2 * wheel, 2 * wheel));
  o.Box(paint, V3(0, wheel, 0), V3(width, body, length));
  if (cabin > 0.0f) {
    o.Box(c.m.glass, V3(0, wheel + body, -0.1f), V3(width - 0.15f, cabin, cabin_length));
  } else {
    o.Box(c.m.glass, V3(0, wheel + 0.45f * body, 0), V3(width + 0.02f, 0.35f * body, 0.85f * length));
  }
  return At(x, z, yaw, width, length);
}

Footprint AddBusShelter(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "bus_shelter");
  o.Place(x, z, yaw);
  const float w = 4.0f, d = 1.6f, h = 2.5f;
  o.Box(c.m.glass, V3(0, 0.1f, -0.5f * d), V3(w, 2.2f, 0.06f));
  for (float sx : {-0.5f * w, 0.5f * w}) o.Box(c.m.glass, V3(sx, 0.1f, -0.1f), V3(0.06f, 2.2f, 0.9f * d - 0.3f));
  for (float sx : {-0.5f * w, 0.5f * w})
    for (float sz : {-0.5f * d, 0.5f * d}) o.Box(c.m.dark_metal, V3(sx, 0, sz), V3(0.08f, h, 0.08f));
  o.Box(c.m.dark_metal, V3(0, h, 0), V3(w + 0.3f, 0.12f, d + 0.3f));
  o.Box(c.m.wood, V3(0, 0.42f, -0.5f * d + 0.3f), V3(2.2f, 0.06f, 0.4f));
  o.Box(c.m.products[1], V3(0.5f * w - 0.2f, 0.3f, 0.3f), V3(0.06f, 1.7f, 1.1f));
  return At(x, z, yaw, w + 0.3f, d + 0.3f);
}

Footprint AddVendingMachine(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "vending_machine");
  o.Place(x, z, yaw);
  o.Box(Pick(c.rng, c.m.car_paint), V3(0, 0, 0), V3(1.0f, 1.85f * c.hs, 0.8f));
  o.Box(Pick(c.rng, c.m.products), V3(-0.15f, 0.7f * c.hs, 0.41f), V3(0.6f, 0.95f * c.hs, 0.02f));
  return At(x, z, yaw, 1.0f, 0.85f);
}

Footprint AddPavilion(PropContext& c, float x, float z, float size) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "pavilion");
  o.Place(x, z, 0);
  const float h = 2.7f;
  for (float sx : {-0.5f * size, 0.5f * size})
    for (float sz : {-0.5f * size, 0.5f * size}) o.Cylinder(c.m.wood, V3(sx, 0, sz), 0.12f, h, 8);
  o.Box(c.m.dark_wood, V3(0, h, 0), V3(size + 0.8f, 0.2f, size + 0.8f));
  o.Frustum(c.m.dark_wood, V3(0, h + 0.2f, 0), 0.75f * (size + 0.8f), 0.1f, 1.2f, 4);
  return At(x, z, 0, size + 0.4f, size + 0.4f);
}

Footprint AddPlayFrame(PropContext& c, float x, float z, float yaw) {
  auto o = c.builder.NewObject(PartLabel::kObstacle, "play_frame");
  o.Place(x, z, yaw);
  const float h = U(c.rng, 2.0f, 3.0f) * c.hs;
  for (float sx : {-1.5f, 1.5f})
    for (float sz : {-0.8f, 0.8f}) o.Box(c.m.plastic[2], V3(sx, 0, sz), V3(0.12f, h, 0.12f));
  o.Box(c.m.wood, V3(0, 0.5f * h, 0), V3(3.1f, 0.1f, 1.7f));
  o.Box(c.m.plastic[1], V3(0, h, 0), V3(3.2f, 0.1f, 1.8f));
  o.Box(c.m.plastic[2], V3(2.2f, 0, 0), V3(1.4f, 0.5f * h, 0.6f), 0.0f);
  return At(x, z, yaw, 4.6f, 1.8f);
}

Footprint AddBuilding(PropContext& c, uint32_t facade, float x, float z, float yaw, float width, float depth,
                      float height) {
  auto o = c.builder.NewObject(PartLabel::kWall, "building");
  o.Place(x, z, yaw);
  o.Box(facade, V3(0, 0, 0), V3(width, height, depth));
  // A plinth and a cornice break the silhouette and give stereo an edge.
  o.Box(c.m.stone, V3(0, 0, 0), V3(width + 0.1f, 0.6f, depth + 0.1f));
  o.Box(c.m.concrete, V3(0, height, 0), V3(width + 0.3f, 0.4f, depth + 0.3f));
  return At(x, z, yaw, width + 0.3f, depth + 0.3f);
}

}  // namespace futureloc::scenes
