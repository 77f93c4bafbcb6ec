#include "eval/frames.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/parallel.h"
#include "core/random.h"
#include "predictor/depth_input.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

void Require(bool present, const predictor::FrameRecord& record, const char* key) {
  if (!present)
    throw InputError(record.source, fmt::format("the record has no '{}' (evaluation reads futureloc corpora)", key));
}

EvalFrame FrameOf(predictor::FrameRecord&& record) {
  Require(record.scene.has_value(), record, "scene");
  Require(record.ground_plane_camera.has_value(), record, "ground_plane_camera");
  Require(!record.future_ego.empty(), record, "future_ego");
  Require(!record.future_camera.empty(), record, "future_camera");
  Require(!record.egospace_exact.empty(), record, "egospace_exact");
  Require(!record.labels_ground.empty(), record, "labels_ground");
  EvalFrame f;
  f.scene = record.scene->file;
  f.family = record.scene->family;
  f.indoor = record.IsIndoor();
  f.true_frame = predictor::EgoFrame::FromGroundPlane(*record.ground_plane_camera);
  f.truth = record.future_ego;
  f.record = std::move(record);
  // Sets of plausible futures are scored in the ego frame (and pure 2D's in
  // the camera's): their world points, a third of a set's size, go now.
  if (f.record.plausible_futures)
    for (predictor::PlausibleFuture& future : f.record.plausible_futures->futures)
      std::vector<Eigen::Vector3d>().swap(future.world);
  return f;
}

}  // namespace

bool IsTrainingSet(const fs::path& directory) {
  std::error_code error;
  if (fs::is_regular_file(directory, error))
    throw InputError(directory.string(), "is a file; give the directory that holds manifest.jsonl");
  if (fs::is_regular_file(directory / "corpus.json", error)) return false;
  if (fs::is_regular_file(directory / "manifest.jsonl", error)) return true;
  throw InputError(directory.string(),
                   "holds neither corpus.json (a corpus) nor manifest.jsonl (a training set, e.g. from futureloc "
                   "import futloc)");
}

std::vector<EvalFrame> ReadTrainingSetFrames(const fs::path& directory, int threads,
                                             std::map<std::string, std::string>& notes) {
  const double rate_hz = predictor::TrajectoryOptions().rate_hz;
  std::vector<EvalFrame> frames;
  predictor::ForEachFrameRecord(directory, [&](predictor::FrameRecord&& record) {
    const char* why = "(evaluating a training set: docs/futloc_layout.md)";
    if (!record.scene)
      throw InputError(record.source, fmt::format("the record has no 'scene', the unit of the split {}", why));
    if (record.depth.empty()) throw InputError(record.source, fmt::format("the record has no 'depth' {}", why));
    if (record.future_world.empty() || record.future_camera.empty())
      throw InputError(record.source, fmt::format("the record has no 'future_world' or 'future_camera' {}", why));
    if (std::abs(record.future_rate_hz - rate_hz) > 1e-9)
      throw InputError(record.source, fmt::format("future_rate_hz {} differs from evaluation's {} Hz",
                                                  record.future_rate_hz, rate_hz));
    EvalFrame f;
    f.scene = record.scene->file;
    f.family = record.scene->family;
    f.indoor = record.IsIndoor();
    f.from_training_set = true;
    f.record = std::move(record);
    frames.push_back(std::move(f));
  });
  // The true ego frame: the record's plane, else RANSAC's on the depth.
  std::vector<char> has_plane(frames.size(), 1);
  ParallelFor(frames.size(), threads, [&](size_t i) {
    EvalFrame& f = frames[i];
    const predictor::FrameRecord& r = f.record;
    if (r.ground_plane_camera) {
      f.true_frame = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_camera);
    } else {
      predictor::DepthInputOptions depth_options;
      depth_options.scale = r.DepthScale();
      predictor::GroundPlaneOptions ground;
      ground.seed = r.frame;
      const predictor::GroundPlaneResult fit = predictor::FitGroundPlane(
          predictor::LoadDepth(r.Resolve(r.depth), r.intrinsics, depth_options), r.intrinsics, ground);
      has_plane[i] = fit.found();
      if (!fit.found()) return;
      f.true_frame = predictor::EgoFrame::FromGroundPlane(fit.plane);
      f.fitted_plane = fit.status;
    }
    f.truth = predictor::FutureInEgoFrame(r.future_world, r.world_from_camera, f.true_frame,
                                          static_cast<int>(r.future_world.size()));
  });
  size_t fitted = 0, dropped = 0;
  std::vector<EvalFrame> kept;
  for (size_t i = 0; i < frames.size(); ++i) {
    if (!has_plane[i]) {
      ++dropped;
      continue;
    }
    fitted += frames[i].fitted_plane.has_value();
    kept.push_back(std::move(frames[i]));
  }
  notes["exact"] = fmt::format(
      "a training set has no exact depth: its one depth source ('stereo' in the tables) is each record's own depth "
      "(for an imported dataset, the released disparity), seen in the record's ground plane ({} of {} frames) or, "
      "where the record has none, in the plane RANSAC fits on that depth ({} frames)",
      kept.size() - fitted, kept.size(), fitted);
  notes["dp"] = "a training set has no stereo pairs to run the DP matcher on";
  notes["occluded space discovery"] = "a training set has no exact ground labels (labels_ground) to score psi against";
  notes["panels"] = "a training set's records have no images to draw the sample frames on";
  if (dropped)
    notes["frames without a ground plane"] = fmt::format(
        "{} records have neither a ground plane nor depth on which RANSAC finds one: their future has no ego frame "
        "to be scored in",
        dropped);
  return kept;
}

std::vector<EvalFrame> ReadEvalFrames(const fs::path& corpus) {
  if (!fs::is_regular_file(corpus / "manifest.jsonl"))
    throw InputError(corpus.string(), "has no manifest.jsonl (run futureloc corpus index once every shard is done)");
  std::vector<EvalFrame> frames;
  predictor::ForEachFrameRecord(corpus, [&](predictor::FrameRecord&& record) { frames.push_back(FrameOf(std::move(record))); });
  return frames;
}

namespace {

// Each environment's scenes, sorted and then shuffled by the seed.
std::vector<std::string> ShuffledScenes(const std::map<std::string, bool>& scene_is_indoor, bool indoor, uint64_t seed) {
  std::vector<std::string> scenes;
  for (const auto& [scene, is_indoor] : scene_is_indoor)
    if (is_indoor == indoor) scenes.push_back(scene);
  // A seeded shuffle of the sorted names: the same split for the same corpus and seed.
  Rng rng = Rng::Derive(seed, indoor ? "split/indoor" : "split/outdoor");
  for (size_t i = scenes.size(); i > 1; --i) std::swap(scenes[i - 1], scenes[rng.UniformInt(static_cast<uint64_t>(i))]);
  return scenes;
}

// Moves ceil(fraction x n) of `train` (at least one left) to `validation`.
void SetValidationApart(std::vector<std::string>& train, std::vector<std::string>& validation, double fraction) {
  if (train.size() < 2 || !(fraction > 0.0)) return;
  size_t count = static_cast<size_t>(std::ceil(fraction * static_cast<double>(train.size())));
  count = std::min(count, train.size() - 1);
  validation.insert(validation.end(), train.end() - static_cast<std::ptrdiff_t>(count), train.end());
  train.resize(train.size() - count);
}

void SortSides(SceneSplit& split) {
  for (auto* side : {&split.train, &split.validation, &split.test, &split.train_units, &split.validation_units, &split.test_units})
    std::sort(side->begin(), side->end());
}

std::vector<std::string> StringList(const nlohmann::json& j, const char* key, const std::string& file) {
  std::vector<std::string> out;
  if (!j.contains(key)) return out;
  if (!j[key].is_array()) throw InputError(file, fmt::format("'{}' is not a list", key));
  for (const nlohmann::json& v : j[key]) {
    if (!v.is_string()) throw InputError(file, fmt::format("'{}' holds a value that is not a string", key));
    out.push_back(v.get<std::string>());
  }
  return out;
}

}  // namespace

std::vector<std::string> SceneSplit::TrainingScenes() const {
  std::vector<std::string> scenes = train;
  scenes.insert(scenes.end(), validation.begin(), validation.end());
  std::sort(scenes.begin(), scenes.end());
  return scenes;
}

SceneSplit SplitScenes(const std::map<std::string, bool>& scene_is_indoor, double test_fraction, uint64_t seed,
                       double validation_fraction) {
  SceneSplit split;
  for (const bool indoor : {true, false}) {
    const std::vector<std::string> scenes = ShuffledScenes(scene_is_indoor, indoor, seed);
    size_t tests = static_cast<size_t>(std::ceil(test_fraction * static_cast<double>(scenes.size())));
    if (scenes.size() < 2) tests = 0;  // one scene cannot be both trained and tested on
    tests = std::min(tests, scenes.size() - (scenes.empty() ? 0 : 1));
    std::vector<std::string> train, validation;
    for (size_t i = 0; i < scenes.size(); ++i) (i < tests ? split.test : train).push_back(scenes[i]);
    SetValidationApart(train, validation, validation_fraction);
    split.train.insert(split.train.end(), train.begin(), train.end());
    split.validation.insert(split.validation.end(), validation.begin(), validation.end());
  }
  SortSides(split);
  return split;
}

SceneSplit SplitWithTestScenes(const std::map<std::string, bool>& scene_is_indoor, const std::set<std::string>& test,
                               uint64_t seed, double validation_fraction) {
  SceneSplit split;
  for (const bool indoor : {true, false}) {
    std::vector<std::string> train, validation;
    for (const std::string& scene : ShuffledScenes(scene_is_indoor, indoor, seed))
      (test.count(scene) ? split.test : train).push_back(scene);
    SetValidationApart(train, validation, validation_fraction);
    split.train.insert(split.train.end(), train.begin(), train.end());
    split.validation.insert(split.validation.end(), validation.begin(), validation.end());
  }
  SortSides(split);
  return split;
}

std::vector<SceneSplit> FoldSplits(const std::map<std::string, bool>& scene_is_indoor, int folds, uint64_t seed,
                                   double validation_fraction) {
  if (folds < 2) throw UsageError("cross-validation needs at least two folds");
  std::vector<SceneSplit> splits(static_cast<size_t>(folds));
  for (const bool indoor : {true, false}) {
    const std::vector<std::string> scenes = ShuffledScenes(scene_is_indoor, indoor, seed);
    for (int f = 0; f < folds; ++f) {
      std::vector<std::string> test, train, validation;
      for (size_t i = 0; i < scenes.size(); ++i) {
        // One scene of an environment is only ever trained on.
        if (scenes.size() >= 2 && static_cast<int>(i % static_cast<size_t>(folds)) == f)
          test.push_back(scenes[i]);
        else
          train.push_back(scenes[i]);
      }
      if (train.empty()) std::swap(train, test);
      SetValidationApart(train, validation, validation_fraction);
      SceneSplit& s = splits[static_cast<size_t>(f)];
      s.test.insert(s.test.end(), test.begin(), test.end());
      s.train.insert(s.train.end(), train.begin(), train.end());
      s.validation.insert(s.validation.end(), validation.begin(), validation.end());
    }
  }
  for (SceneSplit& s : splits) SortSides(s);
  // A fold without a test scene (more folds than scenes) has nothing to score.
  std::erase_if(splits, [](const SceneSplit& s) { return s.test.empty(); });
  return splits;
}

std::string UnitOf(const EvalFrame& frame) { return frame.record.unit.value_or(frame.scene); }

void AssignUnits(const std::vector<EvalFrame>& frames, SceneSplit& split) {
  std::map<std::string, std::string> unit_scene;
  for (const EvalFrame& f : frames) unit_scene[UnitOf(f)] = f.scene;
  const auto in = [](const std::vector<std::string>& scenes, const std::string& scene) {
    return std::find(scenes.begin(), scenes.end(), scene) != scenes.end();
  };
  split.train_units.clear();
  split.validation_units.clear();
  split.test_units.clear();
  for (const auto& [unit, scene] : unit_scene) {
    if (in(split.test, scene)) split.test_units.push_back(unit);
    else if (in(split.validation, scene)) split.validation_units.push_back(unit);
    else if (in(split.train, scene)) split.train_units.push_back(unit);
  }
  SortSides(split);
}

nlohmann::json SplitsToJson(const std::vector<SceneSplit>& splits) {
  nlohmann::json folds = nlohmann::json::array();
  for (const SceneSplit& s : splits)
    folds.push_back({{"train", s.train},
                     {"validation", s.validation},
                     {"test", s.test},
                     {"train_units", s.train_units},
                     {"validation_units", s.validation_units},
                     {"test_units", s.test_units}});
  return {{"format", "futureloc-split"}, {"version", 1}, {"folds", folds}};
}

std::vector<SceneSplit> ReadSplitFile(const fs::path& path, const std::map<std::string, bool>& scene_is_indoor) {
  const std::string file = path.string();
  const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(path, size_t{64} << 20), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(file, "not a JSON object");
  if (j.value("format", "") != "futureloc-split") throw InputError(file, "not a split file ('format' is not \"futureloc-split\")");
  if (!j.contains("folds") || !j["folds"].is_array() || j["folds"].empty()) throw InputError(file, "'folds' is not a non-empty list");
  std::vector<SceneSplit> splits;
  for (const nlohmann::json& fold : j["folds"]) {
    if (!fold.is_object()) throw InputError(file, "a fold is not an object");
    SceneSplit s;
    s.train = StringList(fold, "train", file);
    s.validation = StringList(fold, "validation", file);
    s.test = StringList(fold, "test", file);
    std::map<std::string, int> sides;
    for (const auto* side : {&s.train, &s.validation, &s.test})
      for (const std::string& scene : *side) {
        if (!scene_is_indoor.count(scene)) throw InputError(file, fmt::format("scene '{}' is not in the corpus", scene));
        if (++sides[scene] > 1) throw InputError(file, fmt::format("scene '{}' is on two sides of a fold", scene));
      }
    if (s.test.empty()) throw InputError(file, "a fold has no test scene");
    for (const bool indoor : {true, false}) {
      const auto of = [&](const std::vector<std::string>& scenes) {
        return std::count_if(scenes.begin(), scenes.end(), [&](const std::string& x) { return scene_is_indoor.at(x) == indoor; });
      };
      if (of(s.test) > 0 && of(s.train) == 0)
        throw InputError(file, fmt::format("a fold tests {} scenes but trains on none", indoor ? "indoor" : "outdoor"));
    }
    SortSides(s);
    splits.push_back(std::move(s));
  }
  return splits;
}

}  // namespace futureloc::eval
