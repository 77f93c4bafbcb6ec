// Exact k-nearest-neighbour retrieval of EgoSpace maps (the paper's Section
// 4: "k-nearest neighbors are found", within one of 3 gaze pitch bins).
//
// The index is exact: it returns the same neighbours as brute force (ties
// broken by the smaller index). It prunes with a lower bound instead of
// approximating. The features are projected on their leading principal
// directions P (m of D); for a query q and a stored x,
//   ||q - x||^2 = ||P^T (q - x)||^2 + ||R (q - x)||^2
//              >= ||P^T q - P^T x||^2 + (||R q|| - ||R x||)^2,
// with R the projection on the rest (triangle inequality). The bound is
// computed for every stored map with one m-dimensional pass, and exact
// distances only for maps in increasing order of the bound until the bound
// passes the k-th best exact distance. Why not a kd-tree: EgoSpace maps have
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
  size_t exact_distances = 0;  // full-dimensional distances computed
};

class KnnIndex {
 public:
  struct Options {
    int projection_dims = 32;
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
  void Restore(FeatureMatrix features, Eigen::VectorXf mean, Eigen::MatrixXf projection);

 private:
  void Precompute();

  FeatureMatrix features_;     // N x D
  Eigen::VectorXf mean_;       // D
  Eigen::MatrixXf projection_; // D x m, orthonormal columns
  FeatureMatrix projected_;    // N x m: P^T (x - mean)
  Eigen::VectorXf projected_norms_;  // ||P^T (x - mean)||^2
  Eigen::VectorXf residual_norms_;   // ||R (x - mean)||
};

// The squared Euclidean distance both searches use, so that their results
// agree to the last bit.
float SquaredDistance(const float* a, const float* b, int dimensions);

}  // namespace futureloc::predictor
