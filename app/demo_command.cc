// futureloc demo: the main job on a built-in default.
//
// A scene of every family with its overhead map; the demo corpus (every
// family, a minute of walking each); a model trained on it; and predictions,
// with pictures, on frames of scenes the model never saw. Every step is
// resumable, so rerunning the demo redoes only what is missing.
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/log.h"
#include "scenes/families.h"
#include "scenes/ground_grid.h"
#include "scenes/overhead_map.h"
#include "scenes/scene_io.h"

namespace futureloc::app {
namespace {

struct DemoFlags {
  std::string output = "futureloc-demo";
  uint64_t seed = 1;
  int jobs = 2;
};

// The frames of a corpus's index to predict on: the middle frame of each unit.
std::vector<nlohmann::json> MiddleFrames(const std::filesystem::path& corpus) {
  std::map<std::string, std::vector<nlohmann::json>> by_unit;
  const std::string text = ReadFileBytes(corpus / "manifest.jsonl", size_t{1} << 30);
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    const nlohmann::json record = nlohmann::json::parse(text.substr(start, end - start));
    by_unit[record["unit"].get<std::string>()].push_back(record);
    start = end == std::string::npos ? text.size() : end + 1;
  }
  std::vector<nlohmann::json> frames;
  for (const auto& [unit, records] : by_unit) frames.push_back(records[records.size() / 2]);
  return frames;
}

void RunDemo(const DemoFlags& flags) {
  namespace fs = std::filesystem;
  using namespace futureloc::scenes;
  const fs::path out(flags.output);
  EnsureDirectory(out / "scenes");
  std::printf("%-10s %-8s %10s %12s  %s\n", "family", "env", "triangles", "walkable_m2", "files");
  for (const FamilyInfo& family : Families()) {
    const auto start = std::chrono::steady_clock::now();
    const Scene scene = MakeScene(family.name, flags.seed);
    const fs::path glb = out / "scenes" / (family.name + ".glb");
    const fs::path png = out / "scenes" / (family.name + "_map.png");
    SaveScene(scene, glb);
    const GroundGrid grid = RasterizeGround(scene);
    WritePng(png, RenderOverheadMap(scene, grid));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    LogInfo("{}: {} triangles in {:.2f} s", family.name, scene.TriangleCount(), seconds);
    std::printf("%-10s %-8s %10zu %12.0f  %s %s\n", family.name.c_str(),
                std::string(EnvironmentName(family.environment)).c_str(), scene.TriangleCount(), grid.FreeArea(),
                glb.string().c_str(), png.string().c_str());
  }

  // The corpus, the model, and predictions on unseen scenes.
  const std::string jobs = std::to_string(flags.jobs);
  const fs::path corpus = out / "corpus", test_corpus = out / "test-corpus", model = out / "model.flm";
  LogInfo("generating the demo corpus in {}", corpus.string());
  RunSelf({"generate", "--preset", "demo", "--seed", std::to_string(flags.seed), "-j", jobs, "--resume", "-o",
           corpus.string()});
  RunSelf({"train", "--corpus", corpus.string(), "-o", model.string()});
  LogInfo("generating unseen test scenes in {}", test_corpus.string());
  RunSelf({"generate", "--preset", "tiny", "--seed", std::to_string(flags.seed + 1000), "-j", jobs, "--resume", "-o",
           test_corpus.string()});
  for (const nlohmann::json& frame : MiddleFrames(test_corpus)) {
    const fs::path record = test_corpus / "episodes" / frame["unit"].get<std::string>() /
                            fmt::format("{:06d}.json", frame["number"].get<int>());
    const fs::path prediction = out / "predictions" / fmt::format("{}-{:06d}", frame["unit"].get<std::string>(),
                                                                  frame["number"].get<int>());
    RunSelf({"predict", "--model", model.string(), "--left", (test_corpus / frame["left"].get<std::string>()).string(),
             "--right", (test_corpus / frame["right"].get<std::string>()).string(), "--intrinsics", record.string(),
             "--baseline", fmt::format("{}", frame["baseline_m"].get<double>()), "--truth", record.string(), "-o",
             prediction.string()});
    std::printf("prediction on an unseen %s frame: %s\n", frame["scene"]["family"].get<std::string>().c_str(),
                prediction.string().c_str());
  }
  std::printf("demo output is in %s: scenes/, corpus/, model.flm, test-corpus/, predictions/\n", out.string().c_str());
}

}  // namespace

void RegisterDemoCommand(CLI::App& app, Action& action) {
  auto flags = std::make_shared<DemoFlags>();
  CLI::App* demo = app.add_subcommand(
      "demo", "run the main job on the built-in default: scenes, the demo corpus, a model, predictions on unseen scenes");
  demo->add_option("-o,--output", flags->output, "output directory")->capture_default_str();
  demo->add_option("--seed", flags->seed, "scene and corpus seed")->check(kSeed)->capture_default_str();
  demo->add_option("-j,--jobs", flags->jobs, "worker processes for generation")->capture_default_str();
  demo->callback([flags, &action] { action = [flags] { RunDemo(*flags); }; });
}

}  // namespace futureloc::app
