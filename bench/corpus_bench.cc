// What a corpus frame's crowd annotations (`people`, corpus/crowd_annotations.h)
// cost per frame: positions, velocities and futures of every crowd member in
// three frames, the pixels of each in the label image, and the box of each
// one seen (issue 18). A street of 50 m with range(0) people; the label image
// marks every one of them as seen, the case that costs most (each box
// projects the person mesh).
#include <benchmark/benchmark.h>

#include "corpus/crowd_annotations.h"
#include "predictor/ego_frame.h"
#include "scenes/families.h"
#include "sim/collision_world.h"
#include "sim/episode.h"
#include "sim/walkable_map.h"

namespace {

using namespace futureloc;

void BM_CrowdAnnotations(benchmark::State& state) {
  const scenes::Scene scene = scenes::MakeScene("street", 1, {{"length", 50.0}});
  const sim::CollisionWorld world(scene);
  const sim::WalkableMap map(scene, world);
  sim::EpisodeOptions options;
  options.seed = 3;
  options.duration_s = 20.0;
  options.crowd = static_cast<int>(state.range(0));
  const sim::Episode episode = sim::SimulateEpisode(scene, world, map, options);
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);
  // Every person seen: a block of each one's pixels.
  LabelImage labels(640, 480, 1, 0u);
  for (size_t p = 0; p < episode.crowd.size(); ++p)
    for (int v = 0; v < 20; ++v)
      for (int u = 0; u < 10; ++u)
        labels.at(static_cast<int>(10 * (p % 60) + u), static_cast<int>(20 * (p / 60) + v)) =
            scenes::EncodeLabel(scenes::PartLabel::kAgent, episode.crowd[p].instance_id);
  predictor::GroundPlaneModel plane;
  plane.normal_camera = Eigen::Vector3d(0.0, -1.0, 0.0);
  plane.eye_height = 1.6;
  const predictor::EgoFrame frame = predictor::EgoFrame::FromGroundPlane(plane);
  size_t step = 0, people = 0;
  for (auto _ : state) {
    const auto annotations =
        corpus::CrowdAnnotations(episode, step, episode.world_from_camera[step], frame, camera, labels);
    people = annotations.size();
    benchmark::DoNotOptimize(annotations);
    step = (step + 15) % (episode.frame_count() - 1);
  }
  state.counters["people"] = static_cast<double>(people);
}

BENCHMARK(BM_CrowdAnnotations)->Arg(5)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
