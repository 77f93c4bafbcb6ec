// Evaluation on an imported dataset (docs/futloc_layout.md): a small dataset
// in the paper's layout, written here, goes through `futureloc import
// futloc` and then the evaluation, as whoever holds EgoMotion would run it.
// The split follows the layout's train/ and test/, the headline methods have
// intervals, and what needs a corpus (discovery, exact depth, panels) is
// reported as skipped instead of failing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <unistd.h>

#include <fmt/format.h>

#include "core/error.h"
#include "corpus/futloc_dataset.h"
#include "corpus/futloc_layout.h"
#include "eval/evaluation.h"
#include "eval/frames.h"
#include "eval/method.h"
#include "predictor/frame_record.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::eval {
namespace {
namespace fs = std::filesystem;

// Flat ground seen by a camera 1.6 m above it, pitched down 10 degrees, on an
// 80 x 60 disparity grid; 30 Hz frames, a future point every 5 frames.
constexpr double kEyeHeightM = 1.6;
constexpr double kPitchRad = 10.0 * M_PI / 180.0;
constexpr double kBaselineM = 0.1;
constexpr double kSpeedMps = 1.2;
constexpr int kFrames = 5;
const PinholeCamera kCamera{80, 60, 40.0, 40.0, 39.5, 29.5};

// The feet t seconds on, in the camera frame of now: every walk of an
// environment is the same turn, indoor ones to the left, outdoor ones to the
// right (so that a model trained on the other environment, or going
// straight, misses it late in the horizon).
// The feet t seconds on, on the ground (x right, z forward, from the feet now).
Eigen::Vector2d FeetOnGround(double t, bool indoor) {
  const double turn = indoor ? -0.06 : 0.06;  // rad/s
  return {kSpeedMps / turn * (1.0 - std::cos(turn * t)), kSpeedMps / turn * std::sin(turn * t)};
}

Eigen::Vector3d FeetInCamera(double t, bool indoor) {
  const Eigen::Vector2d on_ground = FeetOnGround(t, indoor);
  const Eigen::Vector3d ground(on_ground.x(), 0.0, on_ground.y());
  // Ground (x right, y up, z forward, origin at the feet) to the pitched camera (y down).
  const Eigen::Vector3d camera_centre_up(0.0, kEyeHeightM, 0.0);
  const Eigen::Vector3d relative = ground - camera_centre_up;
  const Eigen::Matrix3d pitch = Eigen::AngleAxisd(kPitchRad, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d level(relative.x(), -relative.y(), relative.z());  // y down
  return pitch * level;
}

// Up (feet to camera) in the camera frame.
Eigen::Vector3d UpInCamera() { return -FeetInCamera(0.0, true); }

std::string GroundDisparityText() {
  Image<float> disparity(kCamera.width, kCamera.height, 1, 0.0f);
  const Eigen::Vector3d normal = UpInCamera().normalized();
  for (int y = 0; y < kCamera.height; ++y)
    for (int x = 0; x < kCamera.width; ++x) {
      const Eigen::Vector3d ray((x - kCamera.cx) / kCamera.fx, (y - kCamera.cy) / kCamera.fy, 1.0);
      const double towards_ground = -normal.dot(ray);
      if (towards_ground <= 1e-3) continue;
      const double z = kEyeHeightM / towards_ground;  // ray has z = 1: z is the depth
      if (z < 40.0) disparity.at(x, y) = static_cast<float>(kCamera.fx * kBaselineM / z);
    }
  return corpus::FormatFutlocDisparity(disparity);
}

// One sequence in the layout (trajectories in the rectified camera: imported
// with --rectified-trajectories). `with_up`: false writes zero up vectors,
// leaving the plane to RANSAC.
void WriteSequence(const fs::path& folder, bool indoor, bool with_up = true) {
  const corpus::FutlocCalibration calibration{.width = kCamera.width,
                                              .height = kCamera.height,
                                              .fx = kCamera.fx,
                                              .fy = kCamera.fy,
                                              .cx = kCamera.cx,
                                              .cy = kCamera.cy,
                                              .baseline_m = kBaselineM};
  const std::string disparity = GroundDisparityText();
  std::vector<std::string> names;
  std::vector<corpus::FutlocTrajectoryFrame> frames;
  fs::create_directories(folder / "disparity");
  for (int i = 0; i < kFrames; ++i) {
    names.push_back(fmt::format("{:06d}.png", i));
    testing::WriteTextFile(folder / "disparity" / (names.back() + ".disp.txt"), disparity);
    corpus::FutlocTrajectoryFrame frame;
    frame.frame = i;
    frame.up = with_up ? UpInCamera() : Eigen::Vector3d::Zero();
    for (int later = i + 5; later <= i + 15 * 30; later += 5) {
      corpus::FutlocFuturePoint point;
      point.frame = later;
      const Eigen::Vector3d feet = FeetInCamera((later - i) / 30.0, indoor);
      point.camera_centre = feet + UpInCamera();
      point.pixel = kCamera.Project(feet);
      frame.future.push_back(point);
    }
    frames.push_back(frame);
  }
  testing::WriteTextFile(folder / "im_list.list", corpus::FormatFutlocImageList(names));
  testing::WriteTextFile(folder / "traj_prediction.txt", corpus::FormatFutlocTrajectories(frames, frames.size()));
  testing::WriteTextFile(folder / "calib_fisheye.txt", corpus::FormatFutlocCalibration(calibration));
}

// Three indoor and three outdoor training walks (one indoor one without up
// vectors), two of each for testing: enough for validation walks and for
// intervals over test walks in each environment.
fs::path WriteDataset(const fs::path& root) {
  for (const char* name : {"hall_0", "hall_1", "hall_2"})
    WriteSequence(root / "train" / name, true, std::string(name) != "hall_2");
  for (const char* name : {"park_0", "park_1", "park_2"}) WriteSequence(root / "train" / name, false);
  for (const char* name : {"hall_3", "hall_4"}) WriteSequence(root / "test" / name, true);
  for (const char* name : {"park_3", "park_4"}) WriteSequence(root / "test" / name, false);
  return root;
}

const std::vector<std::string> kImportFlags = {"--rectified-trajectories",
                                               "--outdoor",
                                               "park_0",
                                               "--outdoor",
                                               "park_1",
                                               "--outdoor",
                                               "park_2",
                                               "--outdoor",
                                               "park_3",
                                               "--outdoor",
                                               "park_4"};

testing::CommandResult Import(const fs::path& dataset, const fs::path& out) {
  std::vector<std::string> args = {"import", "futloc", dataset.string(), "-o", (out / "manifest.jsonl").string()};
  args.insert(args.end(), kImportFlags.begin(), kImportFlags.end());
  return testing::RunFutureloc(args);
}

// The imported training set, once for the tests that only read it (not in a
// test's scratch directory, which the next ScratchDir() call clears).
const fs::path& Imported() {
  static const fs::path out = [] {
    const fs::path dir = testing::ProgramScratchDir("imported");
    fs::remove_all(dir);
    const testing::CommandResult run = Import(WriteDataset(dir / "layout"), dir / "imported");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return dir / "imported";
  }();
  return out;
}

EvaluationOptions FastOptions() {
  EvaluationOptions options;
  options.split_file = Imported() / "split.json";
  options.bootstrap.resamples = 200;
  options.threads = 2;
  return options;
}

const EvaluationResult& Evaluated() {
  static const EvaluationResult result = Evaluate(Imported(), FastOptions());
  return result;
}

std::set<std::string> Set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

TEST(ImportedEvaluation, TheSplitIsTheLayoutsTrainAndTestWithValidationFromTrain) {
  const SceneSplit& split = Evaluated().split;
  EXPECT_EQ(Set(split.test), (std::set<std::string>{"test/hall_3", "test/hall_4", "test/park_3", "test/park_4"}));
  const std::set<std::string> training = Set(split.TrainingScenes());
  EXPECT_EQ(training, (std::set<std::string>{"train/hall_0", "train/hall_1", "train/hall_2", "train/park_0",
                                             "train/park_1", "train/park_2"}));
  // One validation walk per environment, carved from train/, and the run's choice made on them.
  ASSERT_EQ(split.validation.size(), 2u);
  for (const std::string& scene : split.validation) EXPECT_EQ(scene.rfind("train/", 0), 0u) << scene;
  EXPECT_EQ(Evaluated().notes.count("validation"), 0u) << Evaluated().notes.at("validation");
  EXPECT_FALSE(Evaluated().proximity_validation.empty());
  EXPECT_GT(Evaluated().validation_frames, 0u);
  // The same dataset imports to the same split.
  const fs::path again = testing::ScratchDir() / "again";
  ASSERT_EQ(Import(Imported().parent_path() / "layout", again).exit_code, 0);
  EXPECT_EQ(testing::ReadTextFile(again / "split.json"), testing::ReadTextFile(Imported() / "split.json"));
}

TEST(ImportedEvaluation, EveryHeadlineMethodRunsWithIntervals) {
  const EvaluationResult& r = Evaluated();
  EXPECT_EQ(r.method_order, MethodNames());  // every method runs: none needs what a training set lacks
  EXPECT_EQ(r.test_frames, 4u * kFrames);
  const size_t column = ColumnOfK(100);
  for (const std::string& method : r.method_order)
    for (const std::string& group : kGroups) {
      const MethodScores& s = r.methods.at(method).at(group);
      EXPECT_EQ(s.frames, group == "all" ? 4u * kFrames : 2u * kFrames) << method << " " << group;
      for (int w = 0; w < 3; ++w) {
        const Interval& cell = s.precision_cells[w][column];
        EXPECT_TRUE(std::isfinite(cell.low) && std::isfinite(cell.high)) << method << " " << group << " " << w;
        EXPECT_LE(cell.low, cell.value);
        EXPECT_GE(cell.high, cell.value);
      }
    }
  // Every walk of an environment is the same turn: retrieving from the
  // environment's own training walks finds it in every window, in the
  // record's ground plane (EgoSpace) and in the camera (Pure 2D), while going
  // straight leaves it by the last window. This fails if the imported plane,
  // the futures or the maps disagree.
  for (const std::string method : {"egospace", "pure_2d"})
    for (int w = 0; w < 3; ++w)
      EXPECT_EQ(r.methods.at(method).at("all").precision_cells[w][column].value, 1.0) << method << " window " << w;
  EXPECT_LT(r.methods.at("going_straight").at("all").precision_cells[2][column].value, 1.0);
}

TEST(ImportedEvaluation, WhatNeedsACorpusIsSkippedWithAReason) {
  const EvaluationResult& r = Evaluated();
  EXPECT_TRUE(r.discovery.empty());
  for (const std::string what : {"occluded space discovery", "exact", "dp", "panels"})
    EXPECT_TRUE(r.notes.count(what)) << what;
  EXPECT_EQ(r.main_source, "stereo");
  EXPECT_EQ(r.ablation.size(), 1u);  // one depth source: the records' depth
  EXPECT_TRUE(r.panels.empty());
}

// Every frame's future, in the ego frame it is scored in (the file's up
// vector, or the plane RANSAC finds on the depth of the sequence without
// one), is the walk the fixture walked.
TEST(ImportedEvaluation, EveryFutureIsScoredInItsRecordsPlaneOrRansacs) {
  std::map<std::string, std::string> notes;
  size_t fitted = 0;
  for (const EvalFrame& f : ReadTrainingSetFrames(Imported(), 2, notes)) {
    EXPECT_EQ(f.fitted_plane.has_value(), f.scene == "train/hall_2") << f.scene;
    // The file's up vector gives the plane exactly; RANSAC on millimetre depth nearly.
    const double tolerance = f.fitted_plane ? 0.1 : 1e-6;
    if (f.fitted_plane) {
      ++fitted;
      EXPECT_NEAR(f.true_frame.eye_height, kEyeHeightM, 0.05);
    }
    ASSERT_EQ(f.truth.size(), 30u);
    for (size_t k = 0; k < f.truth.size(); ++k) {
      const Eigen::Vector2d right_forward = FeetOnGround((k + 1) / 2.0, f.indoor);
      const Eigen::Vector2d walked(-right_forward.x(), right_forward.y());  // the ego frame's x points left
      EXPECT_LT((f.truth[k] - walked).norm(), tolerance)
          << f.scene << " point " << k << ": " << f.truth[k].transpose() << " against " << walked.transpose();
    }
  }
  EXPECT_EQ(fitted, static_cast<size_t>(kFrames));
}

// A generated corpus exported to the layout and imported back is evaluated
// with the protocol of the corpus itself: the same test frames and walks, and
// Pure 2D (which needs no ground plane, so the imported set's planes cannot
// differ from the corpus's stereo ones) scores exactly as on the corpus.
TEST(ImportedEvaluation, AnExportedCorpusScoresAsTheCorpusDoes) {
  const fs::path dir = testing::ScratchDir();
  const fs::path corpus = dir / "tiny", exported = dir / "layout", imported = dir / "imported";
  ASSERT_EQ(testing::RunFutureloc({"generate", "--preset", "tiny", "-o", corpus.string()}).exit_code, 0);
  // One indoor and one outdoor walk for testing; the outdoor walks named on import.
  std::map<std::string, std::string> scene_of_unit;
  std::vector<std::string> export_args = {"corpus", "export", corpus.string(),  "--format",
                                          "futloc", "-o",     exported.string()};
  std::vector<std::string> import_args = {
      "import", "futloc", exported.string(), "-o", (imported / "manifest.jsonl").string(), "--frame-rate-hz", "2"};
  std::set<bool> tested;
  for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(corpus)) {
    if (scene_of_unit.count(*r.unit)) continue;
    scene_of_unit[*r.unit] = r.scene->file;
    if (!r.IsIndoor()) import_args.insert(import_args.end(), {"--outdoor", *r.unit});
    if (tested.insert(r.IsIndoor()).second) export_args.insert(export_args.end(), {"--test-unit", *r.unit});
  }
  ASSERT_EQ(tested.size(), 2u);
  ASSERT_EQ(testing::RunFutureloc(export_args).exit_code, 0);
  const testing::CommandResult import_run = testing::RunFutureloc(import_args);
  ASSERT_EQ(import_run.exit_code, 0) << import_run.err;
  // The corpus's split: the imported one, each sequence ("<split>/<unit>") as its unit's scene.
  SceneSplit split = ReadSplitFile(imported / "split.json",
                                   [&] {
                                     std::map<std::string, bool> scenes;
                                     for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(imported))
                                       scenes[r.scene->file] = r.IsIndoor();
                                     return scenes;
                                   }())
                         .front();
  for (auto* side : {&split.train, &split.validation, &split.test})
    for (std::string& scene : *side) scene = scene_of_unit.at(scene.substr(scene.find('/') + 1));
  testing::WriteTextFile(dir / "corpus_split.json", SplitsToJson({split}).dump());

  EvaluationOptions options;
  options.bootstrap.resamples = 100;
  options.split_file = imported / "split.json";
  const EvaluationResult from_import = Evaluate(imported, options);
  options.split_file = dir / "corpus_split.json";
  options.depth_sources = {"stereo"};
  const EvaluationResult from_corpus = Evaluate(corpus, options);
  EXPECT_EQ(from_import.test_frames, from_corpus.test_frames);
  EXPECT_EQ(from_import.train_frames, from_corpus.train_frames);
  EXPECT_EQ(from_import.unit_is_indoor.size(), from_corpus.unit_is_indoor.size());
  const size_t column = ColumnOfK(100);
  for (const std::string& group : kGroups)
    for (int w = 0; w < 3; ++w)
      EXPECT_EQ(from_import.methods.at("pure_2d").at(group).precision_cells[w][column].value,
                from_corpus.methods.at("pure_2d").at(group).precision_cells[w][column].value)
          << group << " window " << w;
}

TEST(ImportedEvaluation, TheCommandLineRunsItAndRefusesBadInputsInOneLine) {
  const fs::path report = testing::ScratchDir() / "report";
  const testing::CommandResult run =
      testing::RunFutureloc({"eval", "--corpus", Imported().string(), "--split", (Imported() / "split.json").string(),
                             "-o", report.string(), "--resamples", "100"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("egospace_optimized"), std::string::npos) << run.out;
  const std::string markdown = testing::ReadTextFile(report / "report.md");
  EXPECT_NE(markdown.find("Not evaluated: occluded space discovery"), std::string::npos);
  EXPECT_NE(testing::ReadTextFile(report / "metrics.json").find("precision/egospace_optimized/all/0-5/k100"),
            std::string::npos);

  const fs::path dir = testing::ScratchDir();
  // A sequence --outdoor names that the dataset lacks; an environment that is neither.
  const fs::path layout = Imported().parent_path() / "layout";
  const testing::CommandResult unknown = testing::RunFutureloc(
      {"import", "futloc", layout.string(), "-o", (dir / "a" / "manifest.jsonl").string(), "--outdoor", "beach"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("--outdoor: 'beach' is not a sequence of"), std::string::npos) << unknown.err;
  const testing::CommandResult environment = testing::RunFutureloc(
      {"import", "futloc", layout.string(), "-o", (dir / "b" / "manifest.jsonl").string(), "--environment", "sky"});
  EXPECT_EQ(environment.exit_code, 1);
  EXPECT_NE(environment.err.find("--environment: 'sky' is neither indoor nor outdoor"), std::string::npos)
      << environment.err;
  // Records without a scene (imported before scenes were recorded, or from elsewhere): the record is named.
  const fs::path sceneless = dir / "sceneless";
  fs::create_directories(sceneless);
  std::string manifest = testing::ReadTextFile(Imported() / "manifest.jsonl");
  const std::string first = manifest.substr(0, manifest.find('\n'));
  nlohmann::json record = nlohmann::json::parse(first);
  record.erase("scene");
  testing::WriteTextFile(sceneless / "manifest.jsonl", record.dump() + "\n");
  const testing::CommandResult no_scene =
      testing::RunFutureloc({"eval", "--corpus", sceneless.string(), "-o", (dir / "r").string()});
  EXPECT_EQ(no_scene.exit_code, 1);
  EXPECT_NE(no_scene.err.find("manifest.jsonl"), std::string::npos) << no_scene.err;
  EXPECT_NE(no_scene.err.find("has no 'scene'"), std::string::npos) << no_scene.err;
  EXPECT_EQ(no_scene.err.find("error:"), no_scene.err.rfind("error:")) << no_scene.err;  // one error line
  // Neither a corpus nor a training set.
  const testing::CommandResult empty =
      testing::RunFutureloc({"eval", "--corpus", dir.string(), "-o", (dir / "r").string()});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.err.find("holds neither corpus.json"), std::string::npos) << empty.err;
  // Another depth source than the records' own.
  const testing::CommandResult exact = testing::RunFutureloc(
      {"eval", "--corpus", Imported().string(), "-o", (dir / "r").string(), "--depth-sources", "exact"});
  EXPECT_EQ(exact.exit_code, 2) << exact.err;
  EXPECT_NE(exact.err.find("has one depth source"), std::string::npos) << exact.err;
}

}  // namespace
}  // namespace futureloc::eval
