// The paper's experiments on a corpus (docs/evaluation.md): a scene split,
// the five methods, predictive precision and minADE/minFDE, the depth
// source ablation, trajectory bases, the gaze analysis, and occluded space
// discovery against exact labels.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image.h"
#include "eval/metrics.h"
#include "predictor/model.h"
#include "predictor/trajectory_basis.h"

namespace futureloc::eval {

struct EvaluationOptions {
  double test_fraction = 0.25;  // of each environment's scenes, at least one when there are two
  uint64_t split_seed = 0;
  std::vector<std::string> depth_sources = {"stereo", "exact", "dp"};  // the first is the main one
  int k_max = 100;
  double epsilon_m = 1.5;
  float psi_threshold = 0.3f;  // metres: the detection threshold of psi
  int panels = 4;              // qualitative sample frames
  int threads = 2;
  void Check() const;
};

// Scenes are the unit of the split: no test scene's frame is ever trained on.
struct SceneSplit {
  std::vector<std::string> train, test;  // scene files ("scenes/mall-s00.glb")
};
SceneSplit SplitScenes(const std::map<std::string, bool>& scene_is_indoor, double test_fraction, uint64_t seed);

inline const std::vector<std::string> kMethodNames = {"going_straight", "pure_2d", "2d_ground_plane", "egospace",
                                                      "egospace_optimized"};
inline const std::vector<std::string> kGroups = {"indoor", "outdoor", "all"};

struct MethodScores {
  size_t frames = 0;     // test frames of the group
  size_t predicted = 0;  // frames the method made a prediction for
  // precision[w][k-1]: fraction of frames precise in window w with the first k trajectories.
  std::array<std::vector<double>, 3> precision;
  std::vector<double> min_ade, min_fde;  // [k-1], mean over predicted frames
};

struct DiscoveryScores {
  size_t frames = 0;
  double detection_rate = 0.0;  // at the threshold; NaN when nothing is detected
  double found = 0.0;           // recall: occluded free cells detected / all in view
  PrecisionRecall curve;
};

struct Panel {
  std::string name;  // "<unit> frame <n>"
  ImageRgb8 image_with_truth, depth, egospace, trajectories, psi;
};

struct EvaluationResult {
  SceneSplit split;
  std::string main_source;
  std::map<std::string, std::string> notes;  // what was skipped and why
  size_t train_frames = 0, test_frames = 0, short_future_frames = 0;
  // method -> group -> scores, for the main depth source.
  std::map<std::string, std::map<std::string, MethodScores>> methods;
  // source -> method ("egospace", "egospace_optimized") -> group -> scores.
  std::map<std::string, std::map<std::string, std::map<std::string, MethodScores>>> ablation;
  predictor::ReconstructionCurve pca, dct;
  int pca_components_99 = 0, dct_components_99 = 0;
  // pitch bin -> histogram of the direction to the 10 s position relative to the gaze, 5-degree bins over [-90, 90].
  std::vector<std::vector<double>> gaze_histograms;
  std::vector<size_t> gaze_counts;
  std::map<std::string, DiscoveryScores> discovery;  // family (and "indoor", "outdoor", "all") -> scores
  std::vector<Panel> panels;
  std::map<std::string, double> seconds;  // stage timings
  int model_components = 0;
  double model_explained = 0.0;
  size_t model_samples = 0;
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
