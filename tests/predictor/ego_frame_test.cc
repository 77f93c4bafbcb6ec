#include "predictor/ego_frame.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/geometry.h"

namespace futureloc::predictor {
namespace {

// The ground's up direction seen from a camera with this attitude.
GroundPlaneModel PlaneFor(double pitch, double roll, double height) {
  const Eigen::Matrix3d world_from_camera = WorldFromCameraRotation(0.3, pitch, roll);
  return {world_from_camera.transpose() * Eigen::Vector3d::UnitY(), height};
}

TEST(EgoFrame, RecoversPitchRollAndHeight) {
  for (double pitch : {-0.2, 0.0, 0.15, 0.5, 1.2})
    for (double roll : {-0.1, 0.0, 0.07}) {
      const EgoFrame frame = EgoFrame::FromGroundPlane(PlaneFor(pitch, roll, 1.65));
      EXPECT_NEAR(frame.pitch, pitch, 1e-9);
      EXPECT_NEAR(frame.roll, roll, 1e-9);
      EXPECT_DOUBLE_EQ(frame.eye_height, 1.65);
      EXPECT_TRUE(IsRigid(frame.camera_from_ego));
    }
}

TEST(EgoFrame, AxesFollowThePaper) {
  const double pitch = 0.3;
  const EgoFrame frame = EgoFrame::FromGroundPlane(PlaneFor(pitch, 0.0, 1.5));
  // The eye is h above the feet, on the ego Y axis.
  const Eigen::Vector3d eye_ego = frame.ego_from_camera() * Eigen::Vector3d::Zero();
  EXPECT_NEAR((eye_ego - Eigen::Vector3d(0.0, 1.5, 0.0)).norm(), 0.0, 1e-12);
  // Straight ahead on the ground is +Z: it projects to the image's centre column, below the centre when looking down.
  const Eigen::Vector3d ahead = frame.CameraFromGround(0.0, 3.0);
  EXPECT_NEAR(ahead.x(), 0.0, 1e-12);
  EXPECT_GT(ahead.z(), 0.0);
  // +X is to the wearer's left: the image's left half (negative camera x).
  const Eigen::Vector3d left = frame.CameraFromGround(1.0, 3.0);
  EXPECT_LT(left.x(), 0.0);
  // The ground point straight ahead at distance h / tan(pitch) lies on the optical axis.
  const Eigen::Vector3d on_axis = frame.CameraFromGround(0.0, 1.5 / std::tan(pitch));
  EXPECT_NEAR(on_axis.x(), 0.0, 1e-9);
  EXPECT_NEAR(on_axis.y(), 0.0, 1e-9);
}

TEST(EgoFrame, LookingStraightDownStillHasAForwardDirection) {
  const EgoFrame frame = EgoFrame::FromGroundPlane(PlaneFor(M_PI / 2, 0.0, 1.6));
  EXPECT_NEAR(frame.pitch, M_PI / 2, 1e-9);
  EXPECT_TRUE(IsRigid(frame.camera_from_ego));
  // Forward is the image's up direction.
  EXPECT_LT(frame.CameraFromGround(0.0, 1.0).y(), 0.0);
}

TEST(EgoFrame, RejectsImpossiblePlanes) {
  EXPECT_THROW(EgoFrame::FromGroundPlane({Eigen::Vector3d(0, -2, 0), 1.6}), InputError);
  EXPECT_THROW(EgoFrame::FromGroundPlane({Eigen::Vector3d(0, -1, 0), -1.0}), InputError);
  EXPECT_THROW(EgoFrame::FromGroundPlane({Eigen::Vector3d(0, NAN, 0), 1.6}), InputError);
}

}  // namespace
}  // namespace futureloc::predictor
