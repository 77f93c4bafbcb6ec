// Synthetic training frames for the predictor: a box world, a camera on a
// walker's head, and the walker's future, with every quantity known.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/geometry.h"
#include "predictor/ego_frame.h"
#include "predictor/model.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::testing {

struct SyntheticFrame {
  BoxWorld world;
  PinholeCamera camera;
  Rigid3 world_from_camera;
  predictor::EgoFrame true_frame;     // from the true ground plane
  Eigen::VectorXd future_ego;         // 2F: x_1 z_1 ... in the true ego frame
  std::vector<Eigen::Vector3d> future_world;  // F feet positions
};

// The true ego frame of a camera pose above the ground y = 0.
predictor::EgoFrame TrueEgoFrame(const Rigid3& world_from_camera);
// Ego (x, z) of the true frame to world feet positions.
std::vector<Eigen::Vector3d> EgoToWorld(const Rigid3& world_from_camera, const Eigen::VectorXd& ego);

// A random world and pose (yaw, pitch in the three bins, height 1.5-1.85 m)
// with a random walk (which ignores the boxes).
SyntheticFrame RandomFrame(uint64_t seed, const PinholeCamera& camera, const predictor::TrajectoryOptions& trajectory);

// One occluder 5 to 6 m ahead, jittered, with a walk that passes around it
// and continues behind it: the case occluded space discovery must find.
SyntheticFrame OccluderFrame(uint64_t seed, const PinholeCamera& camera, const predictor::TrajectoryOptions& trajectory);

// The training sample of a frame: its EgoSpace map from the rendered depth
// and the true ground plane, its future and its pitch.
predictor::TrainingSample SampleOf(const SyntheticFrame& frame, const predictor::EgoSpaceOptions& options,
                                   uint64_t id);

// Writes frames as a training directory `futureloc train --corpus` reads:
// depth/NNNNNN.png (16-bit millimetres) and manifest.jsonl.
void WriteTrainingDirectory(const std::filesystem::path& directory, const std::vector<SyntheticFrame>& frames,
                            double rate_hz);

}  // namespace futureloc::testing
