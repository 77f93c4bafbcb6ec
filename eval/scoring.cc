#include "eval/scoring.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::eval {

std::string KColumn::Name() const { return k > 0 ? fmt::format("k{}", k) : fmt::format("pool{:g}%", 100.0 * pool_share); }
std::string KColumn::Title() const {
  return k > 0 ? fmt::format("k={}", k) : fmt::format("k={:g}% of pool", 100.0 * pool_share);
}
int KColumn::KFor(size_t pool) const {
  if (k > 0) return k;
  return std::max(1, static_cast<int>(std::lround(pool_share * static_cast<double>(pool))));
}

const std::vector<KColumn>& ReportedColumns() {
  static const std::vector<KColumn> columns = {{1, 0.0},  {5, 0.0},    {10, 0.0},   {30, 0.0},  {60, 0.0},
                                               {100, 0.0}, {0, 0.01}, {0, 0.05}, {0, 0.10}};
  return columns;
}

size_t ColumnOfK(int k) {
  const std::vector<KColumn>& columns = ReportedColumns();
  for (size_t c = 0; c < columns.size(); ++c)
    if (columns[c].k == k) return c;
  throw Error(fmt::format("k = {} is not a reported column", k));
}

namespace {

template <class Path>
void AccumulatePaths(MethodScores& s, UnitTally& unit, const std::vector<Path>& paths, const Path& truth, size_t pool,
                     int k_max, double epsilon, double rate_hz, const CoverageCurves* coverage) {
  const std::vector<TimeWindow> windows = PaperWindows();
  const std::vector<KColumn>& columns = ReportedColumns();
  for (int w = 0; w < 3; ++w) {
    if (coverage)
      for (size_t c = 0; c < columns.size(); ++c) {
        const int k = columns[c].KFor(pool);
        if (k <= k_max) unit.covered[w][c] += (*coverage)[w][static_cast<size_t>(k - 1)];
      }
    const std::vector<double> best = BestMaxDistanceByK(paths, truth, static_cast<size_t>(k_max), windows[w], rate_hz);
    for (int k = 0; k < k_max; ++k) s.precision[w][k] += best[k] < epsilon;
    for (size_t c = 0; c < columns.size(); ++c) {
      const int k = columns[c].KFor(pool);
      if (k <= k_max) unit.precise[w][c] += best[static_cast<size_t>(k - 1)] < epsilon;
    }
  }
  for (int k = 0; k < k_max; ++k) {
    s.min_ade[k] += MinAde(paths, truth, static_cast<size_t>(k + 1));
    s.min_fde[k] += MinFde(paths, truth, static_cast<size_t>(k + 1));
  }
  for (size_t c = 0; c < columns.size(); ++c) {
    const int k = columns[c].KFor(pool);
    if (k > k_max) continue;
    unit.ade[c] += MinAde(paths, truth, static_cast<size_t>(k));
    unit.fde[c] += MinFde(paths, truth, static_cast<size_t>(k));
  }
}

}  // namespace

CoverageCurves CoverageOf(const MethodOutput& o, const PlausibleFutureSet& set, int k_max, double epsilon,
                          double rate_hz) {
  CoverageCurves curves;
  const std::vector<TimeWindow> windows = PaperWindows();
  const size_t max_k = static_cast<size_t>(k_max);
  for (int w = 0; w < 3; ++w) {
    if (!o.predicted)
      curves[w].assign(max_k, 0.0);
    else if (!o.camera_paths.empty())
      curves[w] = CoverageByK(o.camera_paths, set, max_k, windows[w], rate_hz, epsilon);
    else
      curves[w] = CoverageByK(o.paths, set, max_k, windows[w], rate_hz, epsilon);
  }
  return curves;
}

void Accumulate(MethodScores& s, const MethodOutput& o, const Trajectory2d& truth, const Trajectory3d& truth_camera,
                const std::string& unit_name, int k_max, double epsilon, double rate_hz,
                const CoverageCurves* coverage) {
  const size_t columns = ReportedColumns().size();
  if (s.min_ade.empty()) {
    for (auto& curve : s.precision) curve.assign(static_cast<size_t>(k_max), 0.0);
    s.min_ade.assign(static_cast<size_t>(k_max), 0.0);
    s.min_fde.assign(static_cast<size_t>(k_max), 0.0);
  }
  UnitTally& unit = s.units[unit_name];
  if (unit.ade.empty()) {
    for (auto& row : unit.precise) row.assign(columns, 0.0);
    unit.ade.assign(columns, 0.0);
    unit.fde.assign(columns, 0.0);
    unit.beyond_k.assign(columns, 0.0);
    for (auto& row : unit.covered) row.assign(columns, 0.0);
    unit.set_beyond_k.assign(columns, 0.0);
  }
  ++s.frames;
  unit.frames += 1.0;
  // A pool share whose k was not computed makes its column unavailable, predicted or not.
  for (size_t c = 0; c < columns; ++c) unit.beyond_k[c] += ReportedColumns()[c].KFor(o.pool) > k_max;
  if (coverage) {
    ++s.set_frames;
    unit.set_frames += 1.0;
    for (size_t c = 0; c < columns; ++c) unit.set_beyond_k[c] += ReportedColumns()[c].KFor(o.pool) > k_max;
  }
  if (!o.predicted) return;  // a miss: precise nowhere, nothing of the set covered
  ++s.predicted;
  unit.predicted += 1.0;
  if (!o.camera_paths.empty())
    AccumulatePaths(s, unit, o.camera_paths, truth_camera, o.pool, k_max, epsilon, rate_hz, coverage);
  else
    AccumulatePaths(s, unit, o.paths, truth, o.pool, k_max, epsilon, rate_hz, coverage);
}

void Finish(MethodScores& s) {
  for (auto& curve : s.precision)
    for (double& v : curve) v = s.frames ? v / static_cast<double>(s.frames) : 0.0;
  for (double& v : s.min_ade) v = s.predicted ? v / static_cast<double>(s.predicted) : std::nan("");
  for (double& v : s.min_fde) v = s.predicted ? v / static_cast<double>(s.predicted) : std::nan("");
}

namespace {

std::vector<std::string> UnitsOf(const std::map<std::string, bool>& unit_is_indoor, const std::string& group) {
  std::vector<std::string> units;
  for (const auto& [unit, indoor] : unit_is_indoor)
    if (group == "all" || (group == "indoor") == indoor) units.push_back(unit);
  return units;
}

std::vector<int> StrataOf(const std::vector<std::string>& units, const std::map<std::string, bool>& unit_is_indoor) {
  std::vector<int> strata;
  for (const std::string& u : units) strata.push_back(unit_is_indoor.at(u) ? 0 : 1);
  return strata;
}

// One figure's per-unit numerator and denominator, in the sample's unit order.
struct PerUnit {
  std::vector<double> numerator, denominator;
  bool available = true;  // false when a frame's k exceeded the computed k_max
};

enum class Figure { kPrecision, kAde, kFde, kCoverage };

PerUnit Extract(const MethodScores& s, const GroupSample& sample, Figure figure, int window, size_t column) {
  PerUnit out;
  for (const std::string& name : sample.units()) {
    const auto it = s.units.find(name);
    if (it == s.units.end()) {
      out.numerator.push_back(0.0);
      out.denominator.push_back(0.0);
      continue;
    }
    const UnitTally& u = it->second;
    if ((figure == Figure::kCoverage ? u.set_beyond_k : u.beyond_k)[column] > 0.0) out.available = false;
    switch (figure) {
      case Figure::kPrecision:
        out.numerator.push_back(u.precise[static_cast<size_t>(window)][column]);
        out.denominator.push_back(u.frames);
        break;
      case Figure::kAde:
        out.numerator.push_back(u.ade[column]);
        out.denominator.push_back(u.predicted);
        break;
      case Figure::kFde:
        out.numerator.push_back(u.fde[column]);
        out.denominator.push_back(u.predicted);
        break;
      case Figure::kCoverage:
        out.numerator.push_back(u.covered[static_cast<size_t>(window)][column]);
        out.denominator.push_back(u.set_frames);
        break;
    }
  }
  return out;
}

Interval Unavailable() { return {std::nan(""), std::nan(""), std::nan("")}; }

// Keeps the figure and drops an interval that resampling cannot give.
Interval Checked(Interval interval, const GroupSample& sample) {
  if (!sample.resamplable()) interval.low = interval.high = std::nan("");
  return interval;
}

}  // namespace

Interval RatioCell(const std::vector<double>& numerator, const std::vector<double>& denominator,
                   const GroupSample& sample) {
  return Checked(RatioInterval(numerator, denominator, sample.draws()), sample);
}

namespace {

Interval CellOf(const MethodScores& s, const GroupSample& sample, Figure figure, int window, size_t column) {
  const PerUnit values = Extract(s, sample, figure, window, column);
  return values.available ? RatioCell(values.numerator, values.denominator, sample) : Unavailable();
}

}  // namespace

GroupSample::GroupSample(const std::map<std::string, bool>& unit_is_indoor, const BootstrapOptions& options,
                         const std::string& group)
    : units_(UnitsOf(unit_is_indoor, group)), draws_(StrataOf(units_, unit_is_indoor), options, group) {
  std::map<int, size_t> per_stratum;
  for (const int stratum : StrataOf(units_, unit_is_indoor)) ++per_stratum[stratum];
  resamplable_ = !per_stratum.empty();
  for (const auto& [stratum, walks] : per_stratum) resamplable_ = resamplable_ && walks >= kMinimumWalks;
}

void FillIntervals(MethodScores& s, const GroupSample& sample) {
  const size_t columns = ReportedColumns().size();
  for (int w = 0; w < 3; ++w) {
    s.precision_cells[w].clear();
    for (size_t c = 0; c < columns; ++c) s.precision_cells[w].push_back(CellOf(s, sample, Figure::kPrecision, w, c));
  }
  for (int w = 0; w < 3; ++w) {
    s.coverage_cells[w].clear();
    if (s.set_frames == 0) continue;  // no set in the group: no coverage to report
    for (size_t c = 0; c < columns; ++c) s.coverage_cells[w].push_back(CellOf(s, sample, Figure::kCoverage, w, c));
  }
  s.ade_cells.clear();
  s.fde_cells.clear();
  for (size_t c = 0; c < columns; ++c) {
    s.ade_cells.push_back(CellOf(s, sample, Figure::kAde, 0, c));
    s.fde_cells.push_back(CellOf(s, sample, Figure::kFde, 0, c));
  }
}

Interval PrecisionDifference(const MethodScores& a, const MethodScores& b, int window, size_t column, const GroupSample& sample) {
  const PerUnit pa = Extract(a, sample, Figure::kPrecision, window, column);
  const PerUnit pb = Extract(b, sample, Figure::kPrecision, window, column);
  if (!pa.available || !pb.available) return Unavailable();
  return Checked(DifferenceInterval(pa.numerator, pa.denominator, pb.numerator, pb.denominator, sample.draws()), sample);
}

}  // namespace futureloc::eval
