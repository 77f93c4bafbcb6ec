// Plausible futures (sim/plausible_futures.h, issue 19): on a planted fork
// the set holds both branches as distinct homotopy classes with the weights
// the behaviour model gives them; the true future is always the set's first;
// sets repeat by seed; kept futures respect the separation and stay on
// walkable ground; a set of one is the true future alone.
#include "sim/plausible_futures.h"

#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

#include "core/geometry.h"
#include "scenes/families.h"
#include "sim/destination_choice.h"
#include "tests/sim/sim_setup.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::sim {
namespace {

using scenes::PartLabel;

using testing::ForkScene;

std::vector<Destination> BranchEnds() {
  return {{{-2.5, 8.0}, "left", PassingMeaning()}, {{2.5, 8.0}, "right", PassingMeaning()}};
}

WearerState AtTheCorridorFoot() {
  WearerState state;
  state.position = {0.0, -7.0};
  state.look_yaw = 0.0;  // north
  state.speed_mps = 1.1;
  state.preferred_speed_mps = 1.1;
  return state;
}

std::vector<Eigen::Vector2d> StandingStill(const Eigen::Vector2d& p) { return std::vector<Eigen::Vector2d>(30, p); }

PlausibleFutureOptions NoRandomPoints() {
  PlausibleFutureOptions options;
  options.random_destinations = 0;
  return options;
}

TEST(PlausibleFutures, AForkGivesBothBranchesAsDistinctClassesOfEqualWeight) {
  const SimSetup setup(ForkScene());
  const PlausibleFuturePlanner planner(*setup.world, *setup.map, BranchEnds(), EpisodeOptions{});
  const WearerState state = AtTheCorridorFoot();
  // First the branches as planned (a wearer standing still as the "truth"),
  // then the left one as the true future.
  const std::vector<PlannedFuture> planned =
      planner.Futures(state, StandingStill(state.position), 2.0, 7, NoRandomPoints());
  ASSERT_EQ(planned.size(), 3u);
  const auto branch = [&](const std::vector<PlannedFuture>& set, const std::string& kind) -> const PlannedFuture& {
    for (const PlannedFuture& f : set)
      if (f.destination == kind) return f;
    ADD_FAILURE() << "no future to " << kind;
    return set.front();
  };
  const PlannedFuture& left = branch(planned, "left");
  const PlannedFuture& right = branch(planned, "right");
  // Both branches have passed the block's end within 15 s: the last points lie in their channels.
  EXPECT_LT(left.points.back().x(), -1.0);
  EXPECT_GT(left.points.back().y(), 2.0);
  EXPECT_GT(right.points.back().x(), 1.0);
  EXPECT_NE(left.route_class, right.route_class);
  EXPECT_NEAR(left.weight, right.weight, 1e-9);

  const std::vector<PlannedFuture> set = planner.Futures(state, left.points, 2.0, 7, NoRandomPoints());
  ASSERT_EQ(set.size(), 2u) << "the planned left branch merges into the true one";
  EXPECT_EQ(set[0].destination, "true");
  EXPECT_EQ(set[0].route_class, 0);
  EXPECT_EQ(set[1].destination, "right");
  EXPECT_EQ(set[1].route_class, 1);
  EXPECT_NEAR(set[0].weight, 0.5, 1e-9);
  EXPECT_NEAR(set[1].weight, 0.5, 1e-9);
}

// The same fork looked at from the side: the left branch in view, the right
// out of it. The behaviour model gives them the ahead probability and the
// rest; the walked branch takes its choice's probability.
TEST(PlausibleFutures, WeightsFollowTheAheadProbabilityAndTheWalkedChoice) {
  const SimSetup setup(ForkScene());
  EpisodeOptions behaviour;
  behaviour.intent.ahead_probability = 0.7;
  const PlausibleFuturePlanner planner(*setup.world, *setup.map, BranchEnds(), behaviour);
  WearerState state = AtTheCorridorFoot();
  state.look_yaw = DegToRad(-50.0);  // the left end 40 degrees off the gaze, the right one 60
  ASSERT_TRUE(DestinationInView(*setup.world, *setup.map, state.position, state.look_yaw, state.eye_height_m,
                                DegToRad(45.0), BranchEnds()[0].point));
  ASSERT_FALSE(DestinationInView(*setup.world, *setup.map, state.position, state.look_yaw, state.eye_height_m,
                                 DegToRad(45.0), BranchEnds()[1].point));
  const std::vector<PlannedFuture> planned =
      planner.Futures(state, StandingStill(state.position), 2.0, 7, NoRandomPoints());
  ASSERT_EQ(planned.size(), 3u);
  // (The standing "truth" without a destination takes the least likely
  // choice's weight, so only the branches' ratio is the model's here.)
  double left_weight = 0.0, right_weight = 0.0;
  for (const PlannedFuture& f : planned) {
    if (f.destination == "left") left_weight = f.weight;
    if (f.destination == "right") right_weight = f.weight;
  }
  EXPECT_NEAR(left_weight / right_weight, 0.7 / 0.3, 1e-9);
  // Walking the right branch: the true future takes the right choice's 0.3,
  // the planned right route is not repeated.
  state.heading_for = BranchEnds()[1].point;
  const PlannedFuture* right = nullptr;
  for (const PlannedFuture& f : planned)
    if (f.destination == "right") right = &f;
  ASSERT_NE(right, nullptr);
  const std::vector<PlannedFuture> set = planner.Futures(state, right->points, 2.0, 7, NoRandomPoints());
  ASSERT_EQ(set.size(), 2u);
  EXPECT_NEAR(set[0].weight, 0.3, 1e-9);
  EXPECT_EQ(set[1].destination, "left");
  EXPECT_NEAR(set[1].weight, 0.7, 1e-9);
  EXPECT_NE(set[0].route_class, set[1].route_class);
}

TEST(PlausibleFutures, RoutesRoundAnObstacleOnDifferentSidesDiffer) {
  auto builder = testing::FlatGroundBuilder(10.0f, scenes::Environment::kIndoor);
  testing::AddBoxObject(builder, PartLabel::kObstacle, {0, 0, 0}, {2.0f, 2.0f, 2.0f});
  const SimSetup setup(std::move(builder).Finish());
  const Eigen::Vector2d start(0, -5);
  const std::vector<Eigen::Vector2d> west = {{-1, -3}, {-2, -1}, {-2, 1}, {-1, 3}, {0, 5}};
  const std::vector<Eigen::Vector2d> east = {{1, -3}, {2, -1}, {2, 1}, {1, 3}, {0, 5}};
  const std::vector<Eigen::Vector2d> wider_west = {{-1.5, -3}, {-2.8, -1}, {-2.8, 1}, {-1.5, 3}, {0, 5}};
  EXPECT_TRUE(DifferentRoutes(*setup.map, start, west, east));
  EXPECT_FALSE(DifferentRoutes(*setup.map, start, west, wider_west));
  // Parting in open space is not a different way round anything.
  const std::vector<Eigen::Vector2d> south_west = {{-3, -7}, {-6, -8}}, south_east = {{3, -7}, {6, -8}};
  EXPECT_FALSE(DifferentRoutes(*setup.map, start, south_west, south_east));
  // A future that is not a number cannot be told apart (and does not hang).
  const std::vector<Eigen::Vector2d> broken = {{std::nan(""), 0.0}};
  EXPECT_FALSE(DifferentRoutes(*setup.map, start, west, broken));
}

// Frames of a real episode: the set's invariants.
TEST(PlausibleFutures, EveryFrameOfAnEpisodeGetsAValidSetThatRepeatsBySeed) {
  for (const std::string family : {"office", "street"}) {
    SCOPED_TRACE(family);
    const SimSetup setup(scenes::MakeScene(family, 3));
    EpisodeOptions behaviour;
    behaviour.seed = 5;
    behaviour.duration_s = 60.0;
    behaviour.crowd = 4;
    const Episode episode = setup.Run(behaviour);
    const PlausibleFuturePlanner planner(*setup.world, *setup.map, SceneDestinations(setup.scene, *setup.map),
                                         behaviour);
    const PlausibleFutureOptions options;
    size_t multi_class = 0, frames = 0;
    double true_weight = 0.0;
    for (size_t step = 0; step + 15 * 30 < episode.frame_count(); step += 60) {
      const WearerState state = WearerStateAt(episode, step);
      ASSERT_TRUE(state.heading_for.has_value());
      std::vector<Eigen::Vector2d> truth;
      for (int j = 1; j <= 30; ++j) {
        const Eigen::Vector3d& p = episode.feet[step + static_cast<size_t>(j) * 15];
        truth.emplace_back(p.x(), p.z());
      }
      const std::vector<PlannedFuture> set = planner.Futures(state, truth, 2.0, step, options);
      ++frames;
      ASSERT_GE(set.size(), 1u);
      ASSERT_LE(set.size(), static_cast<size_t>(options.count));
      EXPECT_EQ(set[0].points, truth) << "the true future is the set's first, unchanged";
      EXPECT_EQ(set[0].route_class, 0);
      double total = 0.0;
      for (size_t i = 0; i < set.size(); ++i) {
        EXPECT_GT(set[i].weight, 0.0);
        total += set[i].weight;
        ASSERT_EQ(set[i].points.size(), truth.size());
        if (i > 0) {
          for (const Eigen::Vector2d& p : set[i].points)
            EXPECT_GT(setup.map->Clearance(p), 0.0) << "a planned future leaves the ground people stand on";
        }
        for (size_t j = 0; j < i; ++j) {
          double separation = 0.0;
          for (size_t k = 0; k < truth.size(); ++k)
            separation = std::max(separation, (set[i].points[k] - set[j].points[k]).norm());
          EXPECT_GE(separation, options.min_separation_m);
        }
      }
      EXPECT_NEAR(total, 1.0, 1e-9);
      true_weight += set[0].weight;
      int classes = 0;
      for (const PlannedFuture& f : set) classes = std::max(classes, f.route_class + 1);
      if (classes > 1) ++multi_class;
      // Standing at a destination, every planned future waits out the stay.
      if (state.depart_in_s >= 0.5)
        for (size_t i = 1; i < set.size(); ++i)
          EXPECT_LT((set[i].points[0] - state.position).norm(), 1e-9) << "a future left before the stay ended";
      // The same seed, the same set, to the bit.
      const auto contents = [](const std::vector<PlannedFuture>& futures) {
        std::vector<std::tuple<std::vector<Eigen::Vector2d>, double, int>> out;
        for (const PlannedFuture& f : futures) out.emplace_back(f.points, f.weight, f.route_class);
        return out;
      };
      EXPECT_EQ(contents(planner.Futures(state, truth, 2.0, step, options)), contents(set));
      // A set of one is the true future alone.
      PlausibleFutureOptions one = options;
      one.count = 1;
      const std::vector<PlannedFuture> single = planner.Futures(state, truth, 2.0, step, one);
      ASSERT_EQ(single.size(), 1u);
      EXPECT_EQ(single[0].points, truth);
      EXPECT_EQ(single[0].weight, 1.0);
    }
    EXPECT_GT(frames, 3u);
    RecordProperty(family + "_mean_true_weight", std::to_string(true_weight / static_cast<double>(frames)));
    RecordProperty(family + "_multi_class_frames", static_cast<int>(multi_class));
  }
}

TEST(PlausibleFutures, OptionsOutOfRangeAreRefused) {
  PlausibleFutureOptions options;
  options.count = 65;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.min_separation_m = 0.0;
  EXPECT_THROW(options.Check(), InputError);
  options = {};
  options.random_destinations = -1;
  EXPECT_THROW(options.Check(), InputError);
  EXPECT_NO_THROW(PlausibleFutureOptions{}.Check());
}

}  // namespace
}  // namespace futureloc::sim
