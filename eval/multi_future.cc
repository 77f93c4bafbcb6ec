#include "eval/multi_future.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::eval {
namespace {

// The future's points in the predictions' frame: ego (x, z) for 2D, camera for 3D.
const Trajectory2d& PointsOf(const predictor::PlausibleFuture& f, const Trajectory2d*) { return f.ego; }
const Trajectory3d& PointsOf(const predictor::PlausibleFuture& f, const Trajectory3d*) { return f.camera; }

double TotalWeight(const PlausibleFutureSet& set) {
  double total = 0.0;
  for (const predictor::PlausibleFuture& f : set.futures) total += f.weight;
  return total;
}

template <class Path>
std::vector<double> CoverageByKOf(const std::vector<Path>& predicted, const PlausibleFutureSet& set, size_t max_k,
                                  const TimeWindow& window, double rate_hz, double epsilon_m) {
  std::vector<double> coverage(max_k, 0.0);
  const double total = TotalWeight(set);
  if (!(total > 0.0)) return coverage;
  for (const predictor::PlausibleFuture& f : set.futures) {
    const std::vector<double> best =
        BestMaxDistanceByK(predicted, PointsOf(f, static_cast<const Path*>(nullptr)), max_k, window, rate_hz);
    for (size_t k = 0; k < max_k; ++k)
      if (best[k] < epsilon_m) coverage[k] += f.weight;
  }
  // Divided by the stored total (1 up to the record's rounding), so that a
  // set of one future gives exactly 0 or 1.
  for (double& c : coverage) c /= total;
  return coverage;
}

// A subset of the set's futures as a bit mask (the record holds at most 64).
using FutureMask = uint64_t;

double WeightOfMask(FutureMask mask, const std::vector<double>& weights) {
  double sum = 0.0;
  for (size_t j = 0; j < weights.size(); ++j)
    if (mask >> j & 1u) sum += weights[j];
  return sum;
}

// C(n, k), or `cap` + 1 once it exceeds `cap`.
size_t SubsetsUpTo(size_t n, size_t k, size_t cap) {
  double count = 1.0;
  for (size_t i = 0; i < k; ++i) {
    count = count * static_cast<double>(n - i) / static_cast<double>(i + 1);
    if (count > static_cast<double>(cap)) return cap + 1;
  }
  return static_cast<size_t>(std::llround(count));
}

// The best weight any `left` more picks from futures[start..] add to `covered`.
void EnumerateCoverage(const std::vector<FutureMask>& covers, const std::vector<double>& weights, size_t start,
                       size_t left, FutureMask covered, double& best) {
  if (left == 0) {
    best = std::max(best, WeightOfMask(covered, weights));
    return;
  }
  for (size_t i = start; i + left <= covers.size(); ++i)
    EnumerateCoverage(covers, weights, i + 1, left - 1, covered | covers[i], best);
}

double GreedyCoverage(const std::vector<FutureMask>& covers, const std::vector<double>& weights, size_t k) {
  FutureMask covered = 0;
  for (size_t pick = 0; pick < k; ++pick) {
    double gain = 0.0;
    size_t chosen = covers.size();
    for (size_t i = 0; i < covers.size(); ++i) {
      const double added = WeightOfMask(covers[i] & ~covered, weights);
      if (added > gain) {
        gain = added;
        chosen = i;
      }
    }
    if (chosen == covers.size()) break;  // everything within reach is covered
    covered |= covers[chosen];
  }
  return WeightOfMask(covered, weights);
}

}  // namespace

std::vector<double> CoverageByK(const std::vector<Trajectory2d>& predicted, const PlausibleFutureSet& set, size_t max_k,
                                const TimeWindow& window, double rate_hz, double epsilon_m) {
  return CoverageByKOf(predicted, set, max_k, window, rate_hz, epsilon_m);
}
std::vector<double> CoverageByK(const std::vector<Trajectory3d>& predicted, const PlausibleFutureSet& set, size_t max_k,
                                const TimeWindow& window, double rate_hz, double epsilon_m) {
  return CoverageByKOf(predicted, set, max_k, window, rate_hz, epsilon_m);
}

double BestPossiblePrecision(const PlausibleFutureSet& set, size_t k, const TimeWindow& window, double rate_hz,
                             double epsilon_m, bool* exact) {
  if (exact) *exact = true;
  const size_t n = set.futures.size();
  const double total = TotalWeight(set);
  if (k == 0 || n == 0 || !(total > 0.0)) return 0.0;
  if (k >= n) return 1.0;  // every future predicted: each matches itself
  if (n > 64) throw Error(fmt::format("a set of plausible futures holds at most 64 futures, not {}", n));
  std::vector<double> weights;
  for (const predictor::PlausibleFuture& f : set.futures) weights.push_back(f.weight / total);
  // covers[i]: the futures that future i, predicted, would match in the window.
  std::vector<FutureMask> covers(n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
      if (i == j || MaxDistanceInWindow(set.futures[i].ego, set.futures[j].ego, window, rate_hz) < epsilon_m)
        covers[i] |= FutureMask{1} << j;
  if (SubsetsUpTo(n, k, kMaxEnumeratedSubsets) <= kMaxEnumeratedSubsets) {
    double best = 0.0;
    EnumerateCoverage(covers, weights, 0, k, 0, best);
    return best;
  }
  if (exact) *exact = false;
  return GreedyCoverage(covers, weights, k);
}

std::vector<size_t> NonMaximumSuppressionOrder(const std::vector<Trajectory2d>& ranked, double radius_m) {
  const auto horizon_distance = [](const Trajectory2d& a, const Trajectory2d& b) {
    double worst = 0.0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, (a[i] - b[i]).norm());
    return worst;
  };
  std::vector<size_t> kept, deferred;
  for (size_t i = 0; i < ranked.size(); ++i) {
    const bool near_a_kept = std::any_of(kept.begin(), kept.end(),
                                         [&](size_t j) { return horizon_distance(ranked[i], ranked[j]) < radius_m; });
    if (near_a_kept)
      deferred.push_back(i);
    else
      kept.push_back(i);
  }
  kept.insert(kept.end(), deferred.begin(), deferred.end());
  return kept;
}

}  // namespace futureloc::eval
