// Metrics against a frame's set of plausible futures (predictor/frame_record.h,
// PlausibleFutureSet) instead of its one recorded future, and the diversity
// step the paper conjectures helps at small k (docs/evaluation.md,
// "Multi-future ground truth").
//
// The paper's precision asks whether one of k predictions follows the one
// future the wearer walked. When the wearer could as well have turned left
// as right, a method that predicts both is right about the scene but is
// scored on a coin flip. Coverage scores it against every plausible future,
// weighted by how likely the behaviour model made it; the best possible
// precision says how much of the precision scale a corpus's ambiguity
// leaves to be won at each k.
#pragma once

#include <cstddef>
#include <vector>

#include "eval/metrics.h"
#include "predictor/frame_record.h"

namespace futureloc::eval {

using predictor::PlausibleFutureSet;

// Coverage at k = 1..max_k in a window: the weighted share of the set's
// futures f_j that one of the first k predictions matches, i.e.
//   C_k = sum_j w_j [min_{i <= k} D_w(p_i, f_j) < eps] / sum_j w_j,
// D_w the max distance over the window's points (MaxDistanceInWindow). With
// the truth drawn from the set by its weights, C_k is the expected precision
// at k; for a set holding only the true future it is the precision indicator.
// 2D predictions are compared with the futures' ego points (the frame's true
// ego frame), 3D ones (pure 2D) with their camera points.
std::vector<double> CoverageByK(const std::vector<Trajectory2d>& predicted, const PlausibleFutureSet& set, size_t max_k,
                                const TimeWindow& window, double rate_hz, double epsilon_m = 1.5);
std::vector<double> CoverageByK(const std::vector<Trajectory3d>& predicted, const PlausibleFutureSet& set, size_t max_k,
                                const TimeWindow& window, double rate_hz, double epsilon_m = 1.5);

// The best precision any k predictions could expect, given the set: the
// largest C_k over k trajectories chosen among the set's own futures (a
// weighted maximum coverage problem; every future covers itself, so k >= the
// set's size gives 1). Exact, by enumerating every k-subset, when there are
// at most kMaxEnumeratedSubsets of them; otherwise greedy maximum coverage
// (each pick the future that adds the most uncovered weight), a lower bound
// within 1 - 1/e of the optimum, and `exact` (when given) is set false.
// Not an upper bound over every trajectory: one drawn between two futures
// closer than 2 eps could match both.
constexpr size_t kMaxEnumeratedSubsets = 20000;
double BestPossiblePrecision(const PlausibleFutureSet& set, size_t k, const TimeWindow& window, double rate_hz,
                             double epsilon_m = 1.5, bool* exact = nullptr);

// The diversity step: greedy non-maximum suppression in trajectory space.
// Walks the ranking; a trajectory whose max distance over the whole horizon
// to an already kept one is below `radius_m` is deferred. Returns the order:
// the kept ones, then the deferred ones, each in their original order, so
// the list keeps its length (precision at the largest k is unchanged) and
// radius 0 gives the original order.
std::vector<size_t> NonMaximumSuppressionOrder(const std::vector<Trajectory2d>& ranked, double radius_m);

}  // namespace futureloc::eval
