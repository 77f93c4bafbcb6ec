// Metrics against a set of plausible futures, and the diversity step, on
// hand-made futures whose answers follow from their geometry.
#include "eval/multi_future.h"

#include <algorithm>
#include <numeric>

#include <gtest/gtest.h>

namespace futureloc::eval {
namespace {

constexpr double kRate = 2.0;
constexpr size_t kPoints = 30;

// A walk at 1 m/s along z that drifts sideways at `lateral` m/s (x to the left).
Trajectory2d Branch(double lateral, double offset_x = 0.0) {
  Trajectory2d path;
  for (size_t i = 1; i <= kPoints; ++i) {
    const double t = static_cast<double>(i) / kRate;
    path.emplace_back(offset_x + lateral * t, t);
  }
  return path;
}

predictor::PlausibleFuture Future(const Trajectory2d& ego, double weight, int route_class) {
  predictor::PlausibleFuture f;
  f.weight = weight;
  f.route_class = route_class;
  f.ego = ego;
  for (const Eigen::Vector2d& p : ego) {
    f.camera.emplace_back(-p.x(), 1.6, p.y());  // a level camera 1.6 m above the ground
    f.world.push_back(f.camera.back());
  }
  return f;
}

PlausibleFutureSet SetOf(std::vector<predictor::PlausibleFuture> futures) {
  PlausibleFutureSet set;
  set.futures = std::move(futures);
  return set;
}

std::vector<Trajectory3d> CameraPathsOf(const std::vector<Trajectory2d>& paths) {
  std::vector<Trajectory3d> out;
  for (const Trajectory2d& path : paths) out.push_back(Future(path, 1.0, 0).camera);
  return out;
}

TEST(Coverage, ASetOfOnlyTheTrueFutureGivesExactlyThePrecision) {
  const Trajectory2d truth = Branch(0.1);
  const PlausibleFutureSet set = SetOf({Future(truth, 1.0, 0)});
  // Predictions at various distances from the truth, some inside epsilon in
  // some windows only (they drift away with time).
  std::vector<Trajectory2d> predicted;
  for (const double lateral : {0.5, -0.35, 0.25, 0.2, 0.12})
    for (const double offset : {2.0, -1.0, 0.3}) predicted.push_back(Branch(lateral, offset));
  const size_t max_k = predicted.size() + 3;  // beyond the predictions too
  int precise_cells = 0;
  for (const TimeWindow& window : PaperWindows()) {
    const std::vector<double> coverage = CoverageByK(predicted, set, max_k, window, kRate);
    const std::vector<double> coverage_3d = CoverageByK(CameraPathsOf(predicted), set, max_k, window, kRate);
    ASSERT_EQ(coverage.size(), max_k);
    for (size_t k = 1; k <= max_k; ++k) {
      const double precise = IsPrecise(predicted, truth, k, window, kRate) ? 1.0 : 0.0;
      EXPECT_EQ(coverage[k - 1], precise) << "k " << k << " window " << window.end_s;
      EXPECT_EQ(coverage_3d[k - 1], precise) << "k " << k << " window " << window.end_s;
      precise_cells += precise > 0.0;
    }
  }
  // The case holds both outcomes: it can tell a wrong coverage from the precision.
  EXPECT_GT(precise_cells, 0);
  EXPECT_LT(precise_cells, static_cast<int>(3 * max_k));
}

TEST(Coverage, PredictionsDownOneOfTwoEquallyLikelyBranchesCoverHalfTheSet) {
  // Left and right branches, 0.8 m/s apart sideways: more than 3 m apart by
  // t = 5 s, so nothing within 1.5 m of one is within 1.5 m of the other.
  const Trajectory2d left = Branch(0.4), right = Branch(-0.4);
  const PlausibleFutureSet set = SetOf({Future(left, 0.5, 0), Future(right, 0.5, 1)});
  const std::vector<Trajectory2d> down_the_left = {left, Branch(0.45), Branch(0.35, 0.2)};
  for (const TimeWindow& window : PaperWindows()) {
    for (const double c : CoverageByK(down_the_left, set, 3, window, kRate)) EXPECT_DOUBLE_EQ(c, 0.5);
    // One down each branch covers the whole set from k = 2 on.
    const std::vector<double> both = CoverageByK({left, right}, set, 2, window, kRate);
    EXPECT_DOUBLE_EQ(both[0], 0.5);
    EXPECT_DOUBLE_EQ(both[1], 1.0);
  }
}

TEST(BestPossiblePrecision, IsOneWithAsManyPicksAsFuturesAndTheLargestWeightWithOneWhenFarApart) {
  // Three routes far apart (1 m/s apart sideways), unequal weights.
  const PlausibleFutureSet set =
      SetOf({Future(Branch(0.0), 0.3, 0), Future(Branch(1.0), 0.5, 1), Future(Branch(-1.0), 0.2, 2)});
  for (const TimeWindow& window : PaperWindows()) {
    bool exact = false;
    EXPECT_DOUBLE_EQ(BestPossiblePrecision(set, 1, window, kRate, 1.5, &exact), 0.5);
    EXPECT_TRUE(exact);
    EXPECT_DOUBLE_EQ(BestPossiblePrecision(set, 2, window, kRate), 0.8);
    for (const size_t k : {3, 4, 100}) EXPECT_DOUBLE_EQ(BestPossiblePrecision(set, k, window, kRate), 1.0) << k;
    EXPECT_EQ(BestPossiblePrecision(set, 0, window, kRate), 0.0);
  }
}

TEST(BestPossiblePrecision, OnePickCoversFuturesWithinEpsilonOfIt) {
  // Two variants of one route 1 m apart, and a third route far away with the
  // largest single weight: one pick on the route covers both variants.
  const PlausibleFutureSet set =
      SetOf({Future(Branch(0.0), 0.3, 0), Future(Branch(0.0, 1.0), 0.3, 0), Future(Branch(1.5), 0.4, 1)});
  for (const TimeWindow& window : PaperWindows()) EXPECT_DOUBLE_EQ(BestPossiblePrecision(set, 1, window, kRate), 0.6);
  // Coverage by the chosen future is what the bound is made of: no single
  // future of the set covers more.
  const TimeWindow last = PaperWindows().back();
  for (const predictor::PlausibleFuture& f : set.futures)
    EXPECT_LE(CoverageByK({f.ego}, set, 1, last, kRate).front(), 0.6 + 1e-12);
}

TEST(BestPossiblePrecision, ManyFuturesAreChosenGreedilyAndSaySo) {
  // 30 routes far apart: C(30, 10) choices are too many to enumerate; greedy
  // picks the ten heaviest, which is optimal when no two overlap.
  std::vector<predictor::PlausibleFuture> futures;
  std::vector<double> weights;
  double total = 0.0;
  for (int j = 0; j < 30; ++j) total += j + 1.0;
  for (int j = 0; j < 30; ++j) {
    weights.push_back((j + 1.0) / total);
    futures.push_back(Future(Branch(0.5 * (j - 15)), weights.back(), j));
  }
  const PlausibleFutureSet set = SetOf(futures);
  std::sort(weights.rbegin(), weights.rend());
  bool exact = true;
  const double greedy = BestPossiblePrecision(set, 10, PaperWindows().back(), kRate, 1.5, &exact);
  EXPECT_FALSE(exact);
  EXPECT_NEAR(greedy, std::accumulate(weights.begin(), weights.begin() + 10, 0.0), 1e-12);
  // Few choices are enumerated.
  BestPossiblePrecision(set, 2, PaperWindows().back(), kRate, 1.5, &exact);
  EXPECT_TRUE(exact);
}

TEST(NonMaximumSuppression, DefersNearDuplicatesKeepsTheLengthAndBothOrders) {
  const Trajectory2d a = Branch(0.0), b = Branch(0.6), c = Branch(-0.6);
  // a, a nearly, b, a nearly, c, b nearly.
  const std::vector<Trajectory2d> ranked = {a, Branch(0.0, 0.2), b, Branch(0.02), c, Branch(0.6, -0.3)};
  const std::vector<size_t> order = NonMaximumSuppressionOrder(ranked, 1.0);
  EXPECT_EQ(order, (std::vector<size_t>{0, 2, 4, 1, 3, 5}));
  // Radius 0 suppresses nothing, even exact duplicates.
  std::vector<size_t> identity(ranked.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(NonMaximumSuppressionOrder(ranked, 0.0), identity);
  EXPECT_EQ(NonMaximumSuppressionOrder({a, a, a}, 0.0), (std::vector<size_t>{0, 1, 2}));
  // A large radius keeps only the first ahead; the rest follow in order.
  EXPECT_EQ(NonMaximumSuppressionOrder(ranked, 1000.0), identity);
  EXPECT_EQ(NonMaximumSuppressionOrder({}, 1.0), std::vector<size_t>{});
}

TEST(NonMaximumSuppression, ReachesASecondRouteSoonerAndKeepsPrecisionAtTheLargestK) {
  // The ranking's first three are one route; the truth is the fourth's.
  const Trajectory2d truth = Branch(-0.6);
  const std::vector<Trajectory2d> ranked = {Branch(0.3), Branch(0.3, 0.3), Branch(0.32), Branch(-0.6, 0.2)};
  std::vector<Trajectory2d> diverse;
  for (const size_t i : NonMaximumSuppressionOrder(ranked, 1.5)) diverse.push_back(ranked[i]);
  ASSERT_EQ(diverse.size(), ranked.size());
  for (const TimeWindow& window : {PaperWindows()[1], PaperWindows()[2]}) {
    EXPECT_FALSE(IsPrecise(ranked, truth, 2, window, kRate));
    EXPECT_TRUE(IsPrecise(diverse, truth, 2, window, kRate));
  }
  for (const TimeWindow& window : PaperWindows())
    EXPECT_EQ(BestMaxDistanceByK(diverse, truth, 4, window, kRate).back(),
              BestMaxDistanceByK(ranked, truth, 4, window, kRate).back());
}

}  // namespace
}  // namespace futureloc::eval
