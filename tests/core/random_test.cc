#include "core/random.h"

#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace futureloc {
namespace {

std::vector<uint64_t> Draw(Rng rng, int n) {
  std::vector<uint64_t> values;
  for (int i = 0; i < n; ++i) values.push_back(rng.NextU64());
  return values;
}

TEST(Random, SameSeedSameSequence) {
  EXPECT_EQ(Draw(Rng(42), 100), Draw(Rng(42), 100));
  EXPECT_EQ(Draw(Rng::Derive(42, "walker/3"), 100), Draw(Rng::Derive(42, "walker/3"), 100));
}

TEST(Random, DifferentSeedsAndStreamsDiffer) {
  EXPECT_NE(Draw(Rng(42), 10), Draw(Rng(43), 10));
  EXPECT_NE(Draw(Rng::Derive(42, "walker/3"), 10), Draw(Rng::Derive(42, "walker/4"), 10));
  EXPECT_NE(Draw(Rng::Derive(42, "a"), 10), Draw(Rng::Derive(43, "a"), 10));
}

TEST(Random, SeedZeroIsASeedLikeAnyOther) {
  const auto zero = Draw(Rng(0), 50);
  EXPECT_EQ(zero, Draw(Rng(0), 50));
  EXPECT_NE(zero, Draw(Rng(1), 50));
  // Not degenerate: the values are all different.
  EXPECT_EQ(std::set<uint64_t>(zero.begin(), zero.end()).size(), zero.size());
}

TEST(Random, TwoDrawsInARowDiffer) {
  Rng rng(7);
  EXPECT_NE(rng.NextU64(), rng.NextU64());
}

TEST(Random, UniformStaysInRangeWithTheRightMoments) {
  Rng rng(1);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
}

TEST(Random, UniformIntCoversEveryValueEvenly) {
  Rng rng(3);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) counts[rng.UniformInt(uint64_t{7})]++;
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 0.05 * n / 7.0);
  for (int i = 0; i < 1000; ++i) {
    const int64_t v = rng.UniformInt(-3, 3);
    EXPECT_GE(v, -3);
    EXPECT_LE(v, 3);
  }
}

TEST(Random, NormalHasMeanZeroAndUnitVariance) {
  Rng rng(5);
  double sum = 0.0, sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
}

}  // namespace
}  // namespace futureloc
