// Park: a lawn with a winding loop path and paths in from the gates, clumps
// of trees and bushes that hide stretches of path, a pavilion, a playground
// behind a low fence, lamp posts, benches and picnic tables.
#include <algorithm>
#include <vector>

#include "core/geometry.h"
#include "scenes/families/kit.h"

namespace futureloc::scenes {

Scene GeneratePark(uint64_t seed, const FamilyParams& params) {
  using P = TexturePattern;
  FamilyKit kit("park", seed, Environment::kOutdoor, params);
  auto& b = kit.builder;
  auto& pal = kit.palette;
  const float e = params.GetF("extent") * kit.common.size;
  const float h = 0.5f * e;

  const uint32_t lawn = pal.Add("lawn", P::kGrass, {0.38f, 0.58f, 0.26f}, {0.22f, 0.40f, 0.16f}, 0.05f);
  const uint32_t gravel = pal.Add("gravel", P::kGravel, {0.70f, 0.64f, 0.54f}, {0.50f, 0.45f, 0.38f}, 0.04f);
  const uint32_t sand = pal.Add("sand", P::kNoise, {0.82f, 0.74f, 0.56f}, {0.66f, 0.58f, 0.42f}, 0.08f);
  const uint32_t paving = pal.Add("paving", P::kTiles, {0.66f, 0.62f, 0.58f}, {0.46f, 0.43f, 0.40f}, 0.4f);
  GroundPainter ground(-h, -h, h, h, 0.5f, lawn);

  // The loop: a closed polyline at a noisy radius.
  const int loop_points = 14;
  const float loop_r = 0.33f * e;
  std::vector<Eigen::Vector2f> loop;
  for (int i = 0; i < loop_points; ++i) {
    const float a = 2.0f * 3.14159265f * i / loop_points;
    const float r = loop_r * kit.U(0.8f, 1.15f);
    loop.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  std::vector<std::pair<Eigen::Vector2f, Eigen::Vector2f>> segments;
  for (int i = 0; i < loop_points; ++i) segments.push_back({loop[i], loop[(i + 1) % loop_points]});
  // Paths in from gates on three or four sides, each with one bend.
  std::vector<Eigen::Vector2f> gates;
  for (int side = 0; side < 4; ++side) {
    if (side == 3 && kit.rng.Bernoulli(0.5)) continue;
    const float along = kit.U(-0.3f * e, 0.3f * e);
    const float rot = side * 1.5707963f;
    const Eigen::Vector2f gate(std::cos(rot) * (h - 0.5f) - std::sin(rot) * along,
                               std::sin(rot) * (h - 0.5f) + std::cos(rot) * along);
    const Eigen::Vector2f target = loop[static_cast<size_t>(side * loop_points / 4) % loop.size()];
    const Eigen::Vector2f bend = 0.5f * (gate + target) + Eigen::Vector2f(kit.U(-6, 6), kit.U(-6, 6));
    segments.push_back({gate, bend});
    segments.push_back({bend, target});
    gates.push_back(gate);
    b.AddPoi(PoiKind::kEntrance, gate.x() * 0.97f, gate.y() * 0.97f);
    b.AddPoi(PoiKind::kCorner, bend.x(), bend.y());
  }
  // A cross path through the middle.
  segments.push_back({loop[2], loop[2 + loop_points / 2]});
  const float path_w = kit.U(2.4f, 3.4f);
  for (const auto& [p0, p1] : segments) {
    ground.PaintSegment(p0, p1, path_w, gravel);
    const Eigen::Vector2f d = (p1 - p0).normalized();
    Footprint f;
    f.center = 0.5f * (p0 + p1);
    f.half = {0.5f * path_w, 0.5f * (p1 - p0).norm() + 0.5f * path_w};
    f.yaw = std::atan2(d.x(), d.y());
    kit.placer.Reserve(f);
  }
  // Pavilion on a paved circle beside the loop; playground on sand.
  const Eigen::Vector2f pav = loop[loop_points / 4 + 1] * 0.72f;
  ground.PaintDisc(pav, 6.0f, paving);
  const Eigen::Vector2f play = loop[3 * loop_points / 4] * 0.65f;
  ground.PaintDisc(play, 7.0f, sand);
  ground.Emit(b, "ground");
  kit.placer.Occupy(AddPavilion(kit.ctx, pav.x(), pav.y(), kit.U(4.0f, 6.0f)));
  b.AddPoi(PoiKind::kDisplay, pav.x(), pav.y());
  for (int i = 0; i < 2; ++i)
    kit.Scatter(play.x() - 4, play.y() - 4, play.x() + 4, play.y() + 4, 4.6f, 1.8f, 1.5f, true,
                [&](float x, float z, float yaw) { return AddPlayFrame(kit.ctx, x, z, yaw); });
  // A low fence around the playground, with a gap towards the loop.
  {
    const int posts = 24;
    const float gap_angle = std::atan2(-play.y(), -play.x());
    auto fence = b.NewObject(PartLabel::kObstacle, "fence");
    for (int i = 0; i < posts; ++i) {
      const float a0 = 2.0f * 3.14159265f * i / posts, a1 = 2.0f * 3.14159265f * (i + 1) / posts;
      if (std::abs(WrapAngle(0.5 * (a0 + a1) - gap_angle)) < 0.35f) continue;
      const Eigen::Vector2f p0 = play + 7.5f * Eigen::Vector2f(std::cos(a0), std::sin(a0));
      const Eigen::Vector2f p1 = play + 7.5f * Eigen::Vector2f(std::cos(a1), std::sin(a1));
      const Eigen::Vector2f m = 0.5f * (p0 + p1), d = p1 - p0;
      fence.Box(kit.props.wood, {m.x(), 0.0f, m.y()}, {d.norm(), 0.9f * kit.common.height_scale, 0.08f},
                std::atan2(-d.y(), d.x()));
    }
    kit.placer.Occupy(Footprint::AxisAligned(play.x() - 7.6f, play.y() - 7.6f, play.x() + 7.6f, play.y() + 7.6f));
    b.AddPoi(PoiKind::kBehindOccluder, play.x(), play.y());
  }
  // A kiosk building near a gate.
  if (!gates.empty()) {
    const Eigen::Vector2f g = gates[kit.rng.UniformInt(gates.size())];
    kit.Scatter(0.8f * g.x() - 6, 0.8f * g.y() - 6, 0.8f * g.x() + 6, 0.8f * g.y() + 6, 4.5f, 4.5f, 1.5f, false,
                [&](float x, float z, float yaw) {
                  b.AddPoi(PoiKind::kBehindOccluder, x + 3.5f, z + 3.5f);
                  return AddBuilding(kit.ctx, kit.props.dark_wood, x, z, yaw, 4.0f, 4.0f, 3.0f);
                });
  }
  // Trees and bushes in clumps around random centres.
  const auto clump = [&](int count, float spread, auto add, float size) {
    int placed = 0;
    for (int c = 0; placed < count && c < count; ++c) {
      const Eigen::Vector2f centre(kit.U(-h + 4, h - 4), kit.U(-h + 4, h - 4));
      const int in_clump = std::min<int>(count - placed, static_cast<int>(kit.rng.UniformInt(2, 7)));
      for (int k = 0; k < in_clump; ++k, ++placed) {
        const float x = std::clamp(centre.x() + static_cast<float>(kit.rng.Normal(0, spread)), -h + 2, h - 2);
        const float z = std::clamp(centre.y() + static_cast<float>(kit.rng.Normal(0, spread)), -h + 2, h - 2);
        Footprint f;
        f.center = {x, z};
        f.half = {size, size};
        if (kit.placer.Free(f, 0.5f)) kit.placer.Occupy(add(x, z));
      }
      if (in_clump > 2) b.AddPoi(PoiKind::kBehindOccluder, centre.x() + spread * 2.5f, centre.y());
    }
  };
  clump(
      kit.Count(params.Get("trees")), 4.0f, [&](float x, float z) { return AddTree(kit.ctx, x, z); }, 0.5f);
  clump(
      kit.Count(params.Get("bushes")), 2.5f, [&](float x, float z) { return AddBush(kit.ctx, x, z); }, 1.0f);
  // Along the paths: lamp posts, benches facing the path, bins; picnic tables on the lawn.
  for (const auto& [p0, p1] : segments) {
    const Eigen::Vector2f d = (p1 - p0).normalized();
    const Eigen::Vector2f n(-d.y(), d.x());
    const float len = (p1 - p0).norm();
    // Random strides along the path; the committed scenes are made from this exact sequence.
    // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter)
    for (float t = kit.U(3.0f, 10.0f); t < len; t += kit.U(10.0f, 20.0f)) {
      const float side = kit.rng.Bernoulli(0.5) ? 1.0f : -1.0f;
      const Eigen::Vector2f p = p0 + d * t + n * side * (0.5f * path_w + 0.6f);
      Footprint f;
      f.center = p;
      f.half = {0.9f, 0.4f};
      f.yaw = std::atan2(d.x(), d.y()) + 1.5707963f;
      if (!kit.placer.Free(f, 0.3f)) continue;
      const int kind = static_cast<int>(kit.rng.UniformInt(4));
      if (kind == 0) {
        kit.placer.Occupy(AddLampPost(kit.ctx, p.x(), p.y()));
      } else if (kind == 1) {
        if (!kit.rng.Bernoulli(std::min(1.0, 0.8 * kit.common.density))) continue;
        const float yaw = std::atan2(-n.x() * side, -n.y() * side);  // face the path
        kit.placer.Occupy(AddBench(kit.ctx, p.x(), p.y(), yaw));
        b.AddPoi(PoiKind::kSeat, p.x() - n.x() * side * 0.8f, p.y() - n.y() * side * 0.8f);
      } else if (kind == 2) {
        kit.placer.Occupy(AddBin(kit.ctx, p.x(), p.y()));
      }
    }
  }
  for (int i = 0; i < kit.Count(5); ++i)
    kit.Scatter(-h + 5, -h + 5, h - 5, h - 5, 2.2f, 2.2f, 1.0f, true, [&](float x, float z, float yaw) {
      auto f = AddTable(kit.ctx, x, z, yaw, 1.8f, 0.8f, 0.75f);
      AddBench(kit.ctx, x + 0.75f * std::sin(yaw), z + 0.75f * std::cos(yaw), yaw);
      AddBench(kit.ctx, x - 0.75f * std::sin(yaw), z - 0.75f * std::cos(yaw), yaw + 3.14159265f);
      f.half = {1.0f, 1.1f};
      return f;
    });
  // Hedge rows with gaps along part of the boundary.
  for (int i = 0; i < kit.Count(4); ++i) {
    const float len = kit.U(6.0f, 14.0f);
    const float ht = kit.U(1.0f, 1.8f);
    kit.Scatter(-h + 3, -h + 3, h - 3, h - 3, len, 0.8f, 1.0f, true,
                [&](float x, float z, float yaw) { return AddHedge(kit.ctx, x, z, yaw, len, ht); });
  }
  return kit.Finish();
}

}  // namespace futureloc::scenes
