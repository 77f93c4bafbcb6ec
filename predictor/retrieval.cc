#include "predictor/retrieval.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include <Eigen/Eigenvalues>

#include "core/error.h"

namespace futureloc::predictor {

float SquaredDistance(const float* a, const float* b, int dimensions) {
  // Eight partial sums in a fixed order: vectorisable without -ffast-math,
  // and the same bits in every search.
  float partial[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  int i = 0;
  for (; i + 8 <= dimensions; i += 8)
    for (int lane = 0; lane < 8; ++lane) {
      const float d = a[i + lane] - b[i + lane];
      partial[lane] += d * d;
    }
  for (; i < dimensions; ++i) {
    const float d = a[i] - b[i];
    partial[0] += d * d;
  }
  return ((partial[0] + partial[1]) + (partial[2] + partial[3])) + ((partial[4] + partial[5]) + (partial[6] + partial[7]));
}

namespace {

bool Closer(const Neighbour& a, const Neighbour& b) {
  return a.squared_distance < b.squared_distance || (a.squared_distance == b.squared_distance && a.index < b.index);
}

}  // namespace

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
  Precompute();
}

void KnnIndex::Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection) {
  FL_CHECK(mean.size() == features.cols() && projection.rows() == features.cols());
  features_ = std::move(features);
  mean_ = std::move(mean);
  projection_ = std::move(projection);
  Precompute();
}

void KnnIndex::Precompute() {
  const Eigen::Index n = features_.rows();
  projected_.resize(n, projection_.cols());
  projected_norms_.resize(n);
  residual_norms_.resize(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::VectorXf centred = features_.row(r).transpose() - mean_;
    const Eigen::VectorXf p = projection_.transpose() * centred;
    projected_.row(r) = p.transpose();
    projected_norms_(r) = p.squaredNorm();
    residual_norms_(r) = std::sqrt(std::max(0.0f, centred.squaredNorm() - p.squaredNorm()));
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
  const Eigen::Map<const Eigen::VectorXf> q(query, d);
  const Eigen::VectorXf centred = q - mean_;
  const Eigen::VectorXf qp = projection_.transpose() * centred;
  const float qp_norm = qp.squaredNorm();
  const float q_residual = std::sqrt(std::max(0.0f, centred.squaredNorm() - qp_norm));
  // Lower bounds for all rows in one pass; the expansion ||a||^2 + ||b||^2 -
  // 2 a.b loses a little to rounding, so each bound is lowered by a margin
  // that covers float error (relative 1e-5 of the norms).
  const Eigen::VectorXf dots = projected_ * qp;
  std::vector<std::pair<float, uint32_t>> bounds(n);
  for (size_t r = 0; r < n; ++r) {
    const float norms = projected_norms_(static_cast<Eigen::Index>(r)) + qp_norm;
    const float residual = q_residual - residual_norms_(static_cast<Eigen::Index>(r));
    const float bound = norms - 2.0f * dots(static_cast<Eigen::Index>(r)) + residual * residual;
    bounds[r] = {bound - 1e-5f * (norms + residual * residual) - 1e-6f, static_cast<uint32_t>(r)};
  }
  // Best k so far, worst on top.
  std::priority_queue<Neighbour, std::vector<Neighbour>, decltype(&Closer)> best(Closer);
  size_t evaluated = 0;
  size_t position = 0;
  size_t chunk = std::max<size_t>(4 * keep, 256);
  bool done = false;
  while (!done && position < n) {
    const size_t end = std::min(n, position + chunk);
    std::nth_element(bounds.begin() + static_cast<std::ptrdiff_t>(position), bounds.begin() + static_cast<std::ptrdiff_t>(end - 1),
                     bounds.end());
    std::sort(bounds.begin() + static_cast<std::ptrdiff_t>(position), bounds.begin() + static_cast<std::ptrdiff_t>(end));
    for (size_t i = position; i < end; ++i) {
      if (best.size() == keep && bounds[i].first > best.top().squared_distance) {
        done = true;  // every later bound is at least this one
        break;
      }
      const uint32_t r = bounds[i].second;
      const Neighbour candidate{r, SquaredDistance(query, features_.row(r).data(), d)};
      ++evaluated;
      if (best.size() < keep) {
        best.push(candidate);
      } else if (Closer(candidate, best.top())) {
        best.pop();
        best.push(candidate);
      }
    }
    position = end;
    chunk *= 2;
  }
  if (stats) stats->exact_distances = evaluated;
  std::vector<Neighbour> result(best.size());
  for (size_t i = result.size(); i-- > 0;) {
    result[i] = best.top();
    best.pop();
  }
  return result;
}

}  // namespace futureloc::predictor
