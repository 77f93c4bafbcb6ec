// Training sets for `futureloc train`: a directory of frame records, one
// JSON object per line in manifest.jsonl (or a corpus's episodes/*/manifest.jsonl),
// each pointing at a depth image and giving the camera, its pose and the
// wearer's future feet positions. docs/dataset.md documents the fields; the
// corpus that `futureloc generate` writes is such a directory.
//
//   {"frame": 12, "depth": "depth/000012.png", "depth_scale": 0.001,
//    "intrinsics": {"width": 640, "height": 480, "fx": ..., "fy": ..., "cx": ..., "cy": ...},
//    "world_from_camera": [[4x4 row-major]], "future_rate_hz": 2.0,
//    "future_world": [[x, y, z], ...],              // F feet positions, world frame
//    "ground_plane_camera": {"normal": [nx, ny, nz], "eye_height": h}}   // optional, the true plane
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/geometry.h"
#include "predictor/ego_frame.h"
#include "predictor/ground_plane.h"
#include "predictor/model.h"

namespace futureloc::eval {

struct TrainingRecord {
  uint64_t frame = 0;
  std::string source;                 // "<manifest>:<line>", for messages
  std::filesystem::path depth;        // absolute; empty when the record has only maps
  std::optional<std::filesystem::path> egospace_exact;   // a corpus's map from exact depth, true plane
  std::optional<std::filesystem::path> egospace_stereo;  // its map from stereo depth, RANSAC plane
  std::optional<predictor::GroundPlaneModel> ground_plane_stereo;
  bool has_stereo_plane_field = false;
  double depth_scale = 0.001;
  PinholeCamera intrinsics;
  Rigid3 world_from_camera = Rigid3::Identity();
  double future_rate_hz = 0.0;
  std::vector<Eigen::Vector3d> future_world;
  std::optional<predictor::GroundPlaneModel> ground_plane;
};

// Reads and validates every record (not the depth images). Throws
// InputError naming the manifest, the line and the problem.
std::vector<TrainingRecord> ReadTrainingManifest(const std::filesystem::path& directory);
TrainingRecord ParseTrainingRecord(const std::string& line, const std::string& source,
                                   const std::filesystem::path& base_directory);

struct SampleBuildOptions {
  predictor::EgoSpaceOptions egospace;
  predictor::TrajectoryOptions trajectory;
  predictor::GroundPlaneOptions ground;
  bool use_record_ground_plane = false;  // the true plane instead of RANSAC on the depth
  bool use_depth = false;                // recompute maps from depth even where a corpus stores them
  int threads = 2;
};

struct SampleBuildReport {
  size_t used = 0;
  size_t short_future = 0;  // fewer than F future points at the model's rate
  size_t no_ground_plane = 0;
};

// The EgoSpace map, ego-frame future and pitch of every usable record, in
// record order (the same for any thread count).
std::vector<predictor::TrainingSample> BuildTrainingSamples(const std::vector<TrainingRecord>& records,
                                                            const SampleBuildOptions& options,
                                                            SampleBuildReport* report);

// The future in the ego frame of a camera: F points (x, z).
Eigen::VectorXd FutureInEgoFrame(const std::vector<Eigen::Vector3d>& future_world, const Rigid3& world_from_camera,
                                 const predictor::EgoFrame& frame, int points);

// Runs body(i) for i in [0, count) on `threads` threads; rethrows the
// exception of the lowest failing index.
void ParallelFor(size_t count, int threads, const std::function<void(size_t)>& body);

}  // namespace futureloc::eval
