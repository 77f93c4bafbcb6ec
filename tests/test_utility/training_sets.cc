#include "tests/test_utility/training_sets.h"

#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/camera_io.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/random.h"
#include "predictor/egospace.h"

namespace futureloc::testing {

predictor::EgoFrame TrueEgoFrame(const Rigid3& world_from_camera) {
  const Eigen::Vector3d up = world_from_camera.linear().transpose() * Eigen::Vector3d::UnitY();
  return predictor::EgoFrame::FromGroundPlane({up, world_from_camera.translation().y()});
}

std::vector<Eigen::Vector3d> EgoToWorld(const Rigid3& world_from_camera, const Eigen::VectorXd& ego) {
  const Rigid3 world_from_ego = world_from_camera * TrueEgoFrame(world_from_camera).ego_from_camera().inverse();
  std::vector<Eigen::Vector3d> world;
  for (Eigen::Index i = 0; i < ego.size() / 2; ++i) world.push_back(world_from_ego * Eigen::Vector3d(ego(2 * i), 0.0, ego(2 * i + 1)));
  return world;
}

namespace {

double DrawPitch(Rng& rng) {
  const double u = rng.Uniform();
  const double degrees = u < 0.5 ? rng.Normal(4.0, 3.0) : u < 0.83 ? rng.Normal(14.0, 3.0) : rng.Normal(28.0, 4.0);
  return DegToRad(std::clamp(degrees, -5.0, 40.0));
}

SyntheticFrame Finish(SyntheticFrame frame, const PinholeCamera& camera, const Eigen::VectorXd& future_ego) {
  frame.camera = camera;
  frame.true_frame = TrueEgoFrame(frame.world_from_camera);
  frame.future_ego = future_ego;
  frame.future_world = EgoToWorld(frame.world_from_camera, future_ego);
  return frame;
}

}  // namespace

SyntheticFrame RandomFrame(uint64_t seed, const PinholeCamera& camera, const predictor::TrajectoryOptions& trajectory) {
  Rng rng = Rng::Derive(seed, "random_frame");
  SyntheticFrame frame;
  frame.world = RandomBoxWorld(rng.NextSeed(), static_cast<int>(rng.UniformInt(0, 10)));
  const double height = rng.Uniform(1.5, 1.85);
  frame.world_from_camera = CameraPose(Eigen::Vector3d(0.0, height, 0.0), 0.0, DrawPitch(rng), rng.Normal(0.0, 0.03));
  return Finish(std::move(frame), camera, SyntheticWalk(rng.NextSeed(), trajectory.Points(), trajectory.rate_hz));
}

SyntheticFrame OccluderFrame(uint64_t seed, const PinholeCamera& camera, const predictor::TrajectoryOptions& trajectory) {
  Rng rng = Rng::Derive(seed, "occluder_frame");
  SyntheticFrame frame;
  const double near = rng.Uniform(5.0, 6.0), depth = rng.Uniform(0.8, 1.2), half = rng.Uniform(0.8, 1.2);
  const double height = rng.Uniform(1.1, 1.4), shift = rng.Uniform(-0.3, 0.3);
  frame.world.boxes.push_back({Eigen::Vector3d(shift - half, 0.0, near), Eigen::Vector3d(shift + half, height, near + depth)});
  const double eye = rng.Uniform(1.55, 1.8);
  frame.world_from_camera = CameraPose(Eigen::Vector3d(0.0, eye, 0.0), 0.0, DegToRad(rng.Uniform(2.0, 8.0)), 0.0);
  // Around the box on one side, then behind it and on.
  const double side = rng.Bernoulli(0.5) ? 1.0 : -1.0;
  const double pass = shift + side * (half + 0.6);
  const std::vector<Eigen::Vector2d> waypoints = {
      {pass, near - 0.5}, {pass, near + depth + 0.3}, {shift, near + depth + 1.6}, {shift + rng.Normal(0.0, 0.5), 25.0}};
  return Finish(std::move(frame), camera,
                WalkThrough(waypoints, rng.Uniform(1.0, 1.3), trajectory.Points(), trajectory.rate_hz));
}

predictor::TrainingSample SampleOf(const SyntheticFrame& frame, const predictor::EgoSpaceOptions& options, uint64_t id) {
  const DepthImage depth = frame.world.RenderDepth(frame.camera, frame.world_from_camera);
  const predictor::EgoSpaceMap map = predictor::ComputeEgoSpace(depth, frame.camera, frame.true_frame, options);
  predictor::TrainingSample sample;
  sample.egospace = map.values();
  sample.trajectory = frame.future_ego;
  sample.pitch = frame.true_frame.pitch;
  sample.id = id;
  return sample;
}

void WriteTrainingDirectory(const std::filesystem::path& directory, const std::vector<SyntheticFrame>& frames,
                            double rate_hz) {
  EnsureDirectory(directory / "depth");
  std::string manifest;
  for (size_t n = 0; n < frames.size(); ++n) {
    const SyntheticFrame& frame = frames[n];
    const DepthImage depth = frame.world.RenderDepth(frame.camera, frame.world_from_camera);
    Image<uint16_t> millimetres(depth.width(), depth.height(), 1, 0);
    for (size_t i = 0; i < depth.size(); ++i)
      millimetres.data()[i] = static_cast<uint16_t>(std::clamp(std::lround(depth.data()[i] * 1000.0), 0L, 65535L));
    const std::string name = fmt::format("depth/{:06d}.png", n);
    WritePng(directory / name, millimetres, 1);
    nlohmann::json future = nlohmann::json::array();
    for (const Eigen::Vector3d& p : frame.future_world) future.push_back({p.x(), p.y(), p.z()});
    const nlohmann::json record = {{"frame", n},
                                   {"depth", name},
                                   {"depth_scale", 0.001},
                                   {"intrinsics", IntrinsicsToJson(frame.camera)},
                                   {"world_from_camera", RigidToJson(frame.world_from_camera)},
                                   {"future_rate_hz", rate_hz},
                                   {"future_world", future}};
    manifest += record.dump() + "\n";
  }
  AtomicWriteFile(directory / "manifest.jsonl", manifest);
}

}  // namespace futureloc::testing
