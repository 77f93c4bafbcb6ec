#include "core/color_map.h"

#include <algorithm>
#include <cmath>

namespace futureloc {

void ColorMap(float t, uint8_t rgb[3]) {
  // Control points of a turbo-like map.
  static const float kStops[][3] = {{0.19f, 0.07f, 0.23f}, {0.16f, 0.47f, 0.93f}, {0.10f, 0.85f, 0.67f},
                                    {0.64f, 0.99f, 0.24f}, {0.98f, 0.73f, 0.17f}, {0.89f, 0.27f, 0.05f},
                                    {0.48f, 0.02f, 0.01f}};
  constexpr int kCount = 7;
  t = std::clamp(t, 0.0f, 1.0f) * (kCount - 1);
  const int i = std::min(static_cast<int>(t), kCount - 2);
  const float f = t - static_cast<float>(i);
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<uint8_t>(std::lround(255.0f * ((1 - f) * kStops[i][c] + f * kStops[i + 1][c])));
}

Image<uint16_t> DepthToMillimetres(const DepthImage& depth) {
  Image<uint16_t> mm(depth.width(), depth.height());
  for (size_t i = 0; i < depth.size(); ++i) {
    const float z = depth.data()[i];
    const float millimetres = std::round(z * 1000.0f);
    mm.data()[i] = (z > 0.0f && millimetres <= 65535.0f) ? static_cast<uint16_t>(millimetres) : 0;
  }
  return mm;
}

Image<uint8_t> ColorizeDepth(const DepthImage& depth, float max_depth_m) {
  if (max_depth_m <= 0.0f) {
    std::vector<float> valid;
    for (size_t i = 0; i < depth.size(); i += 7)
      if (depth.data()[i] > 0.0f) valid.push_back(depth.data()[i]);
    if (!valid.empty()) {
      const size_t k = valid.size() * 98 / 100;
      std::nth_element(valid.begin(), valid.begin() + static_cast<long>(k), valid.end());
      max_depth_m = valid[k];
    }
    if (max_depth_m <= 0.0f) max_depth_m = 10.0f;
  }
  Image<uint8_t> out(depth.width(), depth.height(), 3, 0);
  for (size_t i = 0; i < depth.size(); ++i) {
    const float z = depth.data()[i];
    if (z > 0.0f) ColorMap(1.0f - std::min(z / max_depth_m, 1.0f), out.data() + 3 * i);
  }
  return out;
}

Image<uint8_t> ColorizeScalar(const Image<float>& values, float low, float high, float invalid_below) {
  Image<uint8_t> out(values.width(), values.height(), 3, 0);
  const float span = high > low ? high - low : 1.0f;
  for (size_t i = 0; i < values.size(); ++i) {
    const float v = values.data()[i];
    if (!(v > invalid_below) || !std::isfinite(v)) continue;
    ColorMap((v - low) / span, out.data() + 3 * i);
  }
  return out;
}

}  // namespace futureloc
