#include "predictor/optimizer.h"

#include <gtest/gtest.h>

#include "core/random.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::predictor {
namespace {

TrajectoryBasis WalkBasis() {
  const TrajectoryOptions o;
  Eigen::MatrixXd walks(800, 2 * o.Points());
  for (int i = 0; i < walks.rows(); ++i)
    walks.row(i) = testing::SyntheticWalk(static_cast<uint64_t>(i), o.Points(), o.rate_hz).transpose();
  return TrajectoryBasis::LearnPca(walks, 0.99);
}

// A map with a wall of height `height` across the way ahead between z0 and
// z1 for x0 < x < x1.
EgoSpaceMap WallMap(double z0, double z1, double x0, double x1, double height) {
  EgoSpaceOptions o;
  EgoSpaceMap map(o);
  for (int i = 0; i < o.radial_samples; ++i)
    for (int j = 0; j < o.angular_samples; ++j) {
      const Eigen::Vector2d g = o.GroundPoint(i, j);
      map.at(i, j) = (g.y() > z0 && g.y() < z1 && g.x() > x0 && g.x() < x1) ? static_cast<float>(height) : 0.0f;
    }
  return map;
}

TEST(Optimizer, NeverRaisesTheCost) {
  const TrajectoryBasis basis = WalkBasis();
  const int k = basis.components(), f = basis.points();
  Rng rng(3);
  int improved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // A random map (random walls), a random start, a random reference.
    const double half_width = rng.Uniform(0.5, 5);
    EgoSpaceMap map = WallMap(rng.Uniform(1, 10), rng.Uniform(10, 20), -half_width, half_width, rng.Uniform(0.2, 2));
    for (float& v : map.values())
      if (rng.Bernoulli(0.1)) v = static_cast<float>(rng.Uniform(0, 2));
    Eigen::VectorXd beta(k);
    for (int c = 0; c < k; ++c) beta(c) = rng.Normal(0.0, 3.0);
    std::vector<float> reference(static_cast<size_t>(f));
    for (float& r : reference) r = static_cast<float>(rng.Bernoulli(0.5) ? 0.0 : rng.Uniform(0, 1));
    const Eigen::VectorXd lower = Eigen::VectorXd::Constant(k, -20), upper = Eigen::VectorXd::Constant(k, 20);
    const OptimizationResult result = OptimizeTrajectory(map, basis, beta, reference.data(), lower, upper);
    EXPECT_LE(result.final_cost, result.initial_cost);
    EXPECT_DOUBLE_EQ(result.initial_cost, OcclusionCost(map, basis, beta, reference.data()));
    EXPECT_DOUBLE_EQ(result.final_cost, OcclusionCost(map, basis, result.beta, reference.data()));
    EXPECT_LE(result.iterations, OptimizerOptions().max_iterations);
    EXPECT_TRUE((result.beta.array() >= lower.array() - 1e-12).all() && (result.beta.array() <= upper.array() + 1e-12).all());
    if (result.final_cost < result.initial_cost - 1e-9) ++improved;
  }
  EXPECT_GT(improved, 50);
}

// A retrieved trajectory that clips an obstacle which its own training image
// did not have (reference 0): the optimised one is moved clear of it, and
// its cost falls to (near) zero. (The optimisation refines a retrieved
// trajectory; it is not a planner, and the retrieval gives the start.)
TEST(Optimizer, MovesATrajectoryOffAnObstacle) {
  const TrajectoryBasis basis = WalkBasis();
  const TrajectoryOptions o;
  const Eigen::VectorXd straight = testing::WalkThrough({{0.0, 30.0}}, 1.2, o.Points(), o.rate_hz);
  const Eigen::VectorXd beta = basis.Encode(straight);
  const EgoSpaceMap map = WallMap(4.0, 6.0, -3.0, 0.15, 1.0);  // the trajectory runs 0.15 m inside its left edge
  const std::vector<float> reference(static_cast<size_t>(o.Points()), 0.0f);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(beta.size(), -30), upper = Eigen::VectorXd::Constant(beta.size(), 30);
  const OptimizationResult result = OptimizeTrajectory(map, basis, beta, reference.data(), lower, upper);
  EXPECT_GT(result.initial_cost, 1.0);
  EXPECT_LT(result.final_cost, 0.1 * result.initial_cost) << result.initial_cost << " -> " << result.final_cost;
  // Zero cost is the global minimum: the optimiser stops there at once.
  const std::vector<float> generous(static_cast<size_t>(o.Points()), 2.0f);
  const OptimizationResult at_zero = OptimizeTrajectory(map, basis, beta, generous.data(), lower, upper);
  EXPECT_EQ(at_zero.initial_cost, 0.0);
  EXPECT_EQ(at_zero.iterations, 0);
  EXPECT_EQ(at_zero.beta, beta);
}

// The paper's point: a trajectory that was itself partly occluded in
// training (reference cost high behind the obstacle) may keep passing
// behind the obstacle in the test image: the hinge does not push it out.
TEST(Optimizer, APartlyOccludedTrainingTrajectoryMayStayOccluded) {
  const TrajectoryBasis basis = WalkBasis();
  const TrajectoryOptions o;
  const Eigen::VectorXd path = testing::WalkThrough({{0.0, 30.0}}, 1.2, o.Points(), o.rate_hz);
  const Eigen::VectorXd beta = basis.Encode(path);
  const EgoSpaceMap map = WallMap(4.0, 6.0, -1.0, 1.0, 1.0);
  std::vector<float> reference(static_cast<size_t>(o.Points()));
  for (int i = 0; i < o.Points(); ++i) {
    const Eigen::Vector2d p = basis.Point(beta, i);
    reference[static_cast<size_t>(i)] = static_cast<float>(map.Evaluate(p.x(), p.y()));  // the same occlusion in training
  }
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(beta.size(), -30), upper = Eigen::VectorXd::Constant(beta.size(), 30);
  const OptimizationResult result = OptimizeTrajectory(map, basis, beta, reference.data(), lower, upper);
  EXPECT_EQ(result.initial_cost, 0.0);
  EXPECT_EQ(result.beta, beta);
}

}  // namespace
}  // namespace futureloc::predictor
