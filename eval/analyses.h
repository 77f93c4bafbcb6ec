// The evaluation's analyses beside the precision tables: trajectory bases
// (the paper's reconstruction-error figure), where people go relative to
// where they look (its "Attention" figure), and the qualitative panels (its
// Figure 7). Occluded space discovery is in eval/discovery.h.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/image.h"
#include "eval/frames.h"
#include "eval/metrics.h"
#include "eval/views.h"
#include "predictor/predictor.h"
#include "predictor/trajectory_basis.h"

namespace futureloc::eval {

struct BasisAnalysis {
  predictor::ReconstructionCurve pca, dct;
  int pca_components_99 = 0, dct_components_99 = 0;  // 0: not within 12
};
// Bases learned on the training futures, measured on the test futures.
BasisAnalysis AnalyseBases(const std::vector<const EvalFrame*>& train, const std::vector<const EvalFrame*>& test,
                           int points);

struct GazeAnalysis {
  // Per pitch bin: the direction to the 10 s position relative to the gaze,
  // 5-degree bins over [-90, 90], as fractions; and the frames counted.
  std::vector<std::vector<double>> histograms;
  std::vector<size_t> counts;
  // Per pitch bin: the same position's direction against the gaze's pitch:
  // the angle below the eye of the ray to the feet 10 s ahead minus the gaze
  // pitch (> 0: below the gaze), 2-degree bins over [-30, 30].
  std::vector<std::vector<double>> pitch_histograms;
};
GazeAnalysis AnalyseGaze(const std::vector<EvalFrame>& frames);

struct Panel {
  std::string name;  // "<unit> frame <n>"
  ImageRgb8 image_with_truth, depth, egospace, trajectories, psi;
};
// One row of the qualitative figure: the image with the true future, the
// depth, the map with the predictions seen from above, the predictions on
// the image, and psi over it.
Panel MakePanel(const std::filesystem::path& corpus, const EvalFrame& frame, const View& view,
                const predictor::Prediction& prediction);

}  // namespace futureloc::eval
