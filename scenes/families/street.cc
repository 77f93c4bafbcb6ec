// Downtown street: a road with sidewalks, continuous shop facades broken by
// alleys to a back lane, a cross street with crosswalks, parked vehicles along
// the curbs, and sidewalk furniture. Parked cars and kiosks hide the road and
// the sidewalk beyond; the alleys and the cross street hide whole streets.
#include <algorithm>
#include <vector>

#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GenerateStreet(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("street", seed, Environment::kOutdoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const float length = params.GetF("length") * s;
  const float rw = params.GetF("road_width");
  const float sw = params.GetF("sidewalk_width");
  const float bd = 12.0f, lane_w = 4.0f;
  const float half_z = 0.5f * rw + sw + bd + lane_w;
  const float hx = 0.5f * length;

  const uint32_t asphalt = pal.Add("asphalt", P::kAsphalt, {0.30f, 0.30f, 0.31f}, {0.18f, 0.18f, 0.19f}, 0.04f);
  const uint32_t sidewalk = pal.Add("sidewalk", P::kTiles, {0.70f, 0.68f, 0.64f}, {0.52f, 0.50f, 0.47f}, 0.5f);
  const uint32_t crossing = pal.Add("crosswalk", P::kStripes, {0.92f, 0.92f, 0.90f}, {0.28f, 0.28f, 0.29f}, 0.5f);
  const uint32_t back_lane = pal.Add("back_lane", P::kConcrete, {0.55f, 0.54f, 0.52f}, {0.38f, 0.37f, 0.36f}, 0.3f);
  const uint32_t facades[5] = {
      pal.Add("facade_brick", P::kBricks, {0.58f, 0.30f, 0.22f}, {0.75f, 0.72f, 0.68f}, 0.25f),
      pal.Add("facade_render", P::kConcrete, {0.86f, 0.80f, 0.66f}, {0.66f, 0.60f, 0.48f}, 0.6f),
      pal.Add("facade_glass", P::kTiles, {0.45f, 0.55f, 0.62f}, {0.20f, 0.24f, 0.28f}, 1.2f),
      pal.Add("facade_stone", P::kBricks, {0.76f, 0.72f, 0.64f}, {0.56f, 0.52f, 0.46f}, 0.45f),
      pal.Add("facade_dark", P::kTiles, {0.30f, 0.30f, 0.32f}, {0.55f, 0.50f, 0.40f}, 0.8f)};
  const uint32_t awning = pal.Add("awning", P::kStripes, {0.70f, 0.15f, 0.12f}, {0.92f, 0.90f, 0.86f}, 0.3f);

  const float cross_x = kit.U(-0.2f * length, 0.2f * length);
  const float cross_half = 0.5f * rw + sw;  // road plus sidewalks of the cross street
  GroundPainter ground(-hx, -half_z, hx, half_z, 0.5f, back_lane);
  ground.PaintRect(-hx, -0.5f * rw - sw, hx, 0.5f * rw + sw, sidewalk);
  ground.PaintRect(-hx, -0.5f * rw, hx, 0.5f * rw, asphalt);
  ground.PaintRect(cross_x - cross_half, -half_z, cross_x + cross_half, half_z, sidewalk);
  ground.PaintRect(cross_x - 0.5f * rw, -half_z, cross_x + 0.5f * rw, half_z, asphalt);
  ground.PaintRect(-hx, -0.5f * rw, hx, 0.5f * rw, asphalt);
  // Crosswalks across the main road on both sides of the junction and mid-block.
  std::vector<float> crosswalks = {cross_x - cross_half - 2.0f, cross_x + cross_half + 2.0f};
  if (length > 60.0f) crosswalks.push_back(cross_x > 0 ? -0.3f * length : 0.3f * length);
  for (float cx : crosswalks) ground.PaintRect(cx - 1.5f, -0.5f * rw, cx + 1.5f, 0.5f * rw, crossing);
  for (float cz : {-0.5f * rw - 1.5f, 0.5f * rw + 1.5f})
    ground.PaintRect(cross_x - 0.5f * rw, cz - 1.5f, cross_x + 0.5f * rw, cz + 1.5f, crossing);
  ground.Emit(b, "ground");
  for (float cx : crosswalks) {
    kit.placer.Reserve(Footprint::AxisAligned(cx - 2.2f, -0.5f * rw - sw, cx + 2.2f, 0.5f * rw + sw));
    b.AddPoi(PoiKind::kCorner, cx, 0.5f * rw + 1.0f);
    b.AddPoi(PoiKind::kCorner, cx, -0.5f * rw - 1.0f);
  }
  kit.placer.Reserve(Footprint::AxisAligned(cross_x - cross_half, -half_z, cross_x + cross_half, half_z));
  for (float sz : {-1.0f, 1.0f})
    for (float sx : {-1.0f, 1.0f})
      b.AddPoi(PoiKind::kCorner, cross_x + sx * (cross_half - 1.0f), sz * (0.5f * rw + sw - 1.0f));
  // A clear walking lane along the middle of each sidewalk.
  for (float sz : {-1.0f, 1.0f})
    kit.placer.Reserve(Footprint::AxisAligned(-hx, sz * (0.5f * rw + 0.5f * sw + 0.5f) - 0.6f, hx,
                                              sz * (0.5f * rw + 0.5f * sw + 0.5f) + 0.6f));

  // Facades: buildings from end to end on both sides, with alleys between some.
  for (int side = 0; side < 2; ++side) {
    const float sign = side == 0 ? 1.0f : -1.0f;
    const float zf = sign * (0.5f * rw + sw);
    for (int block = 0; block < 2; ++block) {
      float x = block == 0 ? -hx : cross_x + cross_half;
      const float x_end = block == 0 ? cross_x - cross_half : hx;
      while (x_end - x > 4.0f) {
        const float w = std::min(kit.U(6.0f, 18.0f), x_end - x);
        const float height = kit.U(8.0f, 30.0f);
        const float yaw = side == 0 ? 3.14159265f : 0.0f;  // facade faces the road
        const float d = kit.U(0.8f * bd, bd);
        AddBuilding(kit.ctx, facades[kit.rng.UniformInt(5)], x + 0.5f * w, zf + sign * 0.5f * d, yaw, w, d, height);
        const float door = x + kit.U(0.25f, 0.75f) * w;
        b.AddPoi(PoiKind::kShopDoor, door, zf - sign * 1.0f);
        if (kit.rng.Bernoulli(0.35)) {
          auto aw = b.NewObject(PartLabel::kProp, "awning");
          aw.Box(awning, {door, 2.6f, zf - sign * 0.7f}, {std::min(4.0f, w - 0.5f), 0.15f, 1.4f});
        }
        x += w;
        if (kit.rng.Bernoulli(0.3) && x_end - x > 12.0f) {  // an alley to the back lane
          const float aw = kit.U(3.0f, 5.0f);
          b.AddPoi(PoiKind::kCorner, x + 0.5f * aw, zf + sign * 1.0f);
          b.AddPoi(PoiKind::kBehindOccluder, x + 0.5f * aw, sign * (half_z - 2.0f));
          x += aw;
        }
      }
    }
  }
  // Parked vehicles along both curbs, leaving crosswalks and the junction clear.
  const int vehicles = kit.Count(params.Get("cars"));
  for (int v = 0; v < vehicles; ++v) {
    const float sign = kit.rng.Bernoulli(0.5) ? 1.0f : -1.0f;
    const double r = kit.rng.Uniform();
    const VehicleKind kind = r < 0.75 ? VehicleKind::kCar : (r < 0.93 ? VehicleKind::kVan : VehicleKind::kTruck);
    const float len = kind == VehicleKind::kCar ? 4.3f : (kind == VehicleKind::kVan ? 5.2f : 7.5f);
    const float z = sign * (0.5f * rw - 1.2f);
    kit.Scatter(-hx + 4, z, hx - 4, z, len, 2.4f, 0.6f, false, [&](float x, float zz, float) {
      b.AddPoi(PoiKind::kBehindOccluder, x, zz - sign * 2.0f);
      return AddVehicle(kit.ctx, x, zz, 1.5707963f, kind);
    });
  }
  // Sidewalk furniture in the strip next to the curb.
  const int furniture = kit.Count(length / 4.0);
  for (int f = 0; f < furniture; ++f) {
    const float sign = kit.rng.Bernoulli(0.5) ? 1.0f : -1.0f;
    const float z = sign * (0.5f * rw + 0.7f);
    const int kind = static_cast<int>(kit.rng.UniformInt(7));
    if (kind == 0) {
      kit.Scatter(-hx + 3, z, hx - 3, z, 0.6f, 0.6f, 0.5f, false,
                  [&](float x, float zz, float) { return AddTree(kit.ctx, x, zz); });
    } else if (kind == 1) {
      kit.Scatter(-hx + 3, z, hx - 3, z, 0.3f, 0.3f, 0.5f, false,
                  [&](float x, float zz, float) { return AddLampPost(kit.ctx, x, zz); });
    } else if (kind == 2) {
      kit.Scatter(-hx + 3, z, hx - 3, z, 0.6f, 0.3f, 0.8f, false,
                  [&](float x, float zz, float) { return AddSignPost(kit.ctx, x, zz, 1.5707963f); });
    } else if (kind == 3) {
      const float kz = sign * (0.5f * rw + 1.1f);
      kit.Scatter(-hx + 5, kz, hx - 5, kz, 2.6f, 2.0f, 1.0f, false,
                  [&](float x, float zz, float) { return AddKiosk(kit.ctx, x, zz, sign > 0 ? 3.14159265f : 0.0f); });
    } else if (kind == 4 && kit.rng.Bernoulli(0.3)) {
      const float pz = sign * (0.5f * rw + 1.0f);
      kit.Scatter(-hx + 4, pz, hx - 4, pz, 1.2f, 1.2f, 1.0f, false,
                  [&](float x, float zz, float) { return AddInfoPillar(kit.ctx, x, zz); });
    } else if (kind == 4) {
      kit.Scatter(-hx + 3, z, hx - 3, z, 0.6f, 0.6f, 0.6f, false,
                  [&](float x, float zz, float) { return AddBin(kit.ctx, x, zz); });
    } else if (kind == 5) {
      kit.Scatter(-hx + 3, z, hx - 3, z, 2.1f, 0.8f, 1.0f, false,
                  [&](float x, float zz, float) { return AddBikeRack(kit.ctx, x, zz, 1.5707963f); });
    } else {
      kit.Scatter(-hx + 3, z, hx - 3, z, 0.3f, 0.3f, 1.0f, false,
                  [&](float x, float zz, float) { return AddBollard(kit.ctx, x, zz); });
    }
  }
  // Cafe tables against some facades.
  for (int c = 0; c < kit.Count(3); ++c) {
    const float sign = kit.rng.Bernoulli(0.5) ? 1.0f : -1.0f;
    const float z = sign * (0.5f * rw + sw - 0.55f);
    kit.Scatter(-hx + 3, z, hx - 3, z, 1.6f, 1.0f, 0.6f, false, [&](float x, float zz, float) {
      auto fp = AddTable(kit.ctx, x, zz, 0.0f, 0.8f, 0.8f, 0.75f);
      AddChair(kit.ctx, x - 0.6f, zz, 1.5707963f);
      AddChair(kit.ctx, x + 0.6f, zz, -1.5707963f);
      b.AddPoi(PoiKind::kSeat, x, zz - sign * 0.9f);
      fp.half = {0.9f, 0.5f};
      return fp;
    });
  }
  return kit.Finish();
}

}  // namespace futureloc::scenes
