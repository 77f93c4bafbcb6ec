// The frame record: one line of a training set's or corpus's manifest.jsonl
// (docs/dataset.md, "The record"), one JSON object per frame.
//
// A training set from any camera needs only the core fields: the frame id,
// a depth image, the intrinsics, the camera pose and the wearer's future feet
// positions in the world. A futureloc corpus adds the exact ground plane, the
// precomputed EgoSpace maps, exact labels, the images, the scene and the
// wearer's state; those fields are optional here, and each consumer (train,
// eval, verify) says which it needs. Paths are relative to the directory the
// manifest describes and may not leave it.
//
// This is the only reader and writer of the format: `futureloc generate`
// builds records and writes them with ToJson, `train`, `eval`, `corpus
// verify` and `corpus index` read them with FromJson (or the streaming
// readers below), and docs/dataset.md's table is checked against
// FrameRecordFields() by a test.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/camera.h"
#include "core/geometry.h"
#include "predictor/ego_frame.h"
#include "predictor/ground_plane.h"
#include "predictor/trajectory.h"

namespace futureloc::predictor {

// A file a corpus frame lists with its size and checksum.
struct TrackedFile {
  std::string path;  // relative to the corpus directory
  uint64_t bytes = 0;
  std::string xxh3;  // XXH3-64 of the bytes, 16 hex digits
  bool operator==(const TrackedFile&) const = default;
};

struct RecordScene {
  std::string family, environment, file;  // environment: "indoor" or "outdoor"; file: the scene's mesh
  uint64_t seed = 0;
  bool operator==(const RecordScene&) const = default;
};

// The state of the simulated wearer at the frame (corpora only).
struct RecordWearer {
  double eye_height_m = 0.0;
  double gaze_yaw_deg = 0.0, gaze_pitch_deg = 0.0, gaze_roll_deg = 0.0;  // pitch > 0 looks down
  int pitch_bin = 0;
  double speed_mps = 0.0;
  bool paused = false;
  bool operator==(const RecordWearer&) const = default;
};

// One future the wearer could have walked from this frame (a futureloc
// corpus: docs/dataset.md, "Plausible futures"): the same F points as the
// true future, in the same three frames.
struct PlausibleFuture {
  double weight = 0.0;      // the behaviour model's probability; a set's weights sum to 1
  int route_class = 0;      // homotopy class within the set (0: the true future's)
  std::string destination;  // the kind of place it heads for ("true" for the true future)
  std::vector<Eigen::Vector3d> world, camera;
  Trajectory2d ego;
  bool operator==(const PlausibleFuture&) const = default;
};

// Every plausible future of a frame; the true future is one of them.
struct PlausibleFutureSet {
  size_t true_index = 0;
  std::vector<PlausibleFuture> futures;
  int ClassCount() const;
  bool operator==(const PlausibleFutureSet&) const = default;
};

// One crowd member at the frame (a futureloc corpus: docs/dataset.md, "The
// crowd"): where it stands and goes, in the record's three frames, over the
// same horizon and at the same rate as the wearer's future.
struct RecordPerson {
  // The crowd member's number from 1, the same in every frame of the unit:
  // its pixels in labels_instance are kPersonInstance16 (32768) + id, and the
  // ETH/UCY export names it id + 1 (the wearer is 1).
  int id = 0;
  double height_m = 0.0;
  // Feet on the ground; velocity in m/s (central difference at the simulation rate).
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero(), velocity_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_camera = Eigen::Vector3d::Zero(), velocity_camera = Eigen::Vector3d::Zero();
  Eigen::Vector2d position_ego = Eigen::Vector2d::Zero(), velocity_ego = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector3d> future_world, future_camera;
  Trajectory2d future_ego;
  // Pixels of the left image that show this person (0: hidden or out of view).
  uint64_t visible_pixels = 0;
  // The whole body's box in the left image (u_min, v_min, u_max, v_max, pixel
  // centres at integers), occluded parts included and clipped to the image;
  // present when the person is visible.
  std::optional<Eigen::Vector4d> bbox;
  bool operator==(const RecordPerson&) const = default;
};

struct FrameRecord {
  // Where the record was read from ("<manifest>:<line>") and the directory
  // its paths are relative to. Not part of the JSON.
  std::string source;
  std::filesystem::path base_directory;

  uint64_t frame = 0;  // the dataset-wide id (a corpus: unit index x 1,000,000 + number)
  std::optional<std::string> unit;
  std::optional<uint64_t> number;  // the frame's number within its unit
  std::optional<double> time_s;
  std::optional<RecordScene> scene;
  std::optional<uint64_t> walker_seed;
  std::optional<uint64_t> crowd;  // other pedestrians in the scene

  PinholeCamera intrinsics;
  std::optional<double> baseline_m;
  Rigid3 world_from_camera = Rigid3::Identity();
  std::optional<RecordWearer> wearer;

  // The true ground plane (simulation), and the one RANSAC found on the
  // stereo depth: `stereo_fit_attempted` says that the record reports the
  // fit at all, so that a null plane means "no plane found".
  std::optional<GroundPlaneModel> ground_plane_camera;
  bool stereo_fit_attempted = false;
  std::optional<GroundPlaneModel> ground_plane_stereo;
  std::optional<double> ground_plane_stereo_inlier_ratio;
  // The fit's status ("found", "doubtful", "no_plane", "no_valid_depth";
  // GroundPlaneStatusName), absent in corpora written before it was kept.
  std::optional<GroundPlaneStatus> ground_plane_stereo_status;

  double future_rate_hz = 0.0;
  std::vector<Eigen::Vector3d> future_world;   // F feet positions, world frame
  std::vector<Eigen::Vector3d> future_camera;  // the same in the camera frame (empty when absent)
  Trajectory2d future_ego;                     // the same in the true ego frame (empty when absent)
  // What else the wearer could have done over the same horizon (corpora
  // generated with `futures_count` > 0).
  std::optional<PlausibleFutureSet> plausible_futures;
  // The other pedestrians (a futureloc corpus; `crowd` of them), by id.
  std::optional<std::vector<RecordPerson>> people;

  // Files, relative paths ("" when absent).
  std::string depth;  // the depth image training uses (a corpus: the stereo depth)
  std::optional<double> depth_scale;
  std::string left, right, depth_exact;
  std::string egospace_exact, egospace_stereo, labels_egospace, labels_ground;
  std::string labels_semantic, labels_instance;  // per pixel of the left image (full mode; corpus/labels.h)
  std::string depth_feature;  // the stereo depth subsampled for the 2D baselines (predictor/depth_feature.h)
  std::optional<uint64_t> label_rays;
  std::map<std::string, TrackedFile> files;

  // An absolute path for one of the relative paths above.
  std::filesystem::path Resolve(const std::string& relative) const { return base_directory / relative; }
  double DepthScale() const { return depth_scale.value_or(0.001); }
  bool IsIndoor() const { return scene && scene->environment == "indoor"; }

  // The JSON object, keys sorted (nlohmann::json's order): exactly the bytes
  // `futureloc generate` writes, `dump()` of it being the manifest line.
  nlohmann::json ToJson() const;
  // Validates every field it reads: types, finite numbers, a rigid pose,
  // unit plane normals, positive heights and rates, and relative paths
  // without "..". Unknown keys are ignored (other tools' datasets carry
  // their own). Throws InputError("<source>: <problem>").
  static FrameRecord FromJson(const nlohmann::json& json, const std::string& source,
                              const std::filesystem::path& base_directory);
  static FrameRecord Parse(const std::string& line, const std::string& source,
                           const std::filesystem::path& base_directory);
};

// Every key a record can hold, with its meaning (docs/dataset.md lists the same).
struct RecordField {
  const char* key;
  const char* meaning;
};
const std::vector<RecordField>& FrameRecordFields();

// The manifests of a directory and the directory their paths are relative
// to: DIR/manifest.jsonl (a corpus's index or any training set), else every
// DIR/episodes/*/manifest.jsonl of a corpus not yet indexed. Throws
// InputError when there are none.
struct ManifestFile {
  std::filesystem::path path, base;
};
std::vector<ManifestFile> ManifestsOf(const std::filesystem::path& directory);

// Streams and validates every record of a directory's manifests, in order,
// in constant memory per record. Throws InputError naming the manifest, the
// line and the problem, and when there is no record at all.
void ForEachFrameRecord(const std::filesystem::path& directory, const std::function<void(FrameRecord&& record)>& callback);
std::vector<FrameRecord> ReadFrameRecords(const std::filesystem::path& directory);

}  // namespace futureloc::predictor
