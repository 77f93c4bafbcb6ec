// Occluded space discovery against exact labels, and against three reference
// detectors scored on the same cells (docs/evaluation.md, "Occluded space
// discovery"). Alone, psi's detection rate cannot say whether psi knows
// anything about the space behind an occluder; beside detectors that know
// nothing of where people walk, it can:
//
//   psi              the paper's psi, from the predicted trajectories;
//   nearest_hidden   every hidden cell in view, nearest to the wearer first;
//   free_continues   free ground assumed to continue behind an occluder: a
//                    hidden cell scores by its distance to the nearest ground
//                    the estimated EgoSpace map sees as free;
//   true_future_psi  psi computed from the true future alone (one trajectory):
//                    how often hidden ground on the real path is free, by psi's
//                    rule; a reference, not a bound (one path reaches little).
//
// The cells are those of the true frame's 0.2 m ground raster (the corpus's
// labels_ground) inside the field of view and not visible; a cell is positive
// when it is occluded free ground. Every score is mapped into [0, 1] by a
// fixed monotone rule per detector and counted per walk in kScoreBins bins,
// so a walk's cells cost the same memory however many frames it has, and the
// bootstrap over walks resamples histograms, not cells.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "corpus/labels.h"
#include "eval/bootstrap.h"
#include "eval/frames.h"
#include "eval/metrics.h"
#include "eval/views.h"
#include "predictor/predictor.h"

namespace futureloc::eval {

enum class Detector : int { kPsi = 0, kNearestHidden = 1, kFreeContinues = 2, kTrueFuturePsi = 3 };
inline constexpr int kNumDetectors = 4;
const char* DetectorName(Detector detector);   // "psi", "nearest_hidden", ...
const char* DetectorTitle(Detector detector);  // for the report's tables
// psi and true_future_psi have a threshold in metres (the paper's detection
// rate); the other two only rank cells.
bool DetectorHasThreshold(Detector detector);

// Bins of the mapped score: bin 0 holds score 0 (below every threshold; on
// the precision/recall curve these cells come last, as one tie), bin
// 1 + floor(s * kScoreBins) (clamped) the rest. psi's bins are 2 mm wide.
inline constexpr int kScoreBins = 1000;

// One walk's (or any group's) scored cells.
struct DiscoveryTally {
  size_t frames = 0;
  // Per detector: cells per score bin (kScoreBins + 1 of them), positive
  // (occluded free ground) and negative (occupied, or no ground).
  std::array<std::vector<uint64_t>, kNumDetectors> positives, negatives;
  // At the psi threshold, exactly (not binned): detections and true ones.
  std::array<uint64_t, kNumDetectors> detections{}, true_detections{};
  // Where psi's detections fall, by exact label, the visible in-view cells
  // included (they are not scored: a detection there is psi spilling over
  // ground the wearer sees).
  std::array<uint64_t, corpus::kNumGroundLabels> psi_detections_by_label{};

  DiscoveryTally();
  void Add(const DiscoveryTally& other);
  uint64_t Positives() const;
  uint64_t Cells() const;
};

// One test frame's cells under every detector, added to `tally`. `view` and
// `prediction` are of the estimated frame (the main depth source); psi and
// the maps are resampled at each true cell's ground point seen from it.
// Throws InputError when the frame's labels do not fit the raster. A
// training set's frame (no labels) adds nothing.
void TallyDiscovery(const std::filesystem::path& corpus, const EvalFrame& frame, const View& view,
                    const predictor::Prediction& prediction, float psi_threshold, DiscoveryTally& tally);

struct DetectorScores {
  Interval average_precision;  // step-wise area under the binned precision/recall curve (NaN: no positives)
  // At the psi threshold (NaN for the ranking detectors): true detections
  // over detections (the paper's detection rate) and the share of occluded
  // free ground detected.
  Interval detection_rate, found;
  // The precision at the first score bin whose recall reaches psi's "found"
  // in the same resample: the detectors compared at psi's operating point
  // (NaN when psi finds nothing).
  Interval precision_at_psi_recall;
  // AP(psi) - AP(this detector), paired over the same resampled walks.
  Interval psi_advantage;
  PrecisionRecall curve;  // thresholds in the mapped score, [0, 1]
};

struct DiscoveryScores {
  size_t frames = 0;
  // psi's figures (as before the reference detectors were added).
  double detection_rate = 0.0;  // NaN when nothing is detected
  double found = 0.0;
  PrecisionRecall curve;
  std::array<DetectorScores, kNumDetectors> detectors;
  // Shares of psi's detections by exact label (sum 1; NaN without detections).
  std::array<double, corpus::kNumGroundLabels> psi_detection_share{};
  bool has_intervals = false;
};

// The figures of the walks together; with `draws` (whose units are `walks`,
// in order) each with its percentile interval, otherwise intervals are NaN.
DiscoveryScores ScoreDiscovery(const std::vector<const DiscoveryTally*>& walks, const BootstrapDraws* draws);

}  // namespace futureloc::eval
