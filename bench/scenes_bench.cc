// Scene generation, export and import per family (issue target: make +
// export + import under 1 s per scene on one core).
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "scenes/families.h"
#include "scenes/ground_grid.h"
#include "scenes/scene_bytes.h"
#include "scenes/scene_io.h"
#include "scenes/walkable_levels.h"
#include "tests/test_utility/two_storey_house.h"

namespace {

using namespace futureloc::scenes;

const std::string& FamilyName(int64_t index) { return Families()[static_cast<size_t>(index)].name; }

std::filesystem::path TempGlb() {
  return std::filesystem::temp_directory_path() / ("futureloc-bench-" + std::to_string(::getpid()) + ".glb");
}

// CPU seconds of this process's children: those still running (the
// isolation server, from /proc) and those already waited for.
double ChildrenCpuSeconds() {
  rusage usage{};
  ::getrusage(RUSAGE_CHILDREN, &usage);
  double seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                   1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  std::error_code error;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", error)) {
    std::ifstream children(task.path() / "children");
    for (long pid = 0; children >> pid;) {
      std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
      std::string line;
      std::getline(stat, line);
      const size_t end_of_name = line.rfind(')');  // the name may hold spaces
      if (end_of_name == std::string::npos) continue;
      std::istringstream fields(line.substr(end_of_name + 2));
      std::string field;
      double utime = 0, stime = 0;
      for (int i = 3; i <= 15 && fields >> field; ++i) {  // fields 14 and 15: utime, stime in ticks
        if (i == 14) utime = std::stod(field);
        if (i == 15) stime = std::stod(field);
      }
      seconds += (utime + stime) / ticks;
    }
  }
  return seconds;
}

void BM_Make(benchmark::State& state) {
  const std::string& family = FamilyName(state.range(0));
  uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(MakeScene(family, seed++ % 8));
  state.SetLabel(family);
}

void BM_MakeExportImport(benchmark::State& state) {
  const std::string& family = FamilyName(state.range(0));
  const auto path = TempGlb();
  uint64_t seed = 0;
  size_t triangles = 0;
  for (auto _ : state) {
    const Scene scene = MakeScene(family, seed++ % 8);
    SaveScene(scene, path);
    const Scene loaded = LoadScene(path);
    triangles = loaded.TriangleCount();
    benchmark::DoNotOptimize(loaded);
  }
  std::filesystem::remove(path);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.SetLabel(family);
}

// Import alone, in the isolated child (the default) against this process,
// on the same file: the cost of the import budget (issue target: at most 5%).
void BM_Import(benchmark::State& state) {
  const std::string& family = FamilyName(state.range(0));
  const bool isolated = state.range(1) != 0;
  const auto path = TempGlb();
  SaveScene(MakeScene(family, 1), path);
  LoadOptions options;
  options.isolate_import = isolated;
  // The isolation server's CPU is not in the benchmark's CPU column (this
  // process only): parent and server together are what the budget costs
  // whatever else the machine runs.
  const double children_before = ChildrenCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(LoadScene(path, options));
  state.counters["server_cpu_ms"] =
      benchmark::Counter(1e3 * (ChildrenCpuSeconds() - children_before) / static_cast<double>(state.iterations()));
  std::filesystem::remove(path);
  state.SetLabel(family + (isolated ? " isolated" : " in-process"));
}

// What the isolated import adds to the parser's work: the scene encoded in
// the server and decoded in the caller.
void BM_EncodeDecode(benchmark::State& state) {
  const std::string& family = FamilyName(state.range(0));
  const auto path = TempGlb();
  SaveScene(MakeScene(family, 1), path);
  LoadOptions options;
  options.isolate_import = false;
  const Scene scene = LoadScene(path, options);
  std::filesystem::remove(path);
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string encoded = EncodeScene(scene);
    bytes = encoded.size();
    benchmark::DoNotOptimize(DecodeScene(encoded));
  }
  state.counters["encoded_kb"] = static_cast<double>(bytes) / 1e3;
  state.SetLabel(family);
}

void BM_GroundGrid(benchmark::State& state) {
  const std::string& family = FamilyName(state.range(0));
  const Scene scene = MakeScene(family, 1);
  for (auto _ : state) benchmark::DoNotOptimize(RasterizeGround(scene));
  state.SetLabel(family);
}

// Ground detection on a multi-storey building (tests/test_utility's house
// with range(0) storeys above the ground floor, each with its stairs, on a
// 30 x 30 m terrain): the levels alone, and the whole indoor import that
// uses them to pick the building's ground floor.
// The house file for range(0) upper storeys, removed when done.
struct HouseFile {
  std::filesystem::path path;
  LoadOptions options;
  explicit HouseFile(int upper_storeys)
      : path(std::filesystem::temp_directory_path() /
             ("futureloc-bench-house-" + std::to_string(::getpid()) + ".gltf")) {
    futureloc::testing::HouseOptions house;
    house.upper_storeys = upper_storeys;
    futureloc::testing::WriteTwoStoreyHouse(path, house);
    options.isolate_import = false;
    options.environment = Environment::kIndoor;
  }
  HouseFile(const HouseFile&) = delete;
  HouseFile& operator=(const HouseFile&) = delete;
  ~HouseFile() {
    std::error_code error;
    std::filesystem::remove(path, error);
  }
};

void BM_WalkableLevels(benchmark::State& state) {
  const HouseFile house(static_cast<int>(state.range(0)));
  const Scene scene = LoadScene(house.path, house.options);
  size_t levels = 0;
  for (auto _ : state) {
    const WalkableLevels found = FindWalkableLevels(scene);
    levels = found.levels.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["levels"] = static_cast<double>(levels);
  state.counters["triangles"] = static_cast<double>(scene.TriangleCount());
  state.SetLabel(std::to_string(state.range(0) + 1) + " storeys");
}

void BM_ImportIndoorBuilding(benchmark::State& state) {
  const HouseFile house(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(LoadScene(house.path, house.options));
  state.SetLabel(std::to_string(state.range(0) + 1) + " storeys, indoor ground detection");
}

void AllFamilies(benchmark::internal::Benchmark* b) {
  for (size_t i = 0; i < Families().size(); ++i) b->Arg(static_cast<int64_t>(i));
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_Make)->Apply(AllFamilies);
BENCHMARK(BM_MakeExportImport)->Apply(AllFamilies);
BENCHMARK(BM_GroundGrid)->Apply(AllFamilies);
BENCHMARK(BM_EncodeDecode)->Apply(AllFamilies);
BENCHMARK(BM_WalkableLevels)->Arg(1)->Arg(4)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImportIndoorBuilding)->Arg(1)->Arg(4)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Import)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
