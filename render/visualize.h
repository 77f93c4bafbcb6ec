// Pictures of depth and labels for people to look at, and depth in the
// 16-bit millimetre convention of Kinect, RealSense and TUM.
#pragma once

#include <cstdint>

#include "core/image.h"

namespace futureloc::render {

// Depth as 16-bit millimetres: 0 where there is no surface and where the
// depth exceeds 65.535 m (which 16 bits cannot hold); the .npy keeps those.
Image<uint16_t> DepthToMillimetres(const DepthImage& depth);

// Depth through a perceptual colour map (near is warm), black where invalid.
// max_depth_m <= 0 picks the 98th percentile of valid depths.
Image<uint8_t> ColorizeDepth(const DepthImage& depth, float max_depth_m = 0.0f);

// Labels in colour: hue by part label, shade by instance; black for nothing.
Image<uint8_t> ColorizeLabels(const LabelImage& labels);

}  // namespace futureloc::render
