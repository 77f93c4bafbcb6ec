#include "eval/discovery.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/npy.h"
#include "predictor/discovery.h"
#include "predictor/ground_raster.h"

namespace futureloc::eval {
namespace fs = std::filesystem;

namespace {

using corpus::GroundLabel;

// The ranking detectors' scores fall linearly with distance up to these
// caps (a rank is all they need; the cap only sets the bins' width: 3 cm and
// 2 cm). Beyond them every cell ties at the lowest score, still a detection.
constexpr double kNearestCapM = 30.0;
constexpr double kFreeCapM = 20.0;
constexpr double kLowestScore = 1e-6;

size_t BinOf(double score) {
  if (!(score > 0.0)) return 0;
  return 1 + static_cast<size_t>(std::min<double>(kScoreBins - 1, std::floor(score * kScoreBins)));
}

double RankScore(double distance_m, double cap_m) {
  return std::max(kLowestScore, 1.0 - std::min(distance_m, cap_m) / cap_m);
}

// Distance (metres) from every cell of `raster` to the nearest cell whose
// ground the map sees (phi~ = 0), and a big value where the map sees none.
cv::Mat DistanceToSeenGround(const predictor::EgoSpaceMap& map, const predictor::GroundRaster& raster) {
  const Image<float> phi = map.Rasterize(raster);
  cv::Mat unseen(raster.rows(), raster.columns(), CV_8UC1);
  bool any_seen = false;
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.columns(); ++c) {
      const bool seen = phi.at(c, r) == 0.0f;
      unseen.at<uint8_t>(r, c) = seen ? 0 : 255;
      any_seen = any_seen || seen;
    }
  cv::Mat distance;
  if (!any_seen) return cv::Mat(raster.rows(), raster.columns(), CV_32FC1, cv::Scalar(1e6f));
  cv::distanceTransform(unseen, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  distance *= raster.cell;
  return distance;
}

struct Counted {
  uint64_t positives = 0, detections = 0, true_detections = 0;
};

// Precision and recall walking the bins from the highest score down; one
// point per non-empty bin (ties within a bin are detected together). The
// cells a detector scores 0 come last, as one tie: every curve reaches recall
// 1 over the same cells, so that APs compare rankings of all hidden ground
// (psi leaves most of it at 0; ending its curve early would count that as
// a miss, the ranking detectors' tail as a hit). No positives: AP is NaN.
PrecisionRecall CurveOf(const std::vector<uint64_t>& positives, const std::vector<uint64_t>& negatives) {
  PrecisionRecall pr;
  for (size_t b = 0; b < positives.size(); ++b) {
    pr.positives += positives[b];
    pr.cells += positives[b] + negatives[b];
  }
  uint64_t detections = 0, true_detections = 0;
  double previous_recall = 0.0;
  if (pr.positives == 0) {
    pr.average_precision = std::nan("");
    return pr;
  }
  for (size_t bin = positives.size(); bin-- > 0;) {
    const size_t b = bin;
    if (positives[b] + negatives[b] == 0) continue;
    detections += positives[b] + negatives[b];
    true_detections += positives[b];
    const double precision = static_cast<double>(true_detections) / static_cast<double>(detections);
    const double recall = pr.positives ? static_cast<double>(true_detections) / static_cast<double>(pr.positives) : 0.0;
    pr.thresholds.push_back(b == 0 ? 0.0 : static_cast<double>(b - 1) / kScoreBins);
    pr.precision.push_back(precision);
    pr.recall.push_back(recall);
    pr.average_precision += precision * (recall - previous_recall);
    previous_recall = recall;
  }
  return pr;
}

// The precision where the curve first reaches `recall` (NaN if it never does).
double PrecisionAtRecall(const PrecisionRecall& curve, double recall) {
  if (!std::isfinite(recall) || !(recall > 0.0)) return std::nan("");  // psi found nothing: no operating point
  for (size_t i = 0; i < curve.recall.size(); ++i)
    if (curve.recall[i] >= recall - 1e-12) return curve.precision[i];
  return std::nan("");
}

double Share(uint64_t part, uint64_t whole) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : std::nan("");
}

// Every figure of one group of walks, without intervals.
struct Figures {
  std::array<PrecisionRecall, kNumDetectors> curves;
  std::array<double, kNumDetectors> detection_rate{}, found{}, at_psi_recall{};
};

Figures FiguresOf(const DiscoveryTally& t) {
  Figures f;
  for (int d = 0; d < kNumDetectors; ++d) f.curves[d] = CurveOf(t.positives[d], t.negatives[d]);
  for (int d = 0; d < kNumDetectors; ++d) {
    const bool thresholded = DetectorHasThreshold(static_cast<Detector>(d));
    f.detection_rate[d] = thresholded ? Share(t.true_detections[d], t.detections[d]) : std::nan("");
    f.found[d] = thresholded ? Share(t.true_detections[d], t.Positives()) : std::nan("");
  }
  for (int d = 0; d < kNumDetectors; ++d) f.at_psi_recall[d] = PrecisionAtRecall(f.curves[d], f.found[0]);
  return f;
}

}  // namespace

const char* DetectorName(Detector detector) {
  switch (detector) {
    case Detector::kPsi:
      return "psi";
    case Detector::kNearestHidden:
      return "nearest_hidden";
    case Detector::kFreeContinues:
      return "free_continues";
    case Detector::kTrueFuturePsi:
      return "true_future_psi";
  }
  return "?";
}

const char* DetectorTitle(Detector detector) {
  switch (detector) {
    case Detector::kPsi:
      return "psi (the paper's, from the predictions)";
    case Detector::kNearestHidden:
      return "Nearest hidden cell first";
    case Detector::kFreeContinues:
      return "Free ground continues behind occluders";
    case Detector::kTrueFuturePsi:
      return "psi from the true future (one true trajectory)";
  }
  return "?";
}

bool DetectorHasThreshold(Detector detector) {
  return detector == Detector::kPsi || detector == Detector::kTrueFuturePsi;
}

DiscoveryTally::DiscoveryTally() {
  for (int d = 0; d < kNumDetectors; ++d) {
    positives[d].assign(kScoreBins + 1, 0);
    negatives[d].assign(kScoreBins + 1, 0);
  }
}

void DiscoveryTally::Add(const DiscoveryTally& other) {
  frames += other.frames;
  for (int d = 0; d < kNumDetectors; ++d) {
    for (size_t b = 0; b < positives[d].size(); ++b) {
      positives[d][b] += other.positives[d][b];
      negatives[d][b] += other.negatives[d][b];
    }
    detections[d] += other.detections[d];
    true_detections[d] += other.true_detections[d];
  }
  for (size_t l = 0; l < psi_detections_by_label.size(); ++l)
    psi_detections_by_label[l] += other.psi_detections_by_label[l];
}

uint64_t DiscoveryTally::Positives() const {
  uint64_t n = 0;
  for (const uint64_t v : positives[0]) n += v;
  return n;
}

uint64_t DiscoveryTally::Cells() const {
  uint64_t n = Positives();
  for (const uint64_t v : negatives[0]) n += v;
  return n;
}

void TallyDiscovery(const fs::path& corpus, const EvalFrame& f, const View& v, const predictor::Prediction& p,
                    float psi_threshold, DiscoveryTally& tally) {
  // A training set's record has no exact labels: no cell to score (its
  // report says discovery was not evaluated).
  if (f.from_training_set) return;
  const NpyArray labels = ReadNpy(corpus / f.record.labels_ground, 1u << 20);
  const predictor::GroundRaster raster;
  if (labels.data.size() != static_cast<size_t>(raster.rows() * raster.columns()))
    throw InputError(f.record.source, "labels_ground does not have the raster's size");
  ++tally.frames;
  const predictor::OccludedSpace& psi = p.occluded;
  // The reference: psi's formula on the true future alone, in the
  // estimated frame where the map and psi are.
  predictor::DiscoveryOptions options;
  options.raster = psi.raster;
  const predictor::OccludedSpace truth_psi =
      predictor::DiscoverOccludedSpace(v.map, {predictor::TransferTrajectory(f.truth, f.true_frame, v.frame)}, options);
  const cv::Mat to_seen = DistanceToSeenGround(v.map, psi.raster);
  const double phi_max = v.map.options().phi_max;
  const Rigid3 est_from_camera = v.frame.ego_from_camera();
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.columns(); ++c) {
      const auto label =
          static_cast<GroundLabel>(static_cast<uint8_t>(labels.data[static_cast<size_t>(r) * raster.columns() + c]));
      if (label == GroundLabel::kOutsideView) continue;
      const Eigen::Vector2d g = raster.CellCentre(c, r);
      const Eigen::Vector3d q = est_from_camera * f.true_frame.CameraFromGround(g.x(), g.y());
      const float psi_here = psi.At(q.x(), q.z());
      const bool psi_detects = psi_here >= psi_threshold && psi_here > 0.0f;
      if (psi_detects) ++tally.psi_detections_by_label[static_cast<size_t>(label)];
      if (label == GroundLabel::kVisible) continue;
      const bool positive = label == GroundLabel::kOccluded;
      int sc = 0, sr = 0;
      const double seen_distance =
          psi.raster.CellOf(q.x(), q.z(), &sc, &sr) ? static_cast<double>(to_seen.at<float>(sr, sc)) : kFreeCapM;
      const float truth_here = truth_psi.At(q.x(), q.z());
      const std::array<double, kNumDetectors> scores = {psi_here / phi_max,
                                                        RankScore(std::hypot(q.x(), q.z()), kNearestCapM),
                                                        RankScore(seen_distance, kFreeCapM), truth_here / phi_max};
      for (int d = 0; d < kNumDetectors; ++d) ++(positive ? tally.positives : tally.negatives)[d][BinOf(scores[d])];
      for (const auto& [d, value] : {std::pair{0, psi_here}, std::pair{3, truth_here}})
        if (value >= psi_threshold && value > 0.0f) {
          ++tally.detections[d];
          tally.true_detections[d] += positive;
        }
    }
}

DiscoveryScores ScoreDiscovery(const std::vector<const DiscoveryTally*>& walks, const BootstrapDraws* draws) {
  DiscoveryTally all;
  for (const DiscoveryTally* w : walks) all.Add(*w);
  const Figures sample = FiguresOf(all);
  DiscoveryScores s;
  s.frames = all.frames;
  s.detection_rate = sample.detection_rate[0];
  s.found = sample.found[0];
  s.curve = sample.curves[0];
  uint64_t detections = 0;
  for (const uint64_t n : all.psi_detections_by_label) detections += n;
  for (size_t l = 0; l < s.psi_detection_share.size(); ++l)
    s.psi_detection_share[l] = Share(all.psi_detections_by_label[l], detections);

  // Per figure, its resampled values.
  std::array<std::vector<double>, kNumDetectors> ap, rate, found, at_recall, advantage;
  const bool resample = draws && draws->units() == walks.size() && !walks.empty();
  if (resample) {
    for (const std::vector<uint32_t>& counts : draws->counts()) {
      DiscoveryTally drawn;
      for (size_t u = 0; u < walks.size(); ++u)
        for (uint32_t n = 0; n < counts[u]; ++n) drawn.Add(*walks[u]);
      const Figures f = FiguresOf(drawn);
      for (int d = 0; d < kNumDetectors; ++d) {
        ap[d].push_back(f.curves[d].average_precision);
        rate[d].push_back(f.detection_rate[d]);
        found[d].push_back(f.found[d]);
        at_recall[d].push_back(f.at_psi_recall[d]);
        advantage[d].push_back(f.curves[0].average_precision - f.curves[d].average_precision);
      }
    }
  }
  const double confidence = draws ? draws->confidence() : 0.95;
  const auto interval = [&](double value, std::vector<double>& samples) {
    return resample ? PercentileInterval(value, std::move(samples), confidence)
                    : Interval{value, std::nan(""), std::nan("")};
  };
  for (int d = 0; d < kNumDetectors; ++d) {
    DetectorScores& out = s.detectors[d];
    out.curve = sample.curves[d];
    out.average_precision = interval(sample.curves[d].average_precision, ap[d]);
    out.detection_rate = interval(sample.detection_rate[d], rate[d]);
    out.found = interval(sample.found[d], found[d]);
    out.precision_at_psi_recall = interval(sample.at_psi_recall[d], at_recall[d]);
    out.psi_advantage = interval(sample.curves[0].average_precision - sample.curves[d].average_precision, advantage[d]);
  }
  s.has_intervals = resample;
  return s;
}

}  // namespace futureloc::eval
