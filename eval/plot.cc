#include "eval/plot.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/opencv_bridge.h"

namespace futureloc::eval {

Eigen::Vector3i PlotColour(int index) {
  static const int palette[][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                                   {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127}};
  const auto& c = palette[static_cast<size_t>(index) % 8];
  return {c[0], c[1], c[2]};
}

ImageRgb8 DrawLinePlot(const LinePlot& plot) {
  ImageRgb8 image(plot.width, plot.height, 3, 255);
  cv::Mat canvas = AsMat(image);
  const int left = 62, right = plot.width - 16, top = 34, bottom = plot.height - 48;
  const auto to_pixel = [&](double x, double y) {
    const double u = (x - plot.x_min) / std::max(plot.x_max - plot.x_min, 1e-12);
    const double v = (y - plot.y_min) / std::max(plot.y_max - plot.y_min, 1e-12);
    return cv::Point(static_cast<int>(std::lround(left + u * (right - left))),
                     static_cast<int>(std::lround(bottom - v * (bottom - top))));
  };
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  // Grid and ticks: five divisions on each axis.
  for (int i = 0; i <= 5; ++i) {
    const double x = plot.x_min + (plot.x_max - plot.x_min) * i / 5.0;
    const double y = plot.y_min + (plot.y_max - plot.y_min) * i / 5.0;
    cv::line(canvas, to_pixel(x, plot.y_min), to_pixel(x, plot.y_max), grid, 1);
    cv::line(canvas, to_pixel(plot.x_min, y), to_pixel(plot.x_max, y), grid, 1);
    const std::string xt = fmt::format("{:g}", std::round(x * 100) / 100), yt = fmt::format("{:g}", std::round(y * 100) / 100);
    cv::putText(canvas, xt, to_pixel(x, plot.y_min) + cv::Point(-8, 18), font, 0.4, black, 1, cv::LINE_AA);
    cv::putText(canvas, yt, to_pixel(plot.x_min, y) + cv::Point(-40, 4), font, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(canvas, cv::Point(left, top), cv::Point(right, bottom), black, 1);
  cv::putText(canvas, plot.title, cv::Point(left, 22), font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(canvas, plot.x_label, cv::Point((left + right) / 2 - 40, plot.height - 12), font, 0.45, black, 1, cv::LINE_AA);
  cv::putText(canvas, plot.y_label, cv::Point(4, top - 8), font, 0.45, black, 1, cv::LINE_AA);
  // Series, clipped to the axes.
  cv::Mat plot_area = canvas(cv::Rect(left, top, right - left + 1, bottom - top + 1));
  for (const PlotSeries& s : plot.series) {
    const cv::Scalar colour(s.rgb.x(), s.rgb.y(), s.rgb.z());  // the image is RGB
    for (size_t i = 0; i + 1 < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.y[i]) || !std::isfinite(s.y[i + 1])) continue;
      if (s.dashed && i % 2 == 1) continue;
      cv::line(plot_area, to_pixel(s.x[i], s.y[i]) - cv::Point(left, top),
               to_pixel(s.x[i + 1], s.y[i + 1]) - cv::Point(left, top), colour, 2, cv::LINE_AA);
    }
    if (s.x.size() == 1 && std::isfinite(s.y[0]))
      cv::circle(plot_area, to_pixel(s.x[0], s.y[0]) - cv::Point(left, top), 4, colour, cv::FILLED, cv::LINE_AA);
  }
  // Legend, top right.
  int y = top + 16;
  for (const PlotSeries& s : plot.series) {
    const cv::Scalar colour(s.rgb.x(), s.rgb.y(), s.rgb.z());
    cv::line(canvas, cv::Point(right - 190, y - 4), cv::Point(right - 165, y - 4), colour, 3);
    cv::putText(canvas, s.name, cv::Point(right - 160, y), font, 0.4, black, 1, cv::LINE_AA);
    y += 16;
  }
  return image;
}

}  // namespace futureloc::eval
