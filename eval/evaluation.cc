#include "eval/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "core/camera_io.h"
#include "core/color_map.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/npy.h"
#include "core/random.h"
#include "eval/corpus.h"
#include "eval/occlusion_labels.h"
#include "eval/training_set.h"
#include "predictor/depth_input.h"
#include "predictor/discovery.h"
#include "predictor/figures.h"
#include "predictor/ground_plane.h"
#include "predictor/model.h"
#include "predictor/predictor.h"
#include "predictor/retrieval.h"
#include "predictor/stereo.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

constexpr double kRateHz = 2.0;
constexpr int kPoints = 30;
constexpr int kDepthFeatureSide = 32;  // the 2D baselines' subsampled depth: as many values as the map

// One corpus frame, as evaluation needs it.
struct Frame {
  nlohmann::json record;
  std::string scene, family, source;
  bool indoor = false;
  uint64_t id = 0;
  PinholeCamera camera;
  Rigid3 world_from_camera = Rigid3::Identity();
  predictor::EgoFrame true_frame;
  Path2d truth;  // true ego frame
  std::vector<Eigen::Vector3d> future_world, future_camera;
};

Eigen::Vector3d Vec3(const nlohmann::json& p) { return {p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>()}; }

std::optional<predictor::GroundPlaneModel> PlaneFromJson(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  predictor::GroundPlaneModel plane;
  plane.normal_camera = Vec3(j.at("normal")).normalized();
  plane.eye_height = j.at("eye_height").get<double>();
  return plane;
}

std::vector<Frame> ReadFrames(const fs::path& corpus) {
  const fs::path manifest = corpus / "manifest.jsonl";
  if (!fs::is_regular_file(manifest))
    throw InputError(corpus.string(), "has no manifest.jsonl (run futureloc corpus index once every shard is done)");
  std::vector<Frame> frames;
  const std::string text = ReadFileBytes(manifest, size_t{8} << 30);
  size_t start = 0, line = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    const std::string source = fmt::format("{}:{}", manifest.string(), line);
    Frame f;
    f.source = source;
    f.record = nlohmann::json::parse(text.substr(start, end - start), nullptr, false);
    start = end + 1;
    if (f.record.is_discarded()) throw InputError(source, "not a JSON record");
    try {
      f.scene = f.record.at("scene").at("file").get<std::string>();
      f.family = f.record.at("scene").at("family").get<std::string>();
      f.indoor = f.record.at("scene").at("environment").get<std::string>() == "indoor";
      f.id = f.record.at("frame").get<uint64_t>();
      f.camera = IntrinsicsFromJson(f.record.at("intrinsics"), source);
      f.world_from_camera = RigidFromJson(f.record.at("world_from_camera"), source);
      f.true_frame = predictor::EgoFrame::FromGroundPlane(*PlaneFromJson(f.record.at("ground_plane_camera")));
      for (const auto& p : f.record.at("future_ego")) f.truth.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      for (const auto& p : f.record.at("future_world")) f.future_world.push_back(Vec3(p));
      for (const auto& p : f.record.at("future_camera")) f.future_camera.push_back(Vec3(p));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(source, fmt::format("a corpus record lacks a field or has the wrong type ({})", e.what()));
    }
    frames.push_back(std::move(f));
  }
  if (frames.empty()) throw InputError(manifest.string(), "holds no frames");
  return frames;
}

// A frame seen through one depth source: its map and the ego frame the map
// is in (the true plane for exact depth, RANSAC's on stereo depth).
struct View {
  bool ok = false;
  predictor::EgoFrame frame;
  predictor::EgoSpaceMap map;
  DepthImage depth;  // kept for the panels (stereo source)
};

predictor::EgoSpaceMap LoadMap(const fs::path& path) {
  const Image<float> image = NpyToFloatImage(ReadNpy(path, size_t{1} << 20), path.string());
  return predictor::EgoSpaceMap(predictor::EgoSpaceOptions(), std::vector<float>(image.data(), image.data() + image.size()));
}

View ViewOf(const fs::path& corpus, const Frame& f, const std::string& source, const CorpusConfig& config,
            bool keep_depth) {
  View v;
  if (source == "exact") {
    v.frame = f.true_frame;
    v.map = LoadMap(corpus / f.record.at("egospace_exact").get<std::string>());
    v.ok = true;
  } else if (source == "stereo") {
    const auto plane = PlaneFromJson(f.record.at("ground_plane_stereo"));
    if (!plane || f.record.at("egospace_stereo").is_null()) return v;
    v.frame = predictor::EgoFrame::FromGroundPlane(*plane);
    v.map = LoadMap(corpus / f.record.at("egospace_stereo").get<std::string>());
    v.ok = true;
    if (keep_depth && f.record.contains("depth"))
      v.depth = predictor::LoadDepth(corpus / f.record["depth"].get<std::string>(), f.camera, predictor::DepthInputOptions());
  } else {  // "dp": the paper's matcher on the stored pair
    const ImageRgb8 left = ReadPngRgb8(corpus / f.record.at("left").get<std::string>());
    const ImageRgb8 right = ReadPngRgb8(corpus / f.record.at("right").get<std::string>());
    predictor::StereoOptions stereo;
    stereo.matcher = predictor::StereoMatcher::kDp;
    stereo.dp.num_disparities = config.num_disparities;
    const DepthImage depth = predictor::DisparityToDepth(predictor::ComputeDisparity(left, right, stereo), f.camera.fx,
                                                         f.record.at("baseline_m").get<double>());
    predictor::GroundPlaneOptions ground;
    ground.seed = f.id;
    const predictor::GroundPlaneResult fit = predictor::FitGroundPlane(depth, f.camera, ground);
    if (!fit.found()) return v;
    v.frame = predictor::EgoFrame::FromGroundPlane(fit.plane);
    v.map = predictor::ComputeEgoSpace(depth, f.camera, v.frame);
    v.ok = true;
  }
  return v;
}

// Points of one ego frame expressed in another (through the camera), on the ground.
Path2d ToFrame(const Path2d& path, const predictor::EgoFrame& from, const predictor::EgoFrame& to) {
  Path2d out;
  const Rigid3 to_from_camera = to.ego_from_camera();
  for (const Eigen::Vector2d& p : path) {
    const Eigen::Vector3d q = to_from_camera * from.CameraFromGround(p.x(), p.y());
    out.emplace_back(q.x(), q.z());
  }
  return out;
}

// Camera-frame points placed in a frame's ego coordinates (the pure 2D baseline).
Path2d CameraToFrame(const std::vector<Eigen::Vector3d>& points_camera, const predictor::EgoFrame& to) {
  Path2d out;
  const Rigid3 to_from_camera = to.ego_from_camera();
  for (const Eigen::Vector3d& p : points_camera) {
    const Eigen::Vector3d q = to_from_camera * p;
    out.emplace_back(q.x(), q.z());
  }
  return out;
}

Path2d AsPath(const Eigen::VectorXd& trajectory) {
  Path2d path;
  for (Eigen::Index i = 0; i + 1 < trajectory.size(); i += 2) path.emplace_back(trajectory(i), trajectory(i + 1));
  return path;
}

// The depth image averaged over a 32 x 32 grid of blocks (invalid pixels
// left out; a block with none is 30 m, "far").
std::vector<float> DepthFeature(const fs::path& path) {
  const Image<uint16_t> mm = DecodePngGray16(ReadFileBytes(path, 1u << 28), path.string());
  std::vector<double> sum(kDepthFeatureSide * kDepthFeatureSide, 0.0);
  std::vector<int> count(sum.size(), 0);
  for (int y = 0; y < mm.height(); ++y)
    for (int x = 0; x < mm.width(); ++x) {
      const uint16_t v = mm.at(x, y);
      if (v == 0) continue;
      const size_t cell = static_cast<size_t>(y * kDepthFeatureSide / mm.height()) * kDepthFeatureSide +
                          static_cast<size_t>(x * kDepthFeatureSide / mm.width());
      sum[cell] += std::min(v * 0.001, 30.0);
      ++count[cell];
    }
  std::vector<float> feature(sum.size());
  for (size_t i = 0; i < sum.size(); ++i) feature[i] = count[i] ? static_cast<float>(sum[i] / count[i]) : 30.0f;
  return feature;
}

// Per-frame outcome of one method: its ranked trajectories in the true ego frame.
struct Outcome {
  bool predicted = false;
  std::vector<Path2d> paths;
};

void Accumulate(MethodScores& s, const Outcome& o, const Path2d& truth, int k_max, double epsilon) {
  const std::vector<TimeWindow> windows = PaperWindows();
  for (int w = 0; w < 3; ++w) {
    if (s.precision[w].empty()) s.precision[w].assign(static_cast<size_t>(k_max), 0.0);
    if (!o.predicted) continue;
    const std::vector<double> best = BestMaxDistanceByK(o.paths, truth, static_cast<size_t>(k_max), windows[w], kRateHz);
    for (int k = 0; k < k_max; ++k) s.precision[w][k] += best[k] < epsilon;
  }
  if (s.min_ade.empty()) s.min_ade.assign(static_cast<size_t>(k_max), 0.0), s.min_fde.assign(static_cast<size_t>(k_max), 0.0);
  ++s.frames;
  if (!o.predicted) return;
  ++s.predicted;
  for (int k = 0; k < k_max; ++k) {
    s.min_ade[k] += MinAde(o.paths, truth, static_cast<size_t>(k + 1));
    s.min_fde[k] += MinFde(o.paths, truth, static_cast<size_t>(k + 1));
  }
}

void Finish(MethodScores& s) {
  for (auto& curve : s.precision)
    for (double& v : curve) v = s.frames ? v / static_cast<double>(s.frames) : 0.0;
  for (double& v : s.min_ade) v = s.predicted ? v / static_cast<double>(s.predicted) : std::nan("");
  for (double& v : s.min_fde) v = s.predicted ? v / static_cast<double>(s.predicted) : std::nan("");
}

// psi against the exact labels: the cells of the true frame's raster in view
// and not visible, each scored with psi at the same ground point of the
// estimated frame (docs/evaluation.md).
std::vector<ScoredCell> DiscoveryCells(const fs::path& corpus, const Frame& f, const View& v, const predictor::Prediction& p) {
  std::vector<ScoredCell> cells;
  const NpyArray labels = ReadNpy(corpus / f.record.at("labels_ground").get<std::string>(), 1u << 20);
  const predictor::GroundRaster raster;
  if (labels.data.size() != static_cast<size_t>(raster.rows() * raster.columns()))
    throw InputError(f.source, "labels_ground does not have the raster's size");
  const Rigid3 est_from_camera = v.frame.ego_from_camera();
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.columns(); ++c) {
      const auto label =
          static_cast<GroundLabel>(static_cast<uint8_t>(labels.data[static_cast<size_t>(r) * raster.columns() + c]));
      if (label == GroundLabel::kOutsideView || label == GroundLabel::kVisible) continue;
      const Eigen::Vector2d g = raster.CellCentre(c, r);
      const Eigen::Vector3d q = est_from_camera * f.true_frame.CameraFromGround(g.x(), g.y());
      cells.push_back({p.occluded.At(q.x(), q.z()), label == GroundLabel::kOccluded});
    }
  return cells;
}

// A trajectory drawn into an image, coloured by time (blue at 0.5 s to red at 15 s).
void DrawPathByTime(ImageRgb8& image, const PinholeCamera& camera, const predictor::EgoFrame& frame, const Path2d& path) {
  std::vector<Eigen::Vector2d> pixels;
  std::vector<bool> valid;
  for (const Eigen::Vector2d& p : path) {
    const Eigen::Vector3d c = frame.CameraFromGround(p.x(), p.y());
    valid.push_back(c.z() > 0.2);
    pixels.push_back(c.z() > 0.2 ? camera.Project(c) : Eigen::Vector2d::Zero());
  }
  Image<float> ramp(1, 1);
  for (size_t i = 0; i + 1 < pixels.size(); ++i) {
    if (!valid[i] || !valid[i + 1]) continue;
    const double t = static_cast<double>(i) / static_cast<double>(std::max<size_t>(1, pixels.size() - 2));
    ramp.at(0, 0) = static_cast<float>(t);
    const Image<uint8_t> colour = ColorizeScalar(ramp, 0.0f, 1.0f);
    const int steps = static_cast<int>((pixels[i + 1] - pixels[i]).norm()) + 1;
    if (steps > 5000) continue;
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d q = pixels[i] + (pixels[i + 1] - pixels[i]) * (static_cast<double>(s) / steps);
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = static_cast<int>(std::lround(q.x())) + dx, y = static_cast<int>(std::lround(q.y())) + dy;
          if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) continue;
          for (int ch = 0; ch < 3; ++ch) image.at(x, y, ch) = colour.at(0, 0, ch);
        }
    }
  }
}

}  // namespace

void EvaluationOptions::Check() const {
  const auto fail = [](const std::string& what) { throw UsageError("evaluation options: " + what); };
  if (!(test_fraction > 0.0 && test_fraction < 1.0)) fail("the test fraction must lie in (0, 1)");
  if (depth_sources.empty()) fail("give at least one depth source");
  for (const std::string& s : depth_sources)
    if (s != "stereo" && s != "exact" && s != "dp") fail(fmt::format("unknown depth source '{}' (stereo, exact, dp)", s));
  if (k_max < 1 || k_max > 1000) fail("k must lie in [1, 1000]");
  if (!(epsilon_m > 0.0)) fail("epsilon must be positive");
  if (!(psi_threshold > 0.0f)) fail("the psi threshold must be positive");
  if (threads < 1 || threads > 256) fail("threads must lie in [1, 256]");
}

SceneSplit SplitScenes(const std::map<std::string, bool>& scene_is_indoor, double test_fraction, uint64_t seed) {
  SceneSplit split;
  for (const bool indoor : {true, false}) {
    std::vector<std::string> scenes;
    for (const auto& [scene, is_indoor] : scene_is_indoor)
      if (is_indoor == indoor) scenes.push_back(scene);
    // A seeded shuffle of the sorted names: the same split for the same corpus and seed.
    Rng rng = Rng::Derive(seed, indoor ? "split/indoor" : "split/outdoor");
    for (size_t i = scenes.size(); i > 1; --i) std::swap(scenes[i - 1], scenes[rng.UniformInt(static_cast<uint64_t>(i))]);
    size_t tests = static_cast<size_t>(std::ceil(test_fraction * static_cast<double>(scenes.size())));
    if (scenes.size() < 2) tests = 0;  // one scene cannot be both trained and tested on
    tests = std::min(tests, scenes.size() - (scenes.empty() ? 0 : 1));
    for (size_t i = 0; i < scenes.size(); ++i) (i < tests ? split.test : split.train).push_back(scenes[i]);
  }
  std::sort(split.train.begin(), split.train.end());
  std::sort(split.test.begin(), split.test.end());
  return split;
}

EvaluationResult Evaluate(const fs::path& corpus, const EvaluationOptions& options) {
  options.Check();
  EvaluationResult result;
  const auto start_all = Clock::now();
  const CorpusConfig config = ReadCorpusDirectoryConfig(corpus);
  const bool images = config.mode == CorpusMode::kFull;
  const std::vector<Frame> frames = ReadFrames(corpus);
  std::map<std::string, bool> scenes;
  for (const Frame& f : frames) scenes[f.scene] = f.indoor;
  result.split = SplitScenes(scenes, options.test_fraction, options.split_seed);
  if (result.split.test.empty() || result.split.train.empty())
    throw InputError(corpus.string(), "needs at least two scenes of one environment to split into training and testing");
  const std::set<std::string> test_scenes(result.split.test.begin(), result.split.test.end());
  std::vector<const Frame*> train, test;
  for (const Frame& f : frames) {
    if (static_cast<int>(f.truth.size()) < kPoints) {
      ++result.short_future_frames;
      continue;
    }
    (test_scenes.count(f.scene) ? test : train).push_back(&f);
  }
  result.train_frames = train.size();
  result.test_frames = test.size();
  std::vector<std::string> sources;
  for (const std::string& s : options.depth_sources) {
    if (s == "dp" && !images) {
      result.notes["dp"] = "the corpus is feature-only: no stereo pairs to run the DP matcher on";
      continue;
    }
    if (s == "stereo" && config.matcher != "sgbm") result.notes["stereo"] = "the corpus's stereo depth is from " + config.matcher;
    sources.push_back(s);
  }
  if (sources.empty()) throw UsageError("no usable depth source for this corpus");
  result.main_source = sources.front();
  const int k_max = options.k_max;

  // Views of every frame through every source.
  auto start = Clock::now();
  std::map<std::string, std::vector<View>> train_views, test_views;
  for (const std::string& s : sources) {
    std::vector<View>& train_of = train_views[s];
    std::vector<View>& test_of = test_views[s];
    train_of.resize(train.size());
    test_of.resize(test.size());
    ParallelFor(train.size(), options.threads, [&](size_t i) { train_of[i] = ViewOf(corpus, *train[i], s, config, false); });
    const bool keep_depth = images && s == result.main_source;
    ParallelFor(test.size(), options.threads, [&](size_t i) { test_of[i] = ViewOf(corpus, *test[i], s, config, keep_depth); });
  }
  result.seconds["views"] = SecondsSince(start);

  // Trajectory bases and the gaze analysis, on the true ego frames.
  start = Clock::now();
  {
    Eigen::MatrixXd train_paths(static_cast<Eigen::Index>(train.size()), 2 * kPoints),
        test_paths(static_cast<Eigen::Index>(test.size()), 2 * kPoints);
    for (size_t i = 0; i < train.size(); ++i)
      for (int j = 0; j < kPoints; ++j) train_paths.row(static_cast<Eigen::Index>(i)).segment<2>(2 * j) = train[i]->truth[j];
    for (size_t i = 0; i < test.size(); ++i)
      for (int j = 0; j < kPoints; ++j) test_paths.row(static_cast<Eigen::Index>(i)).segment<2>(2 * j) = test[i]->truth[j];
    const int max_k = std::min<int>(12, static_cast<int>(train.size()) - 1);
    if (max_k >= 2) {
      result.pca = predictor::MeasureReconstruction(train_paths, test_paths, predictor::BasisKind::kPca, max_k);
      result.dct = predictor::MeasureReconstruction(train_paths, test_paths, predictor::BasisKind::kDct, max_k);
      const auto first_99 = [](const predictor::ReconstructionCurve& c) {
        for (size_t i = 0; i < c.explained.size(); ++i)
          if (c.explained[i] >= 0.99) return c.components[i];
        return 0;
      };
      result.pca_components_99 = first_99(result.pca);
      result.dct_components_99 = first_99(result.dct);
    }
    result.gaze_histograms.assign(3, std::vector<double>(36, 0.0));
    result.gaze_counts.assign(3, 0);
    for (const Frame& f : frames) {
      if (static_cast<int>(f.truth.size()) < 20) continue;
      const Eigen::Vector2d ahead = f.truth[19];  // t = 10 s
      if (ahead.norm() < 1.0) continue;           // standing still: no direction
      const double angle = std::atan2(ahead.x(), ahead.y()) * 180.0 / M_PI;  // > 0: to the left of the gaze
      const int bin = std::clamp(f.record.value("pitch_bin", 0), 0, 2);
      const int cell = std::clamp(static_cast<int>(std::floor((angle + 90.0) / 5.0)), 0, 35);
      result.gaze_histograms[bin][cell] += 1.0;
      ++result.gaze_counts[bin];
    }
    for (int b = 0; b < 3; ++b)
      for (double& v : result.gaze_histograms[b]) v = result.gaze_counts[b] ? v / static_cast<double>(result.gaze_counts[b]) : 0.0;
  }
  result.seconds["bases_and_gaze"] = SecondsSince(start);

  // The 2D baselines' index: subsampled stereo depth of the training frames.
  start = Clock::now();
  predictor::KnnIndex depth_index;
  std::vector<size_t> depth_index_rows;  // training frame of each index row
  std::vector<std::vector<float>> test_depth_features(test.size());
  if (images) {
    std::vector<std::vector<float>> features(train.size());
    ParallelFor(train.size(), options.threads,
                [&](size_t i) { features[i] = DepthFeature(corpus / train[i]->record.at("depth").get<std::string>()); });
    ParallelFor(test.size(), options.threads, [&](size_t i) {
      test_depth_features[i] = DepthFeature(corpus / test[i]->record.at("depth").get<std::string>());
    });
    for (size_t i = 0; i < train.size(); ++i) depth_index_rows.push_back(i);
    predictor::FeatureMatrix matrix(static_cast<Eigen::Index>(depth_index_rows.size()), kDepthFeatureSide * kDepthFeatureSide);
    for (size_t r = 0; r < depth_index_rows.size(); ++r)
      for (int c = 0; c < matrix.cols(); ++c) matrix(static_cast<Eigen::Index>(r), c) = features[depth_index_rows[r]][c];
    depth_index.Build(std::move(matrix));
  } else {
    result.notes["pure_2d"] = result.notes["2d_ground_plane"] = "the corpus is feature-only: no depth images to subsample";
  }
  result.seconds["depth_index"] = SecondsSince(start);

  // One model per depth source, trained on that source's maps.
  std::map<std::string, predictor::Model> models;
  start = Clock::now();
  for (const std::string& s : sources) {
    std::vector<predictor::TrainingSample> samples;
    for (size_t i = 0; i < train.size(); ++i) {
      const View& v = train_views[s][i];
      if (!v.ok) continue;
      predictor::TrainingSample sample;
      sample.egospace = v.map.values();
      sample.trajectory = FutureInEgoFrame(train[i]->future_world, train[i]->world_from_camera, v.frame, kPoints);
      sample.pitch = v.frame.pitch;
      sample.id = i;  // the training frame's position, for the 2D+ground-plane baseline's lookup
      samples.push_back(std::move(sample));
    }
    models.emplace(s, predictor::Model::Train(samples, predictor::ModelOptions()));
  }
  result.seconds["training"] = SecondsSince(start);
  const predictor::Model& main_model = models.at(result.main_source);
  result.model_components = static_cast<int>(main_model.basis().basis().cols());
  result.model_explained = main_model.basis().cumulative_explained()(result.model_components - 1);
  result.model_samples = main_model.size();

  // The training futures in their own (main-source) ego frames, for 2D + ground plane.
  std::vector<std::optional<Path2d>> train_ego(train.size());
  for (size_t i = 0; i < train.size(); ++i) {
    const View& v = train_views[result.main_source][i];
    if (v.ok) train_ego[i] = AsPath(FutureInEgoFrame(train[i]->future_world, train[i]->world_from_camera, v.frame, kPoints));
  }

  // Every test frame through every method.
  start = Clock::now();
  struct TestOutcome {
    std::map<std::string, Outcome> methods;                              // main source
    std::map<std::string, std::map<std::string, Outcome>> ablation;      // source -> method
    std::vector<ScoredCell> cells;                                       // discovery, main source
    predictor::Prediction prediction;                                    // main source, for the panels
  };
  std::vector<TestOutcome> outcomes(test.size());
  ParallelFor(test.size(), options.threads, [&](size_t i) {
    const Frame& f = *test[i];
    TestOutcome& out = outcomes[i];
    for (const std::string& s : sources) {
      const View& v = test_views.at(s)[i];
      Outcome retrieved, optimized;
      if (v.ok) {
        predictor::Prediction p;
        p.frame = v.frame;
        p.egospace = v.map;
        predictor::PredictOptions po;
        po.k = k_max;
        po.discover = s == result.main_source;
        predictor::PredictFromEgoSpace(models.at(s), v.map, v.frame.pitch, po, &p);
        retrieved.predicted = optimized.predicted = true;
        for (const predictor::PredictedTrajectory& t : p.trajectories) {
          retrieved.paths.push_back(
              ToFrame(predictor::TrajectoryPoints(models.at(s).basis(), t.beta_retrieved), v.frame, f.true_frame));
          optimized.paths.push_back(ToFrame(t.points, v.frame, f.true_frame));
        }
        if (s == result.main_source) {
          out.cells = DiscoveryCells(corpus, f, v, p);
          out.prediction = std::move(p);
        }
      }
      out.ablation[s]["egospace"] = retrieved;
      out.ablation[s]["egospace_optimized"] = optimized;
      if (s == result.main_source) {
        out.methods["egospace"] = retrieved;
        out.methods["egospace_optimized"] = optimized;
        Outcome straight;
        if (v.ok) {
          Path2d path;
          for (int j = 1; j <= kPoints; ++j) path.emplace_back(0.0, main_model.median_speed() * j / kRateHz);
          straight.predicted = true;
          straight.paths.push_back(ToFrame(path, v.frame, f.true_frame));
        }
        out.methods["going_straight"] = straight;
      }
    }
    if (images) {
      Outcome pure, grounded;
      const View& v = test_views.at(result.main_source)[i];
      pure.predicted = true;
      grounded.predicted = v.ok;
      for (const predictor::Neighbour& n : depth_index.Search(test_depth_features[i].data(), k_max)) {
        const Frame& neighbour = *train[depth_index_rows[n.index]];
        pure.paths.push_back(CameraToFrame(neighbour.future_camera, f.true_frame));
        if (v.ok && train_ego[depth_index_rows[n.index]])
          grounded.paths.push_back(ToFrame(*train_ego[depth_index_rows[n.index]], v.frame, f.true_frame));
      }
      out.methods["pure_2d"] = pure;
      out.methods["2d_ground_plane"] = grounded;
    }
  });
  result.seconds["prediction"] = SecondsSince(start);

  // Scores.
  for (size_t i = 0; i < test.size(); ++i) {
    const Frame& f = *test[i];
    for (const std::string& group : {std::string(f.indoor ? "indoor" : "outdoor"), std::string("all")}) {
      for (const auto& [method, outcome] : outcomes[i].methods)
        Accumulate(result.methods[method][group], outcome, f.truth, k_max, options.epsilon_m);
      for (const auto& [source, methods] : outcomes[i].ablation)
        for (const auto& [method, outcome] : methods)
          Accumulate(result.ablation[source][method][group], outcome, f.truth, k_max, options.epsilon_m);
    }
  }
  for (auto& [method, groups] : result.methods)
    for (auto& [group, scores] : groups) Finish(scores);
  for (auto& [source, methods] : result.ablation)
    for (auto& [method, groups] : methods)
      for (auto& [group, scores] : groups) Finish(scores);

  std::map<std::string, std::vector<ScoredCell>> cells_by;
  std::map<std::string, size_t> frames_by;
  for (size_t i = 0; i < test.size(); ++i) {
    const Frame& f = *test[i];
    for (const std::string& key : {f.family, std::string(f.indoor ? "indoor" : "outdoor"), std::string("all")}) {
      cells_by[key].insert(cells_by[key].end(), outcomes[i].cells.begin(), outcomes[i].cells.end());
      ++frames_by[key];
    }
  }
  for (const auto& [key, cells] : cells_by) {
    DiscoveryScores& d = result.discovery[key];
    d.frames = frames_by[key];
    d.detection_rate = DetectionRate(cells, options.psi_threshold, &d.found);
    d.curve = MeasurePrecisionRecall(cells);
  }

  // Panels: evenly spaced test frames (full corpora only).
  if (images && options.panels > 0 && !test.empty()) {
    const predictor::GroundRaster figure_raster{0.1, 12.0, 0.0, 20.0};
    for (int n = 0; n < options.panels; ++n) {
      const size_t i = static_cast<size_t>(n) * test.size() / static_cast<size_t>(options.panels);
      const Frame& f = *test[i];
      const View& v = test_views[result.main_source][i];
      if (!v.ok) continue;
      const predictor::Prediction& p = outcomes[i].prediction;
      Panel panel;
      panel.name = fmt::format("{} frame {}", f.record.value("unit", std::string()), f.record.value("number", 0));
      const ImageRgb8 left = ReadPngRgb8(corpus / f.record.at("left").get<std::string>());
      panel.image_with_truth = left;
      DrawPathByTime(panel.image_with_truth, f.camera, f.true_frame, f.truth);
      panel.depth = ColorizeDepth(
          v.depth.empty() ? predictor::LoadDepth(corpus / f.record.at("depth_exact").get<std::string>(), f.camera,
                                                 predictor::DepthInputOptions())
                          : v.depth,
          20.0f);
      std::vector<predictor::Trajectory2d> paths;
      for (const predictor::PredictedTrajectory& t : p.trajectories) paths.push_back(t.points);
      const Path2d truth_in_estimate = ToFrame(f.truth, f.true_frame, v.frame);
      panel.egospace = predictor::DrawEgoSpaceFigure(v.map, figure_raster, 3, paths, &truth_in_estimate);
      const ImageRgb8 calm = predictor::Desaturate(left);
      panel.trajectories = predictor::DrawTrajectoriesOnImage(calm, f.camera, v.frame, paths, &truth_in_estimate);
      panel.psi = predictor::DrawPsiOverImage(calm, predictor::ReprojectToImage(p.occluded, f.camera, v.frame), 1.0f);
      result.panels.push_back(std::move(panel));
    }
  }
  result.seconds["total"] = SecondsSince(start_all);
  return result;
}

DiscoveryScores EvaluateDiscovery(const fs::path& corpus, const predictor::Model& model, const EvaluationOptions& options) {
  options.Check();
  const CorpusConfig config = ReadCorpusDirectoryConfig(corpus);
  const std::vector<Frame> frames = ReadFrames(corpus);
  std::vector<std::vector<ScoredCell>> cells(frames.size());
  ParallelFor(frames.size(), options.threads, [&](size_t i) {
    const View v = ViewOf(corpus, frames[i], "stereo", config, false);
    if (!v.ok) return;
    predictor::Prediction p;
    p.frame = v.frame;
    p.egospace = v.map;
    predictor::PredictOptions po;
    po.k = options.k_max;
    predictor::PredictFromEgoSpace(model, v.map, v.frame.pitch, po, &p);
    cells[i] = DiscoveryCells(corpus, frames[i], v, p);
  });
  std::vector<ScoredCell> all;
  for (const auto& c : cells) all.insert(all.end(), c.begin(), c.end());
  DiscoveryScores d;
  d.frames = frames.size();
  d.detection_rate = DetectionRate(all, options.psi_threshold, &d.found);
  d.curve = MeasurePrecisionRecall(all);
  return d;
}

nlohmann::json KeyMetrics(const EvaluationResult& r) {
  nlohmann::json m = nlohmann::json::object();
  const char* windows[3] = {"0-5", "5-10", "10-15"};
  for (const auto& [method, groups] : r.methods)
    for (const auto& [group, s] : groups) {
      for (int w = 0; w < 3; ++w)
        for (const int k : {100, 60, 30})
          if (static_cast<size_t>(k) <= s.precision[w].size())
            m[fmt::format("precision/{}/{}/{}/k{}", method, group, windows[w], k)] = s.precision[w][k - 1];
      if (s.min_ade.size() >= 20 && std::isfinite(s.min_ade[19])) {
        m[fmt::format("min_ade/{}/{}/k20", method, group)] = s.min_ade[19];
        m[fmt::format("min_fde/{}/{}/k20", method, group)] = s.min_fde[19];
      }
    }
  for (const auto& [key, d] : r.discovery) {
    if (std::isfinite(d.detection_rate)) m[fmt::format("discovery/{}/detection_rate", key)] = d.detection_rate;
    m[fmt::format("discovery/{}/average_precision", key)] = d.curve.average_precision;
  }
  m["bases/pca_components_99"] = r.pca_components_99;
  m["frames/test"] = r.test_frames;
  m["frames/train"] = r.train_frames;
  return m;
}

}  // namespace futureloc::eval
