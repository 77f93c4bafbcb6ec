// Showroom: a serpentine path past room sets (three partitions, furniture
// at irregular angles). The path turns at the end of every block, so the next
// segment is hidden until the turn; some partitions have doorways through.
#include <algorithm>

#include "scenes/families/kit.h"

namespace futureloc::scenes {
namespace {

void FurnishRoom(FamilyKit& kit, float x0, float z0, float x1, float z1, float open_z, int kind) {
  // Room-local scatter keeps a strip along the open side free.
  const float inset = 0.6f;
  const float zlo = z0 + inset, zhi = z1 - inset;
  const auto scatter = [&](float w, float d, auto build) {
    kit.Scatter(
        x0 + inset + 0.5f * w, zlo + 0.5f * d, x1 - inset - 0.5f * w, zhi - 0.5f * d, w, d, 0.5f, false,
        [&](float x, float z, float) { return build(x, z, kit.U(-0.5f, 0.5f) + (open_z > 0 ? 3.14159f : 0.0f)); });
  };
  auto& c = kit.ctx;
  switch (kind) {
    case 0:  // living room
      scatter(2.4f, 1.0f, [&](float x, float z, float yaw) { return AddSofa(c, x, z, yaw); });
      for (int i = 0; i < kit.Count(2); ++i)
        scatter(0.9f, 0.9f, [&](float x, float z, float yaw) { return AddArmchair(c, x, z, yaw); });
      scatter(1.1f, 0.6f, [&](float x, float z, float yaw) { return AddTable(c, x, z, yaw, 1.1f, 0.6f, 0.45f); });
      scatter(0.9f, 0.4f, [&](float x, float z, float yaw) { return AddBookshelf(c, x, z, yaw); });
      scatter(0.5f, 0.5f, [&](float x, float z, float) { return AddFloorLamp(c, x, z); });
      break;
    case 1:  // bedroom
      scatter(1.8f, 2.3f, [&](float x, float z, float yaw) { return AddBed(c, x, z, yaw); });
      for (int i = 0; i < kit.Count(1.5); ++i)
        scatter(2.0f, 0.7f, [&](float x, float z, float yaw) { return AddWardrobe(c, x, z, yaw); });
      scatter(0.5f, 0.5f, [&](float x, float z, float) { return AddFloorLamp(c, x, z); });
      break;
    case 2:  // dining room
      scatter(1.8f, 1.0f, [&](float x, float z, float yaw) { return AddTable(c, x, z, yaw, 1.8f, 1.0f, 0.75f); });
      for (int i = 0; i < kit.Count(4); ++i)
        scatter(0.5f, 0.5f, [&](float x, float z, float yaw) { return AddChair(c, x, z, yaw); });
      scatter(0.9f, 0.5f, [&](float x, float z, float yaw) { return AddCabinet(c, x, z, yaw); });
      break;
    default:  // study
      for (int i = 0; i < kit.Count(2); ++i)
        scatter(1.2f, 0.6f, [&](float x, float z, float yaw) { return AddDesk(c, x, z, yaw); });
      for (int i = 0; i < kit.Count(2); ++i)
        scatter(0.5f, 0.5f, [&](float x, float z, float yaw) { return AddChair(c, x, z, yaw); });
      for (int i = 0; i < kit.Count(2); ++i)
        scatter(0.9f, 0.4f, [&](float x, float z, float yaw) { return AddBookshelf(c, x, z, yaw); });
      break;
  }
}

}  // namespace

Scene GenerateShowroom(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("showroom", seed, Environment::kIndoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float s = kit.common.size;
  const int paths = params.GetInt("rows");
  const int rooms = params.GetInt("rooms_per_row");
  const float path_w = params.GetF("path_width");
  const float cell_w = 6.0f * s, cell_d = 5.0f * s;
  const float height = 4.0f, wall_t = 0.2f, part_t = 0.12f;

  const uint32_t path_floor = pal.Add("path_floor", P::kTiles, {0.62f, 0.62f, 0.60f}, {0.42f, 0.42f, 0.42f}, 0.5f);
  const uint32_t room_floors[3] = {
      pal.Add("oak_floor", P::kPlanks, {0.72f, 0.58f, 0.40f}, {0.52f, 0.40f, 0.26f}, 0.14f),
      pal.Add("carpet", P::kFabric, {0.55f, 0.50f, 0.45f}, {0.38f, 0.34f, 0.30f}, 0.06f),
      pal.Add("stone_floor", P::kTiles, {0.70f, 0.68f, 0.64f}, {0.50f, 0.48f, 0.45f}, 0.4f)};
  const uint32_t partitions[3] = {
      pal.Add("partition_white", P::kConcrete, {0.90f, 0.89f, 0.86f}, {0.74f, 0.73f, 0.70f}, 0.4f),
      pal.Add("partition_blue", P::kConcrete, {0.45f, 0.55f, 0.68f}, {0.30f, 0.38f, 0.50f}, 0.4f),
      pal.Add("partition_wallpaper", P::kStripes, {0.80f, 0.72f, 0.60f}, {0.62f, 0.52f, 0.42f}, 0.15f)};
  const uint32_t outer = pal.Add("outer_wall", P::kBricks, {0.70f, 0.70f, 0.72f}, {0.50f, 0.50f, 0.52f}, 0.3f);
  const uint32_t ceiling = pal.Add("ceiling", P::kConcrete, {0.30f, 0.30f, 0.32f}, {0.20f, 0.20f, 0.22f}, 0.8f);

  // z layout: room row, path 0, room row, room row, path 1, ..., path n-1, room row.
  const float width = rooms * cell_w + path_w;
  const float depth = paths * path_w + 2 * paths * cell_d;
  const float ox = -0.5f * width, oz = -0.5f * depth;
  const auto path_z0 = [&](int k) { return oz + cell_d + k * (path_w + 2 * cell_d); };

  for (int k = 0; k < paths; ++k) {
    const float z0 = path_z0(k);
    auto floor_obj = b.NewObject(PartLabel::kGround, "path_floor");
    floor_obj.HorizontalRect(path_floor, ox, z0, ox + width, z0 + path_w, 0.0f);
    kit.placer.Reserve(Footprint::AxisAligned(ox, z0 + 0.4f, ox + width, z0 + path_w - 0.4f));
  }
  // Room rows: row r sits between z_lo and z_hi and opens towards its path.
  struct Row {
    float z_lo, z_hi, open_z;  // open_z: +1 opens towards +z, -1 towards -z
    float x0, x1;
  };
  std::vector<Row> row_list;
  for (int k = 0; k < paths; ++k) {
    const float z0 = path_z0(k);
    // The block after path k leaves a gap at the right end (k even) or the left (k odd).
    const bool last = k == paths - 1;
    const float bx0 = (k % 2 == 0 || last) ? ox : ox + path_w;
    const float bx1 = (k % 2 == 0 && !last) ? ox + width - path_w : ox + width;
    if (k == 0) row_list.push_back({z0 - cell_d, z0, 1.0f, ox, ox + width});
    row_list.push_back({z0 + path_w, z0 + path_w + cell_d, -1.0f, bx0, bx1});
    if (!last) {
      row_list.push_back({z0 + path_w + cell_d, z0 + path_w + 2 * cell_d, 1.0f, bx0, bx1});
      // The turn between path k and k+1.
      const float gx0 = k % 2 == 0 ? ox + width - path_w : ox;
      auto turn = b.NewObject(PartLabel::kGround, "turn_floor");
      turn.HorizontalRect(path_floor, gx0, z0 + path_w, gx0 + path_w, z0 + path_w + 2 * cell_d, 0.0f);
      kit.placer.Reserve(Footprint::AxisAligned(gx0 + 0.3f, z0, gx0 + path_w - 0.3f, z0 + 2 * path_w + 2 * cell_d));
      b.AddPoi(PoiKind::kCorner, gx0 + 0.5f * path_w, z0 + 0.5f * path_w);
      b.AddPoi(PoiKind::kCorner, gx0 + 0.5f * path_w, z0 + 1.5f * path_w + 2 * cell_d);
    }
  }
  int room_index = 0;
  for (const Row& row : row_list) {
    const int n = std::max(1, static_cast<int>(std::round((row.x1 - row.x0) / cell_w)));
    const float w = (row.x1 - row.x0) / n;
    const float back_z = row.open_z > 0 ? row.z_lo : row.z_hi;
    const float open_z = row.open_z > 0 ? row.z_hi : row.z_lo;
    for (int i = 0; i < n; ++i, ++room_index) {
      const float x0 = row.x0 + i * w, x1 = x0 + w;
      auto floor_obj = b.NewObject(PartLabel::kGround, "room_floor");
      floor_obj.HorizontalRect(room_floors[kit.rng.UniformInt(3)], x0, row.z_lo, x1, row.z_hi, 0.0f);
      const uint32_t part = partitions[kit.rng.UniformInt(3)];
      const float part_h = kit.U(2.3f, 2.9f);
      auto walls = b.NewObject(PartLabel::kWall, "partition");
      // A doorway through the back partition now and then connects to the room behind.
      std::vector<Opening> back_openings;
      if (kit.rng.Bernoulli(0.2)) back_openings.push_back({0.5f * w, 1.2f, 2.1f, 0.0f});
      AddWall(walls, part, {x0, back_z}, {x1, back_z}, part_h, part_t, back_openings);
      std::vector<Opening> side_openings;
      if (i > 0 && kit.rng.Bernoulli(0.3)) side_openings.push_back({0.5f * cell_d, 1.1f, 2.1f, 0.0f});
      AddWall(walls, part, {x0, back_z}, {x0, open_z}, part_h, part_t, side_openings);
      if (i == n - 1) AddWall(walls, part, {x1, back_z}, {x1, open_z}, part_h, part_t);
      kit.placer.Occupy(Footprint::AxisAligned(x0 - 0.1f, back_z - 0.1f, x1 + 0.1f, back_z + 0.1f));
      kit.placer.Occupy(Footprint::AxisAligned(x0 - 0.1f, row.z_lo, x0 + 0.1f, row.z_hi));
      FurnishRoom(kit, x0, row.z_lo, x1, row.z_hi, row.open_z, static_cast<int>(kit.rng.UniformInt(4)));
      b.AddPoi(PoiKind::kRoom, 0.5f * (x0 + x1), open_z - row.open_z * 0.35f * cell_d);
    }
  }
  // Displays along the path edges.
  for (int k = 0; k < paths; ++k) {
    const float z0 = path_z0(k);
    const int displays = kit.Count(rooms * 0.5);
    for (int d = 0; d < displays; ++d) {
      const float edge = kit.rng.Bernoulli(0.5) ? z0 + 0.45f : z0 + path_w - 0.45f;
      kit.Scatter(
          ox + 2.0f, edge, ox + width - 2.0f, edge, 0.8f, 0.8f, 1.5f, false,
          [&](float x, float z, float) {
            b.AddPoi(PoiKind::kDisplay, x, z0 + 0.5f * path_w);
            return kit.rng.Bernoulli(0.5) ? AddFloorLamp(kit.ctx, x, z) : AddPlanter(kit.ctx, x, z);
          },
          10);
    }
  }
  // Outer walls: entrance at the start of path 0, exit at the end of the last path.
  const float entry_z = path_z0(0) + 0.5f * path_w;
  const float exit_z = path_z0(paths - 1) + 0.5f * path_w;
  const bool exit_right = (paths - 1) % 2 == 0;
  auto walls = b.NewObject(PartLabel::kWall, "outer_wall");
  AddWall(walls, outer, {ox, oz}, {ox + width, oz}, height, wall_t);
  AddWall(walls, outer, {ox + width, oz + depth}, {ox, oz + depth}, height, wall_t);
  std::vector<Opening> left_open = {{entry_z - oz, path_w - 0.4f, 2.6f, 0.0f}};
  std::vector<Opening> right_open;
  if (exit_right)
    right_open.push_back({exit_z - oz, path_w - 0.4f, 2.6f, 0.0f});
  else
    left_open.push_back({exit_z - oz, path_w - 0.4f, 2.6f, 0.0f});
  AddWall(walls, outer, {ox, oz}, {ox, oz + depth}, height, wall_t, left_open);
  AddWall(walls, outer, {ox + width, oz}, {ox + width, oz + depth}, height, wall_t, right_open);
  for (const auto& [x, z] : {std::pair{ox, entry_z}, std::pair{exit_right ? ox + width : ox, exit_z}}) {
    auto door = b.NewObject(PartLabel::kWall, "door");
    door.Box(kit.props.glass, {x, 0.0f, z}, {0.06f, 2.6f, path_w - 0.4f});
  }
  b.AddPoi(PoiKind::kEntrance, ox + 1.2f, entry_z);
  b.AddPoi(PoiKind::kExit, exit_right ? ox + width - 1.2f : ox + 1.2f, exit_z);
  kit.Ceiling(ceiling, ox, oz, ox + width, oz + depth, height);
  return kit.Finish();
}

}  // namespace futureloc::scenes
