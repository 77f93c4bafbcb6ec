// Intervals by a seeded bootstrap over test walks (units): every precision
// and minADE/minFDE figure is a ratio of per-unit sums (precise frames over
// frames, summed errors over predicted frames), so one set of resampled unit
// counts serves every cell, and the same counts for two methods give the
// paired interval of their difference (docs/evaluation.md, "Statistics").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace futureloc::eval {

struct BootstrapOptions {
  int resamples = 1000;
  double confidence = 0.95;
  uint64_t seed = 0;
  void Check() const;
};

// A figure with its percentile interval; NaN when it has no frame.
struct Interval {
  double value = 0.0, low = 0.0, high = 0.0;
  bool Excludes(double x) const { return x < low || x > high; }
};

// Resampled unit multiplicities: counts[b][u] is how often unit u is drawn in
// resample b. Units are resampled within their stratum (the environment, so
// that the pooled figure keeps the test set's mix of indoor and outdoor walks).
class BootstrapDraws {
 public:
  BootstrapDraws(const std::vector<int>& stratum_of_unit, const BootstrapOptions& options, const std::string& stream);
  size_t units() const { return units_; }
  const std::vector<std::vector<uint32_t>>& counts() const { return counts_; }
  double confidence() const { return confidence_; }

 private:
  size_t units_ = 0;
  double confidence_ = 0.95;
  std::vector<std::vector<uint32_t>> counts_;
};

// The percentile interval of the finite resampled values around `value`
// (NaN bounds when there are none or `value` is not finite).
Interval PercentileInterval(double value, std::vector<double> samples, double confidence);

// sum(numerator) / sum(denominator) over the units, with its interval.
Interval RatioInterval(const std::vector<double>& numerator, const std::vector<double>& denominator,
                       const BootstrapDraws& draws);
// (sum a_num / sum a_den) - (sum b_num / sum b_den), paired: the same draws for both.
Interval DifferenceInterval(const std::vector<double>& a_numerator, const std::vector<double>& a_denominator,
                            const std::vector<double>& b_numerator, const std::vector<double>& b_denominator,
                            const BootstrapDraws& draws);

}  // namespace futureloc::eval
