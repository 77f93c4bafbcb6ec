#include "predictor/retrieval.h"

#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <array>
#include <cstring>
#include <cmath>
#include <memory>
#include <limits>
#include <queue>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace futureloc::predictor {

namespace {

constexpr long kCoarseRange = 8191;

// Sum of squared differences of int16 vectors (length a multiple of 8, at
// most 24, coordinates within +-kCoarseRange), exact: each 32-bit lane sums
// at most 6 squares of at most 16382^2, below 2^31; the lanes add in 64 bits.
int64_t IntegerSquaredDistance(const int16_t* a, const int16_t* b, int length) {
#if defined(__SSE2__)
  __m128i sum = _mm_setzero_si128();
  for (int i = 0; i < length; i += 8) {
    const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i));
    const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + i));
    const __m128i d = _mm_sub_epi16(x, y);
    sum = _mm_add_epi32(sum, _mm_madd_epi16(d, d));
  }
  int32_t lanes[4];
  _mm_storeu_si128(reinterpret_cast<__m128i*>(lanes), sum);
  return (int64_t{lanes[0]} + lanes[1]) + (int64_t{lanes[2]} + lanes[3]);
#else
  int64_t sum = 0;
  for (int i = 0; i < length; ++i) {
    const int64_t d = static_cast<int64_t>(a[i]) - b[i];
    sum += d * d;
  }
  return sum;
#endif
}

// SquaredDistance with early abandoning: the same lanes in the same order
// (so the same bits when it completes), with a check every 128 dimensions;
// returns +inf once the partial sum exceeds `limit`. Float addition of
// non-negative terms is monotone, so a partial sum above the limit proves
// the full one is too.
float SquaredDistanceBounded(const float* a, const float* b, int dimensions, float limit) {
  using Lanes = float __attribute__((vector_size(16)));
  Lanes sum0 = {0, 0, 0, 0}, sum1 = {0, 0, 0, 0};
  const auto reduce = [&] {
    float partial[8];
    std::memcpy(partial, &sum0, sizeof(sum0));
    std::memcpy(partial + 4, &sum1, sizeof(sum1));
    return std::array<float, 8>{partial[0], partial[1], partial[2], partial[3],
                                partial[4], partial[5], partial[6], partial[7]};
  };
  int i = 0;
  while (i + 8 <= dimensions) {
    const int block_end = std::min(dimensions - dimensions % 8, i + 128);
    for (; i < block_end; i += 8) {
      Lanes x0, y0, x1, y1;
      std::memcpy(&x0, a + i, sizeof(x0));
      std::memcpy(&y0, b + i, sizeof(y0));
      std::memcpy(&x1, a + i + 4, sizeof(x1));
      std::memcpy(&y1, b + i + 4, sizeof(y1));
      const Lanes d0 = x0 - y0, d1 = x1 - y1;
      sum0 += d0 * d0;
      sum1 += d1 * d1;
    }
    if (i + 8 <= dimensions) {
      const std::array<float, 8> p = reduce();
      if (((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7])) > limit)
        return std::numeric_limits<float>::infinity();
    }
  }
  std::array<float, 8> p = reduce();
  for (; i < dimensions; ++i) {
    const float delta = a[i] - b[i];
    p[0] += delta * delta;
  }
  return ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
}

bool Closer(const Neighbour& a, const Neighbour& b) {
  return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.index < b.index);
}

}  // namespace

// Eight partial sums in two 4-lane vectors (GCC vector extension: SSE on
// baseline x86-64) and a fixed reduction: fast without -ffast-math, and the
// same bits in every search. (One 8-lane vector is 3x slower on baseline
// x86-64, where GCC splits it badly.) With no limit, the bounded version's
// checks never fire, so both searches share one summation order.
float SquaredDistance(const float* a, const float* b, int dimensions) {
  return SquaredDistanceBounded(a, b, dimensions, std::numeric_limits<float>::infinity());
}

void KnnIndex::Build(FeatureMatrix features, const Options& options) {
  FL_CHECK(options.projection_dims >= 1 && options.max_projection_fit_rows >= 2);
  features_ = std::move(features);
  const Eigen::Index n = features_.rows(), d = features_.cols();
  const int m = static_cast<int>(std::min<Eigen::Index>({options.projection_dims, d, std::max<Eigen::Index>(n - 1, 1)}));
  mean_ = n > 0 ? Eigen::VectorXf(features_.colwise().mean().transpose()) : Eigen::VectorXf::Zero(d);
  if (n >= 2) {
    // Principal directions from an evenly strided subset (deterministic).
    const Eigen::Index fit_rows = std::min<Eigen::Index>(n, options.max_projection_fit_rows);
    Eigen::MatrixXd sample(fit_rows, d);
    for (Eigen::Index r = 0; r < fit_rows; ++r)
      sample.row(r) = (features_.row(r * n / fit_rows).transpose() - mean_).cast<double>().transpose();
    const Eigen::MatrixXd covariance = sample.transpose() * sample;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
    projection_ = solver.eigenvectors().rightCols(m).rowwise().reverse().cast<float>();
  } else {
    projection_ = Eigen::MatrixXf::Identity(d, m);
  }
  Project();
  DeriveBounds();
}

void KnnIndex::Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection) {
  FL_CHECK(mean.size() == features.cols() && projection.rows() == features.cols());
  features_ = std::move(features);
  mean_ = std::move(mean);
  projection_ = std::move(projection);
  Project();
  DeriveBounds();
}

bool KnnIndex::Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection,
                       FeatureMatrix projected) {
  FL_CHECK(mean.size() == features.cols() && projection.rows() == features.cols());
  if (projected.rows() != features.rows() || projected.cols() != projection.cols()) return false;
  const Eigen::Index n = features.rows();
  constexpr Eigen::Index kCheckedRows = 256;
  for (Eigen::Index s = 0; s < std::min(n, kCheckedRows); ++s) {
    const Eigen::Index r = s * n / std::min(n, kCheckedRows);
    const Eigen::VectorXf centred = features.row(r).transpose() - mean;
    const Eigen::VectorXf expected = projection.transpose() * centred;
    const float tolerance = 1e-4f * (1.0f + centred.norm());
    if (!((expected - projected.row(r).transpose()).cwiseAbs().maxCoeff() <= tolerance)) return false;
  }
  features_ = std::move(features);
  mean_ = std::move(mean);
  projection_ = std::move(projection);
  projected_ = std::move(projected);
  DeriveBounds();
  return true;
}

void KnnIndex::Project() {
  const Eigen::Index n = features_.rows(), m = projection_.cols();
  projected_.resize(n, m);
  // Blocks of rows through one matrix product each (row by row, projecting
  // 100k maps takes seconds).
  constexpr Eigen::Index kBlock = 1024;
  for (Eigen::Index start = 0; start < n; start += kBlock) {
    const Eigen::Index rows = std::min(kBlock, n - start);
    const FeatureMatrix centred = features_.middleRows(start, rows).rowwise() - mean_.transpose();
    projected_.middleRows(start, rows).noalias() = centred * projection_;
  }
}

void KnnIndex::DeriveBounds() {
  const Eigen::Index n = features_.rows(), m = projection_.cols();
  coarse_dims_ = static_cast<int>(std::min<Eigen::Index>(24, m));  // 24 at most: see IntegerSquaredDistance
  coarse_stride_ = (coarse_dims_ + 7) / 8 * 8;
  coarse_residuals_.resize(n);
  residual_norms_.resize(n);
  float largest = 0.0f;
  for (Eigen::Index r = 0; r < n; ++r) {
    const float total = (features_.row(r) - mean_.transpose()).squaredNorm();
    const float coarse_norm = projected_.row(r).head(coarse_dims_).squaredNorm();
    coarse_residuals_(r) = std::sqrt(std::max(0.0f, total - coarse_norm));
    residual_norms_(r) = std::sqrt(std::max(0.0f, total - projected_.row(r).squaredNorm()));
    largest = std::max(largest, projected_.row(r).head(coarse_dims_).cwiseAbs().maxCoeff());
  }
  // 16-bit coarse coordinates in [-kCoarseRange, kCoarseRange]: differences
  // fit int16 and a row's sum of squares fits int32.
  coarse_scale_ = largest > 0.0f ? largest / kCoarseRange : 1.0f;
  coarse_.assign(static_cast<size_t>(n) * static_cast<size_t>(coarse_stride_), 0);
  coarse_max_norm_ = 0.0f;
  for (Eigen::Index r = 0; r < n; ++r) {
    double norm2 = 0.0;
    for (int c = 0; c < coarse_dims_; ++c) {
      const long v = std::lround(projected_(r, c) / coarse_scale_);
      const auto q = static_cast<int16_t>(std::clamp<long>(v, -kCoarseRange, kCoarseRange));
      coarse_[static_cast<size_t>(r) * static_cast<size_t>(coarse_stride_) + static_cast<size_t>(c)] = q;
      norm2 += static_cast<double>(q) * q;
    }
    coarse_max_norm_ = std::max(coarse_max_norm_, static_cast<float>(std::sqrt(norm2)) * coarse_scale_);
  }
}

std::vector<Neighbour> KnnIndex::SearchBruteForce(const float* query, int k) const {
  const int d = dimensions();
  std::vector<Neighbour> all(size());
  for (size_t r = 0; r < all.size(); ++r)
    all[r] = {static_cast<uint32_t>(r), SquaredDistance(query, features_.row(static_cast<Eigen::Index>(r)).data(), d)};
  const size_t keep = std::min(all.size(), static_cast<size_t>(std::max(k, 0)));
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(keep), all.end(), Closer);
  all.resize(keep);
  return all;
}

std::vector<Neighbour> KnnIndex::Search(const float* query, int k, SearchStats* stats) const {
  const size_t n = size();
  const size_t keep = std::min(n, static_cast<size_t>(std::max(k, 0)));
  if (keep == 0) return {};
  const int d = dimensions();
  const Eigen::Index m = projection_.cols();
  const Eigen::Map<const Eigen::VectorXf> q(query, d);
  const Eigen::VectorXf centred = q - mean_;
  const Eigen::VectorXf qp = projection_.transpose() * centred;
  const float q_total = centred.squaredNorm();
  const float q_residual = std::sqrt(std::max(0.0f, q_total - qp.squaredNorm()));
  // The query's coarse coordinates, quantised like the rows, and the error
  // bound that keeps the integer distance a lower bound: with a = P1 (q - x)
  // and a~ its quantised form, ||a|| >= ||a~|| - e where e is the query's
  // quantisation error plus the rows' (at most scale/2 per coordinate), so
  // ||a||^2 >= ||a~||^2 - 2 e A with A >= ||a~||.
  const int m1 = coarse_dims_, stride = coarse_stride_;
  std::array<int16_t, 128> q_coarse{};
  FL_CHECK(stride <= 128);
  float q_error2 = 0.0f, q_coarse_norm2 = 0.0f, q_quantised_norm = 0.0f;
  for (int c = 0; c < m1; ++c) {
    const long v = std::clamp<long>(std::lround(qp(c) / coarse_scale_), -kCoarseRange, kCoarseRange);
    q_coarse[static_cast<size_t>(c)] = static_cast<int16_t>(v);
    const float error = qp(c) - static_cast<float>(v) * coarse_scale_;
    q_error2 += error * error;
    q_coarse_norm2 += qp(c) * qp(c);
    q_quantised_norm += static_cast<float>(v) * static_cast<float>(v);
  }
  const float error = std::sqrt(q_error2) + 0.5f * coarse_scale_ * std::sqrt(static_cast<float>(m1));
  const float reach = std::sqrt(q_quantised_norm) * coarse_scale_ + coarse_max_norm_;
  const float slack = 2.0f * error * reach;
  const float scale2 = coarse_scale_ * coarse_scale_;
  const float q_coarse_residual = std::sqrt(std::max(0.0f, q_total - q_coarse_norm2));
  // Coarse bounds for all rows in one pass, with a histogram of their float
  // bit patterns, which order like the values for non-negative floats: the
  // top 11 bits (exponent and 3 mantissa bits) give 2048 buckets of
  // relative width 1/8, without a pass to find the range.
  constexpr int kBuckets = 2048;
  std::array<uint32_t, kBuckets> histogram{};
  // Per-thread scratch, reused: a fresh buffer of this size would come from
  // mmap and cost page faults on every query.
  thread_local std::vector<float> bounds_storage;
  thread_local std::vector<std::pair<float, uint32_t>> candidates;
  if (bounds_storage.size() < n) bounds_storage.resize(n);
  float* bounds = bounds_storage.data();
  const auto bucket_of = [](float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    return bits >> 20;  // sign bit 0 for the non-negative bounds
  };
  const int16_t* rows = coarse_.data();
  for (size_t r = 0; r < n; ++r) {
    const int64_t integer = IntegerSquaredDistance(q_coarse.data(), rows + r * static_cast<size_t>(stride), stride);
    const float residual = q_coarse_residual - coarse_residuals_(static_cast<Eigen::Index>(r));
    // And a margin for float rounding.
    const float bound = std::max(0.0f, static_cast<float>(integer) * scale2 - slack) + residual * residual;
    bounds[r] = std::max(0.0f, bound * (1.0f - 1e-5f) - 1e-6f);
    ++histogram[bucket_of(bounds[r])];
  }
  // Best k so far, worst on top.
  std::priority_queue<Neighbour, std::vector<Neighbour>, decltype(&Closer)> best(Closer);
  size_t fine = 0, evaluated = 0;
  const auto kth = [&] { return best.size() == keep ? best.top().squared_distance : std::numeric_limits<float>::infinity(); };
  // One round over a candidate set: fine bounds for all of them (a tight
  // loop whose independent memory reads overlap), then exact distances in
  // increasing order of the fine bound (the nearest first, so the k-th best
  // distance falls fast), until a fine bound passes the k-th best distance.
  const auto round = [&](std::vector<std::pair<float, uint32_t>>& set) {
    for (auto& [bound, row] : set) {
      const float residual = q_residual - residual_norms_(row);
      const float projected = SquaredDistance(qp.data(), projected_.row(row).data(), static_cast<int>(m));
      bound = std::max(bound, (projected + residual * residual) * (1.0f - 1e-5f) - 1e-6f);
    }
    fine += set.size();
    std::sort(set.begin(), set.end());
    for (const auto& [bound, row] : set) {
      if (bound > kth()) break;
      const Neighbour candidate{row, SquaredDistanceBounded(query, features_.row(row).data(), d, kth())};
      ++evaluated;
      if (best.size() < keep) {
        best.push(candidate);
      } else if (Closer(candidate, best.top())) {
        best.pop();
        best.push(candidate);
      }
    }
  };
  // Round 1: about the `first` rows with the smallest coarse bounds (whole
  // histogram buckets), gathered in one pass.
  const size_t first = std::min(n, std::max<size_t>(8 * keep, 512));
  size_t cumulative = 0;
  uint32_t bucket = 0;
  while (bucket + 1 < kBuckets && cumulative + histogram[bucket] < first) cumulative += histogram[bucket++];
  cumulative += histogram[bucket];
  candidates.clear();
  candidates.reserve(cumulative);
  for (size_t r = 0; r < n; ++r)
    if (bucket_of(bounds[r]) <= bucket) candidates.emplace_back(bounds[r], static_cast<uint32_t>(r));
  round(candidates);
  // Round 2: the rows of later buckets whose coarse bound is still below
  // the k-th best distance (none when round 1's buckets reach past it).
  if (candidates.size() < n) {
    const float limit = kth();
    candidates.clear();
    for (size_t r = 0; r < n; ++r)
      if (bucket_of(bounds[r]) > bucket && bounds[r] <= limit) candidates.emplace_back(bounds[r], static_cast<uint32_t>(r));
    round(candidates);
  }
  if (stats) stats->fine_bounds = fine;
  if (stats) stats->exact_distances = evaluated;
  std::vector<Neighbour> result(best.size());
  for (size_t i = result.size(); i-- > 0;) {
    result[i] = best.top();
    best.pop();
  }
  return result;
}

}  // namespace futureloc::predictor
