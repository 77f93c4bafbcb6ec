#include "sim/episode_map.h"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "core/color_map.h"
#include "core/opencv_bridge.h"
#include "scenes/overhead_map.h"

namespace futureloc::sim {

Image<uint8_t> RenderEpisodeMap(const scenes::Scene& scene, const scenes::GroundGrid& grid, const Episode& episode) {
  scenes::OverheadStyle style;
  style.draw_pois = false;
  style.title = fmt::format("{} seed {}: episode seed {}, {:.0f} s, {} legs, crowd of {}", scene.info.family,
                            scene.info.seed, episode.seed, episode.times.empty() ? 0.0 : episode.times.back(),
                            episode.legs.size(), episode.crowd.size());
  Image<uint8_t> image = scenes::RenderOverheadMap(scene, grid, style);
  const scenes::MapLayout layout = scenes::OverheadLayout(grid, style);
  cv::Mat canvas = AsMat(image);
  const auto px = [&](const Eigen::Vector3d& p) {
    return cv::Point(layout.offset_x + static_cast<int>((p.x() - layout.x0) / layout.metres_per_px),
                     layout.offset_y + static_cast<int>((p.z() - layout.z0) / layout.metres_per_px));
  };
  const size_t step = std::max<size_t>(1, static_cast<size_t>(episode.rate_hz / 5.0));
  // The crowd: thin lines, one grey-blue shade each.
  for (size_t k = 0; k < episode.crowd.size(); ++k) {
    const auto& feet = episode.crowd[k].feet;
    const int shade = 90 + static_cast<int>((k * 53) % 120);
    for (size_t i = step; i < feet.size(); i += step)
      cv::line(canvas, px(feet[i - step]), px(feet[i]), cv::Scalar(shade, shade, 230), 1, cv::LINE_AA);
  }
  // The wearer: thick, coloured by time (the depth colour map, early = blue).
  const size_t n = episode.feet.size();
  for (size_t i = step; i < n; i += step) {
    uint8_t rgb[3];
    ColorMap(static_cast<float>(i) / static_cast<float>(n), rgb);
    cv::line(canvas, px(episode.feet[i - step]), px(episode.feet[i]), cv::Scalar(rgb[0], rgb[1], rgb[2]), 2,
             cv::LINE_AA);
  }
  for (const Leg& leg : episode.legs)
    cv::circle(canvas, px({leg.destination.x(), 0.0, leg.destination.y()}), 4, cv::Scalar(255, 255, 255), 1,
               cv::LINE_AA);
  if (n > 0) {
    cv::circle(canvas, px(episode.feet.front()), 5, cv::Scalar(40, 200, 40), cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, px(episode.feet.back()), 5, cv::Scalar(220, 40, 40), cv::FILLED, cv::LINE_AA);
  }
  return image;
}

}  // namespace futureloc::sim
