// Mall: a main corridor with shops on both sides. Shopfronts have open doors
// and display windows, so the space inside a shop is hidden until the wearer
// turns into it; side corridors branch off between shops and end in exits.
#include <algorithm>
#include <vector>

#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GenerateMall(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("mall", seed, Environment::kIndoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const int n = params.GetInt("shops_per_side");
  const float w = params.GetF("corridor_width") * s;
  const float depth = params.GetF("shop_depth") * s;
  const int side_corridors = params.GetInt("side_corridors");
  const float height = 4.5f;
  const float wall_t = 0.2f;
  const float side_w = 3.6f * s;
  const float side_len = depth + 8.0f * s;

  const uint32_t floor = pal.Add("floor_tiles", P::kTiles, {0.82f, 0.78f, 0.70f}, {0.55f, 0.52f, 0.48f}, 0.6f);
  const uint32_t plaster = pal.Add("plaster", P::kConcrete, {0.85f, 0.83f, 0.78f}, {0.68f, 0.66f, 0.62f}, 0.5f);
  const uint32_t ceiling = pal.Add("ceiling", P::kTiles, {0.92f, 0.92f, 0.90f}, {0.75f, 0.75f, 0.74f}, 0.6f);
  const uint32_t glass_door = kit.props.glass;
  const uint32_t fronts[4] = {
      pal.Add("front_brick", P::kBricks, {0.62f, 0.30f, 0.22f}, {0.80f, 0.78f, 0.72f}, 0.25f),
      pal.Add("front_wood", P::kPlanks, {0.55f, 0.38f, 0.22f}, {0.35f, 0.22f, 0.12f}, 0.2f),
      pal.Add("front_tiles", P::kTiles, {0.25f, 0.45f, 0.60f}, {0.85f, 0.85f, 0.85f}, 0.3f),
      pal.Add("front_stripes", P::kStripes, {0.85f, 0.75f, 0.30f}, {0.30f, 0.30f, 0.32f}, 0.35f)};
  const uint32_t shop_floors[3] = {
      pal.Add("shop_planks", P::kPlanks, {0.70f, 0.55f, 0.38f}, {0.50f, 0.36f, 0.22f}, 0.15f),
      pal.Add("shop_carpet", P::kFabric, {0.45f, 0.40f, 0.50f}, {0.30f, 0.26f, 0.34f}, 0.08f),
      pal.Add("shop_tiles", P::kTiles, {0.75f, 0.75f, 0.72f}, {0.40f, 0.42f, 0.44f}, 0.4f)};

  // Slots along each side: shops, with side corridors inserted between them.
  struct Slot {
    float x0, x1;
    bool corridor;
  };
  const float length = n * 7.5f * s + 8.0f;
  const float x_start = -0.5f * length + 3.0f, x_end = 0.5f * length - 3.0f;
  std::vector<int> corridor_side(2, 0);
  std::vector<std::vector<bool>> corridor_after(2, std::vector<bool>(n, false));
  for (int c = 0; c < side_corridors; ++c) {
    const int side = c % 2;
    // Between shops, never at the very ends.
    for (int attempt = 0; attempt < 20; ++attempt) {
      const int after = static_cast<int>(kit.rng.UniformInt(1, std::max(1, n - 2)));
      if (!corridor_after[side][after]) {
        corridor_after[side][after] = true;
        break;
      }
    }
  }
  for (int side = 0; side < 2; ++side) {
    const float sign = side == 0 ? 1.0f : -1.0f;
    const float z_front = sign * 0.5f * w;
    const float z_back = sign * (0.5f * w + depth);
    std::vector<Slot> slots;
    std::vector<float> weights;
    int corridors = 0;
    for (int i = 0; i < n; ++i) {
      weights.push_back(kit.U(0.7f, 1.3f));
      if (corridor_after[side][i]) ++corridors;
    }
    float total = 0.0f;
    for (float v : weights) total += v;
    const float shop_span = (x_end - x_start) - corridors * side_w;
    float cursor = x_start;
    for (int i = 0; i < n; ++i) {
      const float sw = shop_span * weights[i] / total;
      slots.push_back({cursor, cursor + sw, false});
      cursor += sw;
      if (corridor_after[side][i]) {
        slots.push_back({cursor, cursor + side_w, true});
        cursor += side_w;
      }
    }
    // Side walls at every slot boundary (and at both ends), out to the back.
    for (size_t k = 0; k <= slots.size(); ++k) {
      const float bx = k < slots.size() ? slots[k].x0 : slots.back().x1;
      auto wall = b.NewObject(PartLabel::kWall, "shop_wall");
      AddWall(wall, plaster, {bx, z_front}, {bx, z_back}, height, wall_t);
    }
    for (const Slot& slot : slots) {
      const float cx = 0.5f * (slot.x0 + slot.x1);
      if (slot.corridor) {
        const float z_end = sign * (0.5f * w + side_len);
        auto floor_obj = b.NewObject(PartLabel::kGround, "side_corridor_floor");
        floor_obj.HorizontalRect(floor, slot.x0, std::min(z_front, z_end), slot.x1, std::max(z_front, z_end), 0.0f);
        auto walls = b.NewObject(PartLabel::kWall, "side_corridor_wall");
        AddWall(walls, plaster, {slot.x0, z_back}, {slot.x0, z_end}, height, wall_t);
        AddWall(walls, plaster, {slot.x1, z_back}, {slot.x1, z_end}, height, wall_t);
        AddWall(walls, plaster, {slot.x0, z_end}, {slot.x1, z_end}, height, wall_t,
                {{0.5f * side_w, 1.8f, 2.2f, 0.0f}});
        auto door = b.NewObject(PartLabel::kWall, "exit_door");
        door.Box(glass_door, {cx, 0.0f, z_end}, {1.8f, 2.2f, 0.06f});
        b.AddPoi(PoiKind::kExit, cx, z_end - sign * 1.2f);
        b.AddPoi(PoiKind::kCorner, cx, z_front + sign * 2.0f);
        b.AddPoi(PoiKind::kCorner, cx, z_front - sign * 1.5f);
        kit.placer.Reserve(Footprint::AxisAligned(slot.x0 - 1.0f, z_front - sign * 3.0f, slot.x1 + 1.0f, z_front));
        continue;
      }
      // A shop: floor, a front wall with a door and maybe a window, a back wall.
      const float shop_w = slot.x1 - slot.x0;
      auto floor_obj = b.NewObject(PartLabel::kGround, "shop_floor");
      floor_obj.HorizontalRect(shop_floors[kit.rng.UniformInt(3)], slot.x0, std::min(z_front, z_back), slot.x1,
                               std::max(z_front, z_back), 0.0f);
      const float door_w = std::min(kit.U(1.8f, 4.0f), shop_w - 1.2f);
      const float door_at = kit.U(0.6f + 0.5f * door_w, shop_w - 0.6f - 0.5f * door_w);
      std::vector<Opening> openings = {{door_at, door_w, 2.7f, 0.0f}};
      const float left_room = door_at - 0.5f * door_w, right_room = shop_w - door_at - 0.5f * door_w;
      if (std::max(left_room, right_room) > 2.4f && kit.rng.Bernoulli(0.7)) {
        const bool left = left_room > right_room;
        const float ww = std::min(kit.U(1.5f, 3.5f), std::max(left_room, right_room) - 0.8f);
        const float at = left ? 0.5f * left_room : shop_w - 0.5f * right_room;
        openings.push_back({at, ww, 2.8f, kit.U(0.5f, 0.9f)});
      }
      auto front = b.NewObject(PartLabel::kWall, "shopfront");
      AddWall(front, fronts[kit.rng.UniformInt(4)], {slot.x0, z_front}, {slot.x1, z_front}, height, wall_t, openings);
      auto back = b.NewObject(PartLabel::kWall, "shop_back_wall");
      AddWall(back, plaster, {slot.x0, z_back}, {slot.x1, z_back}, height, wall_t);
      const float door_x = slot.x0 + door_at;
      b.AddPoi(PoiKind::kShopDoor, door_x, z_front - sign * 1.0f);
      // Keep the doorway and the lane in front of the shopfront free.
      kit.placer.Reserve(Footprint::AxisAligned(door_x - 0.5f * door_w - 0.3f, z_front - sign * 2.5f,
                                                door_x + 0.5f * door_w + 0.3f, z_front + sign * 2.2f));
      // Shop contents: shelves along the back wall, racks and tables inside.
      const float inner0 = std::min(z_front, z_back) + 0.5f, inner1 = std::max(z_front, z_back) - 0.5f;
      const int back_shelves = std::max(1, static_cast<int>((shop_w - 1.0f) / 2.2f));
      for (int k = 0; k < back_shelves; ++k) {
        const float sx = slot.x0 + 0.6f + (k + 0.5f) * (shop_w - 1.2f) / back_shelves;
        const float sz = z_back - sign * 0.45f;
        Footprint f;
        f.center = {sx, sz};
        f.half = {0.5f * (shop_w - 1.4f) / back_shelves, 0.25f};
        if (kit.placer.Free(f, 0.0f))
          kit.placer.Occupy(AddShelfUnit(kit.ctx, sx, sz, side == 0 ? 3.14159265f : 0.0f,
                                         (shop_w - 1.4f) / back_shelves, kit.U(1.6f, 2.3f), false));
      }
      const int items = kit.Count(shop_w * depth / 14.0);
      for (int k = 0; k < items; ++k) {
        const int kind = static_cast<int>(kit.rng.UniformInt(3));
        kit.Scatter(slot.x0 + 1.2f, inner0 + 0.5f, slot.x1 - 1.2f, inner1 - 0.5f, 1.7f, 1.1f, 0.9f, true,
                    [&](float x, float z, float yaw) {
                      if (kind == 0) return AddDisplayTable(kit.ctx, x, z, yaw);
                      if (kind == 1) return AddClothesRack(kit.ctx, x, z, yaw);
                      return AddShelfUnit(kit.ctx, x, z, yaw, 1.6f, kit.U(1.2f, 2.0f), true);
                    });
      }
      // Somewhere inside to walk to, away from the door.
      b.AddPoi(PoiKind::kShopInterior, kit.U(slot.x0 + 1.0f, slot.x1 - 1.0f),
               z_front + sign * kit.U(2.0f, depth - 1.5f));
    }
  }

  // The main corridor: floor, end walls with glass entrance doors, columns, clutter.
  auto corridor_floor = b.NewObject(PartLabel::kGround, "corridor_floor");
  corridor_floor.HorizontalRect(floor, -0.5f * length, -0.5f * w, 0.5f * length, 0.5f * w, 0.0f);
  for (float ex : {-0.5f * length, 0.5f * length}) {
    auto end = b.NewObject(PartLabel::kWall, "entrance_wall");
    AddWall(end, plaster, {ex, -0.5f * w - depth}, {ex, 0.5f * w + depth}, height, wall_t,
            {{0.5f * w + depth, std::min(4.0f, w - 1.0f), 3.0f, 0.0f}});
    auto door = b.NewObject(PartLabel::kWall, "entrance_door");
    door.Box(glass_door, {ex, 0.0f, 0.0f}, {0.06f, 3.0f, std::min(4.0f, w - 1.0f)});
    b.AddPoi(ex < 0 ? PoiKind::kEntrance : PoiKind::kExit, ex - (ex < 0 ? -1.5f : 1.5f), 0.0f);
  }
  // Fill the corners between the shops' end walls and the entrance walls.
  for (float sign : {1.0f, -1.0f}) {
    auto wall = b.NewObject(PartLabel::kWall, "corner_wall");
    AddWall(wall, plaster, {-0.5f * length, sign * (0.5f * w + depth)}, {x_start, sign * (0.5f * w + depth)}, height,
            wall_t);
    AddWall(wall, plaster, {x_end, sign * (0.5f * w + depth)}, {0.5f * length, sign * (0.5f * w + depth)}, height,
            wall_t);
    AddWall(wall, plaster, {-0.5f * length, sign * 0.5f * w}, {x_start, sign * 0.5f * w}, height, wall_t);
    AddWall(wall, plaster, {x_end, sign * 0.5f * w}, {0.5f * length, sign * 0.5f * w}, height, wall_t);
  }
  // Lanes along both shopfronts stay free.
  kit.placer.Reserve(Footprint::AxisAligned(-0.5f * length, 0.5f * w - 1.4f, 0.5f * length, 0.5f * w));
  kit.placer.Reserve(Footprint::AxisAligned(-0.5f * length, -0.5f * w, 0.5f * length, -0.5f * w + 1.4f));
  kit.placer.Reserve(Footprint::AxisAligned(-0.5f * length, -2.0f, -0.5f * length + 3.0f, 2.0f));
  kit.placer.Reserve(Footprint::AxisAligned(0.5f * length - 3.0f, -2.0f, 0.5f * length, 2.0f));
  if (w >= 7.0f) {
    const float spacing = kit.U(8.0f, 12.0f);
    const bool round = kit.rng.Bernoulli(0.5);
    // A float counter: the committed scenes, goldens and metrics are made from this exact sequence.
    // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter)
    for (float x = -0.5f * length + 0.5f * spacing; x < 0.5f * length - 2.0f; x += spacing)
      for (float zc : {0.5f * w - 2.2f, -0.5f * w + 2.2f}) {
        Footprint f;
        f.center = {x, zc};
        f.half = {0.3f, 0.3f};
        if (kit.placer.Free(f, 0.3f)) kit.placer.Occupy(AddColumn(kit.ctx, x, zc, height, round));
      }
  }
  const int clutter = kit.Count(length / 6.0);
  const float cz = std::max(0.5f, 0.5f * w - 2.8f);
  for (int k = 0; k < clutter; ++k) {
    const int kind = static_cast<int>(kit.rng.UniformInt(5));
    if (kind == 0) {
      kit.Scatter(
          -0.5f * length + 4, -cz, 0.5f * length - 4, cz, 2.6f, 2.0f, 1.6f, false,
          [&](float x, float z, float) { return AddKiosk(kit.ctx, x, z, kit.rng.Bernoulli(0.5) ? 0.0f : 3.14159f); });
    } else if (kind == 1 || kind == 2) {
      kit.Scatter(-0.5f * length + 4, -cz, 0.5f * length - 4, cz, 1.6f, 0.5f, 1.2f, false,
                  [&](float x, float z, float) {
                    const float yaw = kit.rng.Bernoulli(0.5) ? 0.0f : 3.14159265f;
                    b.AddPoi(PoiKind::kSeat, x + 0.7f * std::sin(yaw), z + 0.7f * std::cos(yaw));
                    return AddBench(kit.ctx, x, z, yaw);
                  });
    } else if (kind == 3) {
      kit.Scatter(-0.5f * length + 4, -cz, 0.5f * length - 4, cz, 1.4f, 1.4f, 1.2f, false,
                  [&](float x, float z, float) { return AddPlanter(kit.ctx, x, z); });
    } else {
      kit.Scatter(-0.5f * length + 4, -cz, 0.5f * length - 4, cz, 0.6f, 0.6f, 1.2f, false,
                  [&](float x, float z, float) {
                    return kit.rng.Bernoulli(0.5) ? AddSignPost(kit.ctx, x, z, 0.0f) : AddBin(kit.ctx, x, z);
                  });
    }
  }
  const float z_extent = 0.5f * w + side_len + 0.2f;
  kit.Ceiling(ceiling, -0.5f * length - 0.2f, -z_extent, 0.5f * length + 0.2f, z_extent, height);
  return kit.Finish();
}

}  // namespace futureloc::scenes
