#include "core/geometry.h"

#include <gtest/gtest.h>

namespace futureloc {
namespace {

TEST(Geometry, LevelCameraLooksAlongItsHeading) {
  const Eigen::Matrix3d r = WorldFromCameraRotation(0.0, 0.0, 0.0);
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d(0, 0, 1)));   // forward = +Z
  EXPECT_TRUE(r.col(1).isApprox(Eigen::Vector3d(0, -1, 0)));  // image down = world down
  EXPECT_TRUE(r.col(0).isApprox(Eigen::Vector3d(-1, 0, 0)));  // image right = -X (X is to the left)
  EXPECT_TRUE(IsRigid(MakeRigid(r, Eigen::Vector3d::Zero())));
}

TEST(Geometry, YawPitchRollFollowTheirConventions) {
  const Eigen::Matrix3d yawed = WorldFromCameraRotation(M_PI / 2, 0.0, 0.0);
  EXPECT_TRUE(yawed.col(2).isApprox(Eigen::Vector3d(1, 0, 0)));  // positive yaw turns to +X
  EXPECT_NEAR(HeadingOf(yawed.col(2)), M_PI / 2, 1e-12);
  const Eigen::Matrix3d pitched = WorldFromCameraRotation(0.0, DegToRad(30), 0.0);
  EXPECT_NEAR(pitched.col(2).y(), -0.5, 1e-12);  // looking down
  const Eigen::Matrix3d rolled = WorldFromCameraRotation(0.0, 0.0, DegToRad(10));
  EXPECT_LT(rolled.col(0).y(), 0.0);  // image x axis tips down
  for (double yaw : {-2.0, 0.3, 3.0})
    for (double pitch : {-0.4, 0.0, 0.9})
      for (double roll : {-0.2, 0.0, 0.1}) {
        const Eigen::Matrix3d m = WorldFromCameraRotation(yaw, pitch, roll);
        EXPECT_TRUE((m.transpose() * m).isIdentity(1e-12));
        EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
      }
}

TEST(Geometry, WrapAngle) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
}

TEST(Geometry, IsRigidRejectsNonFiniteAndScaled) {
  Rigid3 t = Rigid3::Identity();
  EXPECT_TRUE(IsRigid(t));
  t.linear() *= 2.0;
  EXPECT_FALSE(IsRigid(t));
  t = Rigid3::Identity();
  t.translation().x() = std::nan("");
  EXPECT_FALSE(IsRigid(t));
}

}  // namespace
}  // namespace futureloc
