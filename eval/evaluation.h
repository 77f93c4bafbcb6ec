// The paper's experiments on a corpus (docs/evaluation.md): a scene split,
// the methods of eval/methods/, predictive precision and minADE/minFDE, the
// depth source ablation, trajectory bases, the gaze analysis, and occluded
// space discovery against exact labels.
#pragma once

#include <filesystem>
#include <array>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/analyses.h"
#include "eval/bootstrap.h"
#include "eval/discovery.h"
#include "eval/frames.h"
#include "eval/method.h"
#include "eval/scoring.h"
#include "predictor/model.h"
#include "predictor/trajectory_basis.h"

namespace futureloc::eval {

struct EvaluationOptions {
  double test_fraction = 0.25;        // of each environment's scenes, at least one when there are two
  double validation_fraction = 0.25;  // of each environment's training scenes, for the run's choices
  uint64_t split_seed = 0;
  int folds = 1;                      // > 1: leave-scenes-out cross-validation, folds pooled
  std::filesystem::path split_file;   // a split.json to read instead of splitting
  bool mixed_model = false;           // one model for both environments for every method
  bool mixed_ablation = true;         // the ablation row "EgoSpace w/ opt., mixed model"
  BootstrapOptions bootstrap;
  std::vector<std::string> depth_sources = {"stereo", "exact", "dp"};  // the first is the main one
  int k_max = 100;
  double epsilon_m = 1.5;
  float psi_threshold = 0.3f;  // metres: the detection threshold of psi
  int panels = 4;              // qualitative sample frames
  int threads = 2;
  // Methods scored from their predictions alone, "NAME=FILE" or "FILE": JSON
  // Lines of {"frame": id, "trajectories": [[[x, z], ...], ...]} in each test
  // frame's true ego frame, best first (eval/methods/external.cc).
  std::vector<std::string> extra_methods;
  // Sweep the EgoSpace grid on the validation scenes (full corpora: the maps
  // are computed again from the stored depth).
  bool grid_sweep = false;
  void Check() const;
};

inline const std::vector<std::string> kGroups = {"indoor", "outdoor", "all"};

// A paired comparison of two methods (pooled; the headline's at k = 100).
struct Comparison {
  std::string better_candidate, other;  // precision(better_candidate) - precision(other)
  int window = 0;
  Interval difference;
  int k = 100;
};

// One candidate of a choice made on the validation scenes.
struct ValidationRow {
  double value = 0.0;  // the candidate (the proximity weight, the NMS radius)
  // Pooled, per window: precision at the choice's k (the proximity weight:
  // k = min(100, -k)), or its mean over the choice's range of k (the NMS
  // radius: k = 1..5), with intervals over validation walks.
  std::array<double, 3> precision{};
  std::array<Interval, 3> precision_interval;
  Interval score_interval;  // Score() with its interval
  double Score() const { return (precision[0] + precision[1] + precision[2]) / 3.0; }
};

// The k of the best possible precision: the reported columns' fixed k.
const std::vector<int>& BestPossibleKs();

// One walk's sums over its test frames that carry a set of plausible futures
// (eval/multi_future.h); every figure of FutureSetScores is a ratio of them.
struct FutureSetTally {
  double frames = 0.0;
  double multi_class = 0.0;  // frames whose set has two or more homotopy classes
  double futures = 0.0, classes = 0.0;
  double greedy = 0.0;  // frames whose best possible precision was greedy at some k (too many subsets)
  std::array<std::vector<double>, 3> best_possible;  // [window][BestPossibleKs() index]
  void Add(const FutureSetTally& other);
};

// The sets of a group's test frames: how ambiguous the futures are, and the
// best precision any method could have against them.
struct FutureSetScores {
  size_t frames = 0, greedy_frames = 0;
  Interval multi_class_share, mean_futures, mean_classes;
  std::array<std::vector<Interval>, 3> best_possible;  // [window][BestPossibleKs() index]
};

// One EgoSpace grid of the sweep, scored on the validation scenes with
// EgoSpace w/ opt. (pooled, at the largest of the report's fixed k within
// -k; intervals over validation walks).
struct GridRow {
  predictor::EgoSpaceOptions grid;
  std::array<Interval, 3> precision;
  std::array<Interval, 3> difference;  // against the default grid, paired
  double score = 0.0;                  // mean of the three windows
  double retrieval_ms = 0.0;           // mean per validation frame, one thread
  double optimisation_ms = 0.0;
  bool chosen = false;  // the grid the rule recommends (the run itself keeps the corpus's grid)
};

struct EvaluationResult {
  SceneSplit split;                // the first (or only) fold's
  std::vector<SceneSplit> folds;   // every fold's split (one without cross-validation)
  std::map<std::string, bool> unit_is_indoor;  // every test unit
  std::map<std::string, std::string> unit_family;
  std::map<std::string, double> straight_speed;  // category -> going straight's speed, m/s (first fold)
  std::string main_source;
  std::map<std::string, std::string> notes;  // what was skipped and why
  std::map<std::string, std::string> method_notes;  // method -> what a reader should know (an extra method's coverage)
  size_t train_frames = 0, test_frames = 0, short_future_frames = 0;
  std::vector<std::string> method_order;  // the methods evaluated, in table order
  std::map<std::string, std::string> method_titles;  // name -> the tables' row name
  // method -> group -> scores, for the main depth source.
  std::map<std::string, std::map<std::string, MethodScores>> methods;
  // source -> method (those run per depth source) -> group -> scores.
  std::map<std::string, std::map<std::string, std::map<std::string, MethodScores>>> ablation;
  // source -> its depth's disparity errors against the exact depth over the test frames (full corpora).
  std::map<std::string, DisparityErrors> disparity;
  // source -> the test frames' ground planes through it (every fold's test frames).
  std::map<std::string, PlaneCounts> ground_planes;
  predictor::ReconstructionCurve pca, dct;
  int pca_components_99 = 0, dct_components_99 = 0;
  // pitch bin -> histogram of the direction to the 10 s position relative to the gaze, 5-degree bins over [-90, 90].
  std::vector<std::vector<double>> gaze_histograms;
  std::vector<size_t> gaze_counts;
  std::vector<std::vector<double>> gaze_pitch_histograms;  // the same position against the gaze's pitch, 2-degree bins over [-30, 30]
  std::map<std::string, DiscoveryScores> discovery;  // family (and "indoor", "outdoor", "all") -> scores
  std::vector<Panel> panels;
  std::vector<Comparison> comparisons;
  // Per optimising method (main source): what the optimisation did to every predicted trajectory.
  std::map<std::string, std::vector<OptimisationChange>> optimisation_changes;
  // The timing-keeping variant's weight, and how each candidate did on the validation scenes.
  double proximity_weight = 0.0;
  std::vector<ValidationRow> proximity_validation;
  // The NMS row's radius (metres), how each candidate did on the validation
  // scenes, and the row against EgoSpace w/ opt. at small k (pooled, paired).
  double nms_radius_m = 0.0;
  std::vector<ValidationRow> nms_validation;
  std::vector<Comparison> nms_comparisons;
  // Multi-future ground truth, over the test frames that carry a set of
  // plausible futures (none: skipped, and notes["multi_future"] says so):
  // walk -> its sums, group -> its figures. Each method's coverage is in its
  // MethodScores (coverage_cells).
  size_t test_frames_with_futures = 0;
  std::map<std::string, FutureSetTally> future_set_units;
  std::map<std::string, FutureSetScores> future_sets;
  std::vector<GridRow> grid_sweep;  // empty unless asked for (and possible)
  size_t grid_sweep_walks = 0;      // the validation walks its intervals resample
  size_t validation_frames = 0;
  // Stage timings in pipeline order, the total last.
  std::vector<std::pair<std::string, double>> seconds;
  // The process's peak resident set at each stage's end (bytes; the last
  // fold's for training and preparation), in the order of `seconds`.
  std::vector<std::pair<std::string, size_t>> peak_bytes;
  // Appends a stage's time and the peak so far (or `peak`, when given).
  void AddStage(const std::string& stage, double stage_seconds, size_t peak = 0);
  double Seconds(const std::string& stage) const;
  int model_components = 0;
  double model_explained = 0.0;
  size_t model_samples = 0;
  std::map<std::string, size_t> model_samples_by_category;  // main source, first fold
};

EvaluationResult Evaluate(const std::filesystem::path& corpus, const EvaluationOptions& options);

// Occluded space discovery alone, with a given model, over every frame of a
// corpus (the stress sweeps: corpora made only for testing).
DiscoveryScores EvaluateDiscovery(const std::filesystem::path& corpus, const predictor::Model& model,
                                  const EvaluationOptions& options);

// The flat key figures ("precision/egospace_optimized/all/0-5/k100": 0.61, ...)
// that CI compares with expected values.
nlohmann::json KeyMetrics(const EvaluationResult& result);

}  // namespace futureloc::eval
