// Properties that make each family useful (docs/scenes.md): walkable ground
// in a documented range, occluders of many heights, destinations on walkable
// ground, and options that are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "core/error.h"
#include "scenes/families.h"
#include "scenes/ground_grid.h"

namespace futureloc::scenes {
namespace {

struct FamilyExpectation {
  std::string family;
  double walkable_min, walkable_max;  // walkable area / ground area, docs/scenes.md
};

class FamilyProperties : public ::testing::TestWithParam<FamilyExpectation> {};

// Height above the ground of each object instance that stands on it.
std::vector<float> InstanceHeights(const Scene& scene) {
  std::map<uint32_t, std::pair<float, float>> extent;  // instance -> (lowest, highest) y
  for (const Mesh& mesh : scene.meshes) {
    if (mesh.label != PartLabel::kWall && mesh.label != PartLabel::kObstacle && mesh.label != PartLabel::kProp)
      continue;
    auto [it, inserted] = extent.try_emplace(mesh.instance_id, 1e9f, -1e9f);
    for (const auto& p : mesh.positions) {
      it->second.first = std::min(it->second.first, p.y());
      it->second.second = std::max(it->second.second, p.y());
    }
  }
  std::vector<float> heights;
  for (const auto& [id, range] : extent)
    if (range.first <= 0.3f) heights.push_back(range.second);  // hanging signs and roofs do not stand on the ground
  return heights;
}

TEST_P(FamilyProperties, WalkableFractionIsInItsDocumentedRange) {
  const FamilyExpectation& e = GetParam();
  for (uint64_t seed = 0; seed < 5; ++seed) {
    const Scene scene = MakeScene(e.family, seed);
    const GroundGrid grid = RasterizeGround(scene);
    const double fraction = grid.FreeArea() / grid.GroundArea();
    EXPECT_GE(fraction, e.walkable_min) << e.family << " seed " << seed;
    EXPECT_LE(fraction, e.walkable_max) << e.family << " seed " << seed;
    EXPECT_GT(grid.FreeArea(), 300.0) << e.family << " seed " << seed << ": too little room to walk";
  }
}

TEST_P(FamilyProperties, OccludersSpanLowToTallerThanThreeMetres) {
  const FamilyExpectation& e = GetParam();
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const std::vector<float> heights = InstanceHeights(MakeScene(e.family, seed));
    const auto count = [&](float lo, float hi) {
      return std::count_if(heights.begin(), heights.end(), [&](float h) { return h >= lo && h < hi; });
    };
    EXPECT_GE(count(0.3f, 1.2f), 3) << e.family << ": few low occluders (0.3-1.2 m)";
    EXPECT_GE(count(1.2f, 2.3f), 3) << e.family << ": few mid occluders (1.2-2.3 m)";
    EXPECT_GE(count(3.0f, 100.0f), 1) << e.family << ": nothing over 3 m";
    EXPECT_LE(*std::min_element(heights.begin(), heights.end()), 1.0f);
  }
}

TEST_P(FamilyProperties, DestinationsLieOnWalkableGround) {
  const FamilyExpectation& e = GetParam();
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const Scene scene = MakeScene(e.family, seed);
    const GroundGrid grid = RasterizeGround(scene);
    ASSERT_GE(scene.pois.size(), 8u) << e.family;
    int near_free = 0;
    for (const PointOfInterest& poi : scene.pois) {
      bool found = false;
      for (float dx = -0.5f; dx <= 0.5f && !found; dx += 0.1f)
        for (float dz = -0.5f; dz <= 0.5f && !found; dz += 0.1f)
          found = grid.IsFree(poi.position.x() + dx, poi.position.z() + dz);
      near_free += found;
    }
    EXPECT_GE(near_free, static_cast<int>(0.9 * scene.pois.size()))
        << e.family << " seed " << seed << ": " << scene.pois.size() - near_free << " destinations off walkable ground";
  }
}

TEST_P(FamilyProperties, SceneFitsIndoorOrOutdoorScale) {
  const FamilyExpectation& e = GetParam();
  const Scene scene = MakeScene(e.family, 2);
  const FamilyInfo* info = FindFamily(e.family);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(scene.info.environment, info->environment);
  const Eigen::Vector3f size = scene.Bounds().sizes();
  EXPECT_LT(std::max(size.x(), size.z()), 200.0f);
  EXPECT_GT(std::min(size.x(), size.z()), 15.0f);
  EXPECT_LT(scene.TriangleCount(), 200000u);
  // Every surface has a procedural texture with two distinct colours (stereo needs texture).
  for (const Material& m : scene.materials) EXPECT_GT((m.color_a - m.color_b).norm(), 0.02f) << m.name;
}

TEST_P(FamilyProperties, SizeOptionScalesTheLayout) {
  const FamilyExpectation& e = GetParam();
  const float small = MakeScene(e.family, 4, {{"size", 0.6}}).Bounds().sizes().maxCoeff();
  const float large = MakeScene(e.family, 4, {{"size", 1.6}}).Bounds().sizes().maxCoeff();
  EXPECT_GT(large, small);
}

INSTANTIATE_TEST_SUITE_P(
    AllFamilies, FamilyProperties,
    ::testing::Values(FamilyExpectation{"mall", 0.80, 0.95}, FamilyExpectation{"grocery", 0.80, 0.93},
                      FamilyExpectation{"showroom", 0.75, 0.92}, FamilyExpectation{"office", 0.75, 0.92},
                      FamilyExpectation{"campus", 0.65, 0.90}, FamilyExpectation{"park", 0.90, 0.99},
                      FamilyExpectation{"street", 0.50, 0.75}, FamilyExpectation{"busstop", 0.88, 0.98}),
    [](const auto& test) { return test.param.family; });

TEST(FamilyOptions, BadOptionsNameTheFamilyAndTheOption) {
  const auto expect_error = [](const FamilyOptions& options, const std::string& fragment) {
    try {
      MakeScene("mall", 1, options);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("mall"), std::string::npos) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  };
  expect_error({{"colour", 1.0}}, "unknown option 'colour'");
  expect_error({{"corridor_width", 100.0}}, "outside its range");
  expect_error({{"shops_per_side", 3.5}}, "whole number");
  expect_error({{"density", std::nan("")}}, "not a finite number");
  EXPECT_THROW(MakeScene("castle", 1), InputError);
  EXPECT_THROW(ParseOptionAssignment("density"), InputError);
  EXPECT_THROW(ParseOptionAssignment("density=lots"), InputError);
  EXPECT_EQ(ParseOptionAssignment("density=1.5").second, 1.5);
}

TEST(FamilyOptions, ExtremeOptionsStillMakeValidScenes) {
  for (const FamilyInfo& family : Families())
    for (const FamilyOptions& options :
         {FamilyOptions{{"density", 0.0}}, FamilyOptions{{"density", 4.0}},
          FamilyOptions{{"height_scale", 3.0}, {"size", 0.5}}, FamilyOptions{{"height_scale", 0.25}, {"size", 2.0}}})
      EXPECT_NO_THROW(MakeScene(family.name, 5, options)) << family.name;
}

}  // namespace
}  // namespace futureloc::scenes
