#include "render/visualize.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/color_map.h"
#include "core/random.h"
#include "scenes/overhead_map.h"
#include "scenes/scene.h"

namespace futureloc::render {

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

Image<uint8_t> ColorizeLabels(const LabelImage& labels) {
  Image<uint8_t> out(labels.width(), labels.height(), 3, 0);
  for (size_t i = 0; i < labels.size(); ++i) {
    const uint32_t code = labels.data()[i];
    if (code == 0) continue;
    const Eigen::Vector3i base = scenes::LabelColor(scenes::LabelOf(code));
    // Neighbouring instances differ in shade.
    const float shade = 0.6f + 0.4f * static_cast<float>(MixSeed(scenes::InstanceOf(code), 7) % 1000) / 1000.0f;
    for (int c = 0; c < 3; ++c) out.data()[3 * i + c] = static_cast<uint8_t>(std::min(255.0f, base[c] * shade));
  }
  return out;
}

}  // namespace futureloc::render
