// Occluded space discovery's scoring: the binned curve is the exact one at
// the bins' resolution, and the paired comparison with the reference
// detectors tells a better detector from an equal one.
#include "eval/discovery.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

namespace futureloc::eval {
namespace {

// A walk whose cells get scores from `score_of(positive, rng)` for detector
// `d` (every other detector scores 0: never a detection).
DiscoveryTally Walk(int cells, double positive_share, uint32_t seed,
                    const std::array<std::function<double(bool, std::mt19937&)>, kNumDetectors>& score_of,
                    std::vector<ScoredCell>* exact = nullptr) {
  DiscoveryTally t;
  t.frames = 1;
  std::mt19937 rng(seed);
  std::bernoulli_distribution is_positive(positive_share);
  for (int i = 0; i < cells; ++i) {
    const bool positive = is_positive(rng);
    for (int d = 0; d < kNumDetectors; ++d) {
      // Scores on bin centres, so that binning loses nothing.
      const double raw = score_of[d](positive, rng);
      const double score = raw > 0.0 ? (std::floor(raw * kScoreBins) + 0.5) / kScoreBins : 0.0;
      const size_t bin = score > 0.0 ? 1 + static_cast<size_t>(std::floor(score * kScoreBins)) : 0;
      ++(positive ? t.positives : t.negatives)[d][bin];
      if (d == 0 && exact) exact->push_back({static_cast<float>(score), positive});
      if (d == 0 && score >= 0.5) {  // psi's threshold, in the mapped score
        ++t.detections[0];
        t.true_detections[0] += positive;
      }
    }
  }
  return t;
}

double Uniform(std::mt19937& rng) { return std::uniform_real_distribution<double>(0.0, 0.999)(rng); }

TEST(Discovery, BinnedAveragePrecisionIsTheExactOneAtTheBinsResolution) {
  const auto noisy = [](bool positive, std::mt19937& rng) {
    return std::clamp(Uniform(rng) * 0.7 + (positive ? 0.3 : 0.0), 0.0, 0.999);
  };
  const auto zero = [](bool, std::mt19937&) { return 0.0; };
  std::vector<ScoredCell> exact;
  std::vector<DiscoveryTally> walks;
  for (uint32_t w = 0; w < 4; ++w) walks.push_back(Walk(3000, 0.3, w, {noisy, zero, zero, zero}, &exact));
  std::vector<const DiscoveryTally*> pointers;
  for (const DiscoveryTally& w : walks) pointers.push_back(&w);
  const DiscoveryScores s = ScoreDiscovery(pointers, nullptr);
  const PrecisionRecall reference = MeasurePrecisionRecall(exact);
  EXPECT_NEAR(s.curve.average_precision, reference.average_precision, 1e-9);
  EXPECT_EQ(s.curve.positives, reference.positives);
  EXPECT_EQ(s.curve.cells, reference.cells);
  EXPECT_GT(s.curve.average_precision, 0.5);  // the scores do carry the label
  EXPECT_FALSE(s.has_intervals);
  EXPECT_TRUE(std::isnan(s.detectors[0].average_precision.low));
  // A detector that scores nothing ranks every cell in one tie: its AP is the share of positives.
  EXPECT_NEAR(s.detectors[1].average_precision.value,
              static_cast<double>(reference.positives) / static_cast<double>(reference.cells), 1e-12);
  // When psi finds nothing at its threshold there is no operating point to compare at; with no
  // positive cell at all there is no AP.
  DiscoveryTally none;
  none.frames = 1;
  for (int d = 0; d < kNumDetectors; ++d) {
    none.positives[d][7] = 3;
    none.negatives[d][9] = 2;
  }
  const DiscoveryScores found_nothing = ScoreDiscovery({&none}, nullptr);
  EXPECT_EQ(found_nothing.found, 0.0);
  EXPECT_TRUE(std::isnan(found_nothing.detectors[1].precision_at_psi_recall.value));
  DiscoveryTally negatives_only;
  negatives_only.negatives[0][9] = 4;
  EXPECT_TRUE(std::isnan(ScoreDiscovery({&negatives_only}, nullptr).curve.average_precision));
}

TEST(Discovery, PairedIntervalsTellABetterDetectorFromAnEqualOne) {
  // psi separates the labels well; "nearest" is noise; "free" is psi's twin.
  const auto good = [](bool positive, std::mt19937& rng) {
    return positive ? 0.5 + 0.49 * Uniform(rng) : 0.6 * Uniform(rng);
  };
  const auto noise = [](bool, std::mt19937& rng) { return 0.001 + Uniform(rng) * 0.99; };
  const auto zero = [](bool, std::mt19937&) { return 0.0; };
  std::vector<DiscoveryTally> walks;
  std::vector<int> strata;
  for (uint32_t w = 0; w < 12; ++w) {
    // The twin scores each cell as psi does, except that a few positives drop
    // to the lowest bin: a real but tiny difference, which the pairing must
    // still see (every resample holds the same cells for both).
    DiscoveryTally t = Walk(400, 0.2 + 0.03 * w, 100 + w, {good, noise, zero, zero});
    t.positives[2] = t.positives[0];
    t.negatives[2] = t.negatives[0];
    for (size_t b = t.positives[2].size() - 1, moved = 0; b > 1 && moved < 3; --b)
      while (t.positives[2][b] > 0 && moved < 3) {
        --t.positives[2][b];
        ++t.positives[2][1];
        ++moved;
      }
    walks.push_back(std::move(t));
    strata.push_back(static_cast<int>(w % 2));
  }
  std::vector<const DiscoveryTally*> pointers;
  for (const DiscoveryTally& w : walks) pointers.push_back(&w);
  BootstrapOptions options;
  options.resamples = 500;
  const BootstrapDraws draws(strata, options, "discovery-test");
  const DiscoveryScores s = ScoreDiscovery(pointers, &draws);
  ASSERT_TRUE(s.has_intervals);
  const Interval& over_noise = s.detectors[static_cast<int>(Detector::kNearestHidden)].psi_advantage;
  EXPECT_GT(over_noise.low, 0.0) << over_noise.value;
  // Unpaired, the twin's AP interval overlaps psi's almost wholly; paired, the small loss is certain.
  const Interval& over_twin = s.detectors[static_cast<int>(Detector::kFreeContinues)].psi_advantage;
  EXPECT_GT(over_twin.value, 0.0);
  EXPECT_LT(over_twin.value, 0.05);
  EXPECT_GT(over_twin.low, 0.0);
  const Interval& twin_ap = s.detectors[static_cast<int>(Detector::kFreeContinues)].average_precision;
  EXPECT_LT(twin_ap.high - twin_ap.low, 10.0 * (over_twin.high - over_twin.low) + 1.0);  // sanity: both finite
  EXPECT_GT(twin_ap.high, s.detectors[0].average_precision.low);  // the unpaired intervals overlap
  // Every interval holds its figure.
  for (const DetectorScores& d : {s.detectors[0], s.detectors[1]}) {
    EXPECT_LE(d.average_precision.low, d.average_precision.value);
    EXPECT_GE(d.average_precision.high, d.average_precision.value);
  }
  // The noise detector's precision at psi's recall is about the positives' share.
  double positives = 0.0, cells = 0.0;
  for (const DiscoveryTally& w : walks) {
    positives += static_cast<double>(w.Positives());
    cells += static_cast<double>(w.Cells());
  }
  EXPECT_NEAR(s.detectors[1].precision_at_psi_recall.value, positives / cells, 0.06);
}

}  // namespace
}  // namespace futureloc::eval
