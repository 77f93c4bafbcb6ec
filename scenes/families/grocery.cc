// Grocery: rows of double-sided shelves split by a cross aisle, end caps,
// checkouts at the front, fridges along the back and pallets left in aisles.
// Tall shelves hide the parallel aisles; the aisle ends are the destinations.
#include <algorithm>

#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GenerateGrocery(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("grocery", seed, Environment::kIndoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const int rows = params.GetInt("aisles");
  const float aisle_len = params.GetF("aisle_length") * s;
  const float aisle_w = params.GetF("aisle_width");
  const float shelf_h = params.GetF("shelf_height");
  const float height = 5.0f, wall_t = 0.25f;
  const float margin = 3.0f;
  const float shelf_d = 1.0f;

  const uint32_t floor = pal.Add("floor_vinyl", P::kTiles, {0.80f, 0.80f, 0.76f}, {0.60f, 0.62f, 0.60f}, 0.45f);
  const uint32_t wall = pal.Add("wall", P::kBricks, {0.82f, 0.80f, 0.74f}, {0.64f, 0.62f, 0.58f}, 0.3f);
  const uint32_t ceiling = pal.Add("ceiling", P::kTiles, {0.90f, 0.90f, 0.88f}, {0.72f, 0.72f, 0.70f}, 0.6f);

  // z from the front wall (0) to the back; x from the left wall (0).
  const float front_zone = 7.0f, front_aisle = 2.6f, cross_aisle = 2.6f, back_aisle = 3.2f, fridge_d = 0.9f;
  const bool split = aisle_len > 10.0f;
  const float block_len = split ? 0.5f * (aisle_len - cross_aisle) : aisle_len;
  const float width = 2 * margin + rows * shelf_d + (rows + 1) * aisle_w;
  const float depth = front_zone + front_aisle + aisle_len + back_aisle + fridge_d;
  const float ox = -0.5f * width, oz = -0.5f * depth;  // centre the store on the origin

  auto floor_obj = b.NewObject(PartLabel::kGround, "floor");
  floor_obj.HorizontalRect(floor, ox, oz, ox + width, oz + depth, 0.0f);
  auto walls = b.NewObject(PartLabel::kWall, "walls");
  const float door_a = 0.25f * width, door_b = 0.75f * width;
  AddWall(walls, wall, {ox, oz}, {ox + width, oz}, height, wall_t,
          {{door_a, 3.0f, 2.6f, 0.0f}, {door_b, 3.0f, 2.6f, 0.0f}});
  AddWall(walls, wall, {ox + width, oz}, {ox + width, oz + depth}, height, wall_t);
  AddWall(walls, wall, {ox + width, oz + depth}, {ox, oz + depth}, height, wall_t);
  AddWall(walls, wall, {ox, oz + depth}, {ox, oz}, height, wall_t);
  for (float dx : {door_a, door_b}) {
    auto door = b.NewObject(PartLabel::kWall, "glass_door");
    door.Box(kit.props.glass, {ox + dx, 0.0f, oz}, {3.0f, 2.6f, 0.06f});
  }
  b.AddPoi(PoiKind::kEntrance, ox + door_a, oz + 1.5f);
  b.AddPoi(PoiKind::kExit, ox + door_b, oz + 1.5f);
  kit.placer.Reserve(Footprint::AxisAligned(ox + door_a - 2.0f, oz, ox + door_a + 2.0f, oz + 3.0f));
  kit.placer.Reserve(Footprint::AxisAligned(ox + door_b - 2.0f, oz, ox + door_b + 2.0f, oz + 3.0f));

  // Produce tables take the place of the first two shelf rows when there are enough rows.
  const int produce_rows = rows >= 6 ? 2 : 0;
  const float z_blocks = oz + front_zone + front_aisle;
  for (int r = 0; r < rows; ++r) {
    const float x = ox + margin + aisle_w + 0.5f * shelf_d + r * (shelf_d + aisle_w);
    for (int k = 0; k < (split ? 2 : 1); ++k) {
      const float z0 = z_blocks + k * (block_len + cross_aisle);
      const float zc = z0 + 0.5f * block_len;
      if (r < produce_rows) continue;
      kit.placer.Occupy(AddShelfUnit(kit.ctx, x, zc, -1.5707963f, block_len - 2.0f, shelf_h * kit.U(0.9f, 1.1f), true));
      // End caps at both ends of the block.
      kit.placer.Occupy(AddEndCap(kit.ctx, x, z0 + 0.45f, 0.0f));
      kit.placer.Occupy(AddEndCap(kit.ctx, x, z0 + block_len - 0.45f, 3.14159265f));
    }
  }
  // Aisle ends (in the front, cross and back aisles) and block corners.
  for (int a = 0; a <= rows; ++a) {
    const float x = ox + margin + 0.5f * aisle_w + a * (shelf_d + aisle_w);
    b.AddPoi(PoiKind::kAisleEnd, x, z_blocks - 1.2f);
    b.AddPoi(PoiKind::kAisleEnd, x, z_blocks + aisle_len + 1.4f);
    if (split) b.AddPoi(PoiKind::kCorner, x, z_blocks + block_len + 0.5f * cross_aisle);
    // Keep a walking line down each aisle.
    kit.placer.Reserve(
        Footprint::AxisAligned(x - 0.45f, z_blocks - front_aisle, x + 0.45f, z_blocks + aisle_len + back_aisle));
  }
  if (produce_rows > 0) {
    const float x0 = ox + margin + 0.5f, x1 = ox + margin + produce_rows * (shelf_d + aisle_w) + aisle_w - 0.5f;
    const int tables = kit.Count((x1 - x0) * aisle_len / 9.0);
    for (int t = 0; t < tables; ++t)
      kit.Scatter(x0 + 1.0f, z_blocks + 1.0f, x1 - 1.0f, z_blocks + aisle_len - 1.0f, 1.7f, 1.1f, 1.0f, true,
                  [&](float x, float z, float yaw) {
                    b.AddPoi(PoiKind::kDisplay, x + 1.2f * std::cos(yaw), z - 1.2f * std::sin(yaw));
                    return AddDisplayTable(kit.ctx, x, z, yaw);
                  });
  }
  // Fridges along the back wall and part of the right wall.
  for (float x = ox + 1.0f; x + 3.0f < ox + width - 1.0f; x += 3.2f)
    kit.placer.Occupy(AddFreezer(kit.ctx, x + 1.5f, oz + depth - 0.5f * fridge_d - wall_t, 3.14159265f, 3.0f, true));
  for (float z = z_blocks; z + 3.0f < z_blocks + aisle_len; z += 3.2f)
    kit.placer.Occupy(
        AddFreezer(kit.ctx, ox + width - 0.55f - wall_t, z + 1.5f, -1.5707963f, 3.0f, kit.rng.Bernoulli(0.5)));
  // Checkouts in the front zone, with a queue lane beside each.
  const int checkouts = std::max(2, rows / 2);
  for (int c = 0; c < checkouts; ++c) {
    const float x = ox + 0.5f * width + (c - 0.5f * (checkouts - 1)) * 3.0f;
    kit.placer.Occupy(AddCheckout(kit.ctx, x, oz + 3.6f, 0.0f));
    b.AddPoi(PoiKind::kCounter, x + 1.1f, oz + 3.6f);
  }
  // Pallets left in aisles and chest freezers in the front aisle: partial blockages.
  const int pallets = kit.Count(rows * 0.5);
  for (int p = 0; p < pallets; ++p)
    kit.Scatter(ox + margin, z_blocks - front_aisle + 0.8f, ox + width - margin,
                z_blocks + aisle_len + back_aisle - 0.8f, 1.2f, 1.0f, 0.3f, false,
                [&](float x, float z, float yaw) { return AddPalletStack(kit.ctx, x, z, yaw); });
  const int signs = kit.Count(rows * 0.6);
  for (int i = 0; i < signs; ++i)
    kit.Scatter(ox + margin, oz + 1.0f, ox + width - margin, oz + front_zone, 0.6f, 0.6f, 1.0f, false,
                [&](float x, float z, float) {
                  return kit.rng.Bernoulli(0.5) ? AddBin(kit.ctx, x, z) : AddSignPost(kit.ctx, x, z, 0.0f);
                });
  // Aisle signs hang from the ceiling: they occlude the view, not the walk.
  for (int r = produce_rows; r < rows; ++r) {
    const float x = ox + margin + aisle_w + 0.5f * shelf_d + r * (shelf_d + aisle_w);
    auto sign = b.NewObject(PartLabel::kProp, "hanging_sign");
    sign.Box(kit.props.products[r % 4], {x, 3.1f, z_blocks - 0.3f}, {1.6f, 0.6f, 0.05f});
  }
  kit.Ceiling(ceiling, ox, oz, ox + width, oz + depth, height);
  return kit.Finish();
}

}  // namespace futureloc::scenes
