// The EgoSpace map against cases with known answers: flat ground, and a box
// whose shadow the geometry gives exactly.
#include "predictor/egospace.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "predictor/ego_frame.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::predictor {
namespace {

using testing::BoxWorld;
using testing::CameraPose;

constexpr double kEye = 1.6;

struct View {
  PinholeCamera camera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);
  Rigid3 world_from_camera;
  EgoFrame frame;
};

// A camera at (0, kEye, 0) looking along +Z with `pitch`; the ego frame is
// then the world frame (yaw 0), so ego (x, z) = world (x, z).
View MakeView(double pitch) {
  View view;
  view.world_from_camera = CameraPose(Eigen::Vector3d(0.0, kEye, 0.0), 0.0, pitch, 0.0);
  const Eigen::Vector3d up_camera = view.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitY();
  view.frame = EgoFrame::FromGroundPlane({up_camera, kEye});
  return view;
}

bool InView(const View& view, const Eigen::Vector2d& ground, int margin_px) {
  const Eigen::Vector3d p = view.frame.CameraFromGround(ground.x(), ground.y());
  if (p.z() <= 0) return false;
  const Eigen::Vector2d pixel = view.camera.Project(p);
  return pixel.x() >= margin_px && pixel.y() >= margin_px && pixel.x() < view.camera.width - margin_px &&
         pixel.y() < view.camera.height - margin_px;
}

bool NearImageEdge(const View& view, const Eigen::Vector2d& ground) {
  return InView(view, ground, -2) && !InView(view, ground, 2);
}

TEST(EgoSpace, GridIsUniformInInverseRadius) {
  const EgoSpaceOptions o;
  EXPECT_DOUBLE_EQ(o.Radius(0), o.r_min);
  EXPECT_NEAR(o.Radius(o.radial_samples - 1), o.r_max, 1e-9);
  const double step = 1.0 / o.Radius(1) - 1.0 / o.Radius(0);
  for (int i = 1; i < o.radial_samples; ++i) EXPECT_NEAR(1.0 / o.Radius(i) - 1.0 / o.Radius(i - 1), step, 1e-12);
  EXPECT_DOUBLE_EQ(o.Theta(0), M_PI / 6);
  EXPECT_NEAR(o.Theta(o.angular_samples - 1), 5 * M_PI / 6, 1e-12);
}

TEST(EgoSpace, FlatGroundIsZeroInViewAndPhiMaxOutside) {
  const BoxWorld world;  // ground only
  for (double pitch : {0.05, 0.25, 0.6}) {
    const View view = MakeView(pitch);
    const DepthImage depth = world.RenderDepth(view.camera, view.world_from_camera);
    const EgoSpaceMap map = ComputeEgoSpace(depth, view.camera, view.frame);
    const EgoSpaceOptions& o = map.options();
    int seen = 0, outside = 0;
    for (int i = 0; i < o.radial_samples; ++i)
      for (int j = 0; j < o.angular_samples; ++j) {
        const Eigen::Vector2d g = o.GroundPoint(i, j);
        if (NearImageEdge(view, g)) continue;  // the nearest pixel decides there
        if (InView(view, g, 0)) {
          EXPECT_EQ(map.at(i, j), 0.0f) << "pitch " << pitch << " cell " << i << "," << j;
          ++seen;
        } else {
          EXPECT_EQ(map.at(i, j), static_cast<float>(o.phi_max)) << "pitch " << pitch << " cell " << i << "," << j;
          ++outside;
        }
      }
    EXPECT_GT(seen, 50) << pitch;
    EXPECT_GT(outside, 20) << pitch;  // the near ground below the image, or far ground above it when looking down
  }
}

// A box of height h whose front face is at distance d straight ahead, depth
// w. A ray from the eye (height H) to the ground at distance z behind the
// box first meets the front face at height H (1 - d/z) when z < d H/(H-h),
// else the top face (height h) while z(1 - h/H) < d + w: the shadow's far
// edge is at z = (d + w) H / (H - h). Beyond it the ground is seen (phi 0).
TEST(EgoSpace, BoxShadowHasTheHeightAndFarEdgeTheGeometryGives) {
  const double d = 2.0, w = 1.0, h = 0.8, half_width = 3.0;
  BoxWorld world;
  world.boxes.push_back({Eigen::Vector3d(-half_width, 0.0, d), Eigen::Vector3d(half_width, h, d + w)});
  const View view = MakeView(0.12);
  const DepthImage depth = world.RenderDepth(view.camera, view.world_from_camera);
  EgoSpaceOptions dense;  // the default grid has only a sample or two on a shadow this size
  dense.radial_samples = 160;
  const EgoSpaceMap map = ComputeEgoSpace(depth, view.camera, view.frame, dense);
  const double far_edge = (d + w) * kEye / (kEye - h);
  const double top_start = d * kEye / (kEye - h);
  const EgoSpaceOptions& o = map.options();
  int top = 0, front = 0, beyond = 0;
  const int centre = o.angular_samples / 2;
  for (int j = centre - 3; j <= centre + 3; ++j)  // near straight ahead, well inside the box's width
    for (int i = 0; i < o.radial_samples; ++i) {
      const Eigen::Vector2d g = o.GroundPoint(i, j);
      if (!InView(view, g, 2)) continue;
      const double z = g.y();  // the ray's distance along z decides; the box spans x
      if (std::abs(g.x()) > half_width * (d / z) - 0.2) continue;  // ray leaves the box's sides
      const double margin = 0.08 * z;  // the nearest pixel quantises the ray
      if (z < d - margin) {
        EXPECT_EQ(map.at(i, j), 0.0f) << "in front of the box, z " << z;
      } else if (z > d + margin + o.occlusion_tolerance + o.occlusion_tolerance_per_metre * z &&
                 z < top_start - margin) {  // nearer than the tolerance, the face passes for ground
        EXPECT_NEAR(map.at(i, j), kEye * (1.0 - d / z), 0.05) << "front face, z " << z;
        ++front;
      } else if (z > top_start + margin && z < far_edge - margin) {
        EXPECT_NEAR(map.at(i, j), h, 0.02) << "top face, z " << z;
        ++top;
      } else if (z > far_edge + margin) {
        EXPECT_EQ(map.at(i, j), 0.0f) << "beyond the shadow's far edge " << far_edge << ", z " << z;
        ++beyond;
      }
    }
  EXPECT_GT(front, 3);
  EXPECT_GT(top, 3);
  EXPECT_GT(beyond, 3);
}

TEST(EgoSpace, DepthAndExactRayCastingAgreeOnRandomWorlds) {
  for (uint64_t seed = 0; seed < 4; ++seed) {
    const BoxWorld world = testing::RandomBoxWorld(seed, 8);
    const View view = MakeView(0.2);
    const DepthImage depth = world.RenderDepth(view.camera, view.world_from_camera);
    const EgoSpaceMap from_depth = ComputeEgoSpace(depth, view.camera, view.frame);
    // Ego = world here (yaw 0, eye above the origin).
    const EgoSpaceMap exact = ComputeEgoSpaceExact(
        [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& target) { return world.FirstHitHeight(eye, target); },
        view.camera, view.frame);
    int agree = 0, total = 0;
    for (size_t c = 0; c < exact.values().size(); ++c) {
      ++total;
      if (std::abs(exact.values()[c] - from_depth.values()[c]) < 0.1) ++agree;
    }
    // Disagreements only at silhouettes and the image edge, where the nearest pixel's ray differs.
    EXPECT_GT(agree, 0.93 * total) << "seed " << seed;
  }
}

TEST(EgoSpace, CartesianFormInterpolatesTheSamples) {
  EgoSpaceOptions o;
  std::vector<float> values(static_cast<size_t>(o.Cells()));
  for (int i = 0; i < o.radial_samples; ++i)
    for (int j = 0; j < o.angular_samples; ++j)
      values[static_cast<size_t>(i * o.angular_samples + j)] = static_cast<float>(0.05 * i + 0.01 * j);
  const EgoSpaceMap map(o, values);
  for (int i = 0; i < o.radial_samples; ++i)
    for (int j = 0; j < o.angular_samples; ++j) {
      const Eigen::Vector2d g = o.GroundPoint(i, j);
      EXPECT_NEAR(map.Evaluate(g.x(), g.y()), map.at(i, j), 1e-6);
    }
  // Outside the map: behind the wearer, beyond r_max, outside the angular range.
  EXPECT_EQ(map.Evaluate(0.0, -1.0), o.phi_max);
  EXPECT_EQ(map.Evaluate(0.0, o.r_max + 1.0), o.phi_max);
  EXPECT_EQ(map.Evaluate(5.0, 1.0), o.phi_max);
  // The gradient matches finite differences inside a cell.
  const Eigen::Vector2d p(0.7, 3.3);
  Eigen::Vector2d gradient;
  map.EvaluateWithGradient(p.x(), p.y(), &gradient);
  const double e = 1e-6;
  EXPECT_NEAR(gradient.x(), (map.Evaluate(p.x() + e, p.y()) - map.Evaluate(p.x() - e, p.y())) / (2 * e), 1e-4);
  EXPECT_NEAR(gradient.y(), (map.Evaluate(p.x(), p.y() + e) - map.Evaluate(p.x(), p.y() - e)) / (2 * e), 1e-4);
}

TEST(EgoSpace, RejectsMismatchedInput) {
  const View view = MakeView(0.2);
  EXPECT_THROW(ComputeEgoSpace(DepthImage(320, 240, 1, 1.0f), view.camera, view.frame), InputError);
  EgoSpaceOptions bad;
  bad.r_max = 0.1;
  EXPECT_THROW(ComputeEgoSpace(DepthImage(640, 480, 1, 1.0f), view.camera, view.frame, bad), InputError);
  EXPECT_THROW(EgoSpaceMap(EgoSpaceOptions(), std::vector<float>(3, 0.0f)), InputError);
  std::vector<float> nan_values(static_cast<size_t>(EgoSpaceOptions().Cells()), 0.0f);
  nan_values[5] = NAN;
  EXPECT_THROW(EgoSpaceMap(EgoSpaceOptions(), nan_values), InputError);
}

}  // namespace
}  // namespace futureloc::predictor
