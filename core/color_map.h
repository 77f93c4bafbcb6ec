// A perceptual colour map for pictures (depth, time along a path).
#pragma once

#include <cstdint>

namespace futureloc {

// 0 (dark blue) through green and yellow to 1 (dark red); t is clamped to [0, 1].
void ColorMap(float t, uint8_t rgb[3]);

}  // namespace futureloc
