// Labels: every pixel's class and instance match the object drawn there,
// checked against rays cast on the CPU through a constructed scene of boxes.
#include <gtest/gtest.h>

#include <limits>

#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::render {
namespace {

using scenes::PartLabel;

struct Box {
  Eigen::Vector3d lo, hi;
  uint32_t code;
};

// Nearest hit of the ray o + t d among the boxes and the ground square.
uint32_t CastRay(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::vector<Box>& boxes, double half,
                 uint32_t ground_code) {
  double best = std::numeric_limits<double>::infinity();
  uint32_t code = 0;
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = best;
    for (int k = 0; k < 3; ++k) {
      const double inv = 1.0 / d[k];
      double a = (b.lo[k] - o[k]) * inv, c = (b.hi[k] - o[k]) * inv;
      if (a > c) std::swap(a, c);
      t0 = std::max(t0, a);
      t1 = std::min(t1, c);
    }
    if (t0 <= t1 && t0 < best) {
      best = t0;
      code = b.code;
    }
  }
  if (d.y() < 0) {
    const double t = -o.y() / d.y();
    const Eigen::Vector3d p = o + t * d;
    if (t < best && std::abs(p.x()) <= half && std::abs(p.z()) <= half) code = ground_code;
  }
  return code;
}

TEST(Labels, EveryPixelMatchesTheObjectDrawnThere) {
  const float half = 20.0f;
  auto builder = testing::FlatGroundBuilder(half);
  std::vector<Box> boxes;
  const auto add = [&](PartLabel label, const Eigen::Vector3f& center_bottom, const Eigen::Vector3f& size) {
    const uint32_t id = testing::AddBoxObject(builder, label, center_bottom, size, label == PartLabel::kProp ? 2 : 1);
    const Eigen::Vector3d c = center_bottom.cast<double>(), s = size.cast<double>();
    boxes.push_back({c - Eigen::Vector3d(s.x() / 2, 0, s.z() / 2), c + Eigen::Vector3d(s.x() / 2, s.y(), s.z() / 2),
                     scenes::EncodeLabel(label, id)});
  };
  add(PartLabel::kWall, {-4, 0, 12}, {6, 4, 0.5f});
  add(PartLabel::kObstacle, {1.5f, 0, 6}, {1.2f, 1.8f, 1.2f});
  add(PartLabel::kProp, {-1.0f, 0, 4}, {0.6f, 0.9f, 0.6f});
  add(PartLabel::kObstacle, {3.5f, 0, 9}, {1, 2.5f, 3});
  const scenes::Scene scene = std::move(builder).Finish();
  const uint32_t ground_code = scenes::EncodeLabel(PartLabel::kGround, scene.meshes[0].instance_id);

  StereoRenderer renderer(testing::SmallRig(320, 240));
  renderer.SetScene(scene);
  const Rigid3 pose = testing::CameraAt(0.2, 1.6, 0.3, 5, 10);
  const StereoFrame frame = renderer.Render(pose);
  // Expected codes at pixel centres; pixels next to a change of object are edges.
  Image<uint32_t> expected(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d d = pose.linear() * frame.camera.Unproject(u, v, 1.0);
      expected.at(u, v) = CastRay(pose.translation(), d.normalized(), boxes, half, ground_code);
    }
  int compared = 0, mismatches = 0;
  for (int v = 1; v < 239; ++v)
    for (int u = 1; u < 319; ++u) {
      const uint32_t e = expected.at(u, v);
      bool edge = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) edge |= expected.at(u + du, v + dv) != e;
      if (edge) continue;
      ++compared;
      if (frame.left_labels.at(u, v) != e) {
        if (++mismatches <= 5)
          ADD_FAILURE() << "pixel (" << u << ", " << v << "): label " << frame.left_labels.at(u, v) << ", expected "
                        << e;
      }
    }
  EXPECT_GT(compared, 60000);
  EXPECT_EQ(mismatches, 0);
  // Every object is seen.
  for (const Box& b : boxes)
    EXPECT_TRUE(std::find(frame.left_labels.values().begin(), frame.left_labels.values().end(), b.code) !=
                frame.left_labels.values().end());
}

}  // namespace
}  // namespace futureloc::render
