// Campus: buildings around a paved plaza, paths across lawns to their
// entrances, benches, trees, low walls and hedges. The gaps between buildings
// and the lane behind them are walkable space that the buildings hide.
#include <algorithm>
#include <vector>

#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GenerateCampus(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("campus", seed, Environment::kOutdoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float e = params.GetF("extent") * kit.common.size;
  const int buildings = params.GetInt("buildings");
  const float h = 0.5f * e;

  const uint32_t lawn = pal.Add("lawn", P::kGrass, {0.36f, 0.55f, 0.25f}, {0.22f, 0.38f, 0.15f}, 0.05f);
  const uint32_t paving = pal.Add("paving", P::kTiles, {0.70f, 0.66f, 0.60f}, {0.50f, 0.47f, 0.43f}, 0.5f);
  const uint32_t path = pal.Add("path", P::kConcrete, {0.68f, 0.67f, 0.64f}, {0.50f, 0.49f, 0.47f}, 0.3f);
  const uint32_t lane = pal.Add("lane", P::kAsphalt, {0.36f, 0.36f, 0.37f}, {0.22f, 0.22f, 0.23f}, 0.05f);
  const uint32_t facades[4] = {
      pal.Add("facade_brick", P::kBricks, {0.60f, 0.32f, 0.24f}, {0.78f, 0.75f, 0.70f}, 0.25f),
      pal.Add("facade_concrete", P::kConcrete, {0.72f, 0.71f, 0.68f}, {0.52f, 0.51f, 0.49f}, 0.8f),
      pal.Add("facade_panels", P::kTiles, {0.55f, 0.62f, 0.70f}, {0.30f, 0.34f, 0.40f}, 1.5f),
      pal.Add("facade_stone", P::kBricks, {0.80f, 0.74f, 0.62f}, {0.60f, 0.55f, 0.46f}, 0.5f)};

  GroundPainter ground(-h, -h, h, h, 1.0f, lawn);
  const float plaza_r = 0.16f * e;
  ground.PaintDisc({0, 0}, plaza_r, paving);
  // The lane around the site, behind the buildings.
  ground.PaintRect(-h, -h, h, -h + 4.0f, lane);
  ground.PaintRect(-h, h - 4.0f, h, h, lane);
  ground.PaintRect(-h, -h, -h + 4.0f, h, lane);
  ground.PaintRect(h - 4.0f, -h, h, h, lane);

  // Buildings on a ring between the plaza and the lane, facing the centre.
  std::vector<Eigen::Vector2f> entrances;
  for (int i = 0; i < buildings; ++i) {
    for (int attempt = 0; attempt < 40; ++attempt) {
      const int side = static_cast<int>((i + attempt) % 4);
      const float bw = kit.U(12.0f, 24.0f), bd = kit.U(9.0f, 16.0f), bh = kit.U(6.0f, 22.0f);
      const float along = kit.U(-h + 6.0f + 0.5f * bw, h - 6.0f - 0.5f * bw);
      const float inward = h - 6.0f - 0.5f * bd - kit.U(0.0f, 0.12f * e);
      // Side 0: north (z = +), facing -z; 1: east; 2: south; 3: west.
      const float yaw = side * 1.5707963f + 3.14159265f;
      Eigen::Vector2f center;
      if (side == 0)
        center = {along, inward};
      else if (side == 1)
        center = {inward, -along};
      else if (side == 2)
        center = {-along, -inward};
      else
        center = {-inward, along};
      Footprint f;
      f.center = center;
      f.half = {0.5f * bw, 0.5f * bd};
      f.yaw = yaw;
      if (!kit.placer.Free(f, 5.0f) || center.norm() - 0.5f * bd < plaza_r + 4.0f) continue;
      kit.placer.Occupy(AddBuilding(kit.ctx, facades[kit.rng.UniformInt(4)], center.x(), center.y(), yaw, bw, bd, bh));
      // The entrance faces the plaza: local +z of the building.
      const Eigen::Vector2f facing(std::sin(yaw), std::cos(yaw));
      const Eigen::Vector2f door = center + facing * (0.5f * bd + 1.2f) +
                                   Eigen::Vector2f(facing.y(), -facing.x()) * kit.U(-0.3f * bw, 0.3f * bw);
      entrances.push_back(door);
      b.AddPoi(PoiKind::kEntrance, door.x(), door.y());
      // Corners of the building are where paths disappear from view.
      for (float sx : {-1.0f, 1.0f}) {
        const Eigen::Vector2f side_dir(facing.y(), -facing.x());
        const Eigen::Vector2f corner = center + side_dir * sx * (0.5f * bw + 1.5f) + facing * (0.5f * bd + 1.5f);
        b.AddPoi(PoiKind::kCorner, corner.x(), corner.y());
        const Eigen::Vector2f behind = center + side_dir * sx * (0.5f * bw + 2.0f) - facing * (0.5f * bd);
        b.AddPoi(PoiKind::kBehindOccluder, behind.x(), behind.y());
      }
      break;
    }
  }
  // Paths from the plaza to every entrance and out to the lane on each side.
  std::vector<std::pair<Eigen::Vector2f, Eigen::Vector2f>> paths;
  for (const Eigen::Vector2f& door : entrances) paths.push_back({door.normalized() * (plaza_r - 1.0f), door});
  for (int k = 0; k < 4; ++k) {
    const float a = k * 1.5707963f + kit.U(-0.3f, 0.3f) + 0.785f;
    paths.push_back(
        {Eigen::Vector2f(std::cos(a), std::sin(a)) * plaza_r, Eigen::Vector2f(std::cos(a), std::sin(a)) * (1.5f * h)});
  }
  for (const auto& [p0, p1] : paths) {
    const float width = kit.U(2.5f, 4.0f);
    ground.PaintSegment(p0, p1, width, path);
    const Eigen::Vector2f d = (p1 - p0).normalized();
    const float len = (p1 - p0).norm();
    Footprint f;
    f.center = 0.5f * (p0 + p1);
    f.half = {0.5f * width - 0.2f, 0.5f * len};
    f.yaw = std::atan2(d.x(), d.y());
    kit.placer.Reserve(f);
  }
  kit.placer.Reserve(Footprint::AxisAligned(-0.5f * plaza_r, -0.5f * plaza_r, 0.5f * plaza_r, 0.5f * plaza_r));
  ground.Emit(b, "ground");

  // Plaza: a sculpture, benches around it, bollards, a kiosk.
  if (kit.rng.Bernoulli(0.8)) {
    const float a = kit.U(0.0f, 6.28f);
    AddSculpture(kit.ctx, 0.4f * plaza_r * std::cos(a), 0.4f * plaza_r * std::sin(a));
  }
  const auto on_material = [&](float x, float z, uint32_t m) { return ground.MaterialAt(x, z) == m; };
  const int benches = kit.Count(10);
  for (int i = 0; i < benches; ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 1.7f, 0.6f, 1.5f, false, [&](float x, float z, float) {
      const float yaw = std::atan2(-x, -z);  // face the plaza
      b.AddPoi(PoiKind::kSeat, x + 0.7f * std::sin(yaw), z + 0.7f * std::cos(yaw));
      return AddBench(kit.ctx, x, z, yaw);
    });
  const int trees = kit.Count(params.Get("trees"));
  for (int i = 0; i < trees; ++i) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const float x = kit.U(-h + 5, h - 5), z = kit.U(-h + 5, h - 5);
      if (!on_material(x, z, lawn)) continue;
      Footprint f;
      f.center = {x, z};
      f.half = {0.4f, 0.4f};
      if (!kit.placer.Free(f, 1.5f)) continue;
      kit.placer.Occupy(AddTree(kit.ctx, x, z));
      break;
    }
  }
  // Low walls and hedges edging lawns: occluders from 0.5 m to 1.5 m.
  const int edges = kit.Count(8);
  for (int i = 0; i < edges; ++i) {
    const float len = kit.U(4.0f, 12.0f);
    const bool hedge = kit.rng.Bernoulli(0.5);
    const float ht = hedge ? kit.U(0.9f, 1.6f) : kit.U(0.45f, 0.9f);
    kit.Scatter(-h + 6, -h + 6, h - 6, h - 6, len, 0.8f, 1.2f, true, [&](float x, float z, float yaw) {
      return hedge ? AddHedge(kit.ctx, x, z, yaw, len, ht) : AddLowWall(kit.ctx, x, z, yaw, len, ht);
    });
  }
  for (int i = 0; i < kit.Count(10); ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 0.3f, 0.3f, 2.0f, false,
                [&](float x, float z, float) { return AddLampPost(kit.ctx, x, z); });
  for (const Eigen::Vector2f& door : entrances) {
    if (!kit.rng.Bernoulli(0.5 * kit.common.density)) continue;
    kit.Scatter(door.x() - 6, door.y() - 6, door.x() + 6, door.y() + 6, 2.1f, 0.8f, 0.8f, true,
                [&](float x, float z, float yaw) { return AddBikeRack(kit.ctx, x, z, yaw); });
  }
  for (int i = 0; i < kit.Count(6); ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 0.6f, 0.6f, 1.5f, false, [&](float x, float z, float) {
      return kit.rng.Bernoulli(0.5) ? AddBin(kit.ctx, x, z) : AddSignPost(kit.ctx, x, z, kit.U(0, 6.28f));
    });
  // Shrub beds and advertising pillars: occluders at chest to head height.
  for (int i = 0; i < kit.Count(14); ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 2.0f, 2.0f, 0.8f, false,
                [&](float x, float z, float) { return AddBush(kit.ctx, x, z); });
  for (int i = 0; i < kit.Count(3); ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 1.2f, 1.2f, 2.0f, false, [&](float x, float z, float) {
      b.AddPoi(PoiKind::kBehindOccluder, x + 1.2f, z + 1.2f);
      return AddInfoPillar(kit.ctx, x, z);
    });
  if (kit.rng.Bernoulli(0.7))
    kit.Scatter(
        -plaza_r, -plaza_r, plaza_r, plaza_r, 2.7f, 2.1f, 2.0f, false,
        [&](float x, float z, float yaw) { return AddKiosk(kit.ctx, x, z, yaw); }, 20);
  return kit.Finish();
}

}  // namespace futureloc::scenes
