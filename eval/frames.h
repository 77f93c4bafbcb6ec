// A corpus's frames as evaluation sees them, and the split of its scenes
// into training and test scenes (docs/evaluation.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "predictor/ego_frame.h"
#include "predictor/frame_record.h"
#include "predictor/ground_plane.h"
#include "predictor/trajectory.h"

namespace futureloc::eval {

// One corpus frame: its record, with the fields evaluation needs checked.
struct EvalFrame {
  predictor::FrameRecord record;
  std::string scene;   // the scene file ("scenes/mall-s00.glb"), the unit of the split
  std::string family;
  bool indoor = false;
  predictor::EgoFrame true_frame;
  predictor::Trajectory2d truth;  // the future in the true ego frame
  // A training set's frame (ReadTrainingSetFrames): no corpus products, so
  // its one view is computed from the record's depth in `true_frame`.
  bool from_training_set = false;
  // Set when `true_frame` is the plane RANSAC fitted on the depth (the record
  // had none): how sure the fit was.
  std::optional<predictor::GroundPlaneStatus> fitted_plane;
};

// Every frame of an indexed corpus (DIR/manifest.jsonl), through the frame
// record reader. Throws InputError naming the record when a field that
// evaluation needs is missing. The plausible futures' world points are not
// kept (evaluation scores them in the ego and camera frames).
std::vector<EvalFrame> ReadEvalFrames(const std::filesystem::path& corpus);

// Whether `directory` is a training set (frame records in manifest.jsonl and
// no corpus.json, e.g. from `futureloc import futloc`) rather than a corpus.
// Throws InputError naming it when it is neither.
bool IsTrainingSet(const std::filesystem::path& directory);

// Every frame of a training set. A record needs a scene (the unit of the
// split), depth and its future (world and camera); its true ego frame is its
// ground_plane_camera, else the plane RANSAC fits on its depth (seeded by its
// frame id, as `futureloc train` fits it); a record with neither is left out.
// `notes` gets what evaluation skips on a training set and why. Throws
// InputError naming the record when a field is missing or wrong.
std::vector<EvalFrame> ReadTrainingSetFrames(const std::filesystem::path& directory, int threads,
                                             std::map<std::string, std::string>& notes);

// Scenes are the unit of the split: no test scene's frame is ever trained on
// or used for a choice. Walks (units) are the unit of sampling (the bootstrap).
struct SceneSplit {
  // Scene files. Validation scenes are training scenes set apart for the
  // choices a run makes (trained on `train`, scored on `validation`); the
  // final models train on both.
  std::vector<std::string> train, validation, test;
  std::vector<std::string> train_units, validation_units, test_units;  // filled by AssignUnits
  std::vector<std::string> TrainingScenes() const;  // train and validation, sorted
  bool operator==(const SceneSplit&) const = default;
};
// Per environment, a seeded shuffle of the sorted scene names; the first
// ceil(test_fraction x n) are test scenes, leaving at least one to train on;
// of the rest, ceil(validation_fraction x n_train) are validation scenes when
// at least one training scene remains.
SceneSplit SplitScenes(const std::map<std::string, bool>& scene_is_indoor, double test_fraction, uint64_t seed,
                       double validation_fraction = 0.0);
// The split a dataset gives (an imported layout's train/ and test/): the
// `test` scenes as given; of each environment's other scenes, validation
// scenes set apart as SplitScenes does.
SceneSplit SplitWithTestScenes(const std::map<std::string, bool>& scene_is_indoor, const std::set<std::string>& test,
                               uint64_t seed, double validation_fraction);
// Leave-scenes-out cross-validation: each environment's shuffled scenes dealt
// round-robin into `folds` folds; fold f tests its scenes and trains on the
// others, so that every scene (of an environment with two or more) is tested once.
std::vector<SceneSplit> FoldSplits(const std::map<std::string, bool>& scene_is_indoor, int folds, uint64_t seed,
                                   double validation_fraction);
// Lists every frame's unit (walk) under its scene's side of the split.
void AssignUnits(const std::vector<EvalFrame>& frames, SceneSplit& split);
// The unit (walk) of a frame: its record's unit, else its scene.
std::string UnitOf(const EvalFrame& frame);

// split.json: {"format": "futureloc-split", "version": 1, "folds": [{"train": [...], "validation": [...],
// "test": [...], "train_units": [...], ...}]}; ReadSplitFile checks every scene against the corpus (known, on
// one side only, an environment tested only when it also trains) and throws InputError naming the file.
nlohmann::json SplitsToJson(const std::vector<SceneSplit>& splits);
std::vector<SceneSplit> ReadSplitFile(const std::filesystem::path& path, const std::map<std::string, bool>& scene_is_indoor);

}  // namespace futureloc::eval
