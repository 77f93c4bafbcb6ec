// Meshes the project did not make: OBJ, PLY and STL written by hand, Y-up
// and Z-up, in metres and millimetres, with the ground found automatically
// or by a name pattern.
#include <gtest/gtest.h>

#include <functional>

#include "core/error.h"

#include "scenes/ground_grid.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::scenes {
namespace {

using Point = Eigen::Vector3f;
using Transform = std::function<Point(const Point&)>;

// A 20 x 20 m floor, a 1 m crate, a 2 x 1 m table top at 0.75 m (upward and
// horizontal, but not ground) and, optionally, a large basement slab 3 m below.
std::string ShowroomObj(const Transform& to_file, bool basement = false) {
  std::string obj;
  int base = 1;
  const auto quad = [&](const std::string& name, const std::array<Point, 4>& corners) {
    obj += "o " + name + "\n";
    for (const Point& p : corners) {
      const Point q = to_file(p);
      obj += "v " + std::to_string(q.x()) + " " + std::to_string(q.y()) + " " + std::to_string(q.z()) + "\n";
    }
    // Counter-clockwise seen from +Y for horizontal quads given in (x0 z0, x0 z1, x1 z1, x1 z0) order.
    obj += "f " + std::to_string(base) + " " + std::to_string(base + 1) + " " + std::to_string(base + 2) + "\n";
    obj += "f " + std::to_string(base) + " " + std::to_string(base + 2) + " " + std::to_string(base + 3) + "\n";
    base += 4;
  };
  quad("Floor_01", {Point(-10, 0, -10), Point(-10, 0, 10), Point(10, 0, 10), Point(10, 0, -10)});
  quad("TableTop", {Point(2, 0.75f, 2), Point(2, 0.75f, 3), Point(4, 0.75f, 3), Point(4, 0.75f, 2)});
  quad("CrateTop", {Point(-3, 1, -3), Point(-3, 1, -2), Point(-2, 1, -2), Point(-2, 1, -3)});
  quad("CrateSide", {Point(-3, 0, -3), Point(-3, 1, -3), Point(-2, 1, -3), Point(-2, 0, -3)});
  if (basement) quad("Basement", {Point(-30, -3, -30), Point(-30, -3, 30), Point(30, -3, 30), Point(30, -3, -30)});
  return obj;
}

const Transform kYUp = [](const Point& p) { return p; };
// A Y-up point (x, y, z) stored in a Z-up file is (x, -z, y).
const Transform kZUp = [](const Point& p) { return Point(p.x(), -p.z(), p.y()); };

size_t GroundTriangles(const Scene& scene) {
  size_t n = 0;
  for (const Mesh& m : scene.meshes)
    if (m.label == PartLabel::kGround) n += m.triangle_count();
  return n;
}

TEST(ExternalMesh, AutomaticGroundIsTheFloorNotTheTable) {
  const auto path = testing::ScratchDir() / "room.obj";
  testing::WriteTextFile(path, ShowroomObj(kYUp));
  const Scene scene = LoadScene(path);
  EXPECT_EQ(scene.info.family, "external");
  EXPECT_EQ(GroundTriangles(scene), 2u);
  const GroundGrid grid = RasterizeGround(scene);
  EXPECT_NEAR(grid.GroundArea(), 400.0, 1e-3);
  EXPECT_FALSE(grid.IsFree(3, 2.5f)) << "under the table top";
  EXPECT_FALSE(grid.IsFree(-2.5f, -2.99f)) << "the crate side";
  EXPECT_TRUE(grid.IsFree(0, 0));
}

TEST(ExternalMesh, ZUpAndMillimetresGiveTheSameScene) {
  const auto dir = testing::ScratchDir();
  testing::WriteTextFile(dir / "y.obj", ShowroomObj(kYUp));
  testing::WriteTextFile(dir / "z.obj", ShowroomObj(kZUp));
  testing::WriteTextFile(dir / "mm.obj", ShowroomObj([](const Point& p) { return Point(1000 * p); }));
  const Scene y_up = LoadScene(dir / "y.obj");
  LoadOptions z_options;
  z_options.up = UpAxis::kZ;
  const Scene z_up = LoadScene(dir / "z.obj", z_options);
  LoadOptions mm;
  mm.unit_scale = 0.001;
  const Scene millimetres = LoadScene(dir / "mm.obj", mm);
  for (const Scene* other : {&z_up, &millimetres}) {
    EXPECT_TRUE(other->Bounds().min().isApprox(y_up.Bounds().min(), 1e-4f));
    EXPECT_TRUE(other->Bounds().max().isApprox(y_up.Bounds().max(), 1e-4f));
    EXPECT_EQ(GroundTriangles(*other), 2u);
  }
  // Read as Y-up, the Z-up file stands on its side: the floor becomes a wall
  // and the only upward surface left is the crate's side.
  EXPECT_LT(RasterizeGround(LoadScene(dir / "z.obj")).GroundArea(), 2.0);
}

TEST(ExternalMesh, GroundPatternOverridesTheLowestLevel) {
  const auto path = testing::ScratchDir() / "basement.obj";
  testing::WriteTextFile(path, ShowroomObj(kYUp, /*basement=*/true));
  const Scene automatic = LoadScene(path);
  const GroundGrid automatic_grid = RasterizeGround(automatic);
  int c = 0, r = 0;
  ASSERT_TRUE(automatic_grid.CellOf(0.05f, 0.05f, c, r));
  EXPECT_FLOAT_EQ(automatic_grid.ground_height[automatic_grid.Index(c, r)], -3.0f)
      << "the lowest big level is the basement";
  LoadOptions options;
  options.ground_pattern = "floor";
  const Scene named = LoadScene(path, options);
  EXPECT_EQ(GroundTriangles(named), 2u);
  EXPECT_NEAR(RasterizeGround(named).GroundArea(), 400.0, 2.0);
  options.ground_pattern = "nothing_matches_this";
  EXPECT_THROW(LoadScene(path, options), InputError);
}

TEST(ExternalMesh, PlyAndStlLoad) {
  const auto dir = testing::ScratchDir();
  testing::WriteTextFile(
      dir / "floor.ply",
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "-5 0 -5\n-5 0 5\n5 0 5\n5 0 -5\n3 0 1 2\n3 0 2 3\n");
  testing::WriteTextFile(
      dir / "floor.stl",
      "solid floor\nfacet normal 0 1 0\nouter loop\nvertex -5 0 -5\nvertex -5 0 5\nvertex 5 0 5\n"
      "endloop\nendfacet\nfacet normal 0 1 0\nouter loop\nvertex -5 0 -5\nvertex 5 0 5\nvertex 5 0 -5\n"
      "endloop\nendfacet\nendsolid floor\n");
  for (const char* name : {"floor.ply", "floor.stl"}) {
    const Scene scene = LoadScene(dir / name);
    EXPECT_EQ(GroundTriangles(scene), 2u) << name;
    EXPECT_NEAR(RasterizeGround(scene).GroundArea(), 100.0, 1e-3) << name;
  }
}

TEST(ExternalMesh, EnvironmentOptionIsRecorded) {
  const auto path = testing::ScratchDir() / "room.obj";
  testing::WriteTextFile(path, ShowroomObj(kYUp));
  LoadOptions options;
  options.environment = Environment::kIndoor;
  EXPECT_TRUE(LoadScene(path, options).indoor());
}

}  // namespace
}  // namespace futureloc::scenes
