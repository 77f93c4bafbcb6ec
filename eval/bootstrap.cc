#include "eval/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/random.h"

namespace futureloc::eval {
namespace {

double Ratio(const std::vector<double>& numerator, const std::vector<double>& denominator,
             const std::vector<uint32_t>* counts) {
  double n = 0.0, d = 0.0;
  for (size_t u = 0; u < numerator.size(); ++u) {
    const double w = counts ? (*counts)[u] : 1.0;
    n += w * numerator[u];
    d += w * denominator[u];
  }
  return d > 0.0 ? n / d : std::nan("");
}

}  // namespace

Interval PercentileInterval(double value, std::vector<double> samples, double confidence) {
  samples.erase(std::remove_if(samples.begin(), samples.end(), [](double v) { return !std::isfinite(v); }),
                samples.end());
  Interval out{value, std::nan(""), std::nan("")};
  if (samples.empty() || !std::isfinite(value)) return out;
  std::sort(samples.begin(), samples.end());
  const double tail = (1.0 - confidence) / 2.0;
  const auto at = [&](double q) {
    const double position = q * static_cast<double>(samples.size() - 1);
    const auto below = static_cast<size_t>(std::floor(position));
    const size_t above = std::min(below + 1, samples.size() - 1);
    return samples[below] + (position - static_cast<double>(below)) * (samples[above] - samples[below]);
  };
  out.low = at(tail);
  out.high = at(1.0 - tail);
  return out;
}

namespace {

void RequireSize(const std::vector<double>& values, const BootstrapDraws& draws) {
  if (values.size() != draws.units()) throw Error("bootstrap: per-unit values do not match the drawn units");
}

}  // namespace

void BootstrapOptions::Check() const {
  if (resamples < 100 || resamples > 1000000) throw UsageError("bootstrap: resamples must lie in [100, 1000000]");
  if (!(confidence > 0.5 && confidence < 1.0)) throw UsageError("bootstrap: the confidence must lie in (0.5, 1)");
}

BootstrapDraws::BootstrapDraws(const std::vector<int>& stratum_of_unit, const BootstrapOptions& options,
                               const std::string& stream)
    : units_(stratum_of_unit.size()), confidence_(options.confidence) {
  options.Check();
  std::map<int, std::vector<size_t>> strata;
  for (size_t u = 0; u < stratum_of_unit.size(); ++u) strata[stratum_of_unit[u]].push_back(u);
  Rng rng = Rng::Derive(options.seed, "bootstrap/" + stream);
  counts_.assign(static_cast<size_t>(options.resamples), std::vector<uint32_t>(units_, 0));
  for (std::vector<uint32_t>& counts : counts_)
    for (const auto& [stratum, members] : strata)
      for (size_t draw = 0; draw < members.size(); ++draw) ++counts[members[rng.UniformInt(members.size())]];
}

Interval RatioInterval(const std::vector<double>& numerator, const std::vector<double>& denominator,
                       const BootstrapDraws& draws) {
  RequireSize(numerator, draws);
  RequireSize(denominator, draws);
  std::vector<double> samples;
  samples.reserve(draws.counts().size());
  for (const auto& counts : draws.counts()) samples.push_back(Ratio(numerator, denominator, &counts));
  return PercentileInterval(Ratio(numerator, denominator, nullptr), std::move(samples), draws.confidence());
}

Interval DifferenceInterval(const std::vector<double>& a_numerator, const std::vector<double>& a_denominator,
                            const std::vector<double>& b_numerator, const std::vector<double>& b_denominator,
                            const BootstrapDraws& draws) {
  for (const auto* v : {&a_numerator, &a_denominator, &b_numerator, &b_denominator}) RequireSize(*v, draws);
  std::vector<double> samples;
  samples.reserve(draws.counts().size());
  for (const auto& counts : draws.counts())
    samples.push_back(Ratio(a_numerator, a_denominator, &counts) - Ratio(b_numerator, b_denominator, &counts));
  return PercentileInterval(Ratio(a_numerator, a_denominator, nullptr) - Ratio(b_numerator, b_denominator, nullptr),
                            std::move(samples), draws.confidence());
}

}  // namespace futureloc::eval
