// Planning time per query (median and 90th percentile) per scene family and
// planner, in scenes of about 50 m x 50 m (target: median under 50 ms), and
// the cost of simulating an episode per simulated minute.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

#include "scenes/families.h"
#include "sim/episode.h"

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

void BM_EpisodeMinute(benchmark::State& state) {
  Fixture& f = Get(state.range(0));
  uint64_t seed = 0;
  for (auto _ : state) {
    sim::EpisodeOptions options;
    options.seed = seed++;
    options.duration_s = 60.0;
    options.crowd = 8;
    benchmark::DoNotOptimize(sim::SimulateEpisode(f.scene, *f.world, *f.map, options));
  }
  state.SetLabel(scenes::Families()[static_cast<size_t>(state.range(0))].name + ", 30 Hz, crowd of 8");
}

void BM_WalkableMap(benchmark::State& state) {
  Fixture& f = Get(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(sim::WalkableMap(f.scene, *f.world));
  state.SetLabel(scenes::Families()[static_cast<size_t>(state.range(0))].name);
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

}  // namespace

BENCHMARK_MAIN();
