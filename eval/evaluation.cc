#include "eval/evaluation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/resources.h"
#include "core/stopwatch.h"
#include "corpus/layout.h"
#include "eval/methods/methods.h"
#include "predictor/predictor.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

// Test frames predicted at once: their outputs are held until they are
// scored in frame order, so memory stays bounded on large corpora.
constexpr size_t kPredictionBatch = 256;

// The main depth source's optimised prediction gives psi (discovery, panels).
const char* const kDiscoveryMethod = "egospace_optimized";

// A wearer below this speed (m/s) at the frame is standing, not walking.
constexpr double kMovingSpeed = 0.2;

// The timing-keeping variant's candidate weights (0: the paper's cost), and
// the weight used when a split has no validation scenes.
const std::vector<double> kProximityWeights = {0.0, 0.05, 0.1, 0.2, 0.5, 1.0};
constexpr double kDefaultProximityWeight = 0.2;

// The NMS row's candidate radii in metres (0: EgoSpace w/ opt.'s own order),
// chosen by the mean validation precision over k = 1..kNmsLargestK; and the
// radius used without validation scenes: epsilon, since two predictions
// closer than epsilon largely match the same futures, so the second slot is
// better spent elsewhere.
const std::vector<double> kNmsRadii = {0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0};
constexpr int kNmsLargestK = 5;
constexpr double kDefaultNmsRadius = 1.5;

// The frames of a split's sides that have the whole horizon: training
// (train and validation scenes) and test.
void FramesOfSplit(const std::vector<EvalFrame>& frames, const SceneSplit& split, int points, EvalContext& context,
                   size_t* short_future) {
  const std::vector<std::string> training = split.TrainingScenes();
  const std::set<std::string> train_scenes(training.begin(), training.end());
  const std::set<std::string> test_scenes(split.test.begin(), split.test.end());
  for (const EvalFrame& f : frames) {
    if (static_cast<int>(f.truth.size()) < points) {
      if (short_future) ++*short_future;
      continue;
    }
    if (test_scenes.count(f.scene)) context.test.push_back(&f);
    else if (train_scenes.count(f.scene)) context.train.push_back(&f);
  }
}

std::vector<SceneSplit> MakeSplits(const std::vector<EvalFrame>& frames, const EvaluationOptions& options,
                                   const fs::path& corpus) {
  std::map<std::string, bool> scenes;
  for (const EvalFrame& f : frames) scenes[f.scene] = f.indoor;
  std::vector<SceneSplit> splits;
  if (!options.split_file.empty()) splits = ReadSplitFile(options.split_file, scenes);
  else if (options.folds > 1) splits = FoldSplits(scenes, options.folds, options.split_seed, options.validation_fraction);
  else splits = {SplitScenes(scenes, options.test_fraction, options.split_seed, options.validation_fraction)};
  if (splits.empty() || splits.front().test.empty() || splits.front().TrainingScenes().empty())
    throw InputError(corpus.string(), "needs at least two scenes of one environment to split into training and testing");
  for (SceneSplit& split : splits) AssignUnits(frames, split);
  return splits;
}

// Sets of plausible futures are scored on test frames only: the others' go
// (about 10 kB a frame; most of a large corpus's frames train).
void KeepFutureSetsOfTestFrames(const std::vector<SceneSplit>& folds, std::vector<EvalFrame>& frames) {
  std::set<std::string> tested;
  for (const SceneSplit& split : folds) tested.insert(split.test.begin(), split.test.end());
  for (EvalFrame& f : frames)
    if (!tested.count(f.scene)) f.record.plausible_futures.reset();
}

std::vector<std::string> UsableSources(const EvaluationOptions& options, const corpus::CorpusConfig& config,
                                       bool images, EvaluationResult& result) {
  std::vector<std::string> sources;
  for (const std::string& s : options.depth_sources) {
    if (s == "dp" && !images) {
      result.notes["dp"] = "the corpus is feature-only: no stereo pairs to run the DP matcher on";
      continue;
    }
    if (s == "stereo" && config.matcher != "sgbm") result.notes["stereo"] = "the corpus's stereo depth is from " + config.matcher;
    sources.push_back(s);
  }
  if (sources.empty()) throw UsageError("no usable depth source for this corpus");
  return sources;
}

// Every frame's view through every source, once for all folds.
std::map<std::string, std::vector<View>> ComputeViews(const fs::path& corpus, const std::vector<EvalFrame>& frames,
                                                      const std::vector<std::string>& sources,
                                                      const corpus::CorpusConfig& config, int threads) {
  std::map<std::string, std::vector<View>> views;
  for (const std::string& s : sources) {
    std::vector<View>& of = views[s];
    of.resize(frames.size());
    // Disparity errors for the depth sources that estimate depth, on a full corpus.
    const bool compare = config.mode == corpus::CorpusMode::kFull && s != "exact";
    ParallelFor(frames.size(), threads, [&](size_t i) { of[i] = ViewOf(corpus, frames[i], s, config, false, compare); });
  }
  return views;
}

void PointViews(EvalContext& c, const std::vector<EvalFrame>& frames, const std::map<std::string, std::vector<View>>& views) {
  const auto index_of = [&](const EvalFrame* f) { return static_cast<size_t>(f - frames.data()); };
  for (const auto& [s, of] : views) {
    for (const EvalFrame* f : c.train) c.train_views[s].push_back(&of[index_of(f)]);
    for (const EvalFrame* f : c.test) c.test_views[s].push_back(&of[index_of(f)]);
  }
}

// The speed going straight walks at: the median, over the training frames of
// the category whose wearer is moving, of the future's path length over the
// horizon.
double MedianMovingSpeed(const std::vector<const EvalFrame*>& train, const std::string& category, const EvalContext& c,
                         double horizon_s) {
  std::vector<double> speeds;
  for (const EvalFrame* f : train) {
    if (c.CategoryOf(f->indoor) != category) continue;
    if (f->record.wearer && (f->record.wearer->paused || f->record.wearer->speed_mps < kMovingSpeed)) continue;
    double length = f->truth.empty() ? 0.0 : f->truth.front().norm();
    for (size_t i = 1; i < f->truth.size(); ++i) length += (f->truth[i] - f->truth[i - 1]).norm();
    speeds.push_back(length / horizon_s);
  }
  if (speeds.empty()) return 0.0;
  std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
  double median = speeds[speeds.size() / 2];
  if (speeds.size() % 2 == 0) {
    const double below = *std::max_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2));
    median = 0.5 * (median + below);
  }
  return median;
}

// Per depth source one model per environment, trained on that source's maps
// of that environment's training frames in that source's ego frames, as a
// model trained on real data would be; and the mixed model (both).
void TrainModels(EvalContext& c, int points, bool mixed_ablation) {
  std::vector<std::string> categories;
  if (c.mixed_model) categories = {"mixed"};
  else categories = mixed_ablation ? std::vector<std::string>{"indoor", "outdoor", "mixed"} : std::vector<std::string>{"indoor", "outdoor"};
  for (const std::string& s : c.sources)
    for (const std::string& category : categories) {
      if (category == "mixed" && s != c.main_source && !c.mixed_model) continue;  // the ablation row runs on the main source
      std::vector<predictor::TrainingSample> samples;
      for (size_t i = 0; i < c.train.size(); ++i) {
        const View& v = c.TrainView(s, i);
        if (!v.ok || (category != "mixed" && c.CategoryOf(c.train[i]->indoor) != category)) continue;
        predictor::TrainingSample sample;
        sample.egospace = v.map.values();
        sample.trajectory = predictor::ToStacked(
            predictor::FutureInEgoFrame(c.train[i]->record.future_world, c.train[i]->record.world_from_camera, v.frame, points));
        sample.pitch = v.frame.pitch;
        sample.id = i;  // the training frame's position
        samples.push_back(std::move(sample));
      }
      if (samples.empty()) continue;  // an environment without training frames is not tested either
      predictor::ModelOptions model_options;
      model_options.egospace = c.egospace_grid;
      c.models.emplace(EvalContext::ModelKey(s, category), predictor::Model::Train(samples, model_options));
    }
  const double horizon_s = predictor::TrajectoryOptions().horizon_s;
  for (const std::string category : {"indoor", "outdoor", "mixed"}) c.straight_speed[category] = MedianMovingSpeed(c.train, category, c, horizon_s);
}

// What one test frame gets from every method (and source).
struct TestOutcome {
  std::map<std::string, MethodOutput> methods;                          // main source
  std::map<std::string, std::map<std::string, MethodOutput>> ablation;  // source -> method
  std::unique_ptr<predictor::Prediction> discovery_prediction;          // main source
  // A frame with a set of plausible futures: each method's coverage of it
  // (main source), and the set's own sums.
  std::map<std::string, CoverageCurves> coverage;
  FutureSetTally future_set;
};

TestOutcome PredictFrame(const EvalContext& c, const std::vector<const Method*>& methods, size_t i) {
  TestOutcome out;
  for (const Method* method : methods) {
    // A derived method follows from its base method's answer (below) when that was predicted.
    if (!method->DerivedFrom().empty() && std::any_of(methods.begin(), methods.end(), [&](const Method* m) {
          return m->name() == method->DerivedFrom();
        }))
      continue;
    const std::vector<std::string> sources = method->PerDepthSource() ? c.sources : std::vector<std::string>{c.main_source};
    for (const std::string& s : sources) {
      const bool main = s == c.main_source;
      MethodResult r = method->Predict(c, i, s, main && method->name() == kDiscoveryMethod);
      if (r.prediction) out.discovery_prediction = std::move(r.prediction);
      if (method->PerDepthSource()) out.ablation[s][method->name()] = r.output;
      if (main) out.methods[method->name()] = std::move(r.output);
    }
  }
  for (const Method* method : methods)
    if (!method->DerivedFrom().empty() && !out.methods.count(method->name()))
      out.methods[method->name()] = method->Derive(c, out.methods.at(method->DerivedFrom()));
  return out;
}

// A frame's set of plausible futures as sums for its walk: its ambiguity
// and, per window and k, the best precision any method could have against it.
FutureSetTally TallyFutureSet(const PlausibleFutureSet& set, const EvaluationOptions& options, double rate_hz) {
  const std::vector<TimeWindow> windows = PaperWindows();
  FutureSetTally t;
  for (auto& row : t.best_possible) row.assign(BestPossibleKs().size(), 0.0);
  t.frames = 1.0;
  t.multi_class = set.ClassCount() >= 2 ? 1.0 : 0.0;
  t.futures = static_cast<double>(set.futures.size());
  t.classes = set.ClassCount();
  for (int w = 0; w < 3; ++w)
    for (size_t j = 0; j < BestPossibleKs().size(); ++j) {
      bool exact = true;
      t.best_possible[w][j] = BestPossiblePrecision(set, static_cast<size_t>(BestPossibleKs()[j]), windows[w], rate_hz,
                                                    options.epsilon_m, &exact);
      if (!exact) t.greedy = 1.0;
    }
  return t;
}

// What a frame's set of plausible futures adds to its outcome (nothing
// without a set): computed beside the predictions, in parallel, and scored
// with them in frame order.
void MeasureAgainstFutureSet(const EvalFrame& f, const EvaluationOptions& options, TestOutcome& out) {
  if (!f.record.plausible_futures) return;
  const double rate_hz = predictor::TrajectoryOptions().rate_hz;
  for (const auto& [method, output] : out.methods)
    out.coverage[method] = CoverageOf(output, *f.record.plausible_futures, options.k_max, options.epsilon_m, rate_hz);
  out.future_set = TallyFutureSet(*f.record.plausible_futures, options, rate_hz);
}

void Score(const EvalFrame& f, const TestOutcome& outcome, const EvaluationOptions& options, double rate_hz,
           EvaluationResult& result) {
  const std::string unit = UnitOf(f);
  if (outcome.future_set.frames > 0.0) {
    ++result.test_frames_with_futures;
    result.future_set_units[unit].Add(outcome.future_set);
  }
  for (const auto& [method, output] : outcome.methods)
    if (!output.changes.empty())
      result.optimisation_changes[method].insert(result.optimisation_changes[method].end(), output.changes.begin(),
                                                 output.changes.end());
  for (const std::string& group : {std::string(f.indoor ? "indoor" : "outdoor"), std::string("all")}) {
    for (const auto& [method, output] : outcome.methods) {
      const auto coverage = outcome.coverage.find(method);
      Accumulate(result.methods[method][group], output, f.truth, f.record.future_camera, unit, options.k_max,
                 options.epsilon_m, rate_hz, coverage == outcome.coverage.end() ? nullptr : &coverage->second);
    }
    for (const auto& [source, methods] : outcome.ablation)
      for (const auto& [method, output] : methods)
        Accumulate(result.ablation[source][method][group], output, f.truth, f.record.future_camera, unit, options.k_max,
                   options.epsilon_m, rate_hz);
  }
}

std::vector<size_t> PanelFrames(const EvalContext& c, int panels) {
  std::vector<size_t> chosen;
  if (!c.images || panels <= 0 || c.test.empty() || c.test.front()->from_training_set) return chosen;
  for (int n = 0; n < panels; ++n) chosen.push_back(static_cast<size_t>(n) * c.test.size() / static_cast<size_t>(panels));
  return chosen;
}

// A group's sets of plausible futures: each figure a ratio of per-walk sums
// over the walks' frames with a set; nothing when the group has none.
void ScoreFutureSets(const std::map<std::string, FutureSetTally>& units, const GroupSample& sample,
                     const std::string& group, EvaluationResult& result) {
  const size_t n = sample.units().size();
  std::vector<double> frames(n, 0.0), multi_class(n, 0.0), futures(n, 0.0), classes(n, 0.0);
  std::array<std::vector<std::vector<double>>, 3> best;
  for (auto& row : best) row.assign(BestPossibleKs().size(), std::vector<double>(n, 0.0));
  FutureSetScores scores;
  for (size_t u = 0; u < n; ++u) {
    const auto it = units.find(sample.units()[u]);
    if (it == units.end()) continue;
    const FutureSetTally& t = it->second;
    frames[u] = t.frames;
    multi_class[u] = t.multi_class;
    futures[u] = t.futures;
    classes[u] = t.classes;
    for (int w = 0; w < 3; ++w)
      for (size_t j = 0; j < BestPossibleKs().size(); ++j) best[w][j][u] = t.best_possible[w][j];
    scores.frames += static_cast<size_t>(t.frames);
    scores.greedy_frames += static_cast<size_t>(t.greedy);
  }
  if (scores.frames == 0) return;
  scores.multi_class_share = RatioCell(multi_class, frames, sample);
  scores.mean_futures = RatioCell(futures, frames, sample);
  scores.mean_classes = RatioCell(classes, frames, sample);
  for (int w = 0; w < 3; ++w)
    for (size_t j = 0; j < BestPossibleKs().size(); ++j)
      scores.best_possible[w].push_back(RatioCell(best[w][j], frames, sample));
  result.future_sets[group] = std::move(scores);
}

// Fractions, means and every reported cell's interval; the headline's
// paired comparisons (pooled, k = 100) and the NMS row's against its ranking
// at small k.
void FinishAll(EvaluationResult& result, const EvaluationOptions& options,
               const std::map<std::string, DiscoveryTally>& tally_by_unit) {
  for (auto& [method, groups] : result.methods)
    for (auto& [group, scores] : groups) Finish(scores);
  for (auto& [source, methods] : result.ablation)
    for (auto& [method, groups] : methods)
      for (auto& [group, scores] : groups) Finish(scores);
  std::map<std::string, GroupSample> samples;
  for (const std::string& group : kGroups) samples.emplace(group, GroupSample(result.unit_is_indoor, options.bootstrap, group));
  for (auto& [method, groups] : result.methods)
    for (auto& [group, scores] : groups) FillIntervals(scores, samples.at(group));
  for (auto& [source, methods] : result.ablation)
    for (auto& [method, groups] : methods)
      for (auto& [group, scores] : groups) FillIntervals(scores, samples.at(group));
  for (const auto& [group, sample] : samples) ScoreFutureSets(result.future_set_units, sample, group, result);
  if (result.test_frames_with_futures == 0)
    result.notes["multi_future"] =
        "no test frame carries a set of plausible futures (a corpus generated without them): coverage and the best "
        "possible precision are skipped";
  // Discovery: the environments and the pool with intervals over their walks
  // (the same draws as precision), each family without.
  for (const auto& [group, sample] : samples) {
    std::vector<const DiscoveryTally*> walks;
    for (const std::string& unit : sample.units())
      if (tally_by_unit.count(unit)) walks.push_back(&tally_by_unit.at(unit));
    if (walks.empty()) continue;
    const bool complete = walks.size() == sample.units().size() && sample.resamplable();
    result.discovery[group] = ScoreDiscovery(walks, complete ? &sample.draws() : nullptr);
  }
  std::map<std::string, std::vector<const DiscoveryTally*>> walks_of_family;
  for (const auto& [unit, tally] : tally_by_unit) walks_of_family[result.unit_family.at(unit)].push_back(&tally);
  for (const auto& [family, walks] : walks_of_family)
    if (!result.discovery.count(family)) result.discovery[family] = ScoreDiscovery(walks, nullptr);
  // The paper's method against each other method, and its two EgoSpace rows against each other.
  const size_t column = ColumnOfK(100);
  const std::string nms = "egospace_nms";
  for (const std::string& other : result.method_order) {
    // The NMS row is EgoSpace w/ opt. at k = 100 (k = -k) by construction: it is compared at small k below.
    if (other == kDiscoveryMethod || other == nms || !result.methods.count(kDiscoveryMethod)) continue;
    for (int w = 0; w < 3; ++w)
      result.comparisons.push_back({kDiscoveryMethod, other, w,
                                    PrecisionDifference(result.methods.at(kDiscoveryMethod).at("all"),
                                                        result.methods.at(other).at("all"), w, column, samples.at("all"))});
  }
  // NMS never moves the first trajectory, so k = 1 is EgoSpace w/ opt.'s too.
  if (result.methods.count(nms) && result.methods.count(kDiscoveryMethod))
    for (const int k : {5, 10})
      for (int w = 0; w < 3; ++w) {
        Comparison c{
            nms, kDiscoveryMethod, w,
            PrecisionDifference(result.methods.at(nms).at("all"), result.methods.at(kDiscoveryMethod).at("all"), w,
                                ColumnOfK(k), samples.at("all")),
            k};
        result.nms_comparisons.push_back(c);
      }
}

// Every test frame of one fold through every method, scored in frame order;
// occluded space discovery tallied per walk; the panels (first fold).
void PredictAndScore(const EvalContext& c, const std::vector<const Method*>& methods, const EvaluationOptions& options,
                     bool panels, ProgressMeter& progress, EvaluationResult& result,
                     std::map<std::string, DiscoveryTally>& tally_by_unit) {
  const double rate_hz = predictor::TrajectoryOptions().rate_hz;
  const std::vector<size_t> panel_frames = panels ? PanelFrames(c, options.panels) : std::vector<size_t>{};
  std::map<size_t, std::unique_ptr<predictor::Prediction>> panel_predictions;
  for (size_t first = 0; first < c.test.size(); first += kPredictionBatch) {
    const size_t count = std::min(kPredictionBatch, c.test.size() - first);
    std::vector<TestOutcome> outcomes(count);
    std::vector<DiscoveryTally> tallies(count);
    ParallelFor(count, c.threads, [&](size_t j) {
      const size_t i = first + j;
      outcomes[j] = PredictFrame(c, methods, i);
      MeasureAgainstFutureSet(*c.test[i], options, outcomes[j]);
      if (outcomes[j].discovery_prediction)
        TallyDiscovery(c.corpus, *c.test[i], c.TestView(c.main_source, i), *outcomes[j].discovery_prediction,
                       options.psi_threshold, tallies[j]);
    });
    for (size_t j = 0; j < count; ++j) {
      const size_t i = first + j;
      const EvalFrame& f = *c.test[i];
      Score(f, outcomes[j], options, rate_hz, result);
      tally_by_unit[UnitOf(f)].Add(tallies[j]);
      if (outcomes[j].discovery_prediction && std::count(panel_frames.begin(), panel_frames.end(), i))
        panel_predictions[i] = std::move(outcomes[j].discovery_prediction);
    }
    progress.Step(count);
  }
  for (const size_t i : panel_frames) {
    if (!c.TestView(c.main_source, i).ok || !panel_predictions.count(i)) continue;
    // The stereo depth for the panel, read again for these few frames only.
    const View v = ViewOf(c.corpus, *c.test[i], c.main_source, c.config, c.images);
    result.panels.push_back(MakePanel(c.corpus, *c.test[i], v, *panel_predictions.at(i)));
  }
}

// The first fold's validation side as a context of its own: its training
// scenes other than the validation ones train, the validation scenes are
// "tested", on the main depth source only. The choices made on it (the
// proximity weight, the grid sweep) never see a test scene.
EvalContext ValidationContext(const std::vector<EvalFrame>& frames, const EvalContext& base, const SceneSplit& split,
                              int points) {
  SceneSplit validation_split;
  validation_split.train = split.train;
  validation_split.test = split.validation;
  EvalContext v;
  v.corpus = base.corpus;
  v.config = base.config;
  v.images = base.images;
  v.k_max = base.k_max;
  v.threads = base.threads;
  v.mixed_model = base.mixed_model;
  v.sources = {base.main_source};
  v.main_source = base.main_source;
  if (!validation_split.test.empty()) FramesOfSplit(frames, validation_split, points, v, nullptr);
  return v;
}

// The first fold's validation side, trained (ValidationContext): its models
// trained on the training scenes other than the validation ones. Its test
// side is empty when the split has no validation scenes.
EvalContext TrainedValidationContext(const std::vector<EvalFrame>& frames,
                                     const std::map<std::string, std::vector<View>>& views, const EvalContext& base,
                                     int points, EvaluationResult& result) {
  EvalContext v = ValidationContext(frames, base, result.split, points);
  result.validation_frames = v.test.size();
  if (v.test.empty() || v.train.empty()) return v;
  PointViews(v, frames, views);
  TrainModels(v, points, false);
  return v;
}

// A method's answers on every validation frame (main source; an environment
// without training scenes apart from its validation ones has no model: a miss).
std::vector<MethodOutput> PredictValidation(const EvalContext& v, const Method& method) {
  std::vector<MethodOutput> outputs(v.test.size());
  ParallelFor(v.test.size(), v.threads, [&](size_t i) {
    if (v.models.count(EvalContext::ModelKey(v.main_source, v.CategoryOf(v.test[i]->indoor))))
      outputs[i] = method.Predict(v, i, v.main_source, false).output;
  });
  return outputs;
}

// One candidate's validation row: per window the pooled precision averaged
// over k = k_low..k_high (a frame without a prediction is a miss), each a
// ratio of per-walk sums, with intervals over the validation walks. For the
// EgoSpace rows: their trajectories in the ego frame (`paths`).
ValidationRow ScoreValidation(const EvalContext& v, const std::vector<MethodOutput>& outputs, int k_low, int k_high,
                              double value, const EvaluationOptions& options, const GroupSample& sample) {
  const double rate_hz = predictor::TrajectoryOptions().rate_hz;
  const std::vector<TimeWindow> windows = PaperWindows();
  std::map<std::string, size_t> walk_of;
  for (size_t u = 0; u < sample.units().size(); ++u) walk_of[sample.units()[u]] = u;
  const size_t walks = sample.units().size();
  std::array<std::vector<double>, 3> precise;
  for (auto& p : precise) p.assign(walks, 0.0);
  std::vector<double> tries(walks, 0.0);  // frames x the k averaged over
  for (size_t i = 0; i < v.test.size(); ++i) {
    const size_t u = walk_of.at(UnitOf(*v.test[i]));
    tries[u] += k_high - k_low + 1;
    if (!outputs[i].predicted) continue;
    for (int w = 0; w < 3; ++w) {
      const std::vector<double> best =
          BestMaxDistanceByK(outputs[i].paths, v.test[i]->truth, static_cast<size_t>(k_high), windows[w], rate_hz);
      for (int k = k_low; k <= k_high; ++k) precise[w][u] += best[static_cast<size_t>(k - 1)] < options.epsilon_m;
    }
  }
  ValidationRow row;
  row.value = value;
  std::vector<double> all_windows(walks, 0.0), all_tries(walks, 0.0);
  for (int w = 0; w < 3; ++w) {
    row.precision_interval[w] = RatioCell(precise[w], tries, sample);
    row.precision[w] = row.precision_interval[w].value;
    for (size_t u = 0; u < walks; ++u) {
      all_windows[u] += precise[w][u];
      all_tries[u] += tries[u];
    }
  }
  row.score_interval = RatioCell(all_windows, all_tries, sample);
  return row;
}

// The validation walks, resampled by environment, for the choices' intervals.
GroupSample ValidationSample(const EvalContext& v, const EvaluationOptions& options) {
  std::map<std::string, bool> unit_is_indoor;
  for (const EvalFrame* f : v.test) unit_is_indoor[UnitOf(*f)] = f->indoor;
  return GroupSample(unit_is_indoor, options.bootstrap, "all");
}

// Appends the row and keeps its candidate when it scores best so far (ties
// go to the earlier, smaller candidate).
void KeepBest(const ValidationRow& row, std::vector<ValidationRow>& rows, double& chosen) {
  double best = -1.0;
  for (const ValidationRow& earlier : rows) best = std::max(best, earlier.Score());
  if (row.Score() > best + 1e-12) chosen = row.value;
  rows.push_back(row);
}

// The timing-keeping variant's weight, chosen on the first fold's validation
// scenes: each candidate scored on the validation frames (pooled precision
// at k = min(100, -k), the mean of the three windows; ties go to the smaller
// weight). No test frame is used.
void ChooseProximityWeight(EvalContext& v, const EvaluationOptions& options, EvaluationResult& result) {
  if (v.test.empty() || v.train.empty()) {
    result.proximity_weight = kDefaultProximityWeight;
    result.notes["validation"] = fmt::format(
        "the split has no validation scenes (an environment needs two training scenes): the proximity weight is the "
        "default {} and the NMS radius the default {} m, not choices",
        kDefaultProximityWeight, kDefaultNmsRadius);
    return;
  }
  const GroupSample sample = ValidationSample(v, options);
  const auto method = MakeEgoSpaceProximity();
  const int k = std::min(100, options.k_max);
  for (const double weight : kProximityWeights) {
    v.proximity_weight = weight;
    KeepBest(ScoreValidation(v, PredictValidation(v, *method), k, k, weight, options, sample),
             result.proximity_validation, result.proximity_weight);
  }
}

// The NMS row's radius, chosen on the same validation frames: EgoSpace w/
// opt.'s rankings (predicted once; the radius only reorders them) reordered
// with each candidate, scored by the pooled precision averaged over k =
// 1..5 and the three windows (small k, where the conjecture is about; ties go
// to the smaller radius, 0 being EgoSpace w/ opt. itself). No test frame is used.
void ChooseNmsRadius(const EvalContext& v, const EvaluationOptions& options, EvaluationResult& result) {
  if (v.test.empty() || v.train.empty()) {
    result.nms_radius_m = kDefaultNmsRadius;  // ChooseProximityWeight's note says so
    return;
  }
  const GroupSample sample = ValidationSample(v, options);
  const std::vector<MethodOutput> ranked = PredictValidation(v, *MakeEgoSpace(/*optimize=*/true));
  for (const double radius : kNmsRadii) {
    std::vector<MethodOutput> reordered = ranked;
    for (MethodOutput& o : reordered) ReorderByNonMaximumSuppression(o, radius);
    KeepBest(ScoreValidation(v, reordered, 1, std::min(kNmsLargestK, options.k_max), radius, options, sample),
             result.nms_validation, result.nms_radius_m);
  }
}

// The grids the sweep tries: the default first (ties keep it), then more
// rings, a nearer and a farther r_max, and more angular samples.
std::vector<predictor::EgoSpaceOptions> GridCandidates() {
  std::vector<predictor::EgoSpaceOptions> grids(1);
  for (const int rings : {48, 64}) {
    grids.emplace_back();
    grids.back().radial_samples = rings;
  }
  for (const double r_max : {15.0, 30.0}) {
    grids.emplace_back();
    grids.back().r_max = r_max;
  }
  grids.emplace_back();
  grids.back().angular_samples = 48;
  return grids;
}

// The EgoSpace grid, swept on the first fold's validation scenes as the
// proximity weight is: models trained on its other training scenes with
// each grid's maps (computed again from the stored depth), EgoSpace w/ opt.
// scored on the validation frames. A candidate replaces the default only
// when it is better in the mean of the three windows and its paired
// difference against the default excludes zero in at least one window
// without being below zero in any (docs/evaluation.md). No test frame is used.
void SweepGrid(const std::vector<EvalFrame>& frames, const EvalContext& base, const EvaluationOptions& options,
               int points, EvaluationResult& result) {
  if (!options.grid_sweep) return;
  if (!base.images) {
    result.notes["grid_sweep"] = "the grid sweep needs a full corpus: a features-only corpus keeps no depth images";
    return;
  }
  if (base.main_source != "stereo" && base.main_source != "exact") {
    result.notes["grid_sweep"] = "the grid sweep runs on the stored stereo or exact depth, not on " + base.main_source;
    return;
  }
  EvalContext v = ValidationContext(frames, base, result.split, points);
  if (v.test.empty() || v.train.empty()) {
    result.notes["grid_sweep"] = "the split has no validation scenes: no grid sweep";
    return;
  }
  std::map<std::string, bool> unit_is_indoor;
  for (const EvalFrame* f : v.test) unit_is_indoor[UnitOf(*f)] = f->indoor;
  const GroupSample sample(unit_is_indoor, options.bootstrap, "all");  // every validation walk, by environment
  result.grid_sweep_walks = sample.units().size();
  const auto method = MakeEgoSpace(true);
  // The largest k of the report's fixed columns within -k (intervals exist for those).
  int k = 1;
  for (const int candidate : {5, 10, 30, 60, 100})
    if (candidate <= options.k_max) k = candidate;
  const double rate_hz = predictor::TrajectoryOptions().rate_hz;
  std::vector<MethodScores> scores;
  for (const predictor::EgoSpaceOptions& grid : GridCandidates()) {
    // Every frame of both sides on this grid; the rest stay empty (not ok).
    std::map<std::string, std::vector<View>> views_of;  // outlives the context, which points into it
    std::vector<View>& views = views_of[v.main_source];
    views.resize(frames.size());
    std::vector<size_t> needed;
    for (const EvalFrame* f : v.train) needed.push_back(static_cast<size_t>(f - frames.data()));
    for (const EvalFrame* f : v.test) needed.push_back(static_cast<size_t>(f - frames.data()));
    ParallelFor(needed.size(), v.threads,
                [&](size_t j) { views[needed[j]] = ViewOnGrid(v.corpus, frames[needed[j]], v.main_source, grid); });
    EvalContext c = v;  // v holds no views or models: each grid gets its own
    c.egospace_grid = grid;
    PointViews(c, frames, views_of);
    TrainModels(c, points, false);
    std::vector<MethodOutput> outputs(c.test.size());
    std::vector<double> retrieval_ms(c.test.size(), 0.0), optimisation_ms(c.test.size(), 0.0);
    ParallelFor(c.test.size(), c.threads, [&](size_t i) {
      if (!c.models.count(EvalContext::ModelKey(c.main_source, c.CategoryOf(c.test[i]->indoor)))) return;
      MethodResult r = method->Predict(c, i, c.main_source, true);
      outputs[i] = std::move(r.output);
      if (r.prediction) {
        retrieval_ms[i] = r.prediction->times.retrieval_ms;
        optimisation_ms[i] = r.prediction->times.optimisation_ms;
      }
    });
    MethodScores s;
    for (size_t i = 0; i < c.test.size(); ++i)
      Accumulate(s, outputs[i], c.test[i]->truth, c.test[i]->record.future_camera, UnitOf(*c.test[i]), options.k_max,
                 options.epsilon_m, rate_hz);
    Finish(s);
    FillIntervals(s, sample);
    GridRow row;
    row.grid = grid;
    const size_t column = ColumnOfK(k);
    for (int w = 0; w < 3; ++w) {
      row.precision[w] = s.precision_cells[w][column];
      row.score += s.precision[w][static_cast<size_t>(k - 1)] / 3.0;
      row.difference[w] =
          scores.empty() ? Interval{0.0, 0.0, 0.0} : PrecisionDifference(s, scores.front(), w, column, sample);
    }
    double retrieval = 0.0, optimisation = 0.0;
    size_t predicted = 0;
    for (size_t i = 0; i < c.test.size(); ++i) {
      if (!outputs[i].predicted) continue;
      retrieval += retrieval_ms[i];
      optimisation += optimisation_ms[i];
      ++predicted;
    }
    row.retrieval_ms = predicted ? retrieval / static_cast<double>(predicted) : 0.0;
    row.optimisation_ms = predicted ? optimisation / static_cast<double>(predicted) : 0.0;
    result.grid_sweep.push_back(row);
    scores.push_back(std::move(s));
    LogInfo("grid sweep: {} rings x {} angles, r_max {} m: validation precision {:.3f} / {:.3f} / {:.3f}",
            grid.radial_samples, grid.angular_samples, grid.r_max, row.precision[0].value, row.precision[1].value,
            row.precision[2].value);
  }
  size_t chosen = 0;
  for (size_t g = 1; g < result.grid_sweep.size(); ++g) {
    const GridRow& row = result.grid_sweep[g];
    bool better_somewhere = false, worse_somewhere = false;
    for (const Interval& d : row.difference) {
      better_somewhere = better_somewhere || d.low > 0.0;
      worse_somewhere = worse_somewhere || d.high < 0.0;
    }
    if (better_somewhere && !worse_somewhere && row.score > result.grid_sweep[chosen].score + 1e-12) chosen = g;
  }
  result.grid_sweep[chosen].chosen = true;
}

}  // namespace

void FutureSetTally::Add(const FutureSetTally& other) {
  frames += other.frames;
  multi_class += other.multi_class;
  futures += other.futures;
  classes += other.classes;
  greedy += other.greedy;
  for (int w = 0; w < 3; ++w) {
    best_possible[w].resize(other.best_possible[w].size(), 0.0);
    for (size_t j = 0; j < other.best_possible[w].size(); ++j) best_possible[w][j] += other.best_possible[w][j];
  }
}

const std::vector<int>& BestPossibleKs() {
  static const std::vector<int> ks = [] {
    std::vector<int> fixed;
    for (const KColumn& c : ReportedColumns())
      if (c.k > 0) fixed.push_back(c.k);
    return fixed;
  }();
  return ks;
}

std::string EvalContext::CategoryOf(bool indoor) const { return mixed_model ? "mixed" : (indoor ? "indoor" : "outdoor"); }

const predictor::Model& EvalContext::ModelOf(const std::string& source, const std::string& category) const {
  const auto it = models.find(ModelKey(source, category));
  if (it == models.end()) throw Error(fmt::format("no {} model for depth source {} (no training frame)", category, source));
  return it->second;
}

const predictor::Model& EvalContext::ModelFor(const std::string& source, bool indoor) const {
  return ModelOf(source, CategoryOf(indoor));
}

void EvaluationResult::AddStage(const std::string& stage, double stage_seconds, size_t peak) {
  seconds.emplace_back(stage, stage_seconds);
  peak_bytes.emplace_back(stage, peak ? peak : PeakResidentBytes());
}

double EvaluationResult::Seconds(const std::string& stage) const {
  for (const auto& [name, stage_seconds] : seconds)
    if (name == stage) return stage_seconds;
  return 0.0;
}

void EvaluationOptions::Check() const {
  const auto fail = [](const std::string& what) { throw UsageError("evaluation options: " + what); };
  if (!(test_fraction > 0.0 && test_fraction < 1.0)) fail("the test fraction must lie in (0, 1)");
  if (!(validation_fraction >= 0.0 && validation_fraction < 1.0)) fail("the validation fraction must lie in [0, 1)");
  if (folds < 1 || folds > 100) fail("folds must lie in [1, 100]");
  if (folds > 1 && !split_file.empty()) fail("give either --folds or --split, not both");
  if (depth_sources.empty()) fail("give at least one depth source");
  for (const std::string& s : depth_sources)
    if (std::find(kDepthSources.begin(), kDepthSources.end(), s) == kDepthSources.end())
      fail(fmt::format("unknown depth source '{}' (stereo, exact, dp)", s));
  if (k_max < 1 || k_max > 1000) fail("k must lie in [1, 1000]");
  if (!(epsilon_m > 0.0)) fail("epsilon must be positive");
  if (!(psi_threshold > 0.0f)) fail("the psi threshold must be positive");
  if (threads < 1 || threads > 256) fail("threads must lie in [1, 256]");
  bootstrap.Check();
}

EvaluationResult Evaluate(const fs::path& corpus, const EvaluationOptions& options) {
  options.Check();
  EvaluationResult result;
  const Stopwatch total;
  // A training set (records, no corpus.json): views from each record's depth, no labels (docs/futloc_layout.md).
  const bool training_set = IsTrainingSet(corpus);
  const corpus::CorpusConfig config = training_set ? corpus::CorpusConfig() : corpus::ReadCorpusDirectoryConfig(corpus);
  const bool images = config.mode == corpus::CorpusMode::kFull;
  const int points = predictor::TrajectoryOptions().Points();
  // Predictions from elsewhere: read, and refused if bad, before any work.
  std::vector<std::unique_ptr<Method>> extra;
  for (const std::string& spec : options.extra_methods) {
    extra.push_back(ReadExternalMethod(spec, points));
    for (size_t j = 0; j + 1 < extra.size(); ++j)
      if (extra[j]->name() == extra.back()->name())
        throw UsageError(fmt::format("--extra-method: two methods are named '{}'", extra.back()->name()));
  }
  Stopwatch stage;
  std::vector<EvalFrame> frames =
      training_set ? ReadTrainingSetFrames(corpus, options.threads, result.notes) : ReadEvalFrames(corpus);
  result.folds = MakeSplits(frames, options, corpus);
  KeepFutureSetsOfTestFrames(result.folds, frames);
  result.split = result.folds.front();
  const std::vector<std::string> sources =
      training_set ? TrainingSetSources(options.depth_sources) : UsableSources(options, config, images, result);
  result.main_source = sources.front();
  result.AddStage("reading", stage.Seconds());

  stage.Restart();
  const std::map<std::string, std::vector<View>> views = ComputeViews(corpus, frames, sources, config, options.threads);
  result.AddStage("views", stage.Seconds());

  size_t planned = 0;
  std::vector<EvalContext> contexts(result.folds.size());
  for (size_t f = 0; f < result.folds.size(); ++f) {
    EvalContext& c = contexts[f];
    c.corpus = corpus;
    c.config = config;
    c.images = images;
    c.k_max = options.k_max;
    c.threads = options.threads;
    c.mixed_model = options.mixed_model;
    c.sources = sources;
    c.main_source = result.main_source;
    FramesOfSplit(frames, result.folds[f], points, c, f == 0 ? &result.short_future_frames : nullptr);
    PointViews(c, frames, views);
    planned += c.test.size();
    for (const EvalFrame* t : c.test) {
      result.unit_is_indoor[UnitOf(*t)] = t->indoor;
      result.unit_family[UnitOf(*t)] = t->family;
    }
    for (const auto& [source, of] : c.test_views)
      for (const View* v : of) {
        if (v->disparity) result.disparity[source].Add(*v->disparity);
        result.ground_planes[source].Add(*v);
      }
  }
  result.train_frames = contexts.front().train.size();
  for (const EvalContext& c : contexts) result.test_frames += c.test.size();

  stage.Restart();
  const BasisAnalysis bases = AnalyseBases(contexts.front().train, contexts.front().test, points);
  result.pca = bases.pca;
  result.dct = bases.dct;
  result.pca_components_99 = bases.pca_components_99;
  result.dct_components_99 = bases.dct_components_99;
  GazeAnalysis gaze = AnalyseGaze(frames);
  result.gaze_histograms = std::move(gaze.histograms);
  result.gaze_counts = std::move(gaze.counts);
  result.gaze_pitch_histograms = std::move(gaze.pitch_histograms);
  result.AddStage("bases_and_gaze", stage.Seconds());

  stage.Restart();
  {
    EvalContext validation = TrainedValidationContext(frames, views, contexts.front(), points, result);
    ChooseProximityWeight(validation, options, result);
    ChooseNmsRadius(validation, options, result);
  }
  for (EvalContext& c : contexts) {
    c.proximity_weight = result.proximity_weight;
    c.nms_radius_m = result.nms_radius_m;
  }
  SweepGrid(frames, contexts.front(), options, points, result);
  result.AddStage("validation", stage.Seconds());

  double training = 0.0, preparation = 0.0, prediction = 0.0;
  size_t training_peak = 0, preparation_peak = 0;
  std::map<std::string, DiscoveryTally> tally_by_unit;
  ProgressMeter progress(planned, "test frames");
  for (size_t f = 0; f < contexts.size(); ++f) {
    EvalContext& c = contexts[f];
    stage.Restart();
    TrainModels(c, points, options.mixed_ablation);
    training += stage.Seconds();
    training_peak = PeakResidentBytes();
    if (f == 0) {
      result.straight_speed = c.straight_speed;
      const predictor::Model& main_model = c.ModelFor(c.main_source, c.test.front()->indoor);
      result.model_components = static_cast<int>(main_model.basis().basis().cols());
      result.model_explained = main_model.basis().cumulative_explained()(result.model_components - 1);
      for (const std::string category : {"indoor", "outdoor", "mixed"}) {
        const auto it = c.models.find(EvalContext::ModelKey(c.main_source, category));
        if (it != c.models.end()) result.model_samples_by_category[category] = it->second.size();
      }
      result.model_samples = result.model_samples_by_category.count("mixed") ? result.model_samples_by_category.at("mixed")
                                                                             : main_model.size();
    }

    stage.Restart();
    const std::vector<std::unique_ptr<Method>> built_in = MakeMethods();  // fresh per fold: they learn in Prepare
    std::vector<Method*> all_methods;
    for (const auto& method : built_in) all_methods.push_back(method.get());
    for (const auto& method : extra) all_methods.push_back(method.get());
    std::vector<const Method*> methods;
    for (Method* method : all_methods) {
      const std::string why = method->Unavailable(c);
      if (!why.empty()) {
        result.notes[method->name()] = why;
        continue;
      }
      method->Prepare(c);
      methods.push_back(method);
      if (f == 0) {
        result.method_order.push_back(method->name());
        result.method_titles[method->name()] = method->title();
      }
    }
    preparation += stage.Seconds();
    preparation_peak = PeakResidentBytes();

    stage.Restart();
    PredictAndScore(c, methods, options, f == 0, progress, result, tally_by_unit);
    prediction += stage.Seconds();
  }
  progress.Finish();
  result.AddStage("training", training, training_peak);
  result.AddStage("method_preparation", preparation, preparation_peak);
  result.AddStage("prediction", prediction);

  stage.Restart();
  FinishAll(result, options, tally_by_unit);
  if (training_set) result.discovery.clear();  // no labels: TallyDiscovery scored no cell
  for (size_t j = 0; j < extra.size(); ++j) {
    const MethodScores& s = result.methods.at(extra[j]->name()).at("all");
    result.method_notes[extra[j]->name()] = fmt::format("scored from {}: predictions for {} of its {} test frames; the others "
                                                 "count as misses",
                                                 options.extra_methods[j], s.predicted, s.frames);
  }
  result.AddStage("scoring_and_intervals", stage.Seconds());
  result.AddStage("total", total.Seconds());
  return result;
}

DiscoveryScores EvaluateDiscovery(const fs::path& corpus, const predictor::Model& model, const EvaluationOptions& options) {
  options.Check();
  const corpus::CorpusConfig config = corpus::ReadCorpusDirectoryConfig(corpus);
  const std::vector<EvalFrame> frames = ReadEvalFrames(corpus);
  // Per walk, a batch of frames at a time: a frame's tally is 64 KB.
  std::map<std::string, DiscoveryTally> tally_by_unit;
  std::map<std::string, bool> unit_is_indoor;
  for (size_t first = 0; first < frames.size(); first += kPredictionBatch) {
    const size_t count = std::min(kPredictionBatch, frames.size() - first);
    std::vector<DiscoveryTally> tallies(count);
    ParallelFor(count, options.threads, [&](size_t j) {
      const EvalFrame& f = frames[first + j];
      if (static_cast<int>(f.truth.size()) < predictor::TrajectoryOptions().Points()) return;
      const View v = ViewOf(corpus, f, "stereo", config, false);
      if (!v.ok) return;
      predictor::Prediction p;
      p.frame = v.frame;
      p.egospace = v.map;
      predictor::PredictOptions po;
      po.k = options.k_max;
      predictor::PredictFromEgoSpace(model, v.map, v.frame.pitch, po, &p);
      TallyDiscovery(corpus, f, v, p, options.psi_threshold, tallies[j]);
    });
    for (size_t j = 0; j < count; ++j) {
      tally_by_unit[UnitOf(frames[first + j])].Add(tallies[j]);
      unit_is_indoor[UnitOf(frames[first + j])] = frames[first + j].indoor;
    }
  }
  const GroupSample sample(unit_is_indoor, options.bootstrap, "all");
  std::vector<const DiscoveryTally*> walks;
  for (const std::string& unit : sample.units()) walks.push_back(&tally_by_unit.at(unit));
  return ScoreDiscovery(walks, sample.resamplable() ? &sample.draws() : nullptr);
}

nlohmann::json KeyMetrics(const EvaluationResult& r) {
  nlohmann::json m = nlohmann::json::object();
  const char* windows[3] = {"0-5", "5-10", "10-15"};
  const std::vector<KColumn>& columns = ReportedColumns();
  for (const auto& [method, groups] : r.methods)
    for (const auto& [group, s] : groups) {
      for (int w = 0; w < 3; ++w)
        for (size_t c = 0; c < s.precision_cells[w].size(); ++c)
          if (std::isfinite(s.precision_cells[w][c].value))
            m[fmt::format("precision/{}/{}/{}/{}", method, group, windows[w], columns[c].Name())] = s.precision_cells[w][c].value;
      for (int w = 0; w < 3; ++w)
        for (size_t c = 0; c < s.coverage_cells[w].size(); ++c)
          if (std::isfinite(s.coverage_cells[w][c].value))
            m[fmt::format("coverage/{}/{}/{}/{}", method, group, windows[w], columns[c].Name())] =
                s.coverage_cells[w][c].value;
      if (s.min_ade.size() >= 20 && std::isfinite(s.min_ade[19])) {
        m[fmt::format("min_ade/{}/{}/k20", method, group)] = s.min_ade[19];
        m[fmt::format("min_fde/{}/{}/k20", method, group)] = s.min_fde[19];
      }
    }
  for (const auto& [method, changes] : r.optimisation_changes) {
    if (changes.empty()) continue;
    std::vector<float> length;
    size_t moved = 0;
    for (const OptimisationChange& c : changes) {
      length.push_back(c.length_change_m);
      moved += c.max_displacement_m > 0.5f;
    }
    std::nth_element(length.begin(), length.begin() + static_cast<std::ptrdiff_t>(length.size() / 2), length.end());
    m[fmt::format("optimisation/{}/median_length_change", method)] = length[length.size() / 2];
    m[fmt::format("optimisation/{}/share_moved_over_0.5m", method)] = static_cast<double>(moved) / static_cast<double>(changes.size());
  }
  for (const auto& [source, d] : r.disparity) {
    m[fmt::format("depth/{}/bad1", source)] = d.Bad1();
    m[fmt::format("depth/{}/bad2", source)] = d.Bad2();
    m[fmt::format("depth/{}/density", source)] = d.Density();
  }
  for (const auto& [category, speed] : r.straight_speed)
    if (speed > 0.0) m[fmt::format("going_straight/speed/{}", category)] = speed;
  for (const auto& [key, d] : r.discovery) {
    if (std::isfinite(d.detection_rate)) m[fmt::format("discovery/{}/detection_rate", key)] = d.detection_rate;
    m[fmt::format("discovery/{}/average_precision", key)] = d.curve.average_precision;
    for (int k = 1; k < kNumDetectors; ++k)
      m[fmt::format("discovery/{}/{}/average_precision", key, DetectorName(static_cast<Detector>(k)))] =
          d.detectors[k].average_precision.value;
  }
  for (const auto& [group, sets] : r.future_sets) {
    for (int w = 0; w < 3; ++w)
      for (size_t j = 0; j < sets.best_possible[w].size(); ++j)
        m[fmt::format("best_possible_precision/{}/{}/k{}", group, windows[w], BestPossibleKs()[j])] =
            sets.best_possible[w][j].value;
    m[fmt::format("futures/{}/share_multi_class", group)] = sets.multi_class_share.value;
    m[fmt::format("futures/{}/mean_futures", group)] = sets.mean_futures.value;
    m[fmt::format("futures/{}/mean_classes", group)] = sets.mean_classes.value;
  }
  if (r.test_frames_with_futures > 0) m["frames/test_with_futures"] = r.test_frames_with_futures;
  if (!r.nms_validation.empty() || r.methods.count("egospace_nms")) m["nms/radius_m"] = r.nms_radius_m;
  m["bases/pca_components_99"] = r.pca_components_99;
  m["frames/test"] = r.test_frames;
  m["frames/train"] = r.train_frames;
  return m;
}

}  // namespace futureloc::eval
