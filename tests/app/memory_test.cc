// Memory stays bounded on large corpora (issue 8): `futureloc train` keeps
// one EgoSpace map and one future per sample and streams everything else, so
// its peak resident memory is the program's own plus a small multiple of the
// model it writes, however many bytes of images the corpus holds.
// docs/performance.md states the peak for the paper preset (55,524 frames).
#include <gtest/gtest.h>

#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {

namespace fs = std::filesystem;
using testing::CommandResult;
using testing::RunFutureloc;

constexpr double kMiB = 1024.0 * 1024.0;

size_t BytesUnder(const fs::path& root) {
  size_t total = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root))
    if (entry.is_regular_file()) total += entry.file_size();
  return total;
}

struct TrainRun {
  size_t corpus_bytes = 0, model_bytes = 0, peak_rss = 0;
  int samples = 0;
};

// A full-mode corpus (pairs, depth, labels) of `duration_s` of walking per
// walker, and the peak memory of training on it.
TrainRun GenerateAndTrain(const fs::path& dir, double duration_s) {
  const fs::path config = dir / "corpus.yaml";
  testing::WriteTextFile(config, fmt::format("scenes: {{office: 1, street: 1}}\nwalkers_per_scene: 2\n"
                                             "duration_s: {}\nwidth: 320\nheight: 240\nnum_disparities: 48\n",
                                             duration_s));
  const CommandResult generated =
      RunFutureloc({"generate", "--config", config.string(), "--mode", "full", "-j", "2", "-o", (dir / "c").string()});
  TrainRun run;
  EXPECT_EQ(generated.exit_code, 0) << generated.err;
  if (generated.exit_code != 0) return run;
  const CommandResult trained =
      RunFutureloc({"train", "--corpus", (dir / "c").string(), "--threads", "1", "-o", (dir / "model.flm").string()});
  EXPECT_EQ(trained.exit_code, 0) << trained.err;
  if (trained.exit_code != 0) return run;
  run.corpus_bytes = BytesUnder(dir / "c");
  run.model_bytes = fs::file_size(dir / "model.flm");
  run.peak_rss = trained.peak_rss_bytes;
  run.samples = nlohmann::json::parse(trained.out).at("samples").get<int>();
  return run;
}

TEST(Memory, TrainingPeakGrowsWithTheSamplesKeptNotWithTheCorpusBytes) {
  const fs::path dir = testing::ScratchDir();
  // The program's own footprint: libraries loaded, nothing read.
  const CommandResult version = RunFutureloc({"version"});
  ASSERT_EQ(version.exit_code, 0);
  const size_t baseline = version.peak_rss_bytes;
  ASSERT_GT(baseline, 0u);

  fs::create_directories(dir / "small");
  fs::create_directories(dir / "large");
  const TrainRun small = GenerateAndTrain(dir / "small", 17.0);
  const TrainRun large = GenerateAndTrain(dir / "large", 45.0);
  ASSERT_GT(large.samples, 4 * small.samples);
  RecordProperty("baseline_mib", std::to_string(baseline / kMiB));
  RecordProperty("small_peak_mib", std::to_string(small.peak_rss / kMiB));
  RecordProperty("large_peak_mib", std::to_string(large.peak_rss / kMiB));
  std::printf(
      "baseline %.1f MiB; %d samples: peak %.1f MiB (corpus %.1f MiB, model %.2f MiB); %d samples: peak "
      "%.1f MiB (corpus %.1f MiB, model %.2f MiB)\n",
      baseline / kMiB, small.samples, small.peak_rss / kMiB, small.corpus_bytes / kMiB, small.model_bytes / kMiB,
      large.samples, large.peak_rss / kMiB, large.corpus_bytes / kMiB, large.model_bytes / kMiB);

  // The bound docs/reliability.md states: the program, 48 MiB of working
  // memory, and four times the model (the training set, the PCA and index
  // being built, and the model's arrays being written).
  for (const TrainRun* run : {&small, &large})
    EXPECT_LE(run->peak_rss, baseline + static_cast<size_t>(48 * kMiB) + 4 * run->model_bytes)
        << run->samples << " samples";
  // What grows with the corpus is bounded by what the model keeps, and is a
  // small fraction of the image bytes, none of which stay in memory.
  const double growth = static_cast<double>(large.peak_rss) - static_cast<double>(small.peak_rss);
  EXPECT_LE(growth, 4.0 * static_cast<double>(large.model_bytes - small.model_bytes) + 16 * kMiB);
  EXPECT_LT(growth, 0.25 * static_cast<double>(large.corpus_bytes - small.corpus_bytes));
}

}  // namespace
}  // namespace futureloc
