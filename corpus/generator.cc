#include "corpus/generator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"
#include "core/geometry.h"
#include "core/log.h"
#include "core/random.h"
#include "core/stopwatch.h"
#include "corpus/crowd_annotations.h"
#include "corpus/external_scene.h"
#include "corpus/frame_products.h"
#include "corpus/frame_writer.h"
#include "corpus/layout.h"
#include "predictor/frame_record.h"
#include "predictor/model.h"
#include "render/stereo_renderer.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "sim/collision_world.h"
#include "sim/destination_choice.h"
#include "sim/episode.h"
#include "sim/plausible_futures.h"
#include "sim/walkable_map.h"

namespace futureloc::corpus {
namespace fs = std::filesystem;

namespace {

// The people at one step: as the renderer draws them and as the collision
// world and the labels see them. With `several_floors`, the ground labels'
// occupancy leaves out people on another floor than the wearer (feet 1 m or
// more apart in height): someone upstairs does not occupy the ground below.
void CrowdAt(const sim::Episode& episode, size_t step, bool several_floors, std::vector<render::PersonInstance>* people,
             CrowdAtFrame* crowd) {
  for (const sim::CrowdTrack& track : episode.crowd) {
    render::PersonInstance person;
    person.world_from_person = WorldFromPerson(track, step);
    person.height_m = static_cast<float>(track.height_m);
    person.instance_id = track.instance_id;
    person.appearance = track.appearance;
    people->push_back(person);
    crowd->agents.push_back({track.feet[step], 0.25, track.height_m, track.instance_id});
    if (!several_floors || std::abs(track.feet[step].y() - episode.feet[step].y()) < 1.0)
      crowd->feet.emplace_back(track.feet[step].x(), track.feet[step].z());
  }
}

// The frame's plausible futures (sim/plausible_futures.h) in the record's
// three frames: the true future first, as the record holds it; the others'
// feet on the ground of the layer of `map` each point lies on (up or down
// the stairs where a future takes them: docs/sim.md, "Several storeys").
predictor::PlausibleFutureSet PlausibleFuturesAt(const sim::PlausibleFuturePlanner& planner,
                                                 const sim::WalkableMap& map, const sim::Episode& episode, size_t step,
                                                 const FrameInputs& inputs, const FrameProducts& products,
                                                 const sim::PlausibleFutureOptions& options, uint64_t seed) {
  const sim::WearerState state = sim::WearerStateAt(episode, step, &map);
  std::vector<Eigen::Vector2d> truth;
  std::vector<int> truth_layers;
  for (const Eigen::Vector3d& p : inputs.future_world) {
    truth.emplace_back(p.x(), p.z());
    truth_layers.push_back(map.LayerAt(p));
  }
  const std::vector<sim::PlannedFuture> planned =
      planner.Futures(state, truth, predictor::kTrajectoryRateHz, seed, options, truth_layers);

  predictor::PlausibleFutureSet set;
  set.true_index = 0;
  const Rigid3 camera_from_world = inputs.world_from_camera.inverse();
  for (size_t i = 0; i < planned.size(); ++i) {
    predictor::PlausibleFuture future;
    future.weight = planned[i].weight;
    future.route_class = planned[i].route_class;
    future.destination = planned[i].destination;
    if (i == 0) {
      future.world = products.future_world;
      future.camera = products.future_camera;
      future.ego = products.future_ego;
    } else {
      for (size_t k = 0; k < planned[i].points.size(); ++k) {
        const Eigen::Vector2d& p = planned[i].points[k];
        const double ground = map.layer(planned[i].layers[k]).GroundHeight(p);
        // Off the ground (a smoothed corner): the height of the point before, on its floor.
        const double before = k > 0 ? future.world.back().y() : inputs.feet_world.y();
        future.world.emplace_back(p.x(), std::isfinite(ground) ? ground : before, p.y());
        future.camera.push_back(camera_from_world * future.world.back());
      }
      future.ego = predictor::FutureInEgoFrame(future.world, inputs.world_from_camera, products.true_frame,
                                               static_cast<int>(future.world.size()));
    }
    set.futures.push_back(std::move(future));
  }
  return set;
}

// The record's fields other than the frame's files.
predictor::FrameRecord RecordOf(const CorpusUnit& unit, size_t number, uint64_t frame_id,
                                const std::string& environment, const std::string& scene_file,
                                const CorpusConfig& config, const PinholeCamera& camera, const sim::Episode& episode,
                                size_t step, const FrameProducts& products) {
  predictor::FrameRecord r;
  r.frame = frame_id;
  r.unit = unit.name();
  r.number = number;
  r.time_s = episode.times[step];
  r.scene = predictor::RecordScene{unit.family, environment, scene_file, unit.scene_seed};
  r.walker_seed = unit.walker_seed;
  r.crowd = episode.crowd.size();
  r.intrinsics = camera;
  r.baseline_m = config.baseline_m;
  r.world_from_camera = episode.world_from_camera[step];
  predictor::RecordWearer wearer;
  wearer.eye_height_m = products.true_plane.eye_height;
  wearer.gaze_yaw_deg = RadToDeg(episode.gaze_yaw[step]);
  wearer.gaze_pitch_deg = RadToDeg(products.true_frame.pitch);
  wearer.gaze_roll_deg = RadToDeg(products.true_frame.roll);
  wearer.pitch_bin = predictor::PitchBins().BinOf(products.true_frame.pitch);
  wearer.speed_mps = episode.speed[step];
  wearer.paused = episode.paused[step] != 0;
  r.wearer = wearer;
  r.ground_plane_camera = products.true_plane;
  r.stereo_fit_attempted = true;
  if (products.stereo_fit.found()) r.ground_plane_stereo = products.stereo_fit.plane;
  r.ground_plane_stereo_inlier_ratio = products.stereo_fit.inlier_ratio;
  r.ground_plane_stereo_status = products.stereo_fit.status;
  r.future_rate_hz = predictor::kTrajectoryRateHz;
  r.future_world = products.future_world;
  r.future_camera = products.future_camera;
  r.future_ego = products.future_ego;
  r.label_rays = products.label_rays;
  return r;
}

}  // namespace

struct UnitGenerator::State {
  CorpusConfig config;
  fs::path root;
  std::string scene_name;
  std::unique_ptr<scenes::Scene> scene;
  std::unique_ptr<sim::CollisionWorld> world;
  std::unique_ptr<sim::WalkableMap> map;
  // When the config keeps plausible futures: their planner, over every layer of the map.
  std::unique_ptr<sim::PlausibleFuturePlanner> futures;
  std::unique_ptr<render::StereoRenderer> renderer;
  std::string renderer_scene;
  // External scenes as imported, by index: each is imported once per
  // generator (one per worker), however its units interleave with others.
  std::map<int, scenes::Scene> imported;

  // The unit's scene, its world and walkable map: kept while consecutive
  // units share them. Saves the scene's mesh once per corpus.
  void PrepareScene(const CorpusUnit& unit);
  sim::Episode SimulateWalk(const CorpusUnit& unit, const fs::path& unit_dir) const;
  void PrepareRenderer(const CorpusUnit& unit);
  FrameSetting Setting() const;
  // Renders and writes one frame; nullopt when the renderer refuses the pose.
  std::optional<std::string> MakeFrame(const CorpusUnit& unit, const sim::Episode& episode, size_t step,
                                       const fs::path& unit_dir, const FrameSetting& setting, UnitReport& report);
};

void UnitGenerator::State::PrepareScene(const CorpusUnit& unit) {
  if (scene_name != unit.scene_name()) {
    futures.reset();
    scene.reset();
    map.reset();
    world.reset();
    if (unit.external >= 0) {
      auto it = imported.find(unit.external);
      if (it == imported.end())
        it = imported.emplace(unit.external, LoadExternalScene(config.external_scenes.at(unit.external))).first;
      scene = std::make_unique<scenes::Scene>(it->second);
    } else {
      const scenes::FamilyOptions family_options = {{"density", config.occluder_density},
                                                    {"height_scale", config.occluder_height}};
      scene = std::make_unique<scenes::Scene>(scenes::MakeScene(unit.family, unit.scene_seed, family_options));
    }
    world = std::make_unique<sim::CollisionWorld>(*scene);
    try {
      map = std::make_unique<sim::WalkableMap>(*scene, *world);
    } catch (const InputError& e) {
      throw InputError(unit.name(), e.what());
    }
    if (config.futures_count > 0)
      futures = std::make_unique<sim::PlausibleFuturePlanner>(*world, *map, sim::SceneDestinations(*scene, *map),
                                                              config.behaviour);
    scene_name = unit.scene_name();
  }
  std::error_code error;
  const fs::path scene_file = SceneFile(root, unit);
  if (!fs::exists(scene_file, error)) scenes::SaveScene(*scene, scene_file);
}

sim::Episode UnitGenerator::State::SimulateWalk(const CorpusUnit& unit, const fs::path& unit_dir) const {
  sim::EpisodeOptions options = config.behaviour;
  options.seed = unit.walker_seed;
  options.duration_s = config.duration_s;
  options.rate_hz = kSimulationRateHz;
  options.crowd = std::clamp(static_cast<int>(std::lround(config.crowd_density * map->TotalWalkableArea() / 1000.0)), 0,
                             config.crowd_max);
  sim::Episode episode = sim::SimulateEpisode(*scene, *world, *map, options);
  episode.scene_file = fs::relative(SceneFile(root, unit), root).generic_string();
  AtomicWriteFile(unit_dir / "episode.json", sim::EpisodeToJson(episode));
  return episode;
}

void UnitGenerator::State::PrepareRenderer(const CorpusUnit& unit) {
  if (!renderer) {
    render::RendererOptions options;
    options.rig.width = config.width;
    options.rig.height = config.height;
    options.rig.horizontal_fov_deg = config.horizontal_fov_deg;
    options.rig.baseline_m = config.baseline_m;
    options.imaging.noise_sigma = config.noise_sigma;
    options.imaging.noise_seed = MixSeed(config.seed, HashString("sensor-noise"));
    renderer = std::make_unique<render::StereoRenderer>(options);
  }
  if (renderer_scene != unit.scene_name()) {
    renderer->SetScene(*scene);
    renderer_scene = unit.scene_name();
  }
}

FrameSetting UnitGenerator::State::Setting() const {
  FrameSetting setting;
  setting.camera = renderer->options().rig.Camera();
  setting.baseline_m = config.baseline_m;
  setting.stereo.matcher = *predictor::ParseStereoMatcher(config.matcher);
  setting.stereo.sgbm.num_disparities = config.num_disparities;
  setting.stereo.dp.num_disparities = config.num_disparities;
  setting.world = world.get();
  setting.grid = &map->grid();
  return setting;
}

std::optional<std::string> UnitGenerator::State::MakeFrame(const CorpusUnit& unit, const sim::Episode& episode,
                                                           size_t step, const fs::path& unit_dir,
                                                           const FrameSetting& setting, UnitReport& report) {
  const size_t number = FrameNumberOfStep(config, step);
  const uint64_t frame_id = unit.index * kFrameIdStride + number;
  FrameInputs inputs;
  inputs.frame_id = frame_id;
  inputs.world_from_camera = episode.world_from_camera[step];
  inputs.feet_world = episode.feet[step];
  inputs.future_world = TrackFutureAfter(episode.feet, step);
  std::vector<render::PersonInstance> people;
  CrowdAt(episode, step, map->layer_count() > 1, &people, &inputs.crowd);

  Stopwatch watch;
  render::StereoFrame rendered;
  try {
    rendered = renderer->Render(inputs.world_from_camera, people, frame_id);
  } catch (const InputError& e) {
    LogWarning("{}: frame {} skipped: {}", unit.name(), number, e.what());
    ++report.skipped_frames;
    return std::nullopt;
  }
  report.times.render += watch.Seconds();
  inputs.rendered = &rendered;
  // Labels and ground truth on the level the wearer stands on: its layer's ground grid.
  const int layer = map->LayerAt(inputs.feet_world);
  FrameSetting on_layer = setting;
  on_layer.grid = &map->layer(layer).grid();
  const FrameProducts products = ComputeFrameProducts(on_layer, inputs);
  report.times += products.times;
  std::optional<predictor::PlausibleFutureSet> plausible;
  if (futures) {
    watch.Restart();
    plausible = PlausibleFuturesAt(*futures, *map, episode, step, inputs, products, config.Futures(),
                                   MixSeed(MixSeed(unit.walker_seed, HashString("plausible-futures")), number));
    report.times.futures += watch.Seconds();
  }

  watch.Restart();
  predictor::FrameRecord record = RecordOf(
      unit, number, frame_id, std::string(scenes::EnvironmentName(scene->info.environment)),
      fs::relative(SceneFile(root, unit), root).generic_string(), config, setting.camera, episode, step, products);
  record.plausible_futures = std::move(plausible);
  record.people = CrowdAnnotations(episode, step, inputs.world_from_camera, products.true_frame, setting.camera,
                                   rendered.left_labels);
  const std::string line = WriteFrame(root, unit_dir, FrameStem(number), config, rendered, products, record);
  report.times.write += watch.Seconds();
  return line;
}

UnitGenerator::UnitGenerator(const CorpusConfig& config, fs::path root) : state_(std::make_unique<State>()) {
  state_->config = config;
  state_->root = std::move(root);
}

UnitGenerator::~UnitGenerator() = default;

UnitReport UnitGenerator::Generate(const CorpusUnit& unit, const std::atomic<bool>* stop,
                                   const std::function<void()>& on_frame) {
  State& s = *state_;
  UnitReport report;
  const fs::path unit_dir = UnitDirectory(s.root, unit);
  const fs::path manifest_path = unit_dir / "manifest.jsonl";
  std::error_code error;
  if (fs::is_regular_file(manifest_path, error)) {
    report.already_complete = true;
    const std::string text = ReadFileBytes(manifest_path, size_t{1} << 30, true);
    report.frames = static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
    CountStereoPlanes(text, &report);
    return report;
  }
  EnsureDirectory(unit_dir);
  RemoveStaleTemporaries(unit_dir);

  Stopwatch watch;
  s.PrepareScene(unit);
  report.times.scene += watch.Seconds();
  watch.Restart();
  const sim::Episode episode = s.SimulateWalk(unit, unit_dir);
  report.times.simulate += watch.Seconds();
  s.PrepareRenderer(unit);
  const FrameSetting setting = s.Setting();

  std::string manifest;
  for (const size_t step : FrameSteps(s.config, episode.frame_count())) {
    if (stop && stop->load()) throw GenerationInterrupted();
    const size_t number = FrameNumberOfStep(s.config, step);
    const fs::path record_path = unit_dir / (FrameStem(number) + ".json");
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
    const std::optional<std::string> line = s.MakeFrame(unit, episode, step, unit_dir, setting, report);
    if (!line) continue;
    manifest += *line;
    ++report.frames;
    if (on_frame) on_frame();
  }
  SyncTree(unit_dir);                        // every frame's files on disk before the manifest declares them
  AtomicWriteFile(manifest_path, manifest);  // last: the unit is complete
  CountStereoPlanes(manifest, &report);
  for (const fs::directory_entry& entry : fs::directory_iterator(unit_dir, error))
    if (entry.is_regular_file()) report.bytes += entry.file_size();
  return report;
}

}  // namespace futureloc::corpus
