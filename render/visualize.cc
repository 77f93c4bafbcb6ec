#include "render/visualize.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/color_map.h"
#include "core/random.h"
#include "scenes/overhead_map.h"
#include "scenes/scene.h"

namespace futureloc::render {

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
