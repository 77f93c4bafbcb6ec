// Bus stop: a street with a bus parked at a shelter on a wide sidewalk,
// vending and ticket machines, a building front with entrances, and a parking
// lot across the road. The bus and the machines hide the sidewalk behind them.
#include <algorithm>
#include <vector>

#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GenerateBusStop(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("busstop", seed, Environment::kOutdoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const float length = params.GetF("length") * s;
  const int shelters = params.GetInt("shelters");
  const float hx = 0.5f * length;
  const float rw = 8.0f, wide = 7.0f, narrow = 3.0f, lot = 18.0f, plaza = 8.0f;
  const float z_max = 0.5f * rw + wide + plaza;   // building front at this z
  const float z_min = -0.5f * rw - narrow - lot;  // far edge of the lot

  const uint32_t asphalt = pal.Add("asphalt", P::kAsphalt, {0.32f, 0.32f, 0.33f}, {0.18f, 0.18f, 0.19f}, 0.04f);
  const uint32_t sidewalk = pal.Add("sidewalk", P::kTiles, {0.72f, 0.70f, 0.66f}, {0.52f, 0.50f, 0.47f}, 0.45f);
  const uint32_t plaza_m = pal.Add("plaza", P::kBricks, {0.60f, 0.45f, 0.38f}, {0.42f, 0.32f, 0.28f}, 0.22f);
  const uint32_t lot_m = pal.Add("parking", P::kStripes, {0.36f, 0.36f, 0.37f}, {0.80f, 0.80f, 0.78f}, 1.2f);
  const uint32_t bay = pal.Add("bus_bay", P::kConcrete, {0.46f, 0.42f, 0.40f}, {0.30f, 0.28f, 0.27f}, 0.2f);
  const uint32_t facade = pal.Add("facade", P::kTiles, {0.62f, 0.66f, 0.70f}, {0.32f, 0.35f, 0.40f}, 1.1f);

  GroundPainter ground(-hx, z_min, hx, z_max, 0.5f, asphalt);
  ground.PaintRect(-hx, 0.5f * rw, hx, 0.5f * rw + wide, sidewalk);
  ground.PaintRect(-hx, 0.5f * rw + wide, hx, z_max, plaza_m);
  ground.PaintRect(-hx, -0.5f * rw - narrow, hx, -0.5f * rw, sidewalk);
  ground.PaintRect(-hx, z_min, hx, -0.5f * rw - narrow, lot_m);
  const float bus_x = kit.U(-0.2f * length, 0.2f * length);
  ground.PaintRect(bus_x - 8.0f, 0.5f * rw - 3.2f, bus_x + 8.0f, 0.5f * rw, bay);
  ground.Emit(b, "ground");

  // Keep a lane along the wide sidewalk and the plaza free.
  kit.placer.Reserve(Footprint::AxisAligned(-hx, 0.5f * rw + 3.3f, hx, 0.5f * rw + 4.6f));
  // The building: a long facade with entrances, set at the back of the plaza.
  const float building_d = 12.0f;
  AddBuilding(kit.ctx, facade, 0.0f, z_max + 0.5f * building_d, 3.14159265f, length - 6.0f, building_d,
              kit.U(8.0f, 16.0f));
  for (int d = 0; d < 3; ++d) {
    const float x = (d - 1) * 0.3f * length + kit.U(-3.0f, 3.0f);
    b.AddPoi(PoiKind::kEntrance, x, z_max - 1.0f);
    kit.placer.Reserve(Footprint::AxisAligned(x - 1.5f, z_max - 3.0f, x + 1.5f, z_max));
  }
  // The bus at the stop and its shelters.
  const float bus_z = 0.5f * rw - 1.6f;
  kit.placer.Occupy(AddVehicle(kit.ctx, bus_x, bus_z, 1.5707963f, VehicleKind::kBus));
  b.AddPoi(PoiKind::kBusStop, bus_x + 4.0f, 0.5f * rw + 0.8f);
  b.AddPoi(PoiKind::kBehindOccluder, bus_x, 0.5f * rw - 4.0f);
  for (int i = 0; i < shelters; ++i) {
    const float x = bus_x + (i - 0.5f * (shelters - 1)) * 6.0f;
    const float z = 0.5f * rw + 2.0f;
    // The shelter's open side faces the road (-z), its back wall the building.
    kit.placer.Occupy(AddBusShelter(kit.ctx, x, z, 3.14159265f));
    b.AddPoi(PoiKind::kSeat, x, z - 0.2f);
    b.AddPoi(PoiKind::kBusStop, x + 1.0f, z - 1.4f);
    b.AddPoi(PoiKind::kBehindOccluder, x, z + 1.8f);
  }
  // Machines and street furniture on the wide sidewalk and the plaza.
  for (int i = 0; i < 2 + kit.Count(1.5); ++i)
    kit.Scatter(-hx + 4, 0.5f * rw + wide + 0.6f, hx - 4, z_max - 1.5f, 1.1f, 0.9f, 0.8f, false,
                [&](float x, float z, float) {
                  b.AddPoi(PoiKind::kDisplay, x, z - 1.0f);
                  b.AddPoi(PoiKind::kBehindOccluder, x + 1.2f, z + 0.9f);
                  return AddVendingMachine(kit.ctx, x, z, 3.14159265f);
                });
  const int furniture = kit.Count(length / 5.0);
  for (int f = 0; f < furniture; ++f) {
    const int kind = static_cast<int>(kit.rng.UniformInt(6));
    const float z0 = 0.5f * rw + 0.4f, z1 = kind >= 4 ? z_max - 1.5f : 0.5f * rw + 1.0f;
    kit.Scatter(-hx + 2, z0, hx - 2, z1, 0.6f, 0.6f, 2.0f, false, [&](float x, float z, float) {
      switch (kind) {
        case 0:
          return AddSignPost(kit.ctx, x, z, 0.0f);
        case 1:
          return AddLampPost(kit.ctx, x, z);
        case 2:
          return AddBin(kit.ctx, x, z);
        case 3:
          return AddBollard(kit.ctx, x, z);
        case 4:
          return AddTree(kit.ctx, x, z);
        default: {
          b.AddPoi(PoiKind::kSeat, x, z - 0.7f);
          return AddBench(kit.ctx, x, z, 0.0f);
        }
      }
    });
  }
  for (int i = 0; i < kit.Count(3); ++i)
    kit.Scatter(-hx + 4, 0.5f * rw + wide, hx - 4, z_max - 2.0f, 1.4f, 1.4f, 1.5f, false,
                [&](float x, float z, float) { return AddPlanter(kit.ctx, x, z); });
  // Bollards and bins along the curb; an advertising pillar on the plaza.
  for (int i = 0; i < kit.Count(8); ++i)
    kit.Scatter(-hx + 2, 0.5f * rw + 0.3f, hx - 2, 0.5f * rw + 0.3f, 0.3f, 0.3f, 1.2f, false,
                [&](float x, float z, float) {
                  return kit.rng.Bernoulli(0.6) ? AddBollard(kit.ctx, x, z) : AddBin(kit.ctx, x, z);
                });
  for (int i = 0; i < kit.Count(1.5); ++i)
    kit.Scatter(-hx + 4, 0.5f * rw + wide, hx - 4, z_max - 2.0f, 1.2f, 1.2f, 2.0f, false, [&](float x, float z, float) {
      b.AddPoi(PoiKind::kBehindOccluder, x, z + 1.3f);
      return AddInfoPillar(kit.ctx, x, z);
    });
  // Parked vehicles: along the near curb, and in rows in the lot.
  const int vehicles = kit.Count(params.Get("vehicles"));
  for (int v = 0; v < vehicles; ++v) {
    const bool in_lot = kit.rng.Bernoulli(0.65);
    const VehicleKind kind = kit.rng.Bernoulli(0.8) ? VehicleKind::kCar : VehicleKind::kVan;
    if (in_lot) {
      // Nose-in rows facing each other across a lot aisle.
      const int row = static_cast<int>(kit.rng.UniformInt(2));
      const float z = row == 0 ? z_min + 3.0f : -0.5f * rw - narrow - 3.5f;
      kit.Scatter(-hx + 3, z, hx - 3, z, 2.6f, 5.4f, 0.3f, false, [&](float x, float zz, float) {
        b.AddPoi(PoiKind::kBehindOccluder, x + 1.8f, zz);
        return AddVehicle(kit.ctx, x, zz, row == 0 ? 0.0f : 3.14159265f, kind);
      });
    } else {
      const float z = -0.5f * rw + 1.2f;
      kit.Scatter(-hx + 3, z, hx - 3, z, 5.4f, 2.4f, 0.8f, false,
                  [&](float x, float zz, float) { return AddVehicle(kit.ctx, x, zz, 1.5707963f, kind); });
    }
  }
  for (int i = 0; i < kit.Count(5); ++i)
    kit.Scatter(-hx + 3, -0.5f * rw - narrow + 0.4f, hx - 3, -0.5f * rw - 0.4f, 0.4f, 0.4f, 3.0f, false,
                [&](float x, float z, float) {
                  return kit.rng.Bernoulli(0.5) ? AddLampPost(kit.ctx, x, z) : AddTree(kit.ctx, x, z);
                });
  b.AddPoi(PoiKind::kExit, -hx + 2.0f, 0.5f * rw + 3.9f);
  b.AddPoi(PoiKind::kExit, hx - 2.0f, 0.5f * rw + 3.9f);
  b.AddPoi(PoiKind::kCorner, -hx + 2.0f, z_min + 8.0f);
  b.AddPoi(PoiKind::kCorner, hx - 2.0f, z_min + 8.0f);
  return kit.Finish();
}

}  // namespace futureloc::scenes
