// Pictures of depth and labels for people to look at, and depth in the
// 16-bit millimetre convention of Kinect, RealSense and TUM.
#pragma once

#include <cstdint>

#include "core/color_map.h"
#include "core/image.h"

namespace futureloc::render {

// Depth pictures and the millimetre convention live in core/color_map.h,
// since predictor/ draws them too.
using futureloc::ColorizeDepth;
using futureloc::DepthToMillimetres;

// Labels in colour: hue by part label, shade by instance; black for nothing.
Image<uint8_t> ColorizeLabels(const LabelImage& labels);

}  // namespace futureloc::render
