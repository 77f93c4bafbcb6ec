// futureloc eval (the paper's experiments on a corpus, and the report), and
// futureloc stress (occluded space discovery against occluder density,
// occluder height and crowd density).
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/log.h"
#include "eval/corpus.h"
#include "eval/corpus_config.h"
#include "eval/evaluation.h"
#include "eval/plot.h"
#include "eval/report.h"
#include "predictor/model.h"

namespace futureloc::app {
namespace {
namespace fs = std::filesystem;

struct EvalFlags {
  std::string corpus, output, sources = "stereo,exact,dp", expected, write_expected;
  double tolerance = 0.05;
  eval::EvaluationOptions options;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    if (end > start) items.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return items;
}

nlohmann::json ReadJsonFile(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(ReadFileBytes(path, size_t{64} << 20), nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(path, "not a JSON object");
  return j;
}

void RunEval(EvalFlags f) {
  f.options.depth_sources = SplitList(f.sources);
  f.options.Check();
  eval::ReadCorpusDirectoryConfig(f.corpus);  // a bad corpus fails here, before any progress line
  LogInfo("evaluating {} (depth sources {})", f.corpus, f.sources);
  const eval::EvaluationResult result = eval::Evaluate(f.corpus, f.options);
  eval::WriteReport(result, f.options, f.corpus, f.output);
  const nlohmann::json metrics = eval::KeyMetrics(result);
  const auto precision = [&](const std::string& method, const char* window) {
    const std::string key = fmt::format("precision/{}/all/{}/k100", method, window);
    return metrics.contains(key) ? metrics[key].get<double>() : std::nan("");
  };
  std::printf("%zu test frames from %zu scenes; precision at k = 100 (0-5 / 5-10 / 10-15 s):\n", result.test_frames,
              result.split.test.size());
  for (const std::string& method : eval::kMethodNames)
    std::printf("  %-20s %.3f / %.3f / %.3f\n", method.c_str(), precision(method, "0-5"), precision(method, "5-10"),
                precision(method, "10-15"));
  if (result.discovery.count("all"))
    std::printf("occluded space: detection rate %.3f at psi >= %.2f m, AP %.3f\n", result.discovery.at("all").detection_rate,
                f.options.psi_threshold, result.discovery.at("all").curve.average_precision);
  std::printf("report: %s (and report.md, metrics.json), %.1f s\n", (fs::path(f.output) / "index.html").c_str(),
              result.seconds.at("total"));
  if (!f.write_expected.empty()) {
    AtomicWriteFile(f.write_expected, eval::ExpectedFromMetrics(metrics, f.tolerance).dump(2) + "\n");
    LogInfo("wrote expected values to {} (tolerance {})", f.write_expected, f.tolerance);
  }
  if (!f.expected.empty()) {
    const std::vector<std::string> problems = eval::CompareMetrics(ReadJsonFile(f.expected), metrics);
    for (const std::string& p : problems) std::fprintf(stderr, "futureloc: regression: %s\n", p.c_str());
    if (!problems.empty())
      throw Error(fmt::format("{} metrics moved beyond their tolerance (listed above; expected values in {})",
                              problems.size(), f.expected));
    std::printf("every metric of %s holds\n", f.expected.c_str());
  }
}

struct StressFlags {
  std::string model, output, families = "office,grocery,street,park";
  uint64_t seed = 7;
  int jobs = 2;
  double duration = 30.0;
  eval::EvaluationOptions options;
};

void RunStress(const StressFlags& f) {
  const predictor::Model model = predictor::Model::Load(f.model);
  struct Sweep {
    const char* key;
    const char* title;
    std::vector<double> values;
  };
  const std::vector<Sweep> sweeps = {{"occluder_density", "occluder density (x the families' clutter)", {0.5, 1, 2, 3}},
                                     {"occluder_height", "occluder height (x obstacles and props)", {0.5, 1, 2}},
                                     {"crowd_density", "crowd density (people per 1000 m^2)", {0, 8, 24}}};
  nlohmann::json scenes = nlohmann::json::object();
  for (const std::string& family : SplitList(f.families)) scenes[family] = 1;
  EnsureDirectory(fs::path(f.output) / "corpora");
  nlohmann::json results = nlohmann::json::object();
  std::string md = "# futureloc stress: occluded space discovery\n\n";
  md += fmt::format("Model {}; scenes of {} (seed {}), one walker of {} s each, feature-only corpora; detection at "
                    "psi >= {} m against exact labels (docs/evaluation.md).\n\n",
                    f.model, f.families, f.seed, f.duration, f.options.psi_threshold);
  std::vector<std::pair<std::string, ImageRgb8>> figures;
  for (const Sweep& sweep : sweeps) {
    eval::LinePlot plot;
    plot.title = fmt::format("Discovery against {}", sweep.title);
    plot.x_label = sweep.key;
    plot.y_label = "detection rate / AP";
    plot.x_min = sweep.values.front();
    plot.x_max = sweep.values.back();
    eval::PlotSeries rate{"detection rate", {}, {}, eval::PlotColour(0)}, ap{"AP", {}, {}, eval::PlotColour(1)},
        found{"found", {}, {}, eval::PlotColour(2)};
    md += fmt::format("## {}\n\n| {} | frames | detection rate | found | AP | occluded cells |\n| --- | ---: | ---: | ---: | ---: | ---: |\n",
                      sweep.title, sweep.key);
    for (double value : sweep.values) {
      nlohmann::json config = {{"seed", f.seed}, {"scenes", scenes}, {"walkers_per_scene", 1}, {"duration_s", f.duration},
                               {"mode", "features"}};
      config[sweep.key] = value;
      const std::string name = fmt::format("{}-{}", sweep.key, value);
      const fs::path config_path = fs::path(f.output) / "corpora" / (name + ".json");
      AtomicWriteFile(config_path, config.dump(2) + "\n");
      const fs::path corpus = fs::path(f.output) / "corpora" / name;
      RunSelf({"-q", "generate", "--preset", "tiny", "--config", config_path.string(), "-j", std::to_string(f.jobs),
               "--resume", "-o", corpus.string()});
      const eval::DiscoveryScores d = eval::EvaluateDiscovery(corpus, model, f.options);
      results[sweep.key].push_back({{"value", value},
                                    {"frames", d.frames},
                                    {"detection_rate", std::isfinite(d.detection_rate) ? nlohmann::json(d.detection_rate) : nlohmann::json(nullptr)},
                                    {"found", d.found},
                                    {"average_precision", d.curve.average_precision},
                                    {"occluded_cells", d.curve.positives}});
      md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {} |\n", value, d.frames, d.detection_rate, d.found,
                        d.curve.average_precision, d.curve.positives);
      std::printf("%-18s %5.2f: detection rate %.3f, found %.3f, AP %.3f (%zu frames)\n", sweep.key, value,
                  d.detection_rate, d.found, d.curve.average_precision, d.frames);
      for (auto* s : {&rate, &ap, &found}) s->x.push_back(value);
      rate.y.push_back(d.detection_rate);
      ap.y.push_back(d.curve.average_precision);
      found.y.push_back(d.found);
    }
    plot.series = {rate, ap, found};
    const std::string figure = fmt::format("stress_{}.png", sweep.key);
    figures.emplace_back(figure, eval::DrawLinePlot(plot));
    md += fmt::format("\n![{}]({})\n\n", plot.title, figure);
  }
  for (const auto& [name, image] : figures) AtomicWriteFile(fs::path(f.output) / name, EncodePng(image, 6));
  AtomicWriteFile(fs::path(f.output) / "stress.json", results.dump(2) + "\n");
  AtomicWriteFile(fs::path(f.output) / "stress.md", md);
  std::printf("stress report: %s\n", (fs::path(f.output) / "stress.md").c_str());
}

}  // namespace

void RegisterEvalCommands(CLI::App& app, Action& action) {
  auto f = std::make_shared<EvalFlags>();
  CLI::App* cmd = app.add_subcommand("eval", "the paper's experiments on a corpus: split by scene, train, test, report");
  cmd->add_option("--corpus", f->corpus, "corpus directory (indexed: manifest.jsonl)")->required();
  cmd->add_option("-o,--output", f->output, "report directory (index.html, report.md, metrics.json, figures/)")->required();
  cmd->add_option("--test-fraction", f->options.test_fraction, "share of each environment's scenes held out for testing")
      ->capture_default_str();
  cmd->add_option("--split-seed", f->options.split_seed, "seed of the scene split")->check(kSeed)->capture_default_str();
  cmd->add_option("--depth-sources", f->sources, "depth sources, the first for the main tables: stereo, exact, dp")
      ->capture_default_str();
  cmd->add_option("-k", f->options.k_max, "largest k")->capture_default_str();
  cmd->add_option("--psi-threshold", f->options.psi_threshold, "detection threshold of psi, metres")->capture_default_str();
  cmd->add_option("--panels", f->options.panels, "qualitative sample frames")->capture_default_str();
  cmd->add_option("--threads", f->options.threads, "worker threads")->capture_default_str();
  cmd->add_option("--expected", f->expected, "compare key metrics with expected values (CI regression); exit 1 on a drop");
  cmd->add_option("--write-expected", f->write_expected, "write this run's key metrics as expected values");
  cmd->add_option("--tolerance", f->tolerance, "with --write-expected: the tolerance of every metric")->capture_default_str();
  cmd->callback([f, &action] { action = [f] { RunEval(*f); }; });

  auto s = std::make_shared<StressFlags>();
  CLI::App* stress = app.add_subcommand(
      "stress", "occluded space discovery against occluder density and height and crowd density, on procedural scenes");
  stress->add_option("--model", s->model, "model file (futureloc train)")->required();
  stress->add_option("-o,--output", s->output, "output directory (stress.md, stress.json, plots, corpora/)")->required();
  stress->add_option("--families", s->families, "scene families, comma-separated")->capture_default_str();
  stress->add_option("--seed", s->seed, "scene and walker seed of the sweeps")->check(kSeed)->capture_default_str();
  stress->add_option("--duration", s->duration, "seconds of walking per scene")->capture_default_str();
  stress->add_option("-j,--jobs", s->jobs, "worker processes for generation")->capture_default_str();
  stress->add_option("--psi-threshold", s->options.psi_threshold, "detection threshold of psi, metres")->capture_default_str();
  stress->callback([s, &action] { action = [s] { RunStress(*s); }; });
}

}  // namespace futureloc::app
