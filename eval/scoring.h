// Scores of one method on a group of test frames: the paper's precision at
// every k in every window, minADE / minFDE, and the per-walk sums that the
// bootstrap resamples for their intervals (eval/bootstrap.h).
#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "eval/bootstrap.h"
#include "eval/metrics.h"
#include "eval/multi_future.h"

namespace futureloc::eval {

// A column of the tables: a fixed k, or k as a share of the pool the method
// ranked its trajectories from (with a small corpus, k = 100 returns most of
// a pitch bin and measures the pool, not the ranking).
struct KColumn {
  int k = 0;                // > 0: this k
  double pool_share = 0.0;  // else: k = max(1, round(share x pool)) per frame
  std::string Name() const;   // "k100", "pool5%"
  std::string Title() const;  // "k=100", "k=5% of pool"
  int KFor(size_t pool) const;
};
// k = 1, 5, 10, 30, 60, 100, then 1%, 5% and 10% of the pool.
const std::vector<KColumn>& ReportedColumns();
// The column of a fixed k (ReportedColumns()[ColumnOfK(100)]); throws when it is not reported.
size_t ColumnOfK(int k);

// What the optimisation did to one retrieved trajectory.
struct OptimisationChange {
  float length_change_m = 0.0f;     // path length after minus before (< 0: shortened)
  float max_displacement_m = 0.0f;  // the largest distance a point moved
};

// A method's answer for one test frame: its ranked trajectories in the
// frame's true ego frame, or nothing (e.g. no ground plane was found).
struct MethodOutput {
  bool predicted = false;
  std::vector<Trajectory2d> paths;
  // Instead of `paths`: points in the test camera's coordinates, scored in 3D
  // against the true future there (pure 2D: no ground plane to project on).
  std::vector<Trajectory3d> camera_paths;
  size_t pool = 1;  // how many candidates the trajectories were ranked from
  std::vector<OptimisationChange> changes;  // optimising methods: one per trajectory
};

// One walk's sums for one method; every reported figure is a ratio of them.
struct UnitTally {
  double frames = 0.0, predicted = 0.0;
  std::array<std::vector<double>, 3> precise;  // [window][column]: frames precise
  std::vector<double> ade, fde;                // [column]: summed over predicted frames
  std::vector<double> beyond_k;                // [column]: frames whose k exceeded the computed k_max
  // The frames that carry a set of plausible futures, and their summed
  // coverage of it ([window][column], eval/multi_future.h).
  double set_frames = 0.0;
  std::array<std::vector<double>, 3> covered;
  std::vector<double> set_beyond_k;  // [column]: set frames whose k exceeded the computed k_max
};

struct MethodScores {
  size_t frames = 0;     // test frames of the group
  size_t predicted = 0;  // frames the method made a prediction for
  // precision[w][k-1]: fraction of frames precise in window w with the first k trajectories.
  std::array<std::vector<double>, 3> precision;
  std::vector<double> min_ade, min_fde;  // [k-1], mean over predicted frames
  std::map<std::string, UnitTally> units;  // unit -> its sums
  // The reported columns with 95% intervals (FillIntervals); NaN where a
  // pool share's k exceeded the computed k_max.
  std::array<std::vector<Interval>, 3> precision_cells;
  std::vector<Interval> ade_cells, fde_cells;
  size_t set_frames = 0;  // frames with a set of plausible futures
  // Coverage of the sets per [window][column], with intervals; empty when no
  // frame of the group carries a set.
  std::array<std::vector<Interval>, 3> coverage_cells;
};

// One frame's coverage of its set of plausible futures by a method's output,
// per window at k = 1..k_max (CoverageByK; all 0 without a prediction):
// computed once per frame, then accumulated into each of its groups.
using CoverageCurves = std::array<std::vector<double>, 3>;
CoverageCurves CoverageOf(const MethodOutput& output, const PlausibleFutureSet& set, int k_max, double epsilon_m,
                          double rate_hz);

// Adds one frame's outcome (sums; Finish turns them into fractions and means).
// A frame without a prediction counts as imprecise. `truth_camera` is the
// future in the test camera's coordinates (for camera_paths). `coverage`,
// when the frame carries a set of plausible futures, is its CoverageOf.
void Accumulate(MethodScores& scores, const MethodOutput& output, const Trajectory2d& truth,
                const Trajectory3d& truth_camera, const std::string& unit, int k_max, double epsilon_m, double rate_hz,
                const CoverageCurves* coverage = nullptr);
void Finish(MethodScores& scores);

// The walks of one group (all its methods saw the same test frames), in a
// fixed order, and the bootstrap draws over them, stratified by environment.
class GroupSample {
 public:
  GroupSample(const std::map<std::string, bool>& unit_is_indoor, const BootstrapOptions& options, const std::string& group);
  const std::vector<std::string>& units() const { return units_; }
  const BootstrapDraws& draws() const { return draws_; }
  // Whether every environment present has at least kMinimumWalks walks: one
  // walk resampled within its environment is always itself, and its
  // "interval" would have no width. Without them cells carry no interval.
  static constexpr size_t kMinimumWalks = 2;
  bool resamplable() const { return resamplable_; }

 private:
  std::vector<std::string> units_;
  BootstrapDraws draws_;
  bool resamplable_ = false;
};

// sum(numerator) / sum(denominator) over the sample's units (in its order),
// with its interval when the sample can be resampled.
Interval RatioCell(const std::vector<double>& numerator, const std::vector<double>& denominator,
                   const GroupSample& sample);

// Fills the cells and their intervals from the unit sums.
void FillIntervals(MethodScores& scores, const GroupSample& sample);
// Paired interval of precision(a) - precision(b) in a window and column.
Interval PrecisionDifference(const MethodScores& a, const MethodScores& b, int window, size_t column, const GroupSample& sample);

}  // namespace futureloc::eval
