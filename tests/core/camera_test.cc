#include "core/camera.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/error.h"

namespace futureloc {
namespace {

TEST(Camera, FieldOfViewRoundTrips) {
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);
  EXPECT_NEAR(camera.HorizontalFovDeg(), 90.0, 1e-9);
  EXPECT_NEAR(camera.fx, 320.0, 1e-9);
  EXPECT_NEAR(camera.cx, 319.5, 1e-12);
  EXPECT_NO_THROW(camera.Check());
}

TEST(Camera, ProjectInvertsUnproject) {
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(640, 480, 70.0);
  for (double u : {0.0, 100.25, 639.0})
    for (double v : {0.0, 240.0, 479.0})
      for (double depth : {0.3, 5.0, 80.0}) {
        const Eigen::Vector3d p = camera.Unproject(u, v, depth);
        EXPECT_NEAR(p.z(), depth, 1e-12);
        const Eigen::Vector2d pixel = camera.Project(p);
        EXPECT_NEAR(pixel.x(), u, 1e-9);
        EXPECT_NEAR(pixel.y(), v, 1e-9);
        EXPECT_TRUE(camera.InImage(pixel));
      }
  EXPECT_FALSE(camera.InImage({-0.6, 10}));
  EXPECT_FALSE(camera.InImage({10, 479.6}));
}

TEST(Camera, ScaledKeepsPixelEdges) {
  const PinholeCamera camera = PinholeCamera::FromHorizontalFov(1280, 960, 70.0);
  const PinholeCamera half = camera.Scaled(0.5);
  EXPECT_EQ(half.width, 640);
  EXPECT_EQ(half.height, 480);
  EXPECT_NEAR(half.HorizontalFovDeg(), camera.HorizontalFovDeg(), 1e-9);
  EXPECT_NEAR(half.cx, 319.5, 1e-12);
}

TEST(Camera, CheckRejectsImpossibleIntrinsics) {
  PinholeCamera good = PinholeCamera::FromHorizontalFov(640, 480, 70.0);
  const auto expect_bad = [](const PinholeCamera& c) { EXPECT_THROW(c.Check("cam.json"), InputError); };
  PinholeCamera c = good;
  c.width = 0;
  expect_bad(c);
  c = good;
  c.height = -5;
  expect_bad(c);
  c = good;
  c.width = kMaxImageSide + 1;
  expect_bad(c);
  c = good;
  c.fx = std::nan("");
  expect_bad(c);
  c = good;
  c.fy = -1.0;
  expect_bad(c);
  c = good;
  c.cx = 5000.0;
  expect_bad(c);
  c = good;
  c.fx = 1e-3;  // a 180-degree field of view
  expect_bad(c);
  try {
    c.Check("cam.json");
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cam.json: ", 0), 0u);
  }
}

}  // namespace
}  // namespace futureloc
