#include "scenes/overhead_map.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/opencv_bridge.h"

namespace futureloc::scenes {
namespace {

constexpr int kTitleHeight = 28;
constexpr int kLegendHeight = 54;
constexpr int kSideMargin = 10;

cv::Scalar Rgb(const Eigen::Vector3i& c) { return cv::Scalar(c.x(), c.y(), c.z()); }

}  // namespace

Eigen::Vector3i LabelColor(PartLabel label) {
  switch (label) {
    case PartLabel::kGround:
      return {200, 196, 184};
    case PartLabel::kWall:
      return {92, 98, 116};
    case PartLabel::kObstacle:
      return {214, 128, 54};
    case PartLabel::kProp:
      return {64, 136, 220};
    case PartLabel::kAgent:
      return {224, 48, 48};
    case PartLabel::kCeiling:
      return {160, 160, 160};
    default:
      return {255, 0, 255};
  }
}

Eigen::Vector3i PoiColor(PoiKind kind) {
  static const Eigen::Vector3i colors[kNumPoiKinds] = {{255, 215, 0},  {255, 160, 0},  {0, 200, 200}, {230, 30, 30},
                                                       {30, 180, 30},  {160, 80, 200}, {0, 120, 255}, {255, 255, 255},
                                                       {255, 80, 180}, {140, 230, 90}, {120, 60, 20}, {0, 230, 160}};
  return colors[static_cast<size_t>(kind) % kNumPoiKinds];
}

MapLayout OverheadLayout(const GroundGrid& grid, const OverheadStyle& style) {
  MapLayout layout;
  const int longest = std::max(grid.cols, grid.rows);
  layout.stride = std::max(1, static_cast<int>(std::ceil(longest / static_cast<double>(style.max_side_px))));
  layout.pixels_per_cell =
      layout.stride == 1
          ? std::max(1, static_cast<int>(std::lround(style.min_side_px / static_cast<double>(std::max(1, longest)))))
          : 1;
  layout.x0 = grid.x0;
  layout.z0 = grid.z0;
  layout.metres_per_px = grid.cell * layout.stride / layout.pixels_per_cell;
  layout.width = (grid.cols + layout.stride - 1) / layout.stride * layout.pixels_per_cell;
  layout.height = (grid.rows + layout.stride - 1) / layout.stride * layout.pixels_per_cell;
  layout.offset_x = kSideMargin;
  layout.offset_y = kTitleHeight;
  return layout;
}

Image<uint8_t> RenderOverheadMap(const Scene& scene, const GroundGrid& grid, const OverheadStyle& style) {
  const MapLayout layout = OverheadLayout(grid, style);
  const Eigen::AlignedBox3f bounds = scene.Bounds();
  const Eigen::Vector3f size = bounds.sizes();
  const std::string title =
      !style.title.empty()
          ? style.title
          : fmt::format("{} seed {} ({}), {:.1f} x {:.1f} m, walkable {:.0f} m2", scene.info.family, scene.info.seed,
                        EnvironmentName(scene.info.environment), size.x(), size.z(), grid.FreeArea());
  bool kinds_present[kNumPoiKinds] = {};
  if (style.draw_pois)
    for (const PointOfInterest& poi : scene.pois) kinds_present[static_cast<size_t>(poi.kind)] = true;
  // Legend entries decide the canvas width together with the map and the title.
  std::vector<std::pair<cv::Scalar, std::string>> boxes = {{cv::Scalar(215, 210, 200), "walkable"}};
  for (PartLabel label : {PartLabel::kWall, PartLabel::kObstacle, PartLabel::kProp})
    boxes.push_back({Rgb(LabelColor(label)), std::string(LabelName(label))});
  std::vector<std::pair<cv::Scalar, std::string>> dots;
  for (int k = 0; k < kNumPoiKinds; ++k)
    if (kinds_present[k])
      dots.push_back({Rgb(PoiColor(static_cast<PoiKind>(k))), std::string(PoiKindName(static_cast<PoiKind>(k)))});
  const auto text_width = [](const std::string& text, double scale) {
    int baseline = 0;
    return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
  };
  int legend_width = 0;
  for (const auto& entries : {boxes, dots})
    for (const auto& entry : entries) legend_width += 22 + text_width(entry.second, 0.38);
  const int legend_rows = legend_width + 2 * kSideMargin > std::max(layout.width + 2 * kSideMargin, 480) ? 2 : 1;
  const int width = std::max(
      {layout.width + 2 * kSideMargin, text_width(title, 0.5) + 2 * kSideMargin, legend_width / legend_rows + 60, 480});
  const int height = layout.height + kTitleHeight + kLegendHeight + (legend_rows - 1) * 18;
  Image<uint8_t> image(width, height, 3, 30);
  cv::Mat canvas = AsMat(image);
  canvas.setTo(cv::Scalar(30, 32, 40));
  const int stride = layout.stride, ppc = layout.pixels_per_cell;

  for (int py = 0; py < layout.height; ++py) {
    uint8_t* row = image.row(py + layout.offset_y);
    for (int px = 0; px < layout.width; ++px) {
      const int c = std::min(grid.cols - 1, px / ppc * stride), r = std::min(grid.rows - 1, py / ppc * stride);
      const size_t i = grid.Index(c, r);
      Eigen::Vector3f color(34, 36, 44);
      const auto state = static_cast<CellState>(grid.state[i]);
      if (state == CellState::kFree) {
        const Material& m = scene.materials[grid.ground_material[i]];
        color = 255.0f * (0.55f * m.color_a + Eigen::Vector3f::Constant(0.45f));
        if (grid.covered[i]) color *= 0.82f;
      } else if (state == CellState::kBlocked || grid.top_label[i] != static_cast<uint8_t>(PartLabel::kUnknown)) {
        const auto label = static_cast<PartLabel>(grid.top_label[i]);
        color = LabelColor(label == PartLabel::kGround ? PartLabel::kObstacle : label).cast<float>();
        const float h = state == CellState::kBlocked ? grid.obstacle_height[i] : 0.3f;
        color *= 0.6f + 0.4f * std::min(h / 3.0f, 1.0f);
      }
      uint8_t* p = row + 3 * (px + layout.offset_x);
      for (int k = 0; k < 3; ++k) p[k] = static_cast<uint8_t>(std::clamp(color[k], 0.0f, 255.0f));
    }
  }
  const auto to_px = [&](const Eigen::Vector3f& w) {
    return cv::Point(layout.offset_x + static_cast<int>((w.x() - layout.x0) / layout.metres_per_px),
                     layout.offset_y + static_cast<int>((w.z() - layout.z0) / layout.metres_per_px));
  };
  if (style.draw_pois) {
    for (const PointOfInterest& poi : scene.pois) {
      const cv::Point p = to_px(poi.position);
      cv::circle(canvas, p, 4, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
      cv::circle(canvas, p, 3, Rgb(PoiColor(poi.kind)), cv::FILLED, cv::LINE_AA);
    }
  }
  cv::putText(canvas, title, cv::Point(kSideMargin, 19), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(235, 235, 235), 1,
              cv::LINE_AA);
  // Scale bar: a round length near a fifth of the map width.
  const double map_width_m = layout.width * layout.metres_per_px;
  double bar_m = 1.0;
  for (double candidate : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0})
    if (candidate <= 0.22 * map_width_m) bar_m = candidate;
  const int bar_px = static_cast<int>(bar_m / layout.metres_per_px);
  const int legend_y = layout.offset_y + layout.height + 14;
  cv::rectangle(canvas, cv::Point(kSideMargin, legend_y - 5), cv::Point(kSideMargin + bar_px, legend_y + 1),
                cv::Scalar(240, 240, 240), cv::FILLED);
  cv::putText(canvas, fmt::format("{:g} m", bar_m), cv::Point(kSideMargin + bar_px + 6, legend_y + 2),
              cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
  cv::putText(canvas, "x ->  z v", cv::Point(width - 80, legend_y + 2), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(200, 200, 200), 1, cv::LINE_AA);
  // Legend: labels, then the kinds of point of interest that appear.
  int x = kSideMargin;
  int y = legend_y + 22;
  const auto swatch = [&](const cv::Scalar& color, const std::string& text, bool dot) {
    if (x + 22 + text_width(text, 0.38) > width - kSideMargin) {
      x = kSideMargin;
      y += 18;
    }
    if (dot)
      cv::circle(canvas, cv::Point(x + 5, y - 4), 4, color, cv::FILLED, cv::LINE_AA);
    else
      cv::rectangle(canvas, cv::Point(x, y - 9), cv::Point(x + 10, y + 1), color, cv::FILLED);
    cv::putText(canvas, text, cv::Point(x + 14, y), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(220, 220, 220), 1,
                cv::LINE_AA);
    int baseline = 0;
    x += 22 + cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 0.38, 1, &baseline).width;
  };
  for (const auto& [color, text] : boxes) swatch(color, text, false);
  for (const auto& [color, text] : dots) swatch(color, text, true);
  return image;
}

}  // namespace futureloc::scenes
