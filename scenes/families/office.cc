// Office or school: a main corridor with rooms on both sides behind narrow
// doorways, lockers along the walls, and cross corridors that end in exits.
// Doorways and junctions hide walkable space until the wearer is beside them.
#include <algorithm>
#include <vector>

#include "scenes/families/kit.h"

namespace futureloc::scenes {
namespace {

void FurnishRoom(FamilyKit& kit, float x0, float z0, float x1, float z1, float facing_yaw) {
  auto& c = kit.ctx;
  const int kind = static_cast<int>(kit.rng.UniformInt(3));
  const float w = x1 - x0, d = z1 - z0;
  if (kind == 0) {  // classroom: rows of desks facing the front
    const int cols = std::max(1, static_cast<int>((w - 2.0f) / 1.6f));
    const int rows = std::max(1, static_cast<int>((d - 3.0f) / 1.5f));
    for (int r = 0; r < rows; ++r)
      for (int col = 0; col < cols; ++col) {
        if (!kit.rng.Bernoulli(std::min(1.0, 0.75 * kit.common.density))) continue;
        const float x = x0 + 1.0f + (col + 0.5f) * (w - 2.0f) / cols;
        const float z = z0 + 1.5f + (r + 0.5f) * (d - 3.0f) / rows;
        Footprint f;
        f.center = {x, z};
        f.half = {0.6f, 0.6f};
        if (!kit.placer.Free(f, 0.2f)) continue;
        kit.placer.Occupy(AddDesk(kit.ctx, x, z, 0.0f));
        kit.placer.Occupy(AddChair(kit.ctx, x, z - 0.55f, 0.0f));
      }
  } else if (kind == 1) {  // office: desks at random, cabinets
    for (int i = 0; i < kit.Count(w * d / 8.0); ++i)
      kit.Scatter(x0 + 1.0f, z0 + 1.0f, x1 - 1.0f, z1 - 1.0f, 1.3f, 1.2f, 0.6f, false, [&](float x, float z, float) {
        const float yaw = kit.U(-0.3f, 0.3f) + facing_yaw;
        AddChair(c, x + 0.55f * std::sin(yaw + 3.14159f), z + 0.55f * std::cos(yaw + 3.14159f), yaw);
        return AddDesk(c, x, z, yaw);
      });
    for (int i = 0; i < kit.Count(2); ++i)
      kit.Scatter(x0 + 0.6f, z0 + 0.6f, x1 - 0.6f, z1 - 0.6f, 0.9f, 0.5f, 0.4f, false,
                  [&](float x, float z, float) { return AddCabinet(c, x, z, facing_yaw); });
  } else {  // meeting room
    const float tw = std::min(4.0f, w - 2.5f), td = std::min(1.4f, d - 2.5f);
    if (tw > 1.0f && td > 0.6f) {
      const float cx = 0.5f * (x0 + x1), cz = 0.5f * (z0 + z1);
      kit.placer.Occupy(AddTable(c, cx, cz, 0.0f, tw, td, 0.75f));
      // A float counter: the committed scenes are made from this exact sequence.
      // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter)
      for (float x = cx - 0.5f * tw + 0.4f; x < cx + 0.5f * tw - 0.2f; x += 0.8f)
        for (float sz : {-1.0f, 1.0f}) AddChair(c, x, cz + sz * (0.5f * td + 0.35f), sz > 0 ? 3.14159f : 0.0f);
    }
    AddBookshelf(c, x0 + 0.8f, z1 - 0.4f, 3.14159f);
  }
}

}  // namespace

Scene GenerateOffice(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("office", seed, Environment::kIndoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const int n = params.GetInt("rooms_per_side");
  const float cw = params.GetF("corridor_width");
  const float depth = params.GetF("room_depth") * s;
  const int crosses = params.GetInt("cross_corridors");
  const float height = 3.2f, wall_t = 0.2f;
  const float cross_len = depth + 6.0f;

  const uint32_t corridor_floor = pal.Add("terrazzo", P::kGravel, {0.72f, 0.70f, 0.66f}, {0.45f, 0.44f, 0.42f}, 0.05f);
  const uint32_t room_floors[2] = {
      pal.Add("linoleum", P::kTiles, {0.60f, 0.66f, 0.62f}, {0.42f, 0.48f, 0.44f}, 0.3f),
      pal.Add("office_carpet", P::kFabric, {0.40f, 0.42f, 0.48f}, {0.26f, 0.28f, 0.34f}, 0.06f)};
  const uint32_t wall = pal.Add("wall_paint", P::kConcrete, {0.88f, 0.85f, 0.76f}, {0.70f, 0.68f, 0.60f}, 0.4f);
  const uint32_t wall_low = pal.Add("wall_tiles", P::kTiles, {0.45f, 0.60f, 0.62f}, {0.80f, 0.82f, 0.80f}, 0.2f);
  const uint32_t ceiling = pal.Add("ceiling", P::kTiles, {0.92f, 0.92f, 0.90f}, {0.75f, 0.75f, 0.74f}, 0.6f);

  // Room slots along x, the same on both sides, with cross corridors between some.
  std::vector<float> widths;
  for (int i = 0; i < n; ++i) widths.push_back(kit.U(6.0f, 9.0f) * s);
  std::vector<bool> cross_after(n, false);
  for (int c = 0; c < crosses; ++c)
    for (int attempt = 0; attempt < 20; ++attempt) {
      const int at = static_cast<int>(kit.rng.UniformInt(0, std::max(0, n - 2)));
      if (!cross_after[at]) {
        cross_after[at] = true;
        break;
      }
    }
  float length = 2.0f;
  for (int i = 0; i < n; ++i) length += widths[i] + (cross_after[i] ? cw : 0.0f);
  const float ox = -0.5f * length;
  auto floor_obj = b.NewObject(PartLabel::kGround, "corridor_floor");
  floor_obj.HorizontalRect(corridor_floor, ox, -0.5f * cw, ox + length, 0.5f * cw, 0.0f);

  float x = ox + 1.0f;
  std::vector<std::pair<float, float>> wall_spans[2];  // free corridor wall spans for lockers
  for (int i = 0; i < n; ++i) {
    const float x0 = x, x1 = x + widths[i];
    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? 1.0f : -1.0f;
      const float zf = sign * 0.5f * cw, zb = sign * (0.5f * cw + depth);
      auto room_floor = b.NewObject(PartLabel::kGround, "room_floor");
      room_floor.HorizontalRect(room_floors[kit.rng.UniformInt(2)], x0, std::min(zf, zb), x1, std::max(zf, zb), 0.0f);
      const float door_w = kit.U(0.9f, 1.6f);
      const bool near_start = kit.rng.Bernoulli(0.5);
      const float door_at = near_start ? kit.U(0.6f + 0.5f * door_w, 2.0f + 0.5f * door_w)
                                       : widths[i] - kit.U(0.6f + 0.5f * door_w, 2.0f + 0.5f * door_w);
      std::vector<Opening> openings = {{door_at, door_w, 2.1f, 0.0f}};
      // A window onto the corridor in the part of the wall the door leaves free.
      const float free0 = near_start ? door_at + 0.5f * door_w + 0.6f : 0.6f;
      const float free1 = near_start ? widths[i] - 0.6f : door_at - 0.5f * door_w - 0.6f;
      if (free1 - free0 > 1.5f && kit.rng.Bernoulli(0.35)) {
        const float window_w = std::min(0.35f * widths[i], free1 - free0);
        openings.push_back({0.5f * (free0 + free1), window_w, 2.2f, 1.0f});
      }
      std::sort(openings.begin(), openings.end(),
                [](const Opening& a, const Opening& c) { return a.offset < c.offset; });
      auto walls = b.NewObject(PartLabel::kWall, "room_wall");
      AddWall(walls, kit.rng.Bernoulli(0.5) ? wall : wall_low, {x0, zf}, {x1, zf}, height, wall_t, openings);
      AddWall(walls, wall, {x0, zb}, {x1, zb}, height, wall_t);
      AddWall(walls, wall, {x0, zf}, {x0, zb}, height, wall_t);
      AddWall(walls, wall, {x1, zf}, {x1, zb}, height, wall_t);
      const float dx = x0 + door_at;
      b.AddPoi(PoiKind::kEntrance, dx, zf - sign * 0.8f);
      b.AddPoi(PoiKind::kRoom, kit.U(x0 + 1.2f, x1 - 1.2f), zf + sign * kit.U(1.5f, depth - 1.2f));
      kit.placer.Reserve(Footprint::AxisAligned(dx - 0.5f * door_w - 0.2f, zf - sign * 1.4f, dx + 0.5f * door_w + 0.2f,
                                                zf + sign * 1.6f));
      FurnishRoom(kit, x0 + 0.1f, std::min(zf, zb) + 0.1f, x1 - 0.1f, std::max(zf, zb) - 0.1f,
                  side == 0 ? 0.0f : 3.14159f);
      wall_spans[side].push_back({x0, x1});
    }
    x = x1;
    if (cross_after[i]) {
      const float cx0 = x, cx1 = x + cw;
      for (float sign : {1.0f, -1.0f}) {
        const float z_end = sign * (0.5f * cw + cross_len);
        auto cross_floor = b.NewObject(PartLabel::kGround, "cross_corridor_floor");
        cross_floor.HorizontalRect(corridor_floor, cx0, std::min(sign * 0.5f * cw, z_end), cx1,
                                   std::max(sign * 0.5f * cw, z_end), 0.0f);
        auto walls = b.NewObject(PartLabel::kWall, "cross_corridor_wall");
        AddWall(walls, wall, {cx0, sign * (0.5f * cw + depth)}, {cx0, z_end}, height, wall_t);
        AddWall(walls, wall, {cx1, sign * (0.5f * cw + depth)}, {cx1, z_end}, height, wall_t);
        AddWall(walls, wall, {cx0, z_end}, {cx1, z_end}, height, wall_t, {{0.5f * cw, 1.8f, 2.2f, 0.0f}});
        auto door = b.NewObject(PartLabel::kWall, "exit_door");
        door.Box(kit.props.glass, {0.5f * (cx0 + cx1), 0.0f, z_end}, {1.8f, 2.2f, 0.06f});
        b.AddPoi(PoiKind::kExit, 0.5f * (cx0 + cx1), z_end - sign * 1.0f);
        b.AddPoi(PoiKind::kCorner, 0.5f * (cx0 + cx1), sign * (0.5f * cw + 1.5f));
      }
      b.AddPoi(PoiKind::kCorner, 0.5f * (cx0 + cx1), 0.0f);
      kit.placer.Reserve(Footprint::AxisAligned(cx0 - 1.5f, -0.5f * cw, cx1 + 1.5f, 0.5f * cw));
      x = cx1;
    }
  }
  // Corridor ends: walls with exit doors.
  for (float ex : {ox, ox + length}) {
    auto end = b.NewObject(PartLabel::kWall, "corridor_end");
    AddWall(end, wall, {ex, -0.5f * cw - depth}, {ex, 0.5f * cw + depth}, height, wall_t,
            {{0.5f * cw + depth, std::min(1.8f, cw - 0.6f), 2.2f, 0.0f}});
    auto door = b.NewObject(PartLabel::kWall, "exit_door");
    door.Box(kit.props.glass, {ex, 0.0f, 0.0f}, {0.06f, 2.2f, std::min(1.8f, cw - 0.6f)});
    b.AddPoi(PoiKind::kExit, ex + (ex < 0 ? 1.0f : -1.0f), 0.0f);
  }
  for (float sign : {1.0f, -1.0f}) {
    auto w1 = b.NewObject(PartLabel::kWall, "end_wall");
    AddWall(w1, wall, {ox, sign * 0.5f * cw}, {ox + 1.0f, sign * 0.5f * cw}, height, wall_t);
    AddWall(w1, wall, {ox + length - 1.0f, sign * 0.5f * cw}, {ox + length, sign * 0.5f * cw}, height, wall_t);
  }
  // Lockers, benches, bins and fountains along the corridor walls, outside doorways.
  const int clutter = kit.Count(length / 3.5);
  for (int k = 0; k < clutter; ++k) {
    const int side = static_cast<int>(kit.rng.UniformInt(2));
    const float sign = side == 0 ? 1.0f : -1.0f;
    const int kind = static_cast<int>(kit.rng.UniformInt(4));
    const float along = kind == 0 ? kit.U(2.0f, 4.0f) : (kind == 1 ? 1.6f : 0.6f);
    const float deep = 0.5f;
    const float zc = sign * (0.5f * cw - 0.1f - 0.5f * deep - 0.05f);
    kit.Scatter(
        ox + 2.0f, zc, ox + length - 2.0f, zc, along, deep, 0.4f, false,
        [&](float px, float pz, float) {
          const float yaw = side == 0 ? 3.14159265f : 0.0f;
          if (kind == 0) return AddLockers(kit.ctx, px, pz, yaw + 0.0f, along);
          if (kind == 1) {
            b.AddPoi(PoiKind::kSeat, px, pz - sign * 0.8f);
            return AddBench(kit.ctx, px, pz, yaw);
          }
          if (kind == 2) return AddBin(kit.ctx, px, pz);
          return AddCabinet(kit.ctx, px, pz, yaw);
        },
        15);
  }
  kit.Ceiling(ceiling, ox, -0.5f * cw - cross_len - 0.2f, ox + length, 0.5f * cw + cross_len + 0.2f, height);
  return kit.Finish();
}

}  // namespace futureloc::scenes
