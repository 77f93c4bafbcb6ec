// Same (family, seed, options) gives byte-identical .glb files; different
// seeds or options give different scenes; seed 0 is a seed like any other.
#include <gtest/gtest.h>

#include "core/file_io.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/scene_printers.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::scenes {
namespace {

std::string GlbBytes(const Scene& scene, const std::filesystem::path& path) {
  SaveScene(scene, path);
  return ReadFileBytes(path, size_t{1} << 30);
}

class Determinism : public ::testing::TestWithParam<std::string> {};

TEST_P(Determinism, SameSeedSameBytesDifferentSeedDifferentScene) {
  const std::string family = GetParam();
  const auto dir = testing::ScratchDir();
  const std::string a = GlbBytes(MakeScene(family, 7), dir / "a.glb");
  const std::string b = GlbBytes(MakeScene(family, 7), dir / "b.glb");
  EXPECT_EQ(a, b) << family << ": two runs with seed 7 differ";
  const std::string c = GlbBytes(MakeScene(family, 8), dir / "c.glb");
  EXPECT_NE(a, c) << family << ": seeds 7 and 8 give the same scene";
  const Scene zero = MakeScene(family, 0);
  EXPECT_EQ(zero, MakeScene(family, 0));
  EXPECT_NE(zero, MakeScene(family, 1)) << family << ": seed 0 is treated specially";
}

TEST_P(Determinism, OptionsChangeTheScene) {
  const std::string family = GetParam();
  const Scene base = MakeScene(family, 3);
  const Scene denser = MakeScene(family, 3, {{"density", 2.0}});
  const Scene taller = MakeScene(family, 3, {{"height_scale", 2.0}});
  EXPECT_NE(base, denser);
  EXPECT_NE(base, taller);
  EXPECT_GT(denser.TriangleCount(), base.TriangleCount()) << family << ": density 2 did not add clutter";
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, Determinism,
                         ::testing::Values("mall", "grocery", "showroom", "office", "campus", "park", "street",
                                           "busstop"));

}  // namespace
}  // namespace futureloc::scenes
