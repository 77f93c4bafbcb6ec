// Exact k-nearest-neighbour retrieval of EgoSpace maps (the paper's Section
// 4: "k-nearest neighbors are found", within one of 3 gaze pitch bins).
//
// The index is exact: it returns the same neighbours as brute force (ties
// broken by the smaller index). It prunes with a lower bound instead of
// approximating. The features are projected on their leading principal
// directions P (m of D); for a query q and a stored x,
//   ||q - x||^2 = ||P^T (q - x)||^2 + ||R (q - x)||^2
//              >= ||P^T q - P^T x||^2 + (||R q|| - ||R x||)^2,
// with R the projection on the rest (triangle inequality). Two such bounds
// are used: a coarse one from the first 24 principal directions, stored as
// 16-bit integers (with the quantisation error subtracted, so it stays a
// lower bound) and computed for every stored map in one pass over 48 bytes
// per map, and a fine one from all m (default 128); maps are visited in increasing order of the
// coarse bound in batches, the fine bound is computed for each batch, and the
// exact distance in increasing order of the fine bound while it is below the
// k-th best distance so far; the search ends when no coarse bound is. Why not a kd-tree: EgoSpace maps have
// 768 dimensions, where kd-trees (nanoflann, FLANN's single tree) degrade to
// a slow brute force; graph indexes (hnswlib) are approximate and their
// recall must be measured. docs/performance.md records the comparison.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace futureloc::predictor {

using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Neighbour {
  uint32_t index = 0;
  float squared_distance = 0.0f;
  bool operator==(const Neighbour&) const = default;
};

struct SearchStats {
  size_t fine_bounds = 0;      // m-dimensional bounds computed
  size_t exact_distances = 0;  // full-dimensional distances computed
};

class KnnIndex {
 public:
  struct Options {
    int projection_dims = 128;
    int max_projection_fit_rows = 20000;  // rows used to fit the projection (any projection keeps it exact)
  };

  KnnIndex() = default;
  void Build(FeatureMatrix features, const Options& options);
  void Build(FeatureMatrix features) { Build(std::move(features), Options()); }

  size_t size() const { return static_cast<size_t>(features_.rows()); }
  int dimensions() const { return static_cast<int>(features_.cols()); }
  const FeatureMatrix& features() const { return features_; }

  // The k nearest rows to `query` (dimensions() floats), nearest first.
  std::vector<Neighbour> Search(const float* query, int k, SearchStats* stats = nullptr) const;
  // The reference: every distance, then a partial sort.
  std::vector<Neighbour> SearchBruteForce(const float* query, int k) const;

  // For model files: the pieces Build computes.
  const Eigen::VectorXf& mean() const { return mean_; }
  const Eigen::MatrixXf& projection() const { return projection_; }
  const FeatureMatrix& projected() const { return projected_; }
  // Rebuilds the index from saved pieces, recomputing the projection.
  void Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection);
  // The same with the saved projected coordinates, which spares the one
  // large matrix product of a load (100k maps x 1024 x 128). They are checked
  // against a recomputation on an evenly strided sample of rows; false when
  // they disagree (the search's bounds would no longer hold).
  [[nodiscard]] bool Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection,
                             FeatureMatrix projected);

 private:
  void Project();        // projected_ = (features_ - mean_) P
  void DeriveBounds();   // residual norms and the coarse codes, from projected_

  FeatureMatrix features_;     // N x D
  Eigen::VectorXf mean_;       // D
  Eigen::MatrixXf projection_; // D x m, orthonormal columns
  int coarse_dims_ = 0;                // m1 = min(24, m)
  int coarse_stride_ = 0;              // m1 rounded up to 8
  std::vector<int16_t> coarse_;        // N x stride: the first m1 coordinates of P^T (x - mean) / coarse_scale_, rounded
  float coarse_scale_ = 1.0f;
  float coarse_max_norm_ = 0.0f;       // largest ||quantised row|| * scale
  Eigen::VectorXf coarse_residuals_;   // sqrt(||x - mean||^2 - ||first m1 coordinates||^2)
  FeatureMatrix projected_;            // N x m: P^T (x - mean)
  Eigen::VectorXf residual_norms_;     // ||R (x - mean)|| for the full projection
};

// The squared Euclidean distance both searches use, so that their results
// agree to the last bit.
float SquaredDistance(const float* a, const float* b, int dimensions);

}  // namespace futureloc::predictor
