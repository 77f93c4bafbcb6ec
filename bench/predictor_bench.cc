// The predictor's stages at 640x480 with a model of 100,000 training samples
// (targets on one core: whole predict from depth under 10 ms; retrieval at
// least 10x faster than brute force at recall >= 0.99; the DP matcher within
// 2x SGBM's time). Retrieval is measured against brute force and two
// library indexes (hnswlib's HNSW graph, nanoflann's kd-tree) in one run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <thread>

#include <hnswlib/hnswlib.h>
#include <nanoflann.hpp>

#include "core/log.h"
#include "core/random.h"
#include "predictor/predictor.h"
#include "predictor/stereo.h"
#include "tests/test_utility/training_sets.h"

namespace {

using namespace futureloc;
using namespace futureloc::predictor;

constexpr int kTrainingSamples = 100000;
const PinholeCamera kCamera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);

// A training sample from a random box world: the EgoSpace map by exact ray
// casting (ego = world for these frames), which costs microseconds where
// rendering a depth image would cost a millisecond.
TrainingSample ExactSample(uint64_t seed) {
  const testing::SyntheticFrame frame = testing::RandomFrame(seed, kCamera, TrajectoryOptions());
  const EgoSpaceMap map = ComputeEgoSpaceExact(
      [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& target) { return frame.world.FirstHitHeight(eye, target); },
      kCamera, frame.true_frame);
  TrainingSample sample;
  sample.egospace = map.values();
  sample.trajectory = frame.future_ego;
  sample.pitch = frame.true_frame.pitch;
  sample.id = seed;
  return sample;
}

const Model& BigModel() {
  static const Model model = [] {
    const auto start = std::chrono::steady_clock::now();
    std::vector<TrainingSample> samples(kTrainingSamples);
    std::vector<std::thread> threads;
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned t = 0; t < n; ++t)
      threads.emplace_back([&, t] {
        for (size_t i = t; i < samples.size(); i += n) samples[i] = ExactSample(i);
      });
    for (auto& thread : threads) thread.join();
    SetLogLevel(LogLevel::kWarning);
    Model m = Model::Train(samples, ModelOptions());
    std::fprintf(stderr, "model: %zu samples (bins %zu/%zu/%zu), K = %d, built in %.1f s\n", m.size(), m.bins()[0].size(),
                 m.bins()[1].size(), m.bins()[2].size(), m.basis().components(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return m;
  }();
  return model;
}

struct TestFrame {
  testing::SyntheticFrame frame;
  DepthImage depth;
  ImageRgb8 left, right;
};

const std::vector<TestFrame>& TestFrames() {
  static const std::vector<TestFrame> frames = [] {
    std::vector<TestFrame> out;
    for (uint64_t s = 0; s < 8; ++s) {
      TestFrame t;
      t.frame = testing::RandomFrame(1000000 + s, kCamera, TrajectoryOptions());
      t.depth = t.frame.world.RenderDepth(kCamera, t.frame.world_from_camera);
      Rigid3 right = t.frame.world_from_camera;
      right.translation() += t.frame.world_from_camera.linear() * Eigen::Vector3d(0.1, 0, 0);
      t.left = t.frame.world.RenderTexture(kCamera, t.frame.world_from_camera);
      t.right = t.frame.world.RenderTexture(kCamera, right);
      out.push_back(std::move(t));
    }
    return out;
  }();
  return frames;
}

// Held-out maps of the largest bin, for retrieval.
struct Queries {
  int bin = 0;
  FeatureMatrix maps;
};

const Queries& RetrievalQueries() {
  static const Queries queries = [] {
    const Model& model = BigModel();
    Queries q;
    for (int b = 0; b < 3; ++b)
      if (model.bins()[static_cast<size_t>(b)].size() > model.bins()[static_cast<size_t>(q.bin)].size()) q.bin = b;
    std::vector<std::vector<float>> maps;
    for (uint64_t s = 2000000; maps.size() < 200; ++s) {
      const TrainingSample sample = ExactSample(s);
      if (model.options().pitch_bins.BinOf(sample.pitch) == q.bin) maps.push_back(sample.egospace);
    }
    q.maps.resize(static_cast<Eigen::Index>(maps.size()), model.options().egospace.Cells());
    for (size_t i = 0; i < maps.size(); ++i) std::copy(maps[i].begin(), maps[i].end(), q.maps.row(static_cast<Eigen::Index>(i)).data());
    return q;
  }();
  return queries;
}

// ---- stages ----------------------------------------------------------------

void BM_GroundPlane(benchmark::State& state) {
  const auto& frames = TestFrames();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(FitGroundPlane(frames[i++ % frames.size()].depth, kCamera));
}
BENCHMARK(BM_GroundPlane)->Unit(benchmark::kMillisecond);

void BM_EgoSpaceMap(benchmark::State& state) {
  const auto& frames = TestFrames();
  size_t i = 0;
  for (auto _ : state) {
    const TestFrame& t = frames[i++ % frames.size()];
    benchmark::DoNotOptimize(ComputeEgoSpace(t.depth, kCamera, t.frame.true_frame));
  }
}
BENCHMARK(BM_EgoSpaceMap)->Unit(benchmark::kMicrosecond);

// Exact retrieval (lower-bound pruning) and brute force, k = 100, in the
// largest pitch bin.
void BM_Retrieval(benchmark::State& state) {
  const Model& model = BigModel();
  const Queries& q = RetrievalQueries();
  const KnnIndex& index = model.bins()[static_cast<size_t>(q.bin)].index;
  const bool brute = state.range(0) == 1;
  size_t i = 0, exact = 0, fine = 0, searches = 0;
  for (auto _ : state) {
    const float* query = q.maps.row(static_cast<Eigen::Index>(i++ % q.maps.rows())).data();
    if (brute) {
      benchmark::DoNotOptimize(index.SearchBruteForce(query, 100));
    } else {
      SearchStats stats;
      benchmark::DoNotOptimize(index.Search(query, 100, &stats));
      exact += stats.exact_distances;
      fine += stats.fine_bounds;
    }
    ++searches;
  }
  state.counters["bin_size"] = static_cast<double>(index.size());
  if (!brute) {
    state.counters["exact_distances"] = static_cast<double>(exact) / static_cast<double>(searches);
    state.counters["fine_bounds"] = static_cast<double>(fine) / static_cast<double>(searches);
  }
  state.counters["recall"] = 1.0;  // exact by construction; tests/predictor/retrieval checks it against brute force
  state.SetLabel(brute ? "brute force" : "exact, lower-bound pruned");
}
BENCHMARK(BM_Retrieval)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Brute force as one matrix-vector product through Eigen (the batched form):
// ||x||^2 - 2 x.q over the bin, then a partial sort.
void BM_RetrievalEigenMatVec(benchmark::State& state) {
  const Model& model = BigModel();
  const Queries& q = RetrievalQueries();
  const FeatureMatrix& features = model.bins()[static_cast<size_t>(q.bin)].index.features();
  const Eigen::VectorXf norms = features.rowwise().squaredNorm();
  size_t i = 0;
  std::vector<std::pair<float, uint32_t>> scored(static_cast<size_t>(features.rows()));
  for (auto _ : state) {
    const Eigen::Map<const Eigen::VectorXf> query(q.maps.row(static_cast<Eigen::Index>(i++ % q.maps.rows())).data(), features.cols());
    const Eigen::VectorXf d = norms - 2.0f * (features * query);
    for (size_t r = 0; r < scored.size(); ++r) scored[r] = {d(static_cast<Eigen::Index>(r)), static_cast<uint32_t>(r)};
    std::partial_sort(scored.begin(), scored.begin() + 100, scored.end());
    benchmark::DoNotOptimize(scored.data());
  }
  state.SetLabel("brute force, one Eigen mat-vec");
}
BENCHMARK(BM_RetrievalEigenMatVec)->Unit(benchmark::kMicrosecond);

// hnswlib (approximate): recall@100 against the exact answer at several ef.
void BM_RetrievalHnsw(benchmark::State& state) {
  const Model& model = BigModel();
  const Queries& q = RetrievalQueries();
  const KnnIndex& index = model.bins()[static_cast<size_t>(q.bin)].index;
  static std::unique_ptr<hnswlib::L2Space> space;
  static std::unique_ptr<hnswlib::HierarchicalNSW<float>> graph;
  static double build_s = 0.0;
  if (!graph) {
    const auto start = std::chrono::steady_clock::now();
    space = std::make_unique<hnswlib::L2Space>(static_cast<size_t>(index.dimensions()));
    graph = std::make_unique<hnswlib::HierarchicalNSW<float>>(space.get(), index.size(), 16, 200, 42);
    for (size_t r = 0; r < index.size(); ++r) graph->addPoint(index.features().row(static_cast<Eigen::Index>(r)).data(), r);
    build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  graph->setEf(static_cast<size_t>(state.range(0)));
  size_t i = 0, found = 0, wanted = 0;
  for (auto _ : state) {
    const float* query = q.maps.row(static_cast<Eigen::Index>(i % q.maps.rows())).data();
    auto result = graph->searchKnn(query, 100);
    state.PauseTiming();
    if (i < static_cast<size_t>(q.maps.rows())) {
      std::vector<uint32_t> approximate;
      while (!result.empty()) {
        approximate.push_back(static_cast<uint32_t>(result.top().second));
        result.pop();
      }
      for (const Neighbour& n : index.Search(query, 100)) {
        ++wanted;
        found += std::count(approximate.begin(), approximate.end(), n.index);
      }
    }
    ++i;
    state.ResumeTiming();
  }
  state.counters["recall"] = wanted ? static_cast<double>(found) / static_cast<double>(wanted) : 0.0;
  state.counters["build_s"] = build_s;
  state.SetLabel("hnswlib M=16 efC=200, ef=" + std::to_string(state.range(0)));
}
BENCHMARK(BM_RetrievalHnsw)->Arg(100)->Arg(200)->Arg(400)->Unit(benchmark::kMicrosecond);

// nanoflann's kd-tree (exact) on the full 1024 dimensions.
struct MatrixAdaptor {
  const FeatureMatrix& m;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(m.rows()); }
  float kdtree_get_pt(size_t row, size_t dim) const { return m(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(dim)); }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

void BM_RetrievalKdTree(benchmark::State& state) {
  const Model& model = BigModel();
  const Queries& q = RetrievalQueries();
  const FeatureMatrix& features = model.bins()[static_cast<size_t>(q.bin)].index.features();
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, MatrixAdaptor>, MatrixAdaptor, -1>;
  static std::unique_ptr<MatrixAdaptor> adaptor;
  static std::unique_ptr<Tree> tree;
  if (!tree) {
    adaptor = std::make_unique<MatrixAdaptor>(MatrixAdaptor{features});
    tree = std::make_unique<Tree>(static_cast<int>(features.cols()), *adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(20));
    tree->buildIndex();
  }
  std::vector<uint32_t> indices(100);
  std::vector<float> distances(100);
  size_t i = 0;
  for (auto _ : state) {
    const float* query = q.maps.row(static_cast<Eigen::Index>(i++ % q.maps.rows())).data();
    tree->knnSearch(query, 100, indices.data(), distances.data());
    benchmark::DoNotOptimize(indices.data());
  }
  state.SetLabel("nanoflann kd-tree, exact");
}
BENCHMARK(BM_RetrievalKdTree)->Unit(benchmark::kMillisecond);

// The rest of the pipeline on a test frame, with its own map.
struct Stage {
  EgoSpaceMap map;
  std::vector<Neighbour> neighbours;
  const ModelBin* bin = nullptr;
};

Stage PrepareStage(size_t frame_index) {
  const Model& model = BigModel();
  const TestFrame& t = TestFrames()[frame_index % TestFrames().size()];
  Stage s;
  s.map = ComputeEgoSpace(t.depth, kCamera, t.frame.true_frame);
  s.bin = &model.bins()[static_cast<size_t>(model.options().pitch_bins.BinOf(t.frame.true_frame.pitch))];
  s.neighbours = s.bin->index.Search(s.map.values().data(), 100);
  return s;
}

void BM_Optimisation100(benchmark::State& state) {
  const Model& model = BigModel();
  std::vector<Stage> stages;
  for (size_t f = 0; f < TestFrames().size(); ++f) stages.push_back(PrepareStage(f));
  size_t i = 0, evaluations = 0, runs = 0, positive = 0, zeroed = 0;
  double initial = 0.0, final = 0.0;
  for (auto _ : state) {
    const Stage& s = stages[i++ % stages.size()];
    for (const Neighbour& n : s.neighbours) {
      const Eigen::VectorXd beta = s.bin->betas.row(n.index).cast<double>().transpose();
      const OptimizationResult r = OptimizeTrajectory(s.map, model.basis(), beta, s.bin->reference_costs.row(n.index).data(),
                                                      model.beta_lower(), model.beta_upper());
      evaluations += static_cast<size_t>(r.cost_evaluations);
      if (r.initial_cost > 0.0) {
        ++positive;
        initial += r.initial_cost;
        final += r.final_cost;
        zeroed += r.final_cost == 0.0;
      }
      benchmark::DoNotOptimize(r.final_cost);
    }
    ++runs;
  }
  state.counters["evaluations_per_trajectory"] = static_cast<double>(evaluations) / (100.0 * static_cast<double>(runs));
  state.counters["start_cost_positive"] = static_cast<double>(positive) / (100.0 * static_cast<double>(runs));
  state.counters["cost_kept"] = initial > 0.0 ? final / initial : 0.0;  // total final cost over total initial cost
  state.counters["reached_zero"] = positive ? static_cast<double>(zeroed) / static_cast<double>(positive) : 0.0;
}
BENCHMARK(BM_Optimisation100)->Unit(benchmark::kMillisecond);

void BM_Discovery(benchmark::State& state) {
  const Model& model = BigModel();
  const Stage s = PrepareStage(0);
  std::vector<std::vector<Eigen::Vector2d>> paths;
  for (const Neighbour& n : s.neighbours)
    paths.push_back(TrajectoryPoints(model.basis(), s.bin->betas.row(n.index).cast<double>().transpose()));
  for (auto _ : state) benchmark::DoNotOptimize(DiscoverOccludedSpace(s.map, paths));
}
BENCHMARK(BM_Discovery)->Unit(benchmark::kMillisecond);

void BM_PredictFromDepth(benchmark::State& state) {
  const Model& model = BigModel();
  const auto& frames = TestFrames();
  size_t i = 0;
  StageTimes sum;
  size_t runs = 0;
  for (auto _ : state) {
    const Prediction p = PredictFromDepth(model, frames[i++ % frames.size()].depth, kCamera);
    sum.ground_plane_ms += p.times.ground_plane_ms;
    sum.egospace_ms += p.times.egospace_ms;
    sum.retrieval_ms += p.times.retrieval_ms;
    sum.optimisation_ms += p.times.optimisation_ms;
    sum.discovery_ms += p.times.discovery_ms;
    ++runs;
  }
  const double n = static_cast<double>(runs);
  state.counters["ground_ms"] = sum.ground_plane_ms / n;
  state.counters["egospace_ms"] = sum.egospace_ms / n;
  state.counters["retrieval_ms"] = sum.retrieval_ms / n;
  state.counters["optimise_ms"] = sum.optimisation_ms / n;
  state.counters["psi_ms"] = sum.discovery_ms / n;
  state.SetLabel("k = 100, 640x480, 100k-sample model");
}
BENCHMARK(BM_PredictFromDepth)->Unit(benchmark::kMillisecond);

// Loading the 100k-sample model file (written once to the temporary directory).
void BM_ModelLoad(benchmark::State& state) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "futureloc_bench_model.flm";
  BigModel().Save(path);
  for (auto _ : state) benchmark::DoNotOptimize(Model::Load(path));
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Stereo(benchmark::State& state) {
  const auto& frames = TestFrames();
  StereoOptions options;
  options.matcher = state.range(0) == 0 ? StereoMatcher::kSgbm : StereoMatcher::kDp;
  size_t i = 0;
  for (auto _ : state) {
    const TestFrame& t = frames[i++ % frames.size()];
    benchmark::DoNotOptimize(ComputeDisparity(t.left, t.right, options));
  }
  state.SetLabel(std::string(StereoMatcherName(options.matcher)) + ", 640x480, 96 disparities");
}
BENCHMARK(BM_Stereo)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
