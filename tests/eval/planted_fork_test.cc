// Multi-future ground truth on a planted fork, end to end (issue 19): the
// set sim/plausible_futures.h plans there holds both branches as distinct
// classes, and predictions down one branch cover about half of it once the
// branches have parted (all of it before they do).
#include <gtest/gtest.h>

#include "eval/multi_future.h"
#include "sim/collision_world.h"
#include "sim/plausible_futures.h"
#include "sim/walkable_map.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::eval {
namespace {

TEST(PlantedFork, PredictionsDownOneBranchCoverHalfTheSetOnceTheBranchesPart) {
  const scenes::Scene scene = testing::ForkScene();
  const sim::CollisionWorld world(scene);
  const sim::WalkableMap map(scene, world);
  const std::vector<sim::Destination> ends = {{{-2.5, 8.0}, "left", sim::PassingMeaning()},
                                              {{2.5, 8.0}, "right", sim::PassingMeaning()}};
  const sim::PlausibleFuturePlanner planner(world, map, ends, sim::EpisodeOptions{});
  sim::WearerState wearer;
  wearer.position = {0.0, -7.0};
  wearer.speed_mps = wearer.preferred_speed_mps = 1.1;
  sim::PlausibleFutureOptions options;
  options.random_destinations = 0;
  // The left branch as planned, then walked: the recorded future.
  const std::vector<Eigen::Vector2d> standing(30, wearer.position);
  std::vector<Eigen::Vector2d> left;
  for (const sim::PlannedFuture& f : planner.Futures(wearer, standing, 2.0, 1, options))
    if (f.destination == "left") left = f.points;
  ASSERT_EQ(left.size(), 30u);
  wearer.heading_for = ends[0].point;
  const std::vector<sim::PlannedFuture> planned = planner.Futures(wearer, left, 2.0, 1, options);

  // As a record holds it; the world's (x, z) stand in for the ego frame, in
  // which the predictions are given too.
  PlausibleFutureSet set;
  for (const sim::PlannedFuture& f : planned) {
    predictor::PlausibleFuture future;
    future.weight = f.weight;
    future.route_class = f.route_class;
    future.destination = f.destination;
    future.ego = f.points;
    set.futures.push_back(future);
  }
  ASSERT_EQ(set.futures.size(), 2u);
  EXPECT_EQ(set.ClassCount(), 2);
  const std::vector<predictor::Trajectory2d> down_the_left = {left};
  const std::vector<TimeWindow> windows = PaperWindows();
  // The first 2 s: both still near the corridor's foot, within 1.5 m of
  // each other (taut, they head for the corridor's two exits from the start).
  EXPECT_NEAR(CoverageByK(down_the_left, set, 1, TimeWindow{0.0, 2.0}, 2.0)[0], 1.0, 1e-9);
  // 10-15 s: in their channels, 5 m apart; each was as likely.
  EXPECT_NEAR(CoverageByK(down_the_left, set, 1, windows[2], 2.0)[0], 0.5, 0.05);
  // Both branches predicted: all of it; and no method does better with one.
  EXPECT_NEAR(BestPossiblePrecision(set, 2, windows[2], 2.0), 1.0, 1e-9);
  EXPECT_NEAR(BestPossiblePrecision(set, 1, windows[2], 2.0), 0.5, 0.05);
}

}  // namespace
}  // namespace futureloc::eval
