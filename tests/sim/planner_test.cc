// Planner outcomes are statuses, never bad paths; paths are collision-free
// under Bullet at fine resolution; runs repeat for the same seed.
#include "sim/planner.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/families.h"
#include "tests/test_utility/synthetic_scenes.h"

namespace futureloc::sim {
namespace {

using scenes::PartLabel;

struct World {
  scenes::Scene scene;
  std::unique_ptr<CollisionWorld> world;
  std::unique_ptr<WalkableMap> map;
  std::unique_ptr<Planner> planner;
  explicit World(scenes::Scene s) : scene(std::move(s)) {
    world = std::make_unique<CollisionWorld>(scene);
    map = std::make_unique<WalkableMap>(scene, *world);
    planner = std::make_unique<Planner>(*map, *world);
  }
};

// A wall across the middle with a gap at one end, and a closed pen.
scenes::Scene Obstacles() {
  auto builder = testing::FlatGroundBuilder(12.0f);
  testing::AddBoxObject(builder, PartLabel::kWall, {-3, 0, 0}, {18, 2.5f, 0.3f});  // x from -12 to 6: the gap is 6..12
  testing::AddBoxObject(builder, PartLabel::kWall, {-8, 0, 6}, {4.2f, 2, 0.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {-8, 0, 10}, {4.2f, 2, 0.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {-10, 0, 8}, {0.2f, 2, 4.2f});
  testing::AddBoxObject(builder, PartLabel::kWall, {-6, 0, 8}, {0.2f, 2, 4.2f});
  return std::move(builder).Finish();
}

// Every path point is checked again here, independently: Bullet capsules every 2 cm.
void ExpectCollisionFree(const World& w, const std::vector<Eigen::Vector2d>& path) {
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double length = (path[i + 1] - path[i]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.02)));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = path[i] + (static_cast<double>(k) / steps) * (path[i + 1] - path[i]);
      ASSERT_TRUE(w.world->CapsuleFree({p.x(), 0.0, p.y()}, 0.25, 1.8)) << "collision at " << p.transpose();
    }
  }
}

TEST(Planner, GoesRoundTheWallWithAFreePath) {
  const World w(Obstacles());
  for (PlannerKind kind : {PlannerKind::kRrtConnect, PlannerKind::kRrtStar, PlannerKind::kPrmStar, PlannerKind::kLazyPrmStar}) {
    PlanOptions options;
    options.planner = kind;
    options.seed = 5;
    const PlanResult result = w.planner->Plan({-5, -5}, {-5, 5}, options);
    ASSERT_TRUE(result.solved()) << PlannerName(kind) << ": " << result.message;
    EXPECT_EQ((result.path.front() - Eigen::Vector2d(-5, -5)).norm(), 0.0);
    EXPECT_EQ((result.path.back() - Eigen::Vector2d(-5, 5)).norm(), 0.0);
    // It must pass through the gap beyond x = 6: at least 2 * sqrt(11^2 + 5^2) m.
    EXPECT_GT(result.length_m, 24.0) << PlannerName(kind);
    EXPECT_LT(result.length_m, 40.0) << PlannerName(kind) << ": simplification should leave a short path";
    ExpectCollisionFree(w, result.path);
  }
}

TEST(Planner, FailuresAreStatusesNotPaths) {
  const World w(Obstacles());
  PlanOptions options;
  const auto expect = [&](const Eigen::Vector2d& start, const Eigen::Vector2d& goal, PlanStatus status,
                          const PlanOptions& o) {
    const PlanResult r = w.planner->Plan(start, goal, o);
    EXPECT_EQ(r.status, status) << PlanStatusName(r.status) << ": " << r.message;
    EXPECT_TRUE(r.path.empty());
    EXPECT_FALSE(r.message.empty());
  };
  expect({-2, 0}, {5, 5}, PlanStatus::kInvalidStart, options);  // inside the wall
  expect({5, 5}, {-2, 0.1}, PlanStatus::kInvalidGoal, options);
  expect({5, 5}, {30, 5}, PlanStatus::kInvalidGoal, options);  // off the ground
  expect({5, 5}, {-8, 8}, PlanStatus::kUnreachable, options);  // inside the pen
  expect({std::nan(""), 0}, {5, 5}, PlanStatus::kInvalidStart, options);
  PlanOptions tiny = options;
  tiny.max_iterations = 2;  // no way round the wall in two iterations
  const PlanResult r = w.planner->Plan({-5, -5}, {-5, 5}, tiny);
  EXPECT_TRUE(r.status == PlanStatus::kTimeout || r.status == PlanStatus::kApproximate) << PlanStatusName(r.status);
  EXPECT_TRUE(r.path.empty());
  EXPECT_FALSE(r.message.empty());
  PlanOptions bad = options;
  bad.check_resolution_m = 0.0;
  EXPECT_THROW(w.planner->Plan({-5, -5}, {-5, 5}, bad), InputError);
}

TEST(Planner, SameSeedSamePathWhateverRanBefore) {
  const World w(scenes::MakeScene("office", 3));
  Rng rng(11);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> queries;
  while (queries.size() < 6) {
    const auto a = w.map->Sample(rng, w.map->largest_component()), b = w.map->Sample(rng, w.map->largest_component());
    if (a && b && (*a - *b).norm() > 8.0) queries.push_back({*a, *b});
  }
  for (PlannerKind kind : {PlannerKind::kRrtConnect, PlannerKind::kRrtStar, PlannerKind::kLazyPrmStar}) {
    PlanOptions options;
    options.planner = kind;
    options.seed = 21;
    const PlanResult first = w.planner->Plan(queries[0].first, queries[0].second, options);
    ASSERT_TRUE(first.solved()) << first.message;
    for (size_t i = 1; i < queries.size(); ++i) w.planner->Plan(queries[i].first, queries[i].second, options);
    const PlanResult again = w.planner->Plan(queries[0].first, queries[0].second, options);
    EXPECT_EQ(first.path, again.path) << PlannerName(kind);
    options.seed = 22;
    const PlanResult other = w.planner->Plan(queries[0].first, queries[0].second, options);
    EXPECT_TRUE(other.solved());
  }
}

TEST(Planner, SolvesRandomQueriesInEveryFamily) {
  // Statistics over many queries (not one lucky run): every query between
  // two points of the main walkable region is solved, and every path passes
  // the independent Bullet check.
  for (const scenes::FamilyInfo& family : scenes::Families()) {
    const World w(scenes::MakeScene(family.name, 2));
    Rng rng(HashString(family.name));
    int solved = 0, total = 0;
    for (int q = 0; q < 8; ++q) {
      const auto a = w.map->Sample(rng, w.map->largest_component()), b = w.map->Sample(rng, w.map->largest_component());
      if (!a || !b) continue;
      PlanOptions options;
      options.seed = static_cast<uint64_t>(q);
      const PlanResult r = w.planner->Plan(*a, *b, options);
      ++total;
      if (r.solved()) {
        ++solved;
        ExpectCollisionFree(w, r.path);
      } else {
        ADD_FAILURE() << family.name << ": " << PlanStatusName(r.status) << ": " << r.message;
      }
    }
    EXPECT_EQ(solved, total) << family.name;
  }
}

}  // namespace
}  // namespace futureloc::sim
