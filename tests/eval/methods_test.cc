// Each of the paper's methods alone, on hand-made frames with known answers:
// what it retrieves and how its trajectories reach the test frame.
#include "eval/method.h"

#include <gtest/gtest.h>

#include "core/file_io.h"
#include "core/image_io.h"
#include "eval/methods/depth_retrieval.h"
#include "eval/methods/methods.h"
#include "eval/multi_future.h"
#include "predictor/ego_frame.h"
#include "tests/test_utility/box_world.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/training_sets.h"

namespace futureloc::eval {
namespace {
namespace fs = std::filesystem;

const PinholeCamera kCamera = PinholeCamera::FromHorizontalFov(64, 48, 90.0);

// A frame seen from `world_from_camera` over the ground y = 0, walking
// `future_ego` (x, z in its true ego frame), its depth image a constant
// `depth_m` written into the corpus directory.
EvalFrame MakeFrame(const fs::path& corpus, const std::string& name, const Rigid3& world_from_camera,
                    const Trajectory2d& future_ego, double depth_m) {
  EvalFrame f;
  f.true_frame = testing::TrueEgoFrame(world_from_camera);
  f.truth = future_ego;
  f.scene = "scenes/" + name + ".glb";
  predictor::FrameRecord& r = f.record;
  r.intrinsics = kCamera;
  r.world_from_camera = world_from_camera;
  r.future_rate_hz = 2.0;
  r.future_world = testing::EgoToWorld(world_from_camera, predictor::ToStacked(future_ego));
  const Rigid3 camera_from_world = world_from_camera.inverse();
  for (const Eigen::Vector3d& p : r.future_world) r.future_camera.push_back(camera_from_world * p);
  r.future_ego = future_ego;
  r.depth = name + "_depth.png";
  WritePng(corpus / r.depth, Image<uint16_t>(kCamera.width, kCamera.height, 1, static_cast<uint16_t>(depth_m * 1000)));
  return f;
}

Trajectory2d Straight(double speed) {
  Trajectory2d path;
  for (int i = 1; i <= 30; ++i) path.emplace_back(0.0, speed * i * 0.5);
  return path;
}

Trajectory2d TurningLeft() {
  Trajectory2d path;
  for (int i = 1; i <= 30; ++i) path.emplace_back(0.05 * i * i * 0.25, 0.5 * i);
  return path;
}

double MaxGap(const Trajectory2d& a, const Trajectory2d& b) {
  EXPECT_EQ(a.size(), b.size());
  double gap = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) gap = std::max(gap, (a[i] - b[i]).norm());
  return gap;
}

// A model on random box-world samples (the EgoSpace methods), the frames'
// environment (outdoor) given its going-straight speed, and a context
// holding `train` and `test`.
constexpr double kOutdoorSpeed = 1.3;

struct Fixture {
  fs::path corpus = testing::ScratchDir();
  std::vector<EvalFrame> frames;  // train first, then test
  std::vector<View> views;        // one per frame
  std::vector<predictor::TrainingSample> samples;
  EvalContext context;

  void Finish(size_t train_count) {
    predictor::TrajectoryOptions trajectory;
    for (uint64_t seed = 0; seed < 40; ++seed)
      samples.push_back(testing::SampleOf(testing::RandomFrame(seed, kCamera, trajectory), {}, seed));
    context.corpus = corpus;
    context.images = true;
    context.k_max = 5;
    context.threads = 2;
    context.main_source = "exact";
    context.sources = {"exact"};
    context.models.emplace(EvalContext::ModelKey("exact", "outdoor"), predictor::Model::Train(samples, predictor::ModelOptions()));
    context.straight_speed = {{"indoor", 0.7}, {"outdoor", kOutdoorSpeed}};
    views.resize(frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
      views[i].ok = true;
      views[i].frame = frames[i].true_frame;
      (i < train_count ? context.train : context.test).push_back(&frames[i]);
      (i < train_count ? context.train_views : context.test_views)["exact"].push_back(&views[i]);
    }
  }
  const predictor::Model& model() const { return context.ModelOf("exact", "outdoor"); }
};

TEST(Methods, TheRegistryListsThePapersFiveInTableOrderThenTheAblation) {
  EXPECT_EQ(MethodNames(),
            (std::vector<std::string>{"going_straight", "pure_2d", "2d_ground_plane", "egospace", "egospace_optimized",
                                      "egospace_proximity", "egospace_nms", "egospace_optimized_mixed"}));
  EXPECT_EQ(MethodTitle("egospace_optimized"), "EgoSpace w/ opt.");
  EXPECT_EQ(MethodTitle("egospace_nms"), "EgoSpace w/ opt. + NMS");
  for (const auto& method : MakeMethods()) {
    EXPECT_EQ(method->Ablation(), method->name() == "egospace_optimized_mixed" ||
                                      method->name() == "egospace_proximity" || method->name() == "egospace_nms");
    EXPECT_EQ(method->PerDepthSource(), method->name().rfind("egospace", 0) == 0 && !method->Ablation());
  }
}

TEST(Methods, GoingStraightWalksAlongTheGazeAtItsEnvironmentsTrainingSpeed) {
  Fixture fx;
  fx.frames.push_back(MakeFrame(fx.corpus, "t", testing::CameraPose({0, 1.6, 0}, 0.3, 0.2, 0.0), Straight(1.0), 5));
  fx.Finish(0);
  const auto method = MakeGoingStraight();
  const MethodResult r = method->Predict(fx.context, 0, "exact", false);
  ASSERT_TRUE(r.output.predicted);
  ASSERT_EQ(r.output.paths.size(), 1u);
  EXPECT_LT(MaxGap(r.output.paths[0], Straight(kOutdoorSpeed)), 1e-9);
  // An indoor frame walks at the indoor speed.
  fx.frames[0].indoor = true;
  fx.context.models.emplace(EvalContext::ModelKey("exact", "indoor"), fx.model());
  EXPECT_LT(MaxGap(method->Predict(fx.context, 0, "exact", false).output.paths.at(0), Straight(0.7)), 1e-9);
  // No ground plane on this frame's depth: no gaze direction on the ground.
  fx.views[0].ok = false;
  EXPECT_FALSE(method->Predict(fx.context, 0, "exact", false).output.predicted);
}

TEST(Methods, The2dBaselinesRetrieveByDepthAndDifferInHowTheyPlaceTheFuture) {
  Fixture fx;
  // Training: a near wall and a straight walk from a level camera at 1.6 m;
  // open space and a left turn.
  fx.frames.push_back(MakeFrame(fx.corpus, "near", testing::CameraPose({0, 1.6, 0}, 0.0, 0.0, 0.0), Straight(1.0), 2.0));
  fx.frames.push_back(MakeFrame(fx.corpus, "far", testing::CameraPose({5, 1.6, 5}, 1.0, 0.0, 0.0), TurningLeft(), 20.0));
  // Test: a lower camera looking down, near a wall too.
  fx.frames.push_back(MakeFrame(fx.corpus, "test", testing::CameraPose({0, 1.2, 0}, 0.0, DegToRad(20.0), 0.0),
                                Straight(1.0), 2.2));
  fx.Finish(2);
  auto retrieval = std::make_shared<DepthRetrieval>();
  const auto pure = MakePure2d(retrieval), grounded = MakeGroundPlane2d(retrieval);
  pure->Prepare(fx.context);
  grounded->Prepare(fx.context);
  EXPECT_EQ(retrieval->NeighboursOf(0), (std::vector<size_t>{0, 1}));  // nearest depth first
  EXPECT_EQ(retrieval->PoolOf(0), 2u);
  const MethodResult p = pure->Predict(fx.context, 0, "exact", false);
  const MethodResult g = grounded->Predict(fx.context, 0, "exact", false);
  ASSERT_EQ(p.output.camera_paths.size(), 2u);
  EXPECT_TRUE(p.output.paths.empty());
  ASSERT_EQ(g.output.paths.size(), 2u);
  // 2D + ground plane puts the neighbour's ego-frame future on the test
  // frame's ground: the straight walk, exactly.
  EXPECT_LT(MaxGap(g.output.paths[0], Straight(1.0)), 1e-9);
  EXPECT_LT(MaxGap(g.output.paths[1], TurningLeft()), 1e-9);
  // Pure 2D keeps the training camera's coordinates, unadapted: the
  // neighbour's future exactly as its camera saw it, scored in 3D against the
  // test camera's true future, which the lower, tilted camera sees elsewhere
  // (0.4 m lower and 20 degrees of pitch: metres off at 15 s).
  const std::vector<Eigen::Vector3d>& neighbour = fx.frames[0].record.future_camera;
  ASSERT_EQ(p.output.camera_paths[0].size(), neighbour.size());
  for (size_t i = 0; i < neighbour.size(); ++i) EXPECT_LT((p.output.camera_paths[0][i] - neighbour[i]).norm(), 1e-12);
  const std::vector<Eigen::Vector3d>& truth = fx.frames[2].record.future_camera;
  EXPECT_GT((p.output.camera_paths[0].back() - truth.back()).norm(), 1.0);
  EXPECT_GT((p.output.camera_paths[0].front() - truth.front()).norm(), 0.3);  // the height, from the first point on
  // A frame without a ground plane: pure 2D still answers, 2D + ground plane cannot.
  fx.views[2].ok = false;
  EXPECT_TRUE(pure->Predict(fx.context, 0, "exact", false).output.predicted);
  EXPECT_FALSE(grounded->Predict(fx.context, 0, "exact", false).output.predicted);
}

TEST(Methods, EgoSpaceRetrievesTheNearestMapsTrajectoryAndOptimisesIt) {
  Fixture fx;
  fx.frames.push_back(MakeFrame(fx.corpus, "t", testing::CameraPose({0, 1.6, 0}, 0.0, 0.1, 0.0), Straight(1.0), 5));
  fx.Finish(0);
  // The test map is training sample 7's map, in its pitch bin.
  const predictor::TrainingSample& seven = fx.samples[7];
  View& view = fx.views[0];
  view.map = predictor::EgoSpaceMap(predictor::EgoSpaceOptions(), seven.egospace);
  view.frame.pitch = seven.pitch;
  fx.frames[0].true_frame = view.frame;
  const predictor::TrajectoryBasis& basis = fx.model().basis();
  const Trajectory2d expected = predictor::FromStacked(basis.Decode(basis.Encode(seven.trajectory)));

  const auto plain = MakeEgoSpace(false), optimized = MakeEgoSpace(true);
  const MethodResult r = plain->Predict(fx.context, 0, "exact", false);
  ASSERT_TRUE(r.output.predicted);
  ASSERT_EQ(r.output.paths.size(), 5u);
  EXPECT_LT(MaxGap(r.output.paths[0], expected), 1e-4);  // betas are stored as float
  // The pool: the training maps of the test image's pitch bin.
  const predictor::Model& model = fx.model();
  EXPECT_EQ(r.output.pool, model.bins()[static_cast<size_t>(model.options().pitch_bins.BinOf(seven.pitch))].size());
  EXPECT_FALSE(r.prediction);

  const MethodResult o = optimized->Predict(fx.context, 0, "exact", true);
  ASSERT_EQ(o.output.paths.size(), 5u);
  ASSERT_TRUE(o.prediction);
  EXPECT_FALSE(o.prediction->occluded.psi.empty());  // psi, for discovery and the panels
  for (const predictor::PredictedTrajectory& t : o.prediction->trajectories) EXPECT_LE(t.cost, t.initial_cost + 1e-9);
  // What the optimisation did is logged per trajectory; the proximity variant
  // moves them less, and with a prohibitive weight not at all.
  ASSERT_EQ(o.output.changes.size(), 5u);
  EXPECT_TRUE(r.output.changes.empty());  // no optimisation, nothing to log
  const auto proximity = MakeEgoSpaceProximity();
  double paper_moved = 0.0, near_moved = 0.0;
  for (const OptimisationChange& c : o.output.changes) paper_moved += c.max_displacement_m;
  fx.context.proximity_weight = 0.5;
  for (const OptimisationChange& c : proximity->Predict(fx.context, 0, "exact", false).output.changes)
    near_moved += c.max_displacement_m;
  EXPECT_LE(near_moved, paper_moved + 1e-6);
  fx.context.proximity_weight = 1000.0;
  for (const OptimisationChange& c : proximity->Predict(fx.context, 0, "exact", false).output.changes)
    EXPECT_LT(c.max_displacement_m, 1e-4f);
  view.ok = false;
  EXPECT_FALSE(optimized->Predict(fx.context, 0, "exact", false).output.predicted);
}

// The diversity row is EgoSpace w/ opt.'s ranking, reordered: the same
// trajectories, the same list length, and with radius 0 the same order; its
// answer derived from EgoSpace w/ opt.'s output is its own answer.
TEST(Methods, EgoSpaceNmsReordersTheOptimisedRankingWithoutChangingIt) {
  Fixture fx;
  fx.frames.push_back(MakeFrame(fx.corpus, "t", testing::CameraPose({0, 1.6, 0}, 0.0, 0.1, 0.0), Straight(1.0), 5));
  fx.Finish(0);
  fx.context.k_max = 20;
  const predictor::TrainingSample& seven = fx.samples[7];
  fx.views[0].map = predictor::EgoSpaceMap(predictor::EgoSpaceOptions(), seven.egospace);
  fx.views[0].frame.pitch = seven.pitch;
  fx.frames[0].true_frame = fx.views[0].frame;
  const auto optimized = MakeEgoSpace(true), nms = MakeEgoSpaceNms();
  ASSERT_EQ(nms->DerivedFrom(), optimized->name());
  const MethodOutput ranked = optimized->Predict(fx.context, 0, "exact", false).output;
  ASSERT_GE(ranked.paths.size(), 5u);
  const auto same = [](const Trajectory2d& a, const Trajectory2d& b) { return MaxGap(a, b) == 0.0; };
  fx.context.nms_radius_m = 0.0;
  const MethodOutput unchanged = nms->Predict(fx.context, 0, "exact", false).output;
  ASSERT_EQ(unchanged.paths.size(), ranked.paths.size());
  for (size_t i = 0; i < ranked.paths.size(); ++i) EXPECT_TRUE(same(unchanged.paths[i], ranked.paths[i])) << i;
  EXPECT_TRUE(unchanged.changes.empty());  // EgoSpace w/ opt.'s changes, examined once
  EXPECT_EQ(unchanged.pool, ranked.pool);
  // A radius that defers some: a permutation of the ranking, the first kept.
  fx.context.nms_radius_m = 3.0;
  const MethodOutput diverse = nms->Predict(fx.context, 0, "exact", false).output;
  ASSERT_EQ(diverse.paths.size(), ranked.paths.size());
  std::vector<bool> used(ranked.paths.size(), false);
  for (const Trajectory2d& path : diverse.paths) {
    size_t match = 0;
    while (match < ranked.paths.size() && (used[match] || !same(path, ranked.paths[match]))) ++match;
    ASSERT_LT(match, ranked.paths.size()) << "a trajectory not in the ranking";
    used[match] = true;
  }
  EXPECT_TRUE(same(diverse.paths.front(), ranked.paths.front()));
  const std::vector<size_t> order = NonMaximumSuppressionOrder(ranked.paths, fx.context.nms_radius_m);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end())) << "the case defers nothing: it tests no reordering";
  const MethodOutput derived = nms->Derive(fx.context, ranked);
  for (size_t i = 0; i < ranked.paths.size(); ++i) EXPECT_TRUE(same(derived.paths[i], diverse.paths[i])) << i;
}

}  // namespace
}  // namespace futureloc::eval
