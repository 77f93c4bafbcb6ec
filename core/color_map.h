// A perceptual colour map for pictures (depth, time along a path).
#pragma once

#include <cstdint>

#include "core/image.h"

namespace futureloc {

// 0 (dark blue) through green and yellow to 1 (dark red); t is clamped to [0, 1].
void ColorMap(float t, uint8_t rgb[3]);

// Depth as 16-bit millimetres: 0 where there is no surface and where the
// depth exceeds 65.535 m (which 16 bits cannot hold); the .npy keeps those.
Image<uint16_t> DepthToMillimetres(const DepthImage& depth);

// Depth through the colour map (near is warm), black where invalid.
// max_depth_m <= 0 picks the 98th percentile of valid depths.
Image<uint8_t> ColorizeDepth(const DepthImage& depth, float max_depth_m = 0.0f);

// A scalar image through the colour map over [low, high]; values <= `invalid_below` are black.
Image<uint8_t> ColorizeScalar(const Image<float>& values, float low, float high,
                              float invalid_below = -3.4e38f);

}  // namespace futureloc
