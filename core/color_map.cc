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

}  // namespace futureloc
