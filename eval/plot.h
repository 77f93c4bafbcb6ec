// Line plots as RGB images (OpenCV drawing), for the report: axes with
// ticks, a legend, one polyline per series. Deterministic pixels.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace futureloc::eval {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;
  Eigen::Vector3i rgb{0, 0, 0};
  bool dashed = false;
};

struct LinePlot {
  std::string title, x_label, y_label;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  std::vector<PlotSeries> series;
  int width = 640, height = 420;
};

ImageRgb8 DrawLinePlot(const LinePlot& plot);

// A palette of distinguishable colours, by index.
Eigen::Vector3i PlotColour(int index);

}  // namespace futureloc::eval
