#include "predictor/retrieval.h"

#include <gtest/gtest.h>

#include "core/random.h"
#include "predictor/egospace.h"
#include "predictor/ego_frame.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::predictor {
namespace {

// EgoSpace maps of random box worlds seen at random pitch and height: the
// structure the index meets in use (masks by pitch, shadows).
FeatureMatrix RandomMaps(uint64_t seed, int count) {
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
  const EgoSpaceOptions options;
  FeatureMatrix maps(count, options.Cells());
  Rng rng(seed);
  for (int n = 0; n < count; ++n) {
    const testing::BoxWorld world = testing::RandomBoxWorld(rng.NextSeed(), static_cast<int>(rng.UniformInt(0, 10)));
    const double height = rng.Uniform(1.5, 1.85), pitch = rng.Uniform(0.0, 0.4);
    const Rigid3 pose = testing::CameraPose(Eigen::Vector3d(0.0, height, 0.0), 0.0, pitch, rng.Normal(0.0, 0.03));
    const Eigen::Vector3d up = pose.linear().transpose() * Eigen::Vector3d::UnitY();
    const EgoFrame frame = EgoFrame::FromGroundPlane({up, height});
    const EgoSpaceMap map = ComputeEgoSpace(world.RenderDepth(camera, pose), camera, frame, options);
    std::copy(map.values().begin(), map.values().end(), maps.row(n).data());
  }
  return maps;
}

TEST(Retrieval, PrunedSearchEqualsBruteForce) {
  KnnIndex index;
  index.Build(RandomMaps(1, 3000));
  const FeatureMatrix queries = RandomMaps(2, 60);
  size_t exact = 0, found = 0, wanted = 0;
  for (int q = 0; q < queries.rows(); ++q)
    for (int k : {1, 10, 100}) {
      SearchStats stats;
      const std::vector<Neighbour> pruned = index.Search(queries.row(q).data(), k, &stats);
      const std::vector<Neighbour> brute = index.SearchBruteForce(queries.row(q).data(), k);
      ASSERT_EQ(pruned.size(), static_cast<size_t>(k));
      EXPECT_EQ(pruned, brute) << "query " << q << " k " << k;
      for (const Neighbour& n : brute) {
        ++wanted;
        found += std::count(pruned.begin(), pruned.end(), n);
      }
      exact += stats.exact_distances;
    }
  // Recall (the rule: >= 0.99; the index is exact, so 1).
  EXPECT_GE(static_cast<double>(found) / wanted, 0.99);
  EXPECT_EQ(found, wanted);
  // And it prunes: far fewer full distances than brute force's 3000 per query.
  const double per_query = static_cast<double>(exact) / (queries.rows() * 3);
  std::printf("exact distances per query: %.0f of 3000\n", per_query);
  EXPECT_LT(per_query, 1500.0);
}

TEST(Retrieval, HandlesSmallIndexesDuplicatesAndLargeK) {
  FeatureMatrix maps = RandomMaps(5, 20);
  maps.row(7) = maps.row(3);  // an exact duplicate: ties break by index
  KnnIndex index;
  index.Build(maps);
  const std::vector<Neighbour> all = index.Search(maps.row(3).data(), 50);
  ASSERT_EQ(all.size(), 20u);
  EXPECT_EQ(all[0].index, 3u);
  EXPECT_EQ(all[1].index, 7u);
  EXPECT_EQ(all[0].squared_distance, 0.0f);
  EXPECT_EQ(all, index.SearchBruteForce(maps.row(3).data(), 50));
  EXPECT_TRUE(index.Search(maps.row(3).data(), 0).empty());
  KnnIndex empty;
  empty.Build(FeatureMatrix(0, maps.cols()));
  EXPECT_TRUE(empty.Search(maps.row(0).data(), 5).empty());
}

}  // namespace
}  // namespace futureloc::predictor
