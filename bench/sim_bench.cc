// Planning time per query (median and 90th percentile) per scene family and
// planner, in scenes of about 50 m x 50 m (target: median under 50 ms), and
// the cost of simulating an episode per simulated minute, and the cost of a
// corpus frame's plausible futures against planning one OMPL query per
// destination instead (issue 19); and in a house of several storeys, the
// layered map's cost, planning across storeys, and an episode there.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "sim/destination_choice.h"
#include "sim/episode.h"
#include "sim/plausible_futures.h"
#include "tests/test_utility/two_storey_house.h"

namespace {

using namespace futureloc;

struct Fixture {
  scenes::Scene scene;
  std::unique_ptr<sim::CollisionWorld> world;
  std::unique_ptr<sim::WalkableMap> map;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> queries;
};

// Families at about 50 m across.
scenes::FamilyOptions Sized(const std::string& family) {
  if (family == "campus" || family == "park") return {{"extent", 50.0}};
  if (family == "street" || family == "busstop") return {{"length", 50.0}};
  return {};
}

Fixture& Get(int64_t index) {
  static std::map<int64_t, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[index];
  if (!slot) {
    const std::string& family = scenes::Families()[static_cast<size_t>(index)].name;
    slot = std::make_unique<Fixture>();
    slot->scene = scenes::MakeScene(family, 1, Sized(family));
    slot->world = std::make_unique<sim::CollisionWorld>(slot->scene);
    slot->map = std::make_unique<sim::WalkableMap>(slot->scene, *slot->world);
    Rng rng(99);
    while (slot->queries.size() < 40) {
      const auto a = slot->map->Sample(rng, slot->map->largest_component());
      const auto b = slot->map->Sample(rng, slot->map->largest_component());
      if (a && b && (*a - *b).norm() > 10.0) slot->queries.push_back({*a, *b});
    }
  }
  return *slot;
}

void BM_PlanQuery(benchmark::State& state) {
  Fixture& f = Get(state.range(0));
  const auto kind = static_cast<sim::PlannerKind>(state.range(1));
  const sim::Planner planner(*f.map, *f.world);
  std::vector<double> ms;
  int failed = 0;
  for (auto _ : state) {
    for (size_t q = 0; q < f.queries.size(); ++q) {
      sim::PlanOptions options;
      options.planner = kind;
      options.seed = q;
      const auto start = std::chrono::steady_clock::now();
      const sim::PlanResult r = planner.Plan(f.queries[q].first, f.queries[q].second, options);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      failed += !r.solved();
    }
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["failed"] = failed;
  const Eigen::Vector2d size = f.map->max_corner() - f.map->min_corner();
  state.SetLabel(scenes::Families()[static_cast<size_t>(state.range(0))].name + " " +
                 std::string(sim::PlannerName(kind)) + " " + std::to_string(static_cast<int>(size.x())) + "x" +
                 std::to_string(static_cast<int>(size.y())) + " m");
}

// One simulated minute per iteration, at 30 Hz, with `crowd` others, seeds 0, 1, ...
void SimulateMinutes(benchmark::State& state, const Fixture& f, int crowd, const std::string& scene) {
  uint64_t seed = 0;
  for (auto _ : state) {
    sim::EpisodeOptions options;
    options.seed = seed++;
    options.duration_s = 60.0;
    options.crowd = crowd;
    benchmark::DoNotOptimize(sim::SimulateEpisode(f.scene, *f.world, *f.map, options));
  }
  state.SetLabel(scene + ", 30 Hz, crowd of " + std::to_string(crowd));
}

void BM_EpisodeMinute(benchmark::State& state) {
  SimulateMinutes(state, Get(state.range(0)), 8, scenes::Families()[static_cast<size_t>(state.range(0))].name);
}

void BM_WalkableMap(benchmark::State& state) {
  Fixture& f = Get(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(sim::WalkableMap(f.scene, *f.world));
  state.SetLabel(scenes::Families()[static_cast<size_t>(state.range(0))].name);
}

// The plausible futures of every corpus frame (2 Hz) of `episode`, timed;
// their counts, and on a map of several layers the share of frames with a
// future that ends on another layer than the wearer's.
void MeasureFutures(benchmark::State& state, const sim::WalkableMap& map, const sim::Episode& episode,
                    const sim::PlausibleFuturePlanner& planner) {
  const sim::PlausibleFutureOptions options;
  std::vector<double> ms;
  double futures = 0, classes = 0;
  size_t frames = 0, other_floor = 0;
  for (auto _ : state) {
    for (size_t step = 0; step + 451 < episode.frame_count(); step += 15) {
      const sim::WearerState wearer = sim::WearerStateAt(episode, step, &map);
      std::vector<Eigen::Vector2d> truth;
      std::vector<int> layers;
      for (size_t j = 1; j <= 30; ++j) {
        truth.emplace_back(episode.feet[step + 15 * j].x(), episode.feet[step + 15 * j].z());
        layers.push_back(map.LayerAt(episode.feet[step + 15 * j]));
      }
      const auto start = std::chrono::steady_clock::now();
      const std::vector<sim::PlannedFuture> set = planner.Futures(wearer, truth, 2.0, step, options, layers);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      futures += static_cast<double>(set.size());
      int most = 0;
      bool elsewhere = false;
      // Another floor: the future's end more than 2 m above or below the wearer's ground.
      const double ground = map.layer(wearer.layer).GroundHeight(wearer.position);
      for (const sim::PlannedFuture& future : set) {
        most = std::max(most, future.route_class + 1);
        elsewhere =
            elsewhere || (&future != &set.front() &&
                          std::abs(map.layer(future.layers.back()).GroundHeight(future.points.back()) - ground) > 2.0);
      }
      classes += most;
      other_floor += elsewhere;
      ++frames;
    }
  }
  std::sort(ms.begin(), ms.end());
  double total = 0.0;
  for (const double m : ms) total += m;
  state.counters["mean_ms_per_frame"] = total / static_cast<double>(ms.size());
  state.counters["median_ms_per_frame"] = ms[ms.size() / 2];
  state.counters["p90_ms_per_frame"] = ms[ms.size() * 9 / 10];
  state.counters["futures_per_frame"] = futures / static_cast<double>(frames);
  state.counters["classes_per_frame"] = classes / static_cast<double>(frames);
  if (map.layer_count() > 1)
    state.counters["share_other_floor"] = static_cast<double>(other_floor) / static_cast<double>(frames);
}

// A corpus frame's plausible futures (the defaults: 8 kept, 1 m apart, 4
// random points per side) at every corpus frame (2 Hz) of a 120 s episode,
// and, on its first 10 frames, the alternative: one RRTConnect query from
// the wearer to every destination it may choose.
void BM_PlausibleFutures(benchmark::State& state) {
  Fixture& f = Get(state.range(0));
  sim::EpisodeOptions behaviour;
  behaviour.seed = 11;
  behaviour.duration_s = 120.0;
  behaviour.crowd = 8;
  const sim::Episode episode = sim::SimulateEpisode(f.scene, *f.world, *f.map, behaviour);
  const std::vector<sim::Destination> destinations = sim::SceneDestinations(f.scene, *f.map);
  const auto build_start = std::chrono::steady_clock::now();
  const sim::PlausibleFuturePlanner planner(*f.world, *f.map, destinations, behaviour);
  const double build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - build_start).count();
  MeasureFutures(state, *f.map, episode, planner);
  // The alternative, on the first 10 frames.
  const sim::Planner ompl(*f.map, *f.world);
  double ompl_ms = 0.0;
  size_t ompl_frames = 0, queries = 0;
  for (size_t step = 0; step + 451 < episode.frame_count() && ompl_frames < 10; step += 15, ++ompl_frames) {
    const Eigen::Vector2d at(episode.feet[step].x(), episode.feet[step].z());
    const auto start = std::chrono::steady_clock::now();
    for (const sim::Destination& d : destinations) {
      if (f.map->Component(d.point) != f.map->Component(at) || (d.point - at).norm() < behaviour.min_leg_m) continue;
      sim::PlanOptions plan;
      plan.seed = queries++;
      benchmark::DoNotOptimize(ompl.Plan(at, d.point, plan));
    }
    ompl_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["graph_build_ms"] = build_ms;
  state.counters["destinations"] = static_cast<double>(destinations.size());
  state.counters["ompl_ms_per_frame"] = ompl_frames ? ompl_ms / static_cast<double>(ompl_frames) : 0.0;
  state.SetLabel(scenes::Families()[static_cast<size_t>(state.range(0))].name);
}

// The test house (tests/test_utility/two_storey_house.h) with
// `upper_storeys` storeys above its ground floor, its flights on alternate
// walls (`core` 0), stacked in a stair core (1) or a switchback ramp core
// (2), imported as an indoor scene (its floors and stairs), with its world
// and layered map.
Fixture& House(int64_t upper_storeys, int64_t core) {
  static std::map<std::pair<int64_t, int64_t>, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[{upper_storeys, core}];
  if (!slot) {
    const auto path =
        std::filesystem::temp_directory_path() / ("futureloc-bench-house-" + std::to_string(::getpid()) + ".gltf");
    futureloc::testing::HouseOptions house;
    house.upper_storeys = static_cast<int>(upper_storeys);
    house.stair_core = core != 0;
    house.ramps = core == 2;
    futureloc::testing::WriteTwoStoreyHouse(path, house);
    scenes::LoadOptions options;
    options.environment = scenes::Environment::kIndoor;
    slot = std::make_unique<Fixture>();
    slot->scene = scenes::LoadScene(path, options);
    std::filesystem::remove(path);
    slot->world = std::make_unique<sim::CollisionWorld>(slot->scene);
    slot->map = std::make_unique<sim::WalkableMap>(slot->scene, *slot->world);
  }
  return *slot;
}

// Arguments: the storeys above the ground floor, and the core (0 none, 1 stairs, 2 ramps).
Fixture& House(const benchmark::State& state) { return House(state.range(0), state.range(1)); }
std::string StoreysLabel(const benchmark::State& state) {
  static const char* const kCore[] = {"", ", stair core", ", ramp core"};
  return std::to_string(state.range(0) + 1) + " storeys" + kCore[state.range(1)];
}

void BM_StoreysMap(benchmark::State& state) {
  Fixture& f = House(state);
  int layers = 0;
  size_t portals = 0;
  for (auto _ : state) {
    const sim::WalkableMap map(f.scene, *f.world);
    layers = map.layer_count();
    portals = map.portals().size();
    benchmark::DoNotOptimize(map);
  }
  state.counters["layers"] = layers;
  state.counters["portals"] = static_cast<double>(portals);
  state.SetLabel(StoreysLabel(state));
}

// 40 queries between random places of the house (8 m apart or more, any
// storeys), each planned across layers.
void BM_StoreysPlan(benchmark::State& state) {
  Fixture& f = House(state);
  const sim::Planner planner(*f.map, *f.world);
  std::vector<std::pair<sim::MapPoint, sim::MapPoint>> queries;
  Rng rng(99);
  while (queries.size() < 40) {
    const auto a = f.map->SampleRegion(rng, f.map->largest_region());
    const auto b = f.map->SampleRegion(rng, f.map->largest_region());
    if (a && b && ((a->point - b->point).norm() > 8.0 || a->layer != b->layer)) queries.push_back({*a, *b});
  }
  std::vector<double> ms;
  int failed = 0, across = 0;
  for (auto _ : state) {
    for (size_t q = 0; q < queries.size(); ++q) {
      sim::PlanOptions options;
      options.seed = q;
      const auto start = std::chrono::steady_clock::now();
      const sim::PlanResult r = planner.Plan(queries[q].first, queries[q].second, options);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      failed += !r.solved();
      across += queries[q].first.layer != queries[q].second.layer;
    }
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["p90_ms"] = ms[ms.size() * 9 / 10];
  state.counters["failed"] = failed;
  state.counters["across_storeys"] = across;
  state.SetLabel(StoreysLabel(state));
}

void BM_StoreysEpisodeMinute(benchmark::State& state) { SimulateMinutes(state, House(state), 3, StoreysLabel(state)); }

// The plausible futures of a 120 s walk with three others, over every storey.
void BM_StoreysPlausibleFutures(benchmark::State& state) {
  Fixture& f = House(state);
  sim::EpisodeOptions behaviour;
  behaviour.seed = 11;
  behaviour.duration_s = 120.0;
  behaviour.crowd = 3;
  const sim::Episode episode = sim::SimulateEpisode(f.scene, *f.world, *f.map, behaviour);
  const sim::PlausibleFuturePlanner planner(*f.world, *f.map, sim::SceneDestinations(f.scene, *f.map), behaviour);
  MeasureFutures(state, *f.map, episode, planner);
  state.SetLabel(StoreysLabel(state));
}

void StoreysArgs(benchmark::internal::Benchmark* b) {
  b->Args({1, 0})->Args({3, 0})->Args({2, 1})->Args({5, 1})->Args({2, 2})->Unit(benchmark::kMillisecond);
}

void PlannerArgs(benchmark::internal::Benchmark* b) {
  for (int64_t family = 0; family < static_cast<int64_t>(scenes::Families().size()); ++family)
    for (int64_t planner : {0, 1, 2, 3}) b->Args({family, planner});
  b->Iterations(1)->Unit(benchmark::kMillisecond);
}
void FamilyArgs(benchmark::internal::Benchmark* b) {
  for (int64_t family = 0; family < static_cast<int64_t>(scenes::Families().size()); ++family) b->Arg(family);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_PlanQuery)->Apply(PlannerArgs);
BENCHMARK(BM_EpisodeMinute)->Apply(FamilyArgs)->Iterations(2);
BENCHMARK(BM_WalkableMap)->Apply(FamilyArgs)->Iterations(2);
BENCHMARK(BM_PlausibleFutures)->Apply(FamilyArgs)->Iterations(1);
BENCHMARK(BM_StoreysMap)->Apply(StoreysArgs)->Iterations(3);
BENCHMARK(BM_StoreysPlan)->Apply(StoreysArgs)->Iterations(1);
BENCHMARK(BM_StoreysEpisodeMinute)->Apply(StoreysArgs)->Iterations(2);
BENCHMARK(BM_StoreysPlausibleFutures)->Apply(StoreysArgs)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
