// Back faces of closed parts are skipped only where they cannot show: which
// parts count as closed, how far the near plane reaches, and the images: the
// same as drawn two-sided but for edge-on slivers, on procedural scenes and
// with the near plane cutting into a box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/random.h"
#include "render/face_culling.h"
#include "scenes/builder.h"
#include "scenes/families.h"
#include "scenes/ground_grid.h"
#include "tests/test_utility/render_helpers.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::render {
namespace {

scenes::Mesh OnlyMesh(scenes::SceneBuilder&& builder) {
  scenes::Scene scene = std::move(builder).Finish();
  EXPECT_EQ(scene.meshes.size(), 1u);
  return scene.meshes.at(0);
}

scenes::Mesh BoxMesh() {
  scenes::SceneBuilder builder("test", 0, scenes::Environment::kIndoor);
  builder.AddMaterial({"box", scenes::TexturePattern::kNoise, {1, 1, 1}, {0, 0, 0}, 1.0f, 1});
  builder.NewObject(scenes::PartLabel::kObstacle, "box").Box(0, {0, 0, 0}, {1, 2, 3});
  return OnlyMesh(std::move(builder));
}

TEST(SplitIntoParts, ABoxIsOneClosedPart) {
  const scenes::Mesh box = BoxMesh();
  const std::vector<MeshPart> parts = SplitIntoParts(box);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_TRUE(parts[0].closed);
  EXPECT_EQ(parts[0].triangles.size(), box.triangle_count());
  EXPECT_TRUE(parts[0].bounds.isApprox(Eigen::AlignedBox3f(Eigen::Vector3f(-0.5f, 0, -1.5f), Eigen::Vector3f(0.5f, 2, 1.5f))));
}

TEST(SplitIntoParts, EveryBuilderSolidIsClosed) {
  scenes::SceneBuilder builder("test", 0, scenes::Environment::kIndoor);
  builder.AddMaterial({"m", scenes::TexturePattern::kNoise, {1, 1, 1}, {0, 0, 0}, 1.0f, 1});
  builder.NewObject(scenes::PartLabel::kObstacle, "solids")
      .Box(0, {0, 0, 0}, {1, 1, 1}, 0.3f)
      .Cylinder(0, {3, 0, 0}, 0.4f, 2.0f)
      .Frustum(0, {6, 0, 0}, 0.5f, 0.1f, 1.0f)
      .Ellipsoid(0, {9, 1, 0}, {0.5f, 0.8f, 0.3f});
  const std::vector<MeshPart> parts = SplitIntoParts(OnlyMesh(std::move(builder)));
  ASSERT_EQ(parts.size(), 4u);
  for (const MeshPart& part : parts) EXPECT_TRUE(part.closed) << part.bounds.center().transpose();
}

TEST(SplitIntoParts, OpenInsideOutOrNonManifoldIsNotClosed) {
  const scenes::Mesh box = BoxMesh();
  scenes::Mesh missing_face = box;
  missing_face.indices.resize(missing_face.indices.size() - 3);
  EXPECT_FALSE(SplitIntoParts(missing_face).at(0).closed);

  scenes::Mesh inside_out = box;
  for (size_t t = 0; t < inside_out.triangle_count(); ++t)
    std::swap(inside_out.indices[3 * t + 1], inside_out.indices[3 * t + 2]);
  ASSERT_EQ(SplitIntoParts(inside_out).size(), 1u);
  EXPECT_FALSE(SplitIntoParts(inside_out)[0].closed) << "an inward-facing solid shows its back faces from outside";

  scenes::Mesh one_face_flipped = box;
  std::swap(one_face_flipped.indices[1], one_face_flipped.indices[2]);
  EXPECT_FALSE(SplitIntoParts(one_face_flipped).at(0).closed);

  // Two boxes sharing an edge: four triangles on one edge.
  scenes::SceneBuilder builder("test", 0, scenes::Environment::kIndoor);
  builder.AddMaterial({"m", scenes::TexturePattern::kNoise, {1, 1, 1}, {0, 0, 0}, 1.0f, 1});
  builder.NewObject(scenes::PartLabel::kObstacle, "pair").Box(0, {0, 0, 0}, {1, 1, 1}).Box(0, {1, 1, 0}, {1, 1, 1});
  const std::vector<MeshPart> pair = SplitIntoParts(OnlyMesh(std::move(builder)));
  ASSERT_EQ(pair.size(), 1u);
  EXPECT_FALSE(pair[0].closed);

  // Two boxes touching at a corner stay two closed parts.
  scenes::SceneBuilder corner_builder("test", 0, scenes::Environment::kIndoor);
  corner_builder.AddMaterial({"m", scenes::TexturePattern::kNoise, {1, 1, 1}, {0, 0, 0}, 1.0f, 1});
  corner_builder.NewObject(scenes::PartLabel::kObstacle, "pair").Box(0, {0, 0, 0}, {1, 1, 1}).Box(0, {1, 1, 1}, {1, 1, 1});
  const std::vector<MeshPart> touching = SplitIntoParts(OnlyMesh(std::move(corner_builder)));
  ASSERT_EQ(touching.size(), 2u);
  EXPECT_TRUE(touching[0].closed && touching[1].closed);
}

TEST(SplitIntoParts, AGroundRectangleIsOpenAndDegenerateTrianglesAreLeftOut) {
  scenes::Mesh ground = testing::FlatGroundBuilder(5.0f).scene().meshes.at(0);
  const size_t triangles = ground.triangle_count();
  // A zero-area triangle on the rectangle's first corner.
  const auto corner = ground.indices[0];
  ground.indices.insert(ground.indices.end(), {corner, corner, ground.indices[1]});
  const std::vector<MeshPart> parts = SplitIntoParts(ground);
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_FALSE(parts[0].closed);
  EXPECT_EQ(parts[0].triangles.size(), triangles);
}

TEST(NearPlaneReach, IsTheFarthestCornerOfTheNearPlaneRectangle) {
  for (const PinholeCamera& camera : {PinholeCamera::FromHorizontalFov(640, 480, 90.0),
                                      PinholeCamera{320, 240, 200.0, 210.0, 100.0, 150.0}}) {
    const double near = 0.05;
    double farthest = 0.0;
    for (const double u : {-0.5, camera.width - 0.5})
      for (const double v : {-0.5, camera.height - 0.5})
        farthest = std::max(farthest, camera.Unproject(u, v, near).norm());
    EXPECT_NEAR(NearPlaneReach(camera, near), farthest, 1e-12);
  }
}

template <typename T>
size_t DifferentPixels(const Image<T>& a, const Image<T>& b) {
  EXPECT_EQ(a.size(), b.size());
  const size_t channels = static_cast<size_t>(a.channels());
  size_t different = 0;
  for (size_t p = 0; p < a.size() / channels; ++p)
    different += !std::equal(a.data() + p * channels, a.data() + (p + 1) * channels, b.data() + p * channels);
  return different;
}

// The two settings give the same bytes, except at pixels where the two-sided
// render shows a back face that skipping leaves out: a face seen edge-on,
// whose corners, snapped to the rasteriser's sub-pixel grid, turn it into a
// sliver of back face outside the solid's silhouette.
void ExpectSameAsTwoSided(const std::string& name, const scenes::Scene& scene, const std::vector<Rigid3>& poses,
                          RendererOptions options) {
  options.refuse_inside_geometry = false;
  options.right_depth = true;
  options.skip_hidden_back_faces = true;
  StereoRenderer culled(options);
  options.skip_hidden_back_faces = false;
  StereoRenderer two_sided(options);
  culled.SetScene(scene);
  two_sided.SetScene(scene);
  for (size_t i = 0; i < poses.size(); ++i) {
    const StereoFrame a = culled.Render(poses[i]);
    const StereoFrame b = two_sided.Render(poses[i]);
    const auto pixels = static_cast<double>(a.left_labels.size());
    const auto back_faces_left_out =
        static_cast<size_t>(std::lround((b.back_face_fraction - a.back_face_fraction) * pixels));
    EXPECT_LE(a.back_face_fraction, b.back_face_fraction) << name << " pose " << i;
    EXPECT_LE(DifferentPixels(a.left, b.left), back_faces_left_out) << name << " pose " << i;
    EXPECT_LE(DifferentPixels(a.left_depth, b.left_depth), back_faces_left_out) << name << " pose " << i;
    EXPECT_LE(DifferentPixels(a.left_labels, b.left_labels), back_faces_left_out) << name << " pose " << i;
    // The right view has no back-face count; its slivers are as rare.
    EXPECT_LE(static_cast<double>(DifferentPixels(a.right, b.right)), 1e-4 * pixels) << name << " pose " << i;
    EXPECT_LE(static_cast<double>(DifferentPixels(a.right_depth, b.right_depth)), 1e-4 * pixels)
        << name << " pose " << i;
  }
}

TEST(SkipHiddenBackFaces, ProceduralScenesAreMostlyClosedAndRenderAsTwoSided) {
  for (const char* family : {"mall", "park", "office", "street"}) {
    const scenes::Scene scene = scenes::MakeScene(family, 3);
    size_t closed = 0, total = 0;
    for (const scenes::Mesh& mesh : scene.meshes)
      for (const MeshPart& part : SplitIntoParts(mesh)) {
        total += part.triangles.size();
        if (part.closed) closed += part.triangles.size();
      }
    EXPECT_GT(static_cast<double>(closed), 0.8 * static_cast<double>(total))
        << family << ": too few closed triangles for skipping back faces to matter";
    // Eye height at random free cells, any heading, a little downward.
    const scenes::GroundGrid grid = scenes::RasterizeGround(scene);
    Rng rng(5);
    std::vector<Rigid3> poses;
    while (poses.size() < 6) {
      const int c = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.cols)));
      const int r = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.rows)));
      if (grid.state[grid.Index(c, r)] != static_cast<uint8_t>(scenes::CellState::kFree)) continue;
      const Eigen::Vector2f p = grid.CellCenter(c, r);
      poses.push_back(MakeRigid(WorldFromCameraRotation(rng.Uniform(-M_PI, M_PI), DegToRad(12), 0),
                                Eigen::Vector3d(p.x(), grid.ground_height[grid.Index(c, r)] + 1.6, p.y())));
    }
    ExpectSameAsTwoSided(family, scene, poses, testing::SmallRig());
  }
}

TEST(SkipHiddenBackFaces, ABoxTheNearPlaneCutsIsDrawnTwoSided) {
  scenes::SceneBuilder builder = testing::FlatGroundBuilder(10.0f);
  testing::AddBoxObject(builder, scenes::PartLabel::kObstacle, {0, 0, 2}, {2, 2, 2}, 1);  // faces at z = 1 and 3
  const scenes::Scene scene = std::move(builder).Finish();
  RendererOptions options = testing::SmallRig();
  // 2 cm in front of the box's face at z = 1, turned 60 degrees: the near
  // plane (5 cm) cuts into the box, so part of the view shows its inside.
  const Rigid3 pose = testing::CameraAt(0.5, 1.0, 0.98, 60, 0);
  options.refuse_inside_geometry = false;
  StereoRenderer two_sided([&] {
    RendererOptions o = options;
    o.skip_hidden_back_faces = false;
    return o;
  }());
  two_sided.SetScene(scene);
  ASSERT_GT(two_sided.Render(pose).back_face_fraction, 0.05) << "the pose must show the box's inside";
  ExpectSameAsTwoSided("box", scene, {pose, testing::CameraAt(0.5, 1.0, 0.5, 0, 0), testing::CameraAt(-3, 1.6, -4, 30, 10)},
                       options);
}

}  // namespace
}  // namespace futureloc::render
