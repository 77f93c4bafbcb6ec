#include "predictor/figures.h"

#include <algorithm>
#include <functional>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/color_map.h"
#include "core/error.h"
#include "core/opencv_bridge.h"

namespace futureloc::predictor {
namespace {

const cv::Scalar kGrey(200, 200, 200), kRed(230, 30, 30), kWhite(255, 255, 255), kBlack(0, 0, 0);

void Legend(cv::Mat& image, const std::string& text) {
  const double scale = std::clamp(image.cols / 900.0, 0.35, 0.8);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::rectangle(image, cv::Point(0, 0), cv::Point(size.width + 8, size.height + baseline + 8), kBlack, cv::FILLED);
  cv::putText(image, text, cv::Point(4, size.height + 4), cv::FONT_HERSHEY_SIMPLEX, scale, kWhite, 1, cv::LINE_AA);
}

std::vector<cv::Point> Polyline(const Trajectory2d& points, const std::function<bool(const Eigen::Vector2d&, cv::Point*)>& to_pixel,
                                bool from_origin) {
  std::vector<cv::Point> line;
  cv::Point p;
  if (from_origin && to_pixel(Eigen::Vector2d::Zero(), &p)) line.push_back(p);
  for (const Eigen::Vector2d& g : points)
    if (to_pixel(g, &p)) line.push_back(p);
  return line;
}

}  // namespace

ImageRgb8 Desaturate(const ImageRgb8& image) {
  ImageRgb8 out(image.width(), image.height(), 3, 0);
  for (size_t i = 0; i < image.size() / 3; ++i) {
    const auto grey = static_cast<uint8_t>((77 * image.data()[3 * i] + 150 * image.data()[3 * i + 1] + 29 * image.data()[3 * i + 2]) >> 8);
    for (int c = 0; c < 3; ++c) out.data()[3 * i + c] = static_cast<uint8_t>(40 + grey * 3 / 4);
  }
  return out;
}

ImageRgb8 DrawEgoSpaceFigure(const EgoSpaceMap& map, const GroundRaster& raster, int pixels_per_cell,
                             const std::vector<Trajectory2d>& predicted, const Trajectory2d* truth) {
  FL_CHECK(pixels_per_cell >= 1 && raster.Valid());
  const Image<float> values = map.Rasterize(raster);
  const ImageRgb8 small = ColorizeScalar(values, 0.0f, static_cast<float>(map.options().phi_max));
  ImageRgb8 out(small.width() * pixels_per_cell, small.height() * pixels_per_cell, 3, 0);
  cv::resize(AsMat(small), AsMat(out), AsMat(out).size(), 0, 0, cv::INTER_NEAREST);
  cv::Mat canvas = AsMat(out);
  const double scale = pixels_per_cell / raster.cell;
  const auto to_pixel = [&](const Eigen::Vector2d& g, cv::Point* p) {
    *p = cv::Point(static_cast<int>(std::lround((raster.x_extent - g.x()) * scale)),
                   static_cast<int>(std::lround((raster.z_max - g.y()) * scale)));
    return true;
  };
  const int thickness = std::max(1, pixels_per_cell / 2);
  for (const Trajectory2d& t : predicted)
    cv::polylines(canvas, Polyline(t, to_pixel, true), false, kGrey, thickness, cv::LINE_AA);
  if (truth) cv::polylines(canvas, Polyline(*truth, to_pixel, true), false, kRed, thickness + 1, cv::LINE_AA);
  cv::Point feet;
  to_pixel(Eigen::Vector2d::Zero(), &feet);
  cv::circle(canvas, feet, 3 * thickness, kWhite, cv::FILLED);
  Legend(canvas, predicted.empty() && !truth ? "phi: blue 0 .. red 2 m (unknown); wearer's left on the left"
                                               : "phi blue 0 .. red 2 m; grey predicted, red true");
  return out;
}

ImageRgb8 DrawEgoSpacePolar(const EgoSpaceMap& map, int pixels_per_sample) {
  FL_CHECK(pixels_per_sample >= 1);
  const EgoSpaceOptions& o = map.options();
  Image<float> grid(o.angular_samples, o.radial_samples, 1, 0.0f);
  for (int i = 0; i < o.radial_samples; ++i)
    for (int j = 0; j < o.angular_samples; ++j)
      grid.at(o.angular_samples - 1 - j, o.radial_samples - 1 - i) = map.at(i, j);
  const ImageRgb8 small = ColorizeScalar(grid, 0.0f, static_cast<float>(o.phi_max));
  ImageRgb8 out(small.width() * pixels_per_sample, small.height() * pixels_per_sample, 3, 0);
  cv::resize(AsMat(small), AsMat(out), AsMat(out).size(), 0, 0, cv::INTER_NEAREST);
  return out;
}

ImageRgb8 DrawTrajectoriesOnImage(const ImageRgb8& background, const PinholeCamera& camera, const EgoFrame& frame,
                                  const std::vector<Trajectory2d>& predicted, const Trajectory2d* truth) {
  ImageRgb8 out = background;
  cv::Mat canvas = AsMat(out);
  const auto to_pixel = [&](const Eigen::Vector2d& g, cv::Point* p) {
    const Eigen::Vector3d c = frame.CameraFromGround(g.x(), g.y());
    if (c.z() < 0.2) return false;  // behind or at the camera
    const Eigen::Vector2d uv = camera.Project(c);
    if (!uv.allFinite() || std::abs(uv.x()) > 1e5 || std::abs(uv.y()) > 1e5) return false;
    *p = cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    return true;
  };
  const int thickness = std::max(1, camera.width / 400);
  for (const Trajectory2d& t : predicted)
    cv::polylines(canvas, Polyline(t, to_pixel, false), false, kGrey, thickness, cv::LINE_AA);
  if (truth) cv::polylines(canvas, Polyline(*truth, to_pixel, false), false, kRed, thickness + 1, cv::LINE_AA);
  Legend(canvas, "predicted trajectories (grey), true (red), on the ground plane found");
  return out;
}

ImageRgb8 DrawPsiOverImage(const ImageRgb8& background, const Image<float>& psi_image, float psi_max) {
  FL_CHECK(psi_image.width() == background.width() && psi_image.height() == background.height());
  ImageRgb8 out = background;
  uint8_t colour[3];
  for (size_t i = 0; i < psi_image.size(); ++i) {
    const float t = std::clamp(psi_image.data()[i] / std::max(psi_max, 1e-6f), 0.0f, 1.0f);
    if (t <= 0.0f) continue;
    ColorMap(0.5f + 0.5f * t, colour);
    const float alpha = 0.25f + 0.6f * t;
    for (int c = 0; c < 3; ++c)
      out.data()[3 * i + c] = static_cast<uint8_t>(std::lround((1 - alpha) * out.data()[3 * i + c] + alpha * colour[c]));
  }
  cv::Mat canvas = AsMat(out);
  Legend(canvas, "occluded space psi reprojected (yellow low .. red high)");
  return out;
}

}  // namespace futureloc::predictor
