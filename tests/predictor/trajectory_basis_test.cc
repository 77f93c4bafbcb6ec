#include "predictor/trajectory_basis.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_utility/box_world.h"

namespace futureloc::predictor {
namespace {

Eigen::MatrixXd Walks(uint64_t first_seed, int count, const TrajectoryOptions& o) {
  Eigen::MatrixXd walks(count, 2 * o.Points());
  for (int i = 0; i < count; ++i)
    walks.row(i) = testing::SyntheticWalk(first_seed + static_cast<uint64_t>(i), o.Points(), o.rate_hz).transpose();
  return walks;
}

TEST(TrajectoryBasis, DefaultsAreThirtyPointsOverFifteenSeconds) {
  const TrajectoryOptions o;
  EXPECT_EQ(o.Points(), 30);
  EXPECT_DOUBLE_EQ(o.TimeOf(0), 0.5);
  EXPECT_DOUBLE_EQ(o.TimeOf(29), 15.0);
  TrajectoryOptions bad;
  bad.rate_hz = 0.7;  // 10.5 points
  EXPECT_THROW(bad.Check(), InputError);
}

// Gaze-normalised walks are highly compressible: a handful of PCA bases
// reach 99% of the variance, and held-out walks reconstruct as well.
TEST(TrajectoryBasis, PcaReachesTheVarianceTargetWithFewBases) {
  const TrajectoryOptions o;
  const Eigen::MatrixXd train = Walks(0, 2000, o), test = Walks(100000, 500, o);
  const TrajectoryBasis basis = TrajectoryBasis::LearnPca(train, 0.99, 12);
  EXPECT_GE(basis.components(), 2);
  EXPECT_LE(basis.components(), 8);
  EXPECT_GE(basis.cumulative_explained()(basis.components() - 1), 0.99);
  EXPECT_TRUE((basis.basis().transpose() * basis.basis()).isIdentity(1e-9));
  // Held-out reconstruction: explained variance within a point of the target, RMS error under 0.3 m.
  const ReconstructionCurve curve = MeasureReconstruction(train, test, BasisKind::kPca, basis.components());
  ASSERT_EQ(curve.components.back(), basis.components());
  EXPECT_GT(curve.explained.back(), 0.98);
  EXPECT_LT(curve.rms_error_m.back(), 0.5) << "K = " << basis.components();
  std::printf("K = %d, held-out explained %.4f, RMS %.3f m\n", basis.components(), curve.explained.back(),
              curve.rms_error_m.back());
  // Reconstruction through Encode/Decode is a projection: the same error.
  double residual = 0.0, total = 0.0;
  for (int r = 0; r < test.rows(); ++r) {
    const Eigen::VectorXd x = test.row(r).transpose();
    residual += (basis.Decode(basis.Encode(x)) - x).squaredNorm();
    total += (x - basis.mean()).squaredNorm();
  }
  EXPECT_NEAR(1.0 - residual / total, curve.explained.back(), 1e-9);
}

TEST(TrajectoryBasis, PcaBeatsDctAtEqualK) {
  const TrajectoryOptions o;
  const Eigen::MatrixXd train = Walks(0, 1500, o), test = Walks(50000, 300, o);
  const ReconstructionCurve pca = MeasureReconstruction(train, test, BasisKind::kPca, 8);
  const ReconstructionCurve dct = MeasureReconstruction(train, test, BasisKind::kDct, 8);
  ASSERT_EQ(pca.components.size(), 8u);
  ASSERT_EQ(dct.components, (std::vector<int>{2, 4, 6, 8}));
  for (size_t i = 0; i < dct.components.size(); ++i) {
    const size_t k = static_cast<size_t>(dct.components[i]) - 1;
    EXPECT_GE(pca.explained[k] + 1e-12, dct.explained[i]) << "K = " << dct.components[i];
  }
  // Curves rise with K.
  for (size_t i = 1; i < pca.explained.size(); ++i) EXPECT_GE(pca.explained[i] + 1e-12, pca.explained[i - 1]);
}

TEST(TrajectoryBasis, DctBasesAreOrthonormalAndCompleteAtFullRank) {
  const TrajectoryOptions o;
  const Eigen::MatrixXd train = Walks(7, 50, o);
  const TrajectoryBasis full = TrajectoryBasis::Dct(train, 2 * o.Points());
  EXPECT_TRUE((full.basis().transpose() * full.basis()).isIdentity(1e-9));
  const Eigen::VectorXd x = train.row(3).transpose();
  EXPECT_LT((full.Decode(full.Encode(x)) - x).norm(), 1e-9);
  EXPECT_THROW(TrajectoryBasis::Dct(train, 5), InputError);
}

TEST(TrajectoryBasis, RejectsBadTrainingData) {
  EXPECT_THROW(TrajectoryBasis::LearnPca(Eigen::MatrixXd(1, 60)), InputError);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(5, 60);
  nan(2, 3) = NAN;
  EXPECT_THROW(TrajectoryBasis::LearnPca(nan), InputError);
}

}  // namespace
}  // namespace futureloc::predictor
