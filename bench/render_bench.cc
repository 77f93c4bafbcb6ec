// One stereo frame (both views; RGB, depth and labels read back) at 640x480
// beside a bare draw-and-read-back of the same triangles (the same draws,
// with flat colour and no shading): the rasteriser's own limit. Targets: the stereo frame within
// 1.5x of the bare limit and at least 25 stereo frames per second per core.
// Run with LP_NUM_THREADS=1 and =2 (bench/run_benchmarks.sh does both).
#include <benchmark/benchmark.h>

#include "core/random.h"
#include "render/stereo_renderer.h"
#include "scenes/families.h"
#include "scenes/ground_grid.h"

namespace {

using namespace futureloc;

struct Fixture {
  std::string label;
  scenes::Scene scene;
  std::vector<Rigid3> poses;
};

// Poses at free ground cells, eye height 1.65 m, pitch 10 degrees, any heading.
std::vector<Rigid3> Poses(const scenes::Scene& scene, int count) {
  const scenes::GroundGrid grid = scenes::RasterizeGround(scene);
  Rng rng(17);
  std::vector<Rigid3> poses;
  while (static_cast<int>(poses.size()) < count) {
    const int c = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.cols)));
    const int r = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(grid.rows)));
    if (grid.state[grid.Index(c, r)] != static_cast<uint8_t>(scenes::CellState::kFree)) continue;
    const Eigen::Vector2f p = grid.CellCenter(c, r);
    poses.push_back(MakeRigid(WorldFromCameraRotation(rng.Uniform(-M_PI, M_PI), DegToRad(10), 0),
                              Eigen::Vector3d(p.x(), grid.ground_height[grid.Index(c, r)] + 1.65, p.y())));
  }
  return poses;
}

const Fixture& Scene(int64_t which) {
  static const Fixture fixtures[2] = {
      [] {
        Fixture f{
            "park ~50k triangles", scenes::MakeScene("park", 1, {{"density", 3}, {"trees", 110}, {"bushes", 60}}), {}};
        f.poses = Poses(f.scene, 16);
        return f;
      }(),
      [] {
        Fixture f{"mall ~11k triangles", scenes::MakeScene("mall", 1), {}};
        f.poses = Poses(f.scene, 16);
        return f;
      }(),
  };
  return fixtures[which];
}

render::StereoRenderer& Renderer(int64_t which) {
  static std::unique_ptr<render::StereoRenderer> renderers[2];
  if (!renderers[which]) {
    render::RendererOptions options;
    options.refuse_inside_geometry = false;
    renderers[which] = std::make_unique<render::StereoRenderer>(options);
    renderers[which]->SetScene(Scene(which).scene);
  }
  return *renderers[which];
}

void BM_StereoFrame(benchmark::State& state) {
  const Fixture& f = Scene(state.range(0));
  render::StereoRenderer& renderer = Renderer(state.range(0));
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(f.poses[i++ % f.poses.size()]));
  state.counters["stereo_fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["triangles"] = static_cast<double>(renderer.scene_triangles());
  state.SetLabel(f.label);
}

void BM_BareFrame(benchmark::State& state) {
  const Fixture& f = Scene(state.range(0));
  render::StereoRenderer& renderer = Renderer(state.range(0));
  size_t i = 0;
  for (auto _ : state) renderer.RenderBare(f.poses[i++ % f.poses.size()]);
  state.counters["stereo_fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(f.label);
}

// Scene upload: triangles split per face, patterns baked into textures.
void BM_SetScene(benchmark::State& state) {
  const Fixture& f = Scene(state.range(0));
  render::StereoRenderer& renderer = Renderer(state.range(0));
  for (auto _ : state) renderer.SetScene(f.scene);
  state.SetLabel(f.label);
}

BENCHMARK(BM_SetScene)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StereoFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BareFrame)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
