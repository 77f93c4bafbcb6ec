// Export through assimp and import back: labels, instance ids, materials,
// geometry and, for .glb, the points of interest and the scene's family and
// seed. Geometry is exact to float tolerance: assimp's glTF exporter always
// welds vertices closer than a scene-relative epsilon (its enforced
// JoinIdenticalVertices step), which moves them by about one float ulp.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <tuple>

#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/scene_printers.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::scenes {
namespace {

// Ten micrometres: a few float ulps at the 100 m scale of a scene.
constexpr float kFloatTolerance = 1e-5f;

// A mesh as the list of its triangles' corners, which both formats preserve
// even where they re-index vertices.
std::vector<Eigen::Vector3f> Soup(const Mesh& mesh) {
  std::vector<Eigen::Vector3f> corners;
  for (uint32_t i : mesh.indices) corners.push_back(mesh.positions[i]);
  return corners;
}

// Meshes in the order (instance, material name): OBJ importers regroup an
// object's per-material meshes, and mesh order carries no meaning.
std::vector<const Mesh*> Canonical(const Scene& scene) {
  std::vector<const Mesh*> meshes;
  for (const Mesh& m : scene.meshes) meshes.push_back(&m);
  std::stable_sort(meshes.begin(), meshes.end(), [&](const Mesh* a, const Mesh* b) {
    return std::tie(a->instance_id, scene.materials[a->material].name) <
           std::tie(b->instance_id, scene.materials[b->material].name);
  });
  return meshes;
}

void ExpectSameGeometry(const Scene& original, const Scene& loaded, float tolerance) {
  ASSERT_EQ(original.meshes.size(), loaded.meshes.size());
  const auto original_meshes = Canonical(original), loaded_meshes = Canonical(loaded);
  for (size_t m = 0; m < original.meshes.size(); ++m) {
    const Mesh& a = *original_meshes[m];
    const Mesh& b = *loaded_meshes[m];
    EXPECT_EQ(a.label, b.label) << "mesh " << m;
    EXPECT_EQ(a.instance_id, b.instance_id) << "mesh " << m;
    EXPECT_EQ(a.name, b.name) << "mesh " << m;
    EXPECT_EQ(original.materials[a.material], loaded.materials[b.material]) << "mesh " << m;
    const auto sa = Soup(a), sb = Soup(b);
    ASSERT_EQ(sa.size(), sb.size()) << "mesh " << m;
    for (size_t i = 0; i < sa.size(); ++i)
      ASSERT_LE((sa[i] - sb[i]).cwiseAbs().maxCoeff(), tolerance) << "mesh " << m << " corner " << i;
  }
}

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, GlbIsExact) {
  const Scene scene = MakeScene(GetParam(), 11);
  const auto path = testing::ScratchDir() / "scene.glb";
  SaveScene(scene, path);
  const Scene loaded = LoadScene(path);
  EXPECT_EQ(loaded.info, scene.info);
  EXPECT_EQ(loaded.materials, scene.materials);
  EXPECT_EQ(loaded.pois, scene.pois);
  ExpectSameGeometry(scene, loaded, kFloatTolerance);
}

TEST_P(RoundTrip, ObjKeepsLabelsInstancesMaterialsAndGeometry) {
  const Scene scene = MakeScene(GetParam(), 11);
  const auto dir = testing::ScratchDir();
  SaveScene(scene, dir / "scene.obj");
  ASSERT_TRUE(std::filesystem::exists(dir / "scene.mtl"));
  const Scene loaded = LoadScene(dir / "scene.obj");
  ExpectSameGeometry(scene, loaded, kFloatTolerance);
  EXPECT_TRUE(loaded.pois.empty()) << "OBJ has no place for points of interest (documented)";
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, RoundTrip,
                         ::testing::Values("mall", "grocery", "showroom", "office", "campus", "park", "street",
                                           "busstop"));

TEST(RoundTripFiles, NoStagingOrTemporaryFilesRemain) {
  const auto dir = testing::ScratchDir();
  SaveScene(MakeScene("office", 1), dir / "a.obj");
  SaveScene(MakeScene("office", 1), dir / "b.glb");
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.mtl", "a.obj", "b.glb"}));
}

}  // namespace
}  // namespace futureloc::scenes
