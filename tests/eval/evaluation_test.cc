// The evaluation protocol: the scene split never leaks, every method is
// scored, and the report holds every table and figure.
#include "eval/evaluation.h"

#include <cstdlib>
#include <functional>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "corpus/generator.h"
#include "corpus/layout.h"
#include "corpus/maintenance.h"
#include "eval/multi_future.h"
#include "eval/report.h"
#include "eval/views.h"
#include "predictor/ego_frame.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::eval {
namespace {
namespace fs = std::filesystem;
using namespace futureloc::corpus;

TEST(SceneSplit, TestScenesNeverTrainAndBothEnvironmentsAreTested) {
  std::map<std::string, bool> scenes;
  for (int i = 0; i < 5; ++i) scenes[fmt::format("scenes/mall-s{:02d}.glb", i)] = true;
  for (int i = 0; i < 3; ++i) scenes[fmt::format("scenes/park-s{:02d}.glb", i)] = false;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SceneSplit split = SplitScenes(scenes, 0.25, seed);
    std::set<std::string> train(split.train.begin(), split.train.end());
    for (const std::string& s : split.test) EXPECT_EQ(train.count(s), 0u) << s;
    EXPECT_EQ(split.train.size() + split.test.size(), scenes.size());
    int indoor_tests = 0, outdoor_tests = 0;
    for (const std::string& s : split.test) (scenes.at(s) ? indoor_tests : outdoor_tests)++;
    EXPECT_EQ(indoor_tests, 2);                                   // ceil(0.25 x 5)
    EXPECT_EQ(outdoor_tests, 1);                                  // ceil(0.25 x 3)
    EXPECT_EQ(SplitScenes(scenes, 0.25, seed).test, split.test);  // reproducible
  }
  EXPECT_NE(SplitScenes(scenes, 0.25, 1).test, SplitScenes(scenes, 0.25, 2).test);
  // One scene of an environment is trained on, never tested on.
  const SceneSplit lone =
      SplitScenes({{"scenes/a.glb", true}, {"scenes/b.glb", false}, {"scenes/c.glb", false}}, 0.5, 0);
  EXPECT_EQ(std::count(lone.train.begin(), lone.train.end(), "scenes/a.glb"), 1);
}

TEST(SceneSplit, ValidationScenesComeFromTrainingScenesAndFoldsTestEverySceneOnce) {
  std::map<std::string, bool> scenes;
  for (int i = 0; i < 6; ++i) scenes[fmt::format("scenes/mall-s{:02d}.glb", i)] = true;
  for (int i = 0; i < 3; ++i) scenes[fmt::format("scenes/park-s{:02d}.glb", i)] = false;
  const SceneSplit split = SplitScenes(scenes, 0.25, 4, 0.5);
  std::set<std::string> test(split.test.begin(), split.test.end());
  for (const std::string& s : split.validation) EXPECT_EQ(test.count(s), 0u) << s;
  EXPECT_EQ(split.train.size() + split.validation.size() + split.test.size(), scenes.size());
  EXPECT_EQ(split.validation.size(), 2u + 1u);  // ceil(0.5 x 4) indoor, ceil(0.5 x 2) outdoor
  const std::vector<SceneSplit> folds = FoldSplits(scenes, 3, 4, 0.0);
  ASSERT_EQ(folds.size(), 3u);
  std::map<std::string, int> tested;
  for (const SceneSplit& fold : folds) {
    for (const std::string& s : fold.test) ++tested[s];
    for (const std::string& s : fold.train) EXPECT_EQ(std::count(fold.test.begin(), fold.test.end(), s), 0);
  }
  EXPECT_EQ(tested.size(), scenes.size());
  for (const auto& [scene, times] : tested) EXPECT_EQ(times, 1) << scene;
}

TEST(SceneSplit, SplitFilesRoundTripAndBadOnesAreRefusedByName) {
  const std::map<std::string, bool> scenes = {
      {"scenes/a.glb", true}, {"scenes/b.glb", true}, {"scenes/c.glb", false}, {"scenes/d.glb", false}};
  const std::vector<SceneSplit> splits = {SplitScenes(scenes, 0.5, 1, 0.0)};
  const fs::path file = testing::ScratchDir() / "split.json";
  testing::WriteTextFile(file, SplitsToJson(splits).dump(2));
  EXPECT_EQ(ReadSplitFile(file, scenes), splits);
  nlohmann::json bad = SplitsToJson(splits);
  bad["folds"][0]["test"].push_back("scenes/unknown.glb");
  testing::WriteTextFile(file, bad.dump());
  try {
    ReadSplitFile(file, scenes);
    ADD_FAILURE() << "an unknown scene was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": scene 'scenes/unknown.glb' is not in the corpus"),
              std::string::npos)
        << e.what();
  }
  bad = SplitsToJson(splits);
  bad["folds"][0]["train"].push_back(bad["folds"][0]["test"][0]);
  testing::WriteTextFile(file, bad.dump());
  EXPECT_THROW(ReadSplitFile(file, scenes), InputError);  // a scene on two sides
}

// The tiny preset, shortened, in full or features-only mode (same seed);
// `scenes`, when given, replaces its scenes.
fs::path MakeTinyCorpus(CorpusMode mode, const std::map<std::string, int>& scenes = {}) {
  setenv("LP_NUM_THREADS", "1", 1);
  const fs::path dir = testing::ProgramScratchDir(
      fmt::format("tiny_{}{}", mode == CorpusMode::kFull ? "full" : "features", scenes.empty() ? "" : "_more_scenes"));
  CorpusConfig config = CorpusPreset("tiny");
  if (!scenes.empty()) config.scenes = scenes;
  config.duration_s = 17.0;
  config.width = 320;
  config.height = 240;
  config.num_disparities = 48;
  config.mode = mode;
  PrepareCorpusDirectory(dir, config);
  UnitGenerator generator(config, dir);
  for (const CorpusUnit& unit : CorpusUnits(config)) generator.Generate(unit);
  IndexCorpus(dir);
  return dir;
}

const fs::path& TinyCorpus() {
  static const fs::path root = MakeTinyCorpus(CorpusMode::kFull);
  return root;
}

TEST(Evaluation, EveryMethodIsScoredOnTestScenesOnly) {
  EvaluationOptions options;
  options.panels = 2;
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  EXPECT_EQ(result.split.test.size(), 2u);  // one indoor, one outdoor
  EXPECT_EQ(result.train_frames + result.test_frames, 20u);
  EXPECT_EQ(result.method_order, MethodNames());
  for (const std::string& method : MethodNames()) {
    ASSERT_TRUE(result.methods.count(method)) << method;
    for (const std::string& group : kGroups) {
      const MethodScores& s = result.methods.at(method).at(group);
      EXPECT_GT(s.frames, 0u) << method << " " << group;
      for (const auto& curve : s.precision) {
        ASSERT_EQ(curve.size(), 100u);
        for (size_t k = 1; k < curve.size(); ++k) EXPECT_GE(curve[k], curve[k - 1]);  // more trajectories never hurt
        EXPECT_GE(curve.front(), 0.0);
        EXPECT_LE(curve.back(), 1.0);
      }
    }
  }
  // k = 100 exceeds the ten training frames: precision still counts what there is.
  EXPECT_GT(result.methods.at("pure_2d").at("all").precision[0].back(), 0.0);
  for (const std::string source : {"stereo", "exact", "dp"}) EXPECT_TRUE(result.ablation.count(source)) << source;
  // How good each estimated depth was: rates in [0, 1], bad-2 within bad-1; exact depth is not compared.
  EXPECT_EQ(result.disparity.count("exact"), 0u);
  for (const std::string source : {"stereo", "dp"}) {
    ASSERT_TRUE(result.disparity.count(source)) << source;
    const DisparityErrors& d = result.disparity.at(source);
    EXPECT_GT(d.exact_pixels, 0.0);
    EXPECT_LE(d.Bad2(), d.Bad1());
    EXPECT_GT(d.Density(), 0.5) << source;  // both matchers cover most pixels
    EXPECT_LE(d.Density(), 1.0);
    EXPECT_LT(d.Bad1(), 0.5) << source;
  }
  ASSERT_TRUE(result.discovery.count("all"));
  // psi and the reference detectors score the same hidden cells; the ranking
  // ones detect every cell at their lowest score, so their curve ends at
  // recall 1 with the share of occluded free ground as its precision.
  const DiscoveryScores& d = result.discovery.at("all");
  ASSERT_GT(d.curve.positives, 0u);
  for (int k = 0; k < kNumDetectors; ++k) {
    EXPECT_EQ(d.detectors[k].curve.cells, d.curve.cells) << DetectorName(static_cast<Detector>(k));
    EXPECT_EQ(d.detectors[k].curve.positives, d.curve.positives);
    EXPECT_GE(d.detectors[k].average_precision.value, 0.0);
    EXPECT_LE(d.detectors[k].average_precision.value, 1.0);
  }
  for (const Detector k : {Detector::kNearestHidden, Detector::kFreeContinues}) {
    const PrecisionRecall& pr = d.detectors[static_cast<int>(k)].curve;
    ASSERT_FALSE(pr.recall.empty());
    EXPECT_DOUBLE_EQ(pr.recall.back(), 1.0);
    EXPECT_DOUBLE_EQ(pr.precision.back(), static_cast<double>(d.curve.positives) / static_cast<double>(d.curve.cells));
  }
  double shares = 0.0;
  for (const double share : d.psi_detection_share) shares += std::isfinite(share) ? share : 0.0;
  if (std::isfinite(d.detection_rate)) {
    EXPECT_NEAR(shares, 1.0, 1e-9);
  }
  // psi's detection rate is its share of detections on occluded free ground among the scored (hidden) ones.
  EXPECT_EQ(d.detectors[0].detection_rate.value, d.detection_rate);
  EXPECT_EQ(result.panels.size(), 2u);
}

// Every source's test frames are counted by how sure their ground plane was,
// and the stereo counts are the records' own statuses.
TEST(Evaluation, DoubtfulAndMissingPlanesAreCountedPerSource) {
  EvaluationOptions options;
  options.depth_sources = {"stereo", "exact"};
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  std::set<std::string> test_units(result.split.test_units.begin(), result.split.test_units.end());
  size_t frames = 0, doubtful = 0, none = 0;
  for (const std::string& line : testing::Lines(testing::ReadTextFile(TinyCorpus() / "manifest.jsonl"))) {
    const nlohmann::json r = nlohmann::json::parse(line);
    if (!test_units.count(r["unit"].get<std::string>()) || r["future_world"].size() < 30) continue;
    ++frames;
    doubtful += r["ground_plane_stereo_status"] == "doubtful";
    none += r["ground_plane_stereo"].is_null();
  }
  ASSERT_EQ(frames, result.test_frames);
  for (const std::string source : {"stereo", "exact"}) {
    ASSERT_TRUE(result.ground_planes.count(source)) << source;
    EXPECT_EQ(result.ground_planes.at(source).frames, result.test_frames) << source;
    EXPECT_EQ(result.ground_planes.at(source).unknown, 0u) << source;
  }
  EXPECT_EQ(result.ground_planes.at("stereo").doubtful, doubtful);
  EXPECT_EQ(result.ground_planes.at("stereo").none, none);
  EXPECT_EQ(result.ground_planes.at("exact").doubtful + result.ground_planes.at("exact").none, 0u);  // the true plane
}

// Predictions made elsewhere are scored like the built-in methods: the true
// futures themselves are precise in every window with one trajectory, and a
// file that cannot be meant for this evaluation is refused naming itself.
TEST(Evaluation, AnExtraMethodIsScoredFromItsPredictionsFile) {
  const fs::path dir = testing::ScratchDir();
  std::string oracle, short_paths;
  for (const std::string& line : testing::Lines(testing::ReadTextFile(TinyCorpus() / "manifest.jsonl"))) {
    const nlohmann::json r = nlohmann::json::parse(line);
    if (r["future_ego"].size() < 30) continue;
    oracle += nlohmann::json({{"frame", r["frame"]}, {"trajectories", {r["future_ego"]}}}).dump() + "\n";
    nlohmann::json cut = r["future_ego"];
    cut.erase(cut.end() - 1);
    short_paths += nlohmann::json({{"frame", r["frame"]}, {"trajectories", {cut}}}).dump() + "\n";
  }
  testing::WriteTextFile(dir / "oracle.jsonl", oracle);
  testing::WriteTextFile(dir / "short.jsonl", short_paths);
  // A frame id no corpus frame has, with a well-formed trajectory.
  nlohmann::json foreign = nlohmann::json::parse(testing::Lines(oracle).front());
  foreign["frame"] = 999999999;
  testing::WriteTextFile(dir / "foreign.jsonl", foreign.dump() + "\n");

  EvaluationOptions options;
  options.depth_sources = {"stereo"};
  options.mixed_ablation = false;
  options.panels = 0;
  options.extra_methods = {"oracle=" + (dir / "oracle.jsonl").string()};
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  ASSERT_EQ(result.method_order.back(), "oracle");
  const MethodScores& s = result.methods.at("oracle").at("all");
  EXPECT_EQ(s.frames, result.test_frames);
  EXPECT_EQ(s.predicted, result.test_frames);
  for (int w = 0; w < 3; ++w) EXPECT_DOUBLE_EQ(s.precision[w][0], 1.0) << w;
  EXPECT_LT(s.min_ade[0], 1e-3);
  EXPECT_TRUE(result.method_notes.count("oracle"));
  const fs::path out = dir / "report";
  WriteReport(result, options, TinyCorpus(), out);
  EXPECT_NE(testing::ReadTextFile(out / "report.md").find("| oracle |"), std::string::npos);

  const auto refused = [&](const std::string& spec, const std::string& words) {
    EvaluationOptions bad = options;
    bad.extra_methods = {spec};
    try {
      Evaluate(TinyCorpus(), bad);
      ADD_FAILURE() << spec << ": not refused";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("cut=" + (dir / "short.jsonl").string(), (dir / "short.jsonl").string() + ":1: trajectory 0 has 29 points");
  refused("elsewhere=" + (dir / "foreign.jsonl").string(), "none of its 1 frames is a test frame");
  refused("egospace_optimized=" + (dir / "oracle.jsonl").string(), "a built-in method's name");
  refused("missing=" + (dir / "none.jsonl").string(), (dir / "none.jsonl").string());
}

TEST(Evaluation, TheReportHoldsEveryTableAndFigure) {
  EvaluationOptions options;
  options.panels = 1;
  options.depth_sources = {"stereo", "exact"};
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  const fs::path out = testing::ScratchDir() / "report";
  WriteReport(result, options, TinyCorpus(), out);
  const std::string md = testing::ReadTextFile(out / "report.md");
  for (const char* section :
       {"Predictive precision", "minADE and minFDE", "Depth source ablation", "Trajectory bases",
        "Where people go relative to where they look", "Occluded space discovery", "Sample test frames", "test scenes",
        "(0.825)", "Which method is better", "split.json", "EgoSpace w/ opt., mixed model", "manifest checksum",
        "config hash", "m/s", "doubtful plane"})
    EXPECT_NE(md.find(section), std::string::npos) << section;
  for (const char* figure :
       {"precision_k_window0.png", "precision_k_window1.png", "precision_k_window2.png", "reconstruction.png",
        "gaze.png", "gaze_pitch.png", "optimisation_length.png", "optimisation_displacement.png", "discovery_pr.png",
        "panel0_image.png", "panel0_depth.png", "panel0_egospace.png", "panel0_trajectories.png", "panel0_psi.png"}) {
    EXPECT_TRUE(fs::is_regular_file(out / "figures" / figure)) << figure;
    EXPECT_NE(md.find(figure), std::string::npos) << figure;
  }
  // Every plot's data beside its picture: a header and one row per point.
  for (const char* plot :
       {"precision_k_window0", "reconstruction", "gaze", "gaze_pitch", "optimisation_length", "discovery_pr"}) {
    const fs::path csv = out / "figures" / (std::string(plot) + ".csv");
    ASSERT_TRUE(fs::is_regular_file(csv)) << csv;
    EXPECT_GE(testing::Lines(testing::ReadTextFile(csv)).size(), 3u) << csv;
  }
  EXPECT_NE(md.find("counted in the outermost bins"), std::string::npos) << "the gaze histograms say what they clip";
  // Self-contained HTML: every image inlined.
  const std::string html = testing::ReadTextFile(out / "index.html");
  size_t images = 0;
  for (size_t at = html.find("<img"); at != std::string::npos; at = html.find("<img", at + 1)) {
    ++images;
    EXPECT_EQ(html.compare(html.find("src=\"", at) + 5, 22, "data:image/png;base64,"), 0);
  }
  EXPECT_EQ(images, 9u + 5u);
  // The key metrics agree with themselves as expected values, and a drop is named.
  const nlohmann::json metrics = nlohmann::json::parse(testing::ReadTextFile(out / "metrics.json"));
  EXPECT_TRUE(CompareMetrics(ExpectedFromMetrics(metrics, 0.01), metrics).empty());
  EXPECT_TRUE(fs::is_regular_file(out / "split.json"));
  // The timing table in pipeline order, the total last.
  ASSERT_FALSE(result.seconds.empty());
  EXPECT_EQ(result.seconds.front().first, "reading");
  EXPECT_EQ(result.seconds.back().first, "total");
  nlohmann::json expected = ExpectedFromMetrics(metrics, 0.01);
  const std::string key = "precision/egospace_optimized/all/0-5/k100";
  expected[key]["value"] = expected[key]["value"].get<double>() + 0.5;
  const std::vector<std::string> problems = CompareMetrics(expected, metrics);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find(key + ": expected"), std::string::npos) << problems[0];
}

// The stored maps only, no panels, no mixed-model row: the quick setting.
EvaluationOptions QuickOptions() {
  EvaluationOptions options;
  options.panels = 0;
  options.depth_sources = {"stereo"};
  options.mixed_ablation = false;
  return options;
}

// The training frames of an environment in a split (with the whole
// horizon and a ground plane on the stereo depth), counted from the corpus.
size_t TrainingFramesOf(const SceneSplit& split, bool indoor) {
  const corpus::CorpusConfig config = corpus::ReadCorpusDirectoryConfig(TinyCorpus());
  const std::vector<std::string> scenes = split.TrainingScenes();
  size_t count = 0;
  for (const EvalFrame& f : ReadEvalFrames(TinyCorpus()))
    if (f.indoor == indoor && std::count(scenes.begin(), scenes.end(), f.scene) &&
        static_cast<int>(f.truth.size()) == predictor::TrajectoryOptions().Points() &&
        ViewOf(TinyCorpus(), f, "stereo", config, false).ok)
      ++count;
  return count;
}

TEST(Evaluation, EnvironmentModelsTrainOnTheirOwnWalksAndTestUnitsNeverTrain) {
  EvaluationOptions options;
  options.panels = 0;
  options.depth_sources = {"stereo"};
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  ASSERT_TRUE(result.model_samples_by_category.count("indoor"));
  ASSERT_TRUE(result.model_samples_by_category.count("outdoor"));
  EXPECT_EQ(result.model_samples_by_category.at("indoor"), TrainingFramesOf(result.split, true));
  EXPECT_EQ(result.model_samples_by_category.at("outdoor"), TrainingFramesOf(result.split, false));
  EXPECT_EQ(result.model_samples_by_category.at("mixed"),
            TrainingFramesOf(result.split, true) + TrainingFramesOf(result.split, false));
  // From the split file: no test unit or test scene on the training or validation side.
  const fs::path out = testing::ScratchDir() / "isolation";
  WriteReport(result, options, TinyCorpus(), out);
  const nlohmann::json split = nlohmann::json::parse(testing::ReadTextFile(out / "split.json"));
  for (const nlohmann::json& fold : split["folds"]) {
    std::set<std::string> held_out;
    for (const auto& u : fold["test_units"]) held_out.insert(u.get<std::string>());
    for (const auto& s : fold["test"]) held_out.insert(s.get<std::string>());
    EXPECT_FALSE(held_out.empty());
    for (const char* side : {"train", "validation", "train_units", "validation_units"})
      for (const auto& v : fold[side]) EXPECT_EQ(held_out.count(v.get<std::string>()), 0u) << side << " " << v;
  }
  // Every scored walk is a test unit.
  std::set<std::string> test_units(result.split.test_units.begin(), result.split.test_units.end());
  for (const auto& [unit, indoor] : result.unit_is_indoor) EXPECT_EQ(test_units.count(unit), 1u) << unit;
}

TEST(Evaluation, GoingStraightWalksAtItsOwnEnvironmentsMovingSpeed) {
  EvaluationOptions options = QuickOptions();
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  const std::vector<std::string> scenes = result.split.TrainingScenes();
  for (const bool indoor : {true, false}) {
    std::vector<double> speeds;
    for (const EvalFrame& f : ReadEvalFrames(TinyCorpus())) {
      if (f.indoor != indoor || !std::count(scenes.begin(), scenes.end(), f.scene)) continue;
      if (static_cast<int>(f.truth.size()) != predictor::TrajectoryOptions().Points()) continue;
      if (f.record.wearer->paused || f.record.wearer->speed_mps < 0.2) continue;
      double length = f.truth.front().norm();
      for (size_t i = 1; i < f.truth.size(); ++i) length += (f.truth[i] - f.truth[i - 1]).norm();
      speeds.push_back(length / predictor::TrajectoryOptions().horizon_s);
    }
    ASSERT_FALSE(speeds.empty());
    std::sort(speeds.begin(), speeds.end());
    const size_t n = speeds.size();
    const double median = n % 2 ? speeds[n / 2] : 0.5 * (speeds[n / 2 - 1] + speeds[n / 2]);
    EXPECT_NEAR(result.straight_speed.at(indoor ? "indoor" : "outdoor"), median, 1e-12) << indoor;
  }
  EXPECT_NE(result.straight_speed.at("indoor"), result.straight_speed.at("outdoor"));
}

TEST(Evaluation, ASplitFileReadBackGivesIdenticalMetrics) {
  EvaluationOptions options = QuickOptions();
  const EvaluationResult first = Evaluate(TinyCorpus(), options);
  const fs::path out = testing::ScratchDir() / "first";
  WriteReport(first, options, TinyCorpus(), out);
  // Another seed splits differently; reading the file must not.
  options.split_seed = 12345;
  options.split_file = out / "split.json";
  const EvaluationResult second = Evaluate(TinyCorpus(), options);
  EXPECT_EQ(second.split, first.split);
  EXPECT_EQ(KeyMetrics(second).dump(), KeyMetrics(first).dump());
}

TEST(Evaluation, FoldsTestEverySceneOnceAndPoolTheirWalks) {
  EvaluationOptions options = QuickOptions();
  options.folds = 2;
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  ASSERT_EQ(result.folds.size(), 2u);
  std::set<std::string> tested;
  for (const SceneSplit& fold : result.folds) tested.insert(fold.test.begin(), fold.test.end());
  EXPECT_EQ(tested.size(), 4u);  // the tiny preset's four scenes
  EXPECT_EQ(result.unit_is_indoor.size(), 4u);
  EXPECT_EQ(result.methods.at("egospace_optimized").at("all").units.size(), 4u);
}

TEST(Evaluation, AFeaturesOnlyCorpusRunsEveryMethodWithTheFullCorpusResult) {
  const fs::path features = MakeTinyCorpus(CorpusMode::kFeatures);
  EvaluationOptions options;
  options.panels = 0;
  options.depth_sources = {"stereo", "exact"};  // dp needs the stereo pairs of a full corpus
  const EvaluationResult full = Evaluate(TinyCorpus(), options);
  const EvaluationResult only = Evaluate(features, options);
  EXPECT_EQ(only.method_order, MethodNames());
  EXPECT_EQ(only.notes.count("pure_2d"), 0u);
  EXPECT_EQ(only.notes.count("2d_ground_plane"), 0u);
  nlohmann::json a = KeyMetrics(full);
  const nlohmann::json b = KeyMetrics(only);
  // The disparity errors need the full corpus's depth images; everything else must agree.
  for (const std::string key : {"depth/stereo/bad1", "depth/stereo/bad2", "depth/stereo/density"}) {
    EXPECT_TRUE(a.contains(key)) << key;
    EXPECT_FALSE(b.contains(key)) << key;
    a.erase(key);
  }
  EXPECT_TRUE(a.contains("precision/pure_2d/all/0-5/k100"));
  EXPECT_TRUE(a.contains("precision/2d_ground_plane/all/0-5/k100"));
  EXPECT_EQ(a.dump(2), b.dump(2));
  fs::remove_all(features);
}

// A copy of the tiny corpus (the caller removes it) with every record passed
// through `change` first.
fs::path TinyCorpusCopy(const std::string& name, const std::function<void(predictor::FrameRecord&)>& change) {
  const fs::path copy = testing::ProgramScratchDir("tiny_copy_" + name);
  fs::remove_all(copy);
  fs::copy(TinyCorpus(), copy, fs::copy_options::recursive);
  std::string manifest;
  for (const std::string& line : testing::Lines(testing::ReadTextFile(copy / "manifest.jsonl"))) {
    predictor::FrameRecord r = predictor::FrameRecord::Parse(line, "test", copy);
    change(r);
    manifest += r.ToJson().dump() + "\n";
  }
  testing::WriteTextFile(copy / "manifest.jsonl", manifest);
  return copy;
}

// Sets of plausible futures whose answers are known: the true future
// (weight 0.6, class 0) and its mirror image across the gaze (0.4, class 1),
// in all three frames.
void SetTrueAndMirroredFutures(predictor::FrameRecord& r) {
  const predictor::EgoFrame frame = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_camera);
  predictor::PlausibleFuture truth{0.6, 0, "true", r.future_world, r.future_camera, r.future_ego}, mirror;
  mirror.weight = 0.4;
  mirror.route_class = 1;
  mirror.destination = "shop";
  for (const Eigen::Vector2d& p : r.future_ego) {
    mirror.ego.emplace_back(-p.x(), p.y());
    mirror.camera.push_back(frame.CameraFromGround(-p.x(), p.y()));
    mirror.world.push_back(r.world_from_camera * mirror.camera.back());
  }
  r.plausible_futures = predictor::PlausibleFutureSet{0, {truth, mirror}};
}

// Predictions of every test frame's plausible futures (JSON Lines for
// --extra-method), the true future first; `all`: the mirror image too.
std::string FuturesFile(const fs::path& corpus, bool all) {
  std::string lines;
  for (const EvalFrame& f : ReadEvalFrames(corpus)) {
    if (static_cast<int>(f.truth.size()) < predictor::TrajectoryOptions().Points()) continue;
    nlohmann::json trajectories = nlohmann::json::array();
    for (size_t j = 0; j < (all ? f.record.plausible_futures->futures.size() : 1); ++j) {
      nlohmann::json points = nlohmann::json::array();
      for (const Eigen::Vector2d& p : f.record.plausible_futures->futures[j].ego) points.push_back({p.x(), p.y()});
      trajectories.push_back(points);
    }
    lines += nlohmann::json({{"frame", f.record.frame}, {"trajectories", trajectories}}).dump() + "\n";
  }
  return lines;
}

bool HasKeyStartingWith(const nlohmann::json& metrics, const std::string& prefix) {
  for (const auto& [key, value] : metrics.items())
    if (key.rfind(prefix, 0) == 0) return true;
  return false;
}

// Without sets nothing multi-future is reported (and the report says why);
// with them every method's coverage, the best possible precision and the
// sets' ambiguity are, and precision against the true future is unchanged.
TEST(Evaluation, TheMultiFutureSectionIsAbsentWithoutSetsAndPresentWithThem) {
  const fs::path dir = testing::ScratchDir();
  const fs::path corpus = TinyCorpusCopy("mirrored_futures", SetTrueAndMirroredFutures);
  // As a corpus generated before the sets (or with futures_count 0).
  const fs::path no_sets = TinyCorpusCopy("no_futures", [](predictor::FrameRecord& r) { r.plausible_futures.reset(); });
  testing::WriteTextFile(dir / "true_only.jsonl", FuturesFile(corpus, false));
  testing::WriteTextFile(dir / "every_future.jsonl", FuturesFile(corpus, true));
  EvaluationOptions options = QuickOptions();
  options.extra_methods = {"true_only=" + (dir / "true_only.jsonl").string(),
                           "every_future=" + (dir / "every_future.jsonl").string()};

  const EvaluationResult without = Evaluate(no_sets, options);
  EXPECT_EQ(without.test_frames_with_futures, 0u);
  EXPECT_TRUE(without.future_sets.empty());
  ASSERT_TRUE(without.notes.count("multi_future"));
  for (const auto& [method, groups] : without.methods)
    EXPECT_TRUE(groups.at("all").coverage_cells[0].empty()) << method;
  const nlohmann::json without_metrics = KeyMetrics(without);
  for (const char* prefix : {"coverage/", "best_possible_precision/", "futures/", "frames/test_with_futures"})
    EXPECT_FALSE(HasKeyStartingWith(without_metrics, prefix)) << prefix;
  WriteReport(without, options, no_sets, dir / "without");
  const std::string without_md = testing::ReadTextFile(dir / "without" / "report.md");
  EXPECT_EQ(without_md.find("Multi-future ground truth"), std::string::npos);
  EXPECT_NE(without_md.find("no test frame carries a set of plausible futures"), std::string::npos);

  const EvaluationResult with = Evaluate(corpus, options);
  ASSERT_EQ(with.test_frames_with_futures, with.test_frames);
  ASSERT_TRUE(with.future_sets.count("all"));
  const FutureSetScores& sets = with.future_sets.at("all");
  EXPECT_EQ(sets.frames, with.test_frames);
  EXPECT_DOUBLE_EQ(sets.multi_class_share.value, 1.0);  // every set has two classes
  EXPECT_DOUBLE_EQ(sets.mean_futures.value, 2.0);
  EXPECT_DOUBLE_EQ(sets.mean_classes.value, 2.0);
  const size_t k1 = ColumnOfK(1), k5 = ColumnOfK(5);
  // The share of the mirror images each window puts within epsilon of the
  // truth, counted from the records: what predicting the truth alone covers of it.
  std::array<double, 3> mirror_near{};
  const std::set<std::string> test_scenes(with.split.test.begin(), with.split.test.end());
  for (const EvalFrame& f : ReadEvalFrames(corpus)) {
    if (!test_scenes.count(f.scene) || static_cast<int>(f.truth.size()) < predictor::TrajectoryOptions().Points())
      continue;
    for (int w = 0; w < 3; ++w)
      mirror_near[w] += MaxDistanceInWindow(f.record.plausible_futures->futures[1].ego, f.truth, PaperWindows()[w],
                                            2.0) < options.epsilon_m;
  }
  const MethodScores& true_only = with.methods.at("true_only").at("all");
  const MethodScores& every = with.methods.at("every_future").at("all");
  for (int w = 0; w < 3; ++w) {
    EXPECT_DOUBLE_EQ(true_only.precision[w][0], 1.0);
    EXPECT_NEAR(true_only.coverage_cells[w][k1].value,
                0.6 + 0.4 * mirror_near[w] / static_cast<double>(with.test_frames), 1e-3)
        << w;  // weights stored to 1e-4
    EXPECT_DOUBLE_EQ(every.coverage_cells[w][k5].value, 1.0) << w;
    // No method covers more than the best possible; two picks cover every pair.
    EXPECT_GE(sets.best_possible[w][0].value + 1e-9, true_only.coverage_cells[w][k1].value);
    EXPECT_DOUBLE_EQ(sets.best_possible[w][1].value, 1.0);
    for (const std::string& method : with.method_order) {
      const std::vector<Interval>& coverage = with.methods.at(method).at("all").coverage_cells[w];
      ASSERT_EQ(coverage.size(), ReportedColumns().size()) << method;
      EXPECT_LE(coverage[k1].value, sets.best_possible[w][0].value + 1e-9) << method;
    }
  }
  // The sets change no precision against the true future.
  nlohmann::json with_metrics = KeyMetrics(with);
  for (const auto& [key, value] : without_metrics.items()) {
    if (key.rfind("precision/", 0) == 0) {
      EXPECT_EQ(with_metrics.at(key), value) << key;
    }
  }
  for (const char* key : {"coverage/egospace_optimized/all/0-5/k1", "coverage/every_future/indoor/10-15/k100",
                          "best_possible_precision/all/5-10/k1", "best_possible_precision/outdoor/0-5/k100",
                          "futures/all/share_multi_class", "futures/all/mean_futures", "futures/all/mean_classes",
                          "frames/test_with_futures"})
    EXPECT_TRUE(with_metrics.contains(key)) << key;
  WriteReport(with, options, corpus, dir / "with");
  const std::string with_md = testing::ReadTextFile(dir / "with" / "report.md");
  for (const char* text :
       {"Multi-future ground truth", "Coverage, pooled", "Best possible precision", "share with 2+ classes"})
    EXPECT_NE(with_md.find(text), std::string::npos) << text;
  fs::remove_all(corpus);
  fs::remove_all(no_sets);
}

// The diversity row reorders EgoSpace w/ opt.'s ranking and drops nothing:
// at the largest k its precision is EgoSpace w/ opt.'s in every window and
// group. The tiny corpus has no validation scenes: the radius is the
// default, and the report says it is not a choice.
TEST(Evaluation, TheNmsRowKeepsPrecisionAtTheLargestKAndSaysWhereItsRadiusCameFrom) {
  EvaluationOptions options = QuickOptions();
  const EvaluationResult result = Evaluate(TinyCorpus(), options);
  ASSERT_TRUE(result.methods.count("egospace_nms"));
  for (const std::string& group : kGroups)
    for (int w = 0; w < 3; ++w)
      EXPECT_EQ(result.methods.at("egospace_nms").at(group).precision[w].back(),
                result.methods.at("egospace_optimized").at(group).precision[w].back())
          << group << " " << w;
  EXPECT_TRUE(result.split.validation.empty());
  EXPECT_TRUE(result.nms_validation.empty());
  EXPECT_DOUBLE_EQ(result.nms_radius_m, 1.5);
  ASSERT_TRUE(result.notes.count("validation"));
  EXPECT_NE(result.notes.at("validation").find("NMS radius"), std::string::npos);
  EXPECT_EQ(result.nms_comparisons.size(), 6u);  // k = 5, 10 in three windows (k = 1 is unchanged by construction)
  for (int w = 0; w < 3; ++w)
    EXPECT_EQ(result.methods.at("egospace_nms").at("all").precision[w][0],
              result.methods.at("egospace_optimized").at("all").precision[w][0]);
  EXPECT_FALSE(result.optimisation_changes.count("egospace_nms"));  // EgoSpace w/ opt.'s trajectories, examined once
  const fs::path out = testing::ScratchDir() / "nms";
  WriteReport(result, options, TinyCorpus(), out);
  const std::string md = testing::ReadTextFile(out / "report.md");
  EXPECT_NE(md.find("Diversity: EgoSpace w/ opt. + NMS"), std::string::npos);
  EXPECT_NE(md.find("No validation scenes: r is the default"), std::string::npos);
}

// The grid sweep: every candidate scored on validation scenes only, the
// default first and kept unless another is distinguishably better; a
// features-only corpus (no depth images) says why it cannot sweep.
TEST(Evaluation, TheGridSweepScoresEveryCandidateOnValidationScenes) {
  const fs::path corpus = MakeTinyCorpus(
      CorpusMode::kFull, {{"office", 1}, {"grocery", 1}, {"showroom", 1}, {"street", 1}, {"park", 1}, {"campus", 1}});
  EvaluationOptions options;
  options.panels = 0;
  options.depth_sources = {"stereo"};
  options.grid_sweep = true;
  options.bootstrap.resamples = 200;
  const EvaluationResult result = Evaluate(corpus, options);
  ASSERT_FALSE(result.split.validation.empty());
  ASSERT_EQ(result.grid_sweep.size(), 6u);
  EXPECT_EQ(result.grid_sweep.front().grid, predictor::EgoSpaceOptions());
  std::set<int> rings;
  int chosen = 0;
  for (const GridRow& row : result.grid_sweep) {
    rings.insert(row.grid.radial_samples);
    chosen += row.chosen;
    for (int w = 0; w < 3; ++w) {
      EXPECT_GE(row.precision[w].value, 0.0);
      EXPECT_LE(row.precision[w].value, 1.0);
    }
    EXPECT_GT(row.retrieval_ms, 0.0);
  }
  EXPECT_EQ(rings, (std::set<int>{32, 48, 64}));
  EXPECT_EQ(chosen, 1);
  // The default against itself differs by nothing.
  for (const Interval& d : result.grid_sweep.front().difference) EXPECT_EQ(d.value, 0.0);
  // Every validation walk is resampled (both environments), and no test walk.
  std::set<std::string> validation_units(result.split.validation_units.begin(), result.split.validation_units.end());
  EXPECT_EQ(result.grid_sweep_walks, validation_units.size());
  for (const std::string& unit : result.split.test_units) EXPECT_EQ(validation_units.count(unit), 0u) << unit;
  // The test scenes' frames are not among the sweep's: as many validation frames as the proximity choice saw.
  size_t validation_frames = 0;
  const std::set<std::string> validation(result.split.validation.begin(), result.split.validation.end());
  for (const EvalFrame& f : ReadEvalFrames(corpus))
    validation_frames +=
        validation.count(f.scene) && static_cast<int>(f.truth.size()) >= predictor::TrajectoryOptions().Points();
  EXPECT_EQ(result.validation_frames, validation_frames);
  // The NMS radius: every candidate scored on the same validation frames, the
  // best mean chosen (ties to the smaller), 0 (no suppression) among them.
  ASSERT_EQ(result.nms_validation.size(), 8u);
  EXPECT_EQ(result.nms_validation.front().value, 0.0);
  const ValidationRow* best = &result.nms_validation.front();
  for (const ValidationRow& row : result.nms_validation) {
    for (int w = 0; w < 3; ++w) {
      EXPECT_GE(row.precision[w], 0.0);
      EXPECT_LE(row.precision[w], 1.0);
    }
    EXPECT_NEAR(row.score_interval.value, row.Score(), 1e-12);
    if (row.Score() > best->Score() + 1e-12) best = &row;
  }
  EXPECT_EQ(best->value, result.nms_radius_m) << "not the best-scoring radius";
  EXPECT_FALSE(result.notes.count("validation"));
  fs::remove_all(corpus);

  const fs::path features = MakeTinyCorpus(CorpusMode::kFeatures);
  const EvaluationResult only = Evaluate(features, options);
  EXPECT_TRUE(only.grid_sweep.empty());
  ASSERT_TRUE(only.notes.count("grid_sweep"));
  EXPECT_NE(only.notes.at("grid_sweep").find("full corpus"), std::string::npos);
  fs::remove_all(features);
}

}  // namespace
}  // namespace futureloc::eval
