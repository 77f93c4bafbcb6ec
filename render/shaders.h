// GLSL sources of the renderer (version 330 core).
#pragma once

#include <string>

namespace futureloc::render {

// Sensor effects compiled into the fragment shaders only when used.
struct ShaderFeatures {
  bool noise = false;
  bool vignetting = false;
};

// Pattern tiles are baked kPatternTileUnits pattern units on a side, at
// kPatternTexels texels, one mipmapped layer per material.
inline constexpr float kPatternTileUnits = 4.0f;
inline constexpr int kPatternTexels = 256;
// The macro variation tile: 40 m across, features of 2.5 m.
inline constexpr float kMacroTileUnits = 16.0f;
inline constexpr int kMacroTexels = 256;
// The clouds: a tile of kCloudTileUnits cloud-plane units (base features of
// one unit), baked at kCloudTexels; bake program number kCloudsPattern.
inline constexpr float kCloudTileUnits = 16.0f;
inline constexpr int kCloudTexels = 512;
inline constexpr int kCloudsPattern = 100;

// Geometry: flat per-face material, mapping axis and lighting from the
// vertex stage; baked textures, sensor noise and vignetting per fragment.
// Outputs colour (alpha = 1 for front faces, 0 for back faces) and the
// 32-bit label code.
std::string SceneVertexShader();
std::string SceneFragmentShader(const ShaderFeatures& features);
// A full-viewport triangle at infinite depth, for baking.
std::string FullscreenVertexShader();
// The same triangle carrying each pixel's world ray, for the sky.
std::string SkyVertexShader();
// The sky where nothing else was drawn: a gradient with faint clouds, label 0.
std::string SkyFragmentShader(const ShaderFeatures& features);
// One tile of a material's procedural pattern (the value that mixes its two
// colours); one program per pattern (scenes::TexturePattern, or
// kCloudsPattern for the sky's clouds).
std::string BakeFragmentShader(int pattern);
// Flat colour, no shading: the rasteriser's own limit, for benchmarks.
std::string BareFragmentShader();

}  // namespace futureloc::render
