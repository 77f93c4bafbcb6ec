#include "eval/corpus.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/array_file.h"
#include "core/camera_io.h"
#include "core/color_map.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/npy.h"
#include "eval/occlusion_labels.h"
#include "eval/training_set.h"
#include "predictor/ego_frame.h"
#include "predictor/egospace.h"
#include "predictor/ground_plane.h"
#include "predictor/model.h"
#include "predictor/stereo.h"
#include "predictor/trajectory_basis.h"
#include "render/stereo_renderer.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "sim/collision_world.h"
#include "sim/episode.h"
#include "sim/walkable_map.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

constexpr double kSimRateHz = 30.0;
constexpr double kFutureRateHz = 2.0;   // the trajectory bases' rate (predictor::TrajectoryOptions)
constexpr double kHorizonS = 15.0;
constexpr size_t kFrameIdStride = 1000000;  // frame id = unit index * stride + frame number

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

std::string Hex64(uint64_t value) { return fmt::format("{:016x}", value); }

nlohmann::json PointsJson(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json array = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) array.push_back({p.x(), p.y(), p.z()});
  return array;
}

nlohmann::json PlaneJson(const predictor::GroundPlaneModel& plane) {
  return {{"normal", {plane.normal_camera.x(), plane.normal_camera.y(), plane.normal_camera.z()}},
          {"eye_height", plane.eye_height}};
}

double RadToDeg(double radians) { return radians * 180.0 / M_PI; }

// The expected frame numbers of a unit: every (30 / rate)-th simulation step
// that still has the whole 15 s horizon ahead of it.
std::vector<size_t> FrameSteps(const CorpusConfig& config, size_t simulated_steps) {
  const auto stride = static_cast<size_t>(std::lround(kSimRateHz / config.sample_rate_hz));
  const auto horizon = static_cast<size_t>(std::lround(kHorizonS * kSimRateHz));
  std::vector<size_t> steps;
  for (size_t s = 0; s + horizon < simulated_steps; s += stride) steps.push_back(s);
  return steps;
}

std::string CorpusJsonText(const CorpusConfig& config) {
  nlohmann::json units = nlohmann::json::array();
  for (const CorpusUnit& unit : CorpusUnits(config)) units.push_back(unit.name());
  nlohmann::json labels = nlohmann::json::object();
  for (int code = 0; code < kNumGroundLabels; ++code) labels[GroundLabelName(static_cast<GroundLabel>(code))] = code;
  const predictor::GroundRaster raster;
  const nlohmann::json corpus = {
      {"format", "futureloc-corpus"},
      {"version", kCorpusFormatVersion},
      {"config", config.ToJson()},
      {"units", units},
      {"ground_labels", labels},
      {"ground_raster", {{"cell", raster.cell}, {"x_extent", raster.x_extent}, {"z_min", raster.z_min}, {"z_max", raster.z_max}}},
      {"future_rate_hz", kFutureRateHz},
      {"horizon_s", kHorizonS}};
  return corpus.dump(2) + "\n";
}

// Writes bytes atomically and returns their manifest entry.
nlohmann::json WriteTracked(const fs::path& root, const fs::path& path, const std::string& bytes) {
  AtomicWriteFile(path, bytes, Durability::kRenameOnly);  // made durable before the manifest
  return {{"path", fs::relative(path, root).generic_string()}, {"bytes", bytes.size()}, {"xxh3", Hex64(Checksum64(bytes))}};
}

std::string EncodeMap(const std::vector<float>& values, int rows, int columns) {
  NpyArray array;
  array.dtype = "<f4";
  array.shape = {static_cast<size_t>(rows), static_cast<size_t>(columns)};
  array.data.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  return EncodeNpy(array);
}

// True when a frame record parses and every file it lists has its size and
// checksum (files written without fsync may not have survived a power cut).
// What is wrong with one file a record lists ("" when its size and checksum
// match); `bytes_read` counts what was read.
std::string TrackedFileProblem(const fs::path& file, const nlohmann::json& entry, uint64_t* bytes_read = nullptr) {
  std::error_code error;
  if (!fs::is_regular_file(file, error)) return "missing";
  const std::string bytes = ReadFileBytes(file, size_t{1} << 31, true);
  if (bytes_read) *bytes_read += bytes.size();
  const uint64_t expected = entry.value("bytes", uint64_t{0});
  if (bytes.size() != expected) return fmt::format("{} bytes, the manifest says {}", bytes.size(), expected);
  if (Hex64(Checksum64(bytes)) != entry.value("xxh3", std::string())) return "checksum mismatch (damaged or modified)";
  return "";
}

bool FrameFilesIntact(const fs::path& root, const std::string& record_text) {
  const nlohmann::json record = nlohmann::json::parse(record_text, nullptr, false);
  if (record.is_discarded() || !record.is_object() || !record.contains("files") || !record["files"].is_object() ||
      record_text.empty() || record_text.back() != '\n')
    return false;
  for (const auto& [key, entry] : record["files"].items())
    if (!TrackedFileProblem(root / entry.value("path", std::string()), entry).empty()) return false;
  return true;
}

// The episode's feet at `step`, clamped to the last simulated step.
Eigen::Vector3d FeetAt(const sim::Episode& episode, size_t step) {
  return episode.feet[std::min(step, episode.feet.size() - 1)];
}

}  // namespace

GenerationTimes& GenerationTimes::operator+=(const GenerationTimes& o) {
  scene += o.scene;
  simulate += o.simulate;
  render += o.render;
  stereo += o.stereo;
  labels += o.labels;
  egospace += o.egospace;
  write += o.write;
  return *this;
}

size_t PlannedFrames(const CorpusConfig& config) {
  return FrameSteps(config, static_cast<size_t>(std::lround(config.duration_s * kSimRateHz)) + 1).size();
}

void PrepareCorpusDirectory(const fs::path& root, const CorpusConfig& config) {
  const fs::path corpus_json = root / "corpus.json";
  const std::string text = CorpusJsonText(config);
  std::error_code error;
  if (fs::exists(corpus_json, error)) {
    const std::string existing = ReadFileBytes(corpus_json, size_t{64} << 20, true);
    if (existing != text)
      throw InputError(root.string(), "holds another corpus (its corpus.json has a different config); choose another directory");
  } else if (fs::is_directory(root, error) && !fs::is_empty(root, error)) {
    // Allow shards of one corpus started at the same moment: only a directory
    // with foreign content is refused.
    for (const fs::directory_entry& entry : fs::directory_iterator(root, error)) {
      const std::string name = entry.path().filename().string();
      if (name != "scenes" && name != "episodes" && name != "shards" && !IsTemporaryName(name))
        throw InputError(root.string(), fmt::format("is not empty and holds no corpus ('{}'); choose an empty directory", name));
    }
  }
  EnsureDirectory(root / "scenes");
  EnsureDirectory(root / "episodes");
  EnsureDirectory(root / "shards");
  RemoveStaleTemporaries(root);
  if (!fs::exists(corpus_json, error)) AtomicWriteFile(corpus_json, text);
}

std::vector<std::string> StartedUnits(const fs::path& root, const std::vector<CorpusUnit>& units) {
  std::vector<std::string> started;
  std::error_code error;
  for (const CorpusUnit& unit : units)
    if (fs::exists(root / "episodes" / unit.name(), error)) started.push_back(unit.name());
  return started;
}

CorpusConfig ReadCorpusDirectoryConfig(const fs::path& root) {
  const fs::path path = root / "corpus.json";
  const std::string source = path.string();
  const nlohmann::json j = nlohmann::json::parse(ReadFileBytes(path, size_t{64} << 20), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(source, "not a JSON object");
  if (j.value("format", std::string()) != "futureloc-corpus") throw InputError(source, "not a futureloc corpus description");
  if (j.value("version", 0) != kCorpusFormatVersion)
    throw InputError(source, fmt::format("corpus format version {}; this futureloc reads version {}", j.value("version", 0),
                                         kCorpusFormatVersion));
  if (!j.contains("config")) throw InputError(source, "has no config");
  CorpusConfig config = CorpusConfigFromJson(j["config"], source + ": config", CorpusConfig());
  if (CorpusJsonText(config) != ReadFileBytes(path, size_t{64} << 20))
    throw InputError(source, "was modified (it differs from what its config gives)");
  return config;
}

// ---- generation ---------------------------------------------------------

struct UnitGenerator::State {
  CorpusConfig config;
  fs::path root;
  std::string scene_name;
  std::unique_ptr<scenes::Scene> scene;
  std::unique_ptr<sim::CollisionWorld> world;
  std::unique_ptr<sim::WalkableMap> map;
  std::unique_ptr<render::StereoRenderer> renderer;
  std::string renderer_scene;
};

UnitGenerator::UnitGenerator(const CorpusConfig& config, fs::path root) : state_(std::make_unique<State>()) {
  state_->config = config;
  state_->root = std::move(root);
}

UnitGenerator::~UnitGenerator() = default;

UnitReport UnitGenerator::Generate(const CorpusUnit& unit, const std::atomic<bool>* stop,
                                   const std::function<void()>& on_frame) {
  State& s = *state_;
  const CorpusConfig& config = s.config;
  UnitReport report;
  const fs::path unit_dir = s.root / "episodes" / unit.name();
  const fs::path manifest_path = unit_dir / "manifest.jsonl";
  std::error_code error;
  if (fs::is_regular_file(manifest_path, error)) {
    report.already_complete = true;
    const std::string text = ReadFileBytes(manifest_path, size_t{1} << 30, true);
    report.frames = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
    return report;
  }
  EnsureDirectory(unit_dir);
  RemoveStaleTemporaries(unit_dir);

  // The scene, its world and walkable map: kept while consecutive units share them.
  auto start = Clock::now();
  if (s.scene_name != unit.scene_name()) {
    s.scene.reset();
    s.map.reset();
    s.world.reset();
    const scenes::FamilyOptions family_options = {{"density", config.occluder_density},
                                                  {"height_scale", config.occluder_height}};
    s.scene = std::make_unique<scenes::Scene>(scenes::MakeScene(unit.family, unit.scene_seed, family_options));
    s.world = std::make_unique<sim::CollisionWorld>(*s.scene);
    try {
      s.map = std::make_unique<sim::WalkableMap>(*s.scene, *s.world);
    } catch (const InputError& e) {
      throw InputError(unit.name(), e.what());
    }
    s.scene_name = unit.scene_name();
  }
  const fs::path scene_file = s.root / "scenes" / (unit.scene_name() + ".glb");
  if (!fs::exists(scene_file, error)) scenes::SaveScene(*s.scene, scene_file);
  report.times.scene += SecondsSince(start);

  // The walk.
  start = Clock::now();
  sim::EpisodeOptions episode_options;
  episode_options.seed = unit.walker_seed;
  episode_options.duration_s = config.duration_s;
  episode_options.rate_hz = kSimRateHz;
  episode_options.crowd = std::clamp(static_cast<int>(std::lround(config.crowd_density * s.map->WalkableArea() / 1000.0)),
                                     0, config.crowd_max);
  sim::Episode episode = sim::SimulateEpisode(*s.scene, *s.world, *s.map, episode_options);
  episode.scene_file = fs::relative(scene_file, s.root).generic_string();
  AtomicWriteFile(unit_dir / "episode.json", sim::EpisodeToJson(episode));
  report.times.simulate += SecondsSince(start);

  // The camera.
  if (!s.renderer) {
    render::RendererOptions options;
    options.rig.width = config.width;
    options.rig.height = config.height;
    options.rig.horizontal_fov_deg = config.horizontal_fov_deg;
    options.rig.baseline_m = config.baseline_m;
    options.imaging.noise_sigma = config.noise_sigma;
    options.imaging.noise_seed = MixSeed(config.seed, HashString("sensor-noise"));
    s.renderer = std::make_unique<render::StereoRenderer>(options);
  }
  if (s.renderer_scene != unit.scene_name()) {
    s.renderer->SetScene(*s.scene);
    s.renderer_scene = unit.scene_name();
  }
  const PinholeCamera camera = s.renderer->options().rig.Camera();
  predictor::StereoOptions stereo;
  stereo.matcher = *predictor::ParseStereoMatcher(config.matcher);
  stereo.sgbm.num_disparities = config.num_disparities;
  stereo.dp.num_disparities = config.num_disparities;
  const predictor::EgoSpaceOptions egospace_options;
  const predictor::GroundRaster raster;
  const predictor::PitchBins pitch_bins;
  const int future_points = static_cast<int>(std::lround(kHorizonS * kFutureRateHz));
  const auto future_stride = static_cast<size_t>(std::lround(kSimRateHz / kFutureRateHz));
  const bool full = config.mode == CorpusMode::kFull;

  std::string manifest;
  for (const size_t step : FrameSteps(config, episode.frame_count())) {
    if (stop && stop->load()) throw GenerationInterrupted();
    const size_t number = step / static_cast<size_t>(std::lround(kSimRateHz / config.sample_rate_hz));
    const std::string stem = fmt::format("{:06d}", number);
    const fs::path record_path = unit_dir / (stem + ".json");
    if (fs::is_regular_file(record_path, error)) {  // complete before an interruption
      const std::string kept = ReadFileBytes(record_path, size_t{16} << 20, true);
      if (FrameFilesIntact(s.root, kept)) {
        manifest += kept;
        ++report.reused_frames;
        ++report.frames;
        if (on_frame) on_frame();
        continue;
      }
      LogWarning("{}: redoing frame {}: its files do not match its record", unit.name(), number);
    }
    const uint64_t frame_id = unit.index * kFrameIdStride + number;
    const Rigid3& world_from_camera = episode.world_from_camera[step];

    // The people at this instant, drawn and in the Bullet world.
    std::vector<render::PersonInstance> people;
    std::vector<sim::AgentCapsule> agents;
    std::vector<Eigen::Vector2d> people_feet;
    for (const sim::CrowdTrack& track : episode.crowd) {
      render::PersonInstance person;
      person.world_from_person = MakeRigid(
          Eigen::AngleAxisd(track.heading[step], Eigen::Vector3d::UnitY()).toRotationMatrix(), track.feet[step]);
      person.height_m = static_cast<float>(track.height_m);
      person.instance_id = track.instance_id;
      person.appearance = track.appearance;
      people.push_back(person);
      agents.push_back({track.feet[step], 0.25, track.height_m, track.instance_id});
      people_feet.emplace_back(track.feet[step].x(), track.feet[step].z());
    }

    start = Clock::now();
    render::StereoFrame frame;
    try {
      frame = s.renderer->Render(world_from_camera, people, frame_id);
    } catch (const InputError& e) {
      LogWarning("{}: frame {} skipped: {}", unit.name(), number, e.what());
      ++report.skipped_frames;
      continue;
    }
    report.times.render += SecondsSince(start);

    start = Clock::now();
    const DepthImage stereo_depth =
        predictor::DisparityToDepth(predictor::ComputeDisparity(frame.left, frame.right, stereo), camera.fx, config.baseline_m);
    report.times.stereo += SecondsSince(start);

    // The true ground plane: the world's up in camera axes, at the camera's
    // height above the feet.
    start = Clock::now();
    predictor::GroundPlaneModel true_plane;
    true_plane.normal_camera = world_from_camera.linear().transpose() * Eigen::Vector3d::UnitY();
    true_plane.eye_height = world_from_camera.translation().y() - episode.feet[step].y();
    const predictor::EgoFrame true_frame = predictor::EgoFrame::FromGroundPlane(true_plane);
    const predictor::EgoSpaceMap exact_map = predictor::ComputeEgoSpace(frame.left_depth, camera, true_frame, egospace_options);
    predictor::GroundPlaneOptions ground_options;
    ground_options.seed = frame_id;  // as `futureloc train` seeds it
    const predictor::GroundPlaneResult fit = predictor::FitGroundPlane(stereo_depth, camera, ground_options);
    std::optional<predictor::EgoSpaceMap> stereo_map;
    if (fit.found())
      stereo_map = predictor::ComputeEgoSpace(stereo_depth, camera, predictor::EgoFrame::FromGroundPlane(fit.plane),
                                              egospace_options);
    report.times.egospace += SecondsSince(start);

    start = Clock::now();
    s.world->SetAgents(agents);
    GroundLabelContext label_context;
    label_context.world = s.world.get();
    label_context.grid = &s.map->grid();
    label_context.people_feet = people_feet;
    label_context.camera = camera;
    label_context.world_from_camera = world_from_camera;
    label_context.ego = true_frame;
    GroundLabelStats label_stats;
    const Image<uint8_t> labels_egospace = LabelEgoSpaceGrid(label_context, egospace_options, &label_stats);
    const Image<uint8_t> labels_ground = LabelGroundRaster(label_context, raster, &label_stats);
    s.world->SetAgents({});
    report.times.labels += SecondsSince(start);

    // The future: feet every 0.5 s for 15 s, in world, camera and ego frames.
    std::vector<Eigen::Vector3d> future_world, future_camera;
    for (int j = 1; j <= future_points; ++j) {
      future_world.push_back(FeetAt(episode, step + static_cast<size_t>(j) * future_stride));
      future_camera.push_back(world_from_camera.inverse() * future_world.back());
    }
    const Eigen::VectorXd future_ego = FutureInEgoFrame(future_world, world_from_camera, true_frame, future_points);
    nlohmann::json future_ego_json = nlohmann::json::array();
    for (int j = 0; j < future_points; ++j) future_ego_json.push_back({future_ego(2 * j), future_ego(2 * j + 1)});

    start = Clock::now();
    nlohmann::json files = nlohmann::json::object();
    const auto path_of = [&](const std::string& suffix) { return unit_dir / fmt::format("{}_{}", stem, suffix); };
    if (full) {
      files["left"] = WriteTracked(s.root, path_of("left.png"), EncodePng(frame.left, config.png_compression));
      files["right"] = WriteTracked(s.root, path_of("right.png"), EncodePng(frame.right, config.png_compression));
      files["depth_exact"] = WriteTracked(s.root, path_of("depth_mm.png"),
                                          EncodePng(DepthToMillimetres(frame.left_depth), config.png_compression));
      files["depth_stereo"] = WriteTracked(s.root, path_of("depth_stereo_mm.png"),
                                           EncodePng(DepthToMillimetres(stereo_depth), config.png_compression));
    }
    files["egospace_exact"] = WriteTracked(s.root, path_of("egospace_exact.npy"),
                                           EncodeMap(exact_map.values(), egospace_options.radial_samples,
                                                     egospace_options.angular_samples));
    if (stereo_map)
      files["egospace_stereo"] = WriteTracked(s.root, path_of("egospace_stereo.npy"),
                                              EncodeMap(stereo_map->values(), egospace_options.radial_samples,
                                                        egospace_options.angular_samples));
    files["labels_egospace"] = WriteTracked(s.root, path_of("labels_egospace.npy"), EncodeNpy(ToNpy(labels_egospace)));
    files["labels_ground"] = WriteTracked(s.root, path_of("labels_ground.npy"), EncodeNpy(ToNpy(labels_ground)));

    const auto rel = [&](const char* key) { return files[key]["path"]; };
    nlohmann::json record = {
        {"frame", frame_id},
        {"unit", unit.name()},
        {"number", number},
        {"time_s", episode.times[step]},
        {"scene", {{"family", unit.family},
                   {"environment", std::string(scenes::EnvironmentName(s.scene->info.environment))},
                   {"seed", unit.scene_seed},
                   {"file", fs::relative(scene_file, s.root).generic_string()}}},
        {"walker_seed", unit.walker_seed},
        {"intrinsics", IntrinsicsToJson(camera)},
        {"baseline_m", config.baseline_m},
        {"world_from_camera", RigidToJson(world_from_camera)},
        {"eye_height_m", true_plane.eye_height},
        {"gaze_yaw_deg", RadToDeg(episode.gaze_yaw[step])},
        {"gaze_pitch_deg", RadToDeg(true_frame.pitch)},
        {"gaze_roll_deg", RadToDeg(true_frame.roll)},
        {"pitch_bin", pitch_bins.BinOf(true_frame.pitch)},
        {"speed_mps", episode.speed[step]},
        {"paused", episode.paused[step] != 0},
        {"crowd", episode.crowd.size()},
        {"ground_plane_camera", PlaneJson(true_plane)},
        {"ground_plane_stereo", fit.found() ? PlaneJson(fit.plane) : nlohmann::json(nullptr)},
        {"ground_plane_stereo_inlier_ratio", fit.inlier_ratio},
        {"future_rate_hz", kFutureRateHz},
        {"future_world", PointsJson(future_world)},
        {"future_camera", PointsJson(future_camera)},
        {"future_ego", future_ego_json},
        {"egospace_exact", rel("egospace_exact")},
        {"egospace_stereo", stereo_map ? rel("egospace_stereo") : nlohmann::json(nullptr)},
        {"labels_egospace", rel("labels_egospace")},
        {"labels_ground", rel("labels_ground")},
        {"label_rays", label_stats.rays},
        {"files", files}};
    if (full) {
      record["left"] = rel("left");
      record["right"] = rel("right");
      record["depth"] = rel("depth_stereo");  // what training uses, as the paper did
      record["depth_scale"] = 0.001;
      record["depth_exact"] = rel("depth_exact");
    }
    const std::string line = record.dump() + "\n";
    AtomicWriteFile(record_path, line, Durability::kRenameOnly);
    report.times.write += SecondsSince(start);
    manifest += line;
    ++report.frames;
    if (on_frame) on_frame();
  }
  SyncFileSystem(unit_dir);  // every frame's files on disk before the manifest declares them
  AtomicWriteFile(manifest_path, manifest);  // last: the unit is complete
  for (const fs::directory_entry& entry : fs::directory_iterator(unit_dir, error))
    if (entry.is_regular_file()) report.bytes += entry.file_size();
  return report;
}

// ---- verification, index, merge -----------------------------------------

std::string FileChecksum(const fs::path& path) {
  return Hex64(Checksum64(ReadFileBytes(path, size_t{8} << 30, /*allow_empty=*/true)));
}

namespace {

// The lines of a manifest, each parsed; problems appended.
std::vector<nlohmann::json> ReadManifestLines(const fs::path& path, std::vector<std::string>* problems) {
  std::vector<nlohmann::json> lines;
  const std::string text = ReadFileBytes(path, size_t{4} << 30, true);
  size_t start = 0, number = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      problems->push_back(fmt::format("{}: the last line is not terminated (truncated?)", path.string()));
      break;
    }
    ++number;
    nlohmann::json j = nlohmann::json::parse(text.substr(start, end - start), nullptr, false);
    if (j.is_discarded() || !j.is_object())
      problems->push_back(fmt::format("{}:{}: not a JSON record", path.string(), number));
    else
      lines.push_back(std::move(j));
    start = end + 1;
  }
  return lines;
}

}  // namespace

VerifyReport VerifyCorpus(const fs::path& root) {
  VerifyReport report;
  const CorpusConfig config = ReadCorpusDirectoryConfig(root);
  const auto problem = [&](const fs::path& path, const std::string& what) {
    report.problems.push_back(fmt::format("{}: {}", path.string(), what));
  };
  std::error_code error;
  // Stray temporaries anywhere: an interrupted run that was not resumed.
  for (auto it = fs::recursive_directory_iterator(root, error); it != fs::recursive_directory_iterator(); it.increment(error))
    if (it->is_regular_file() && IsTemporaryName(it->path().filename().string()))
      problem(it->path(), "a temporary left by an interrupted run (run generate --resume)");
  std::set<std::string> scenes_needed;
  for (const CorpusUnit& unit : CorpusUnits(config)) {
    ++report.units;
    scenes_needed.insert(unit.scene_name());
    const fs::path unit_dir = root / "episodes" / unit.name();
    const fs::path manifest = unit_dir / "manifest.jsonl";
    if (!fs::is_regular_file(manifest, error)) {
      problem(unit_dir, "incomplete: the unit has no manifest.jsonl");
      continue;
    }
    ++report.complete_units;
    for (const nlohmann::json& line : ReadManifestLines(manifest, &report.problems)) {
      ++report.frames;
      if (!line.contains("files") || !line["files"].is_object() || !line.contains("number")) {
        problem(manifest, "a record without 'files' or 'number'");
        continue;
      }
      const fs::path record_path = unit_dir / fmt::format("{:06d}.json", line["number"].get<uint64_t>());
      if (!fs::is_regular_file(record_path, error)) {
        problem(record_path, "missing (listed in the manifest)");
      } else if (nlohmann::json::parse(ReadFileBytes(record_path, size_t{16} << 20, true), nullptr, false) != line) {
        problem(record_path, "differs from its manifest line");
      }
      for (const auto& [key, entry] : line["files"].items()) {
        const fs::path file = root / entry.value("path", std::string());
        ++report.files;
        const std::string what = TrackedFileProblem(file, entry, &report.bytes);
        if (!what.empty()) problem(file, what);
      }
    }
  }
  for (const std::string& scene : scenes_needed) {
    const fs::path path = root / "scenes" / (scene + ".glb");
    if (!fs::is_regular_file(path, error)) problem(path, "missing");
  }
  const fs::path index = root / "manifest.jsonl";
  if (fs::is_regular_file(index, error) && report.complete_units == report.units) {
    std::string expected;
    for (const CorpusUnit& unit : CorpusUnits(config))
      expected += ReadFileBytes(root / "episodes" / unit.name() / "manifest.jsonl", size_t{4} << 30, true);
    if (ReadFileBytes(index, size_t{4} << 30, true) != expected)
      problem(index, "does not match the units' manifests (run futureloc corpus index)");
  }
  return report;
}

size_t IndexCorpus(const fs::path& root) {
  const CorpusConfig config = ReadCorpusDirectoryConfig(root);
  std::string text;
  std::vector<std::string> missing;
  std::error_code error;
  for (const CorpusUnit& unit : CorpusUnits(config)) {
    const fs::path manifest = root / "episodes" / unit.name() / "manifest.jsonl";
    if (!fs::is_regular_file(manifest, error)) {
      missing.push_back(unit.name());
      continue;
    }
    text += ReadFileBytes(manifest, size_t{4} << 30, true);
  }
  if (!missing.empty())
    throw InputError(root.string(), fmt::format("{} of {} units are incomplete (first: {}); finish their shards first",
                                                missing.size(), CorpusUnits(config).size(), missing.front()));
  AtomicWriteFile(root / "manifest.jsonl", text);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

namespace {

// Hard link, or copy when the file system refuses links (another device).
void LinkOrCopy(const fs::path& from, const fs::path& to) {
  std::error_code error;
  fs::create_hard_link(from, to, error);
  if (!error) return;
  AtomicWriteFile(to, ReadFileBytes(from, size_t{8} << 30, true));
}

}  // namespace

size_t MergeCorpora(const std::vector<fs::path>& inputs, const fs::path& output) {
  if (inputs.empty()) throw UsageError("corpus merge needs at least one input corpus");
  const CorpusConfig config = ReadCorpusDirectoryConfig(inputs.front());
  for (const fs::path& input : inputs)
    if (CorpusJsonText(ReadCorpusDirectoryConfig(input)) != CorpusJsonText(config))
      throw InputError(input.string(), fmt::format("was made from another config than {}", inputs.front().string()));
  std::error_code error;
  PrepareCorpusDirectory(output, config);
  size_t merged = 0;
  std::set<std::string> copied_scenes;
  for (const CorpusUnit& unit : CorpusUnits(config)) {
    const fs::path target = output / "episodes" / unit.name();
    const fs::path* source = nullptr;
    for (const fs::path& input : inputs) {
      if (!fs::is_regular_file(input / "episodes" / unit.name() / "manifest.jsonl", error)) continue;
      if (source == nullptr) {
        source = &input;
      } else if (ReadFileBytes(input / "episodes" / unit.name() / "manifest.jsonl", size_t{4} << 30, true) !=
                 ReadFileBytes(*source / "episodes" / unit.name() / "manifest.jsonl", size_t{4} << 30, true)) {
        throw InputError(input.string(), fmt::format("unit {} differs from the one in {}", unit.name(), source->string()));
      }
    }
    if (source == nullptr || fs::is_regular_file(target / "manifest.jsonl", error)) continue;
    EnsureDirectory(target);
    RemoveStaleTemporaries(target);
    const fs::path from = *source / "episodes" / unit.name();
    std::vector<fs::path> files;
    for (const fs::directory_entry& entry : fs::directory_iterator(from, error))
      if (entry.is_regular_file() && !IsTemporaryName(entry.path().filename().string()) &&
          entry.path().filename() != "manifest.jsonl")
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files)
      if (!fs::exists(target / file.filename(), error)) LinkOrCopy(file, target / file.filename());
    const fs::path scene = *source / "scenes" / (unit.scene_name() + ".glb");
    if (!fs::exists(output / "scenes" / scene.filename(), error)) LinkOrCopy(scene, output / "scenes" / scene.filename());
    // The manifest last, as generation does: the unit is complete only now.
    AtomicWriteFile(target / "manifest.jsonl", ReadFileBytes(from / "manifest.jsonl", size_t{4} << 30, true));
    ++merged;
  }
  for (const fs::path& input : inputs)
    for (const fs::directory_entry& entry : fs::directory_iterator(input / "shards", error))
      if (entry.is_regular_file() && !IsTemporaryName(entry.path().filename().string()) &&
          !fs::exists(output / "shards" / entry.path().filename(), error))
        LinkOrCopy(entry.path(), output / "shards" / entry.path().filename());
  IndexCorpus(output);
  return merged;
}

}  // namespace futureloc::eval
