#include "render/shaders.h"

#include <string>

namespace futureloc::render {
namespace {

// ---------------------------------------------------------------------------
// Shared by every fragment shader: hashing, sensor effects.
constexpr const char kCommon[] = R"GLSL(
uniform float u_noise_sigma;    // sensor noise, in 8-bit levels
uniform uint u_noise_seed;
uniform float u_vignetting;     // brightness lost at the image corners
uniform vec2 u_principal;       // (cx, cy) in window coordinates
uniform float u_half_diagonal;

uint Hash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return x;
}
uint Hash2(ivec2 c, uint seed) { return Hash(uint(c.x) * 0x8da6b343u ^ Hash(uint(c.y) * 0xd8163841u ^ seed)); }
float Rand(ivec2 c, uint seed) { return float(Hash2(c, seed) >> 8) * (1.0 / 16777216.0); }

// Sensor effects: vignetting, then Gaussian noise drawn per pixel from the
// frame's seed (Box-Muller), so that images repeat. Each is compiled in only
// when enabled: llvmpipe evaluates a branch even when its uniform is false.
vec3 Sensor(vec3 color) {
#ifdef FUTURELOC_VIGNETTING
  vec2 r = (gl_FragCoord.xy - 0.5 - u_principal) / u_half_diagonal;
  color *= 1.0 - u_vignetting * dot(r, r);
#endif
#ifdef FUTURELOC_NOISE
  ivec2 pixel = ivec2(gl_FragCoord.xy);
  float u1 = 1.0 - Rand(pixel, u_noise_seed), u2 = Rand(pixel, u_noise_seed ^ 0x9e3779b9u);
  float u3 = 1.0 - Rand(pixel, u_noise_seed ^ 0x85ebca6bu), u4 = Rand(pixel, u_noise_seed ^ 0xc2b2ae35u);
  float m1 = sqrt(-2.0 * log(u1)), m2 = sqrt(-2.0 * log(u3));
  vec3 n = vec3(m1 * cos(6.2831853 * u2), m1 * sin(6.2831853 * u2), m2 * cos(6.2831853 * u4));
  color += n * (u_noise_sigma / 255.0);
#endif
  return clamp(color, 0.0, 1.0);
}
)GLSL";

// ---------------------------------------------------------------------------
// Noise on a lattice that repeats every `period` cells, so that baked
// pattern tiles join without seams.
constexpr const char kNoise[] = R"GLSL(
ivec2 Wrap(ivec2 c, ivec2 period) { return ((c % period) + period) % period; }

float ValueNoise(vec2 p, uint seed, ivec2 period) {
  ivec2 i = ivec2(floor(p));
  vec2 f = fract(p);
  vec2 u = f * f * (3.0 - 2.0 * f);
  float a = Rand(Wrap(i, period), seed), b = Rand(Wrap(i + ivec2(1, 0), period), seed);
  float c = Rand(Wrap(i + ivec2(0, 1), period), seed), d = Rand(Wrap(i + ivec2(1, 1), period), seed);
  return mix(mix(a, b, u.x), mix(c, d, u.x), u.y);
}

// Fractal noise, filtered: an octave whose period falls below about two
// samples (fw is the pattern's units per sample) fades to its mean.
float Fbm(vec2 p, uint seed, int octaves, float fw, ivec2 period) {
  float sum = 0.0, amplitude = 0.5, frequency = 1.0, norm = 0.0;
  for (int o = 0; o < octaves; ++o) {
    float keep = clamp(2.0 - 4.0 * fw * frequency, 0.0, 1.0);
    sum += amplitude * mix(0.5, ValueNoise(p * frequency, seed + uint(o) * 1013u, period * (1 << o)), keep);
    norm += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / norm;
}
)GLSL";

// ---------------------------------------------------------------------------
// Baking: one tile of a material's pattern, u_tile pattern units on a side,
// into one layer of the pattern texture. Every lattice multiplier below times
// the tile size (4) is an integer, so the tile repeats without seams.
constexpr const char kBakeFragmentBody[] = R"GLSL(
uniform uint u_seed;
uniform float u_tile;     // pattern units across the texture
uniform float u_texels;   // texels across the texture
layout(location = 0) out vec4 o_value;

ivec2 Per(vec2 k) { return ivec2(round(u_tile * k)); }

// 1 inside a cell, 0 on its border of half-width w, anti-aliased over fw.
float Inside(float distance_to_edge, float w, float fw) { return smoothstep(w - fw, w + fw, distance_to_edge); }

float Tiles(vec2 uv, uint seed, float fw, vec2 aspect, float grout, float stagger) {
  vec2 q = uv * aspect;
  q.x += stagger * mod(floor(q.y), 2.0);
  vec2 cell = floor(q), f = fract(q);
  float d = min(min(f.x, 1.0 - f.x) / aspect.x * aspect.y, min(f.y, 1.0 - f.y));
  float shade = 0.5 + 0.4 * Rand(Wrap(ivec2(cell), Per(aspect)), seed) +
                0.3 * (Fbm(uv * 7.0, seed + 7u, 3, fw * 7.0, Per(vec2(7.0))) - 0.5);
  return mix(0.05, shade, Inside(d, grout, fw * max(aspect.x, aspect.y)));
}

// FUTURELOC_PATTERN selects the pattern at compile time: llvmpipe evaluates
// every branch of a run-time switch, which made baking all patterns at once
// thirteen times slower.
float Pattern(vec2 uv, uint seed, float fw) {
  const int pattern = FUTURELOC_PATTERN;
  const int kCloudsPattern = FUTURELOC_CLOUDS_PATTERN;
  if (pattern == 1) return Tiles(uv, seed, fw, vec2(1.0), 0.03, 0.0);                     // tiles
  if (pattern == 2) return Tiles(uv, seed, fw, vec2(1.0, 2.5), 0.05, 0.5);                // bricks
  if (pattern == 3) {                                                                       // planks
    float row = floor(uv.y);
    float along = uv.x * 0.5;
    float seam = Inside(min(fract(uv.y), 1.0 - fract(uv.y)), 0.03, fw) *
                 Inside(min(fract(along), 1.0 - fract(along)) * 2.0, 0.03, fw);
    float grain = 0.5 + 0.35 * sin(uv.y * 37.699112 +
                                   8.0 * Fbm(uv * vec2(0.5, 3.0), seed, 3, fw * 3.0, Per(vec2(0.5, 3.0))));
    grain = mix(0.5, grain, clamp(2.0 - 4.0 * fw * 6.0, 0.0, 1.0));
    ivec2 plank = Wrap(ivec2(int(floor(along)), int(row)), Per(vec2(0.5, 1.0)));
    return seam * (0.35 * Rand(plank, seed + 3u) + 0.65 * grain);
  }
  if (pattern == 4)                                                                         // grass
    return clamp(1.6 * (Fbm(uv * 3.0, seed, 6, fw * 3.0, Per(vec2(3.0))) - 0.5) + 0.5, 0.0, 1.0);
  if (pattern == 5) {                                                                       // gravel
    float stones = Rand(Wrap(ivec2(floor(uv * 10.0)), Per(vec2(10.0))), seed);
    return mix(Fbm(uv * 2.0, seed, 4, fw * 2.0, Per(vec2(2.0))), mix(0.5, stones, clamp(2.0 - 40.0 * fw, 0.0, 1.0)), 0.65);
  }
  if (pattern == 6) {                                                                       // asphalt
    float speck = step(0.92, Rand(Wrap(ivec2(floor(uv * 30.0)), Per(vec2(30.0))), seed + 5u)) *
                  clamp(2.0 - 120.0 * fw, 0.0, 1.0);
    return 0.35 + 0.5 * (Fbm(uv * 4.0, seed, 5, fw * 4.0, Per(vec2(4.0))) - 0.5) + 0.45 * speck;
  }
  if (pattern == 7 || pattern == 12) {                                                      // fabric, cloth
    float keep = clamp(2.0 - 4.0 * fw * 8.0, 0.0, 1.0);
    float weave = sin(uv.x * 50.265482) * sin(uv.y * 50.265482) * keep;
    float folds = pattern == 12 ? 0.2 * sin(uv.x * 6.2831853 + 4.0 * Fbm(uv * 0.5, seed, 2, fw, Per(vec2(0.5)))) : 0.0;
    return 0.5 + 0.2 * weave + folds + 0.6 * (Fbm(uv, seed, 4, fw, Per(vec2(1.0))) - 0.5);
  }
  if (pattern == 8) {                                                                       // stripes
    float f = fract(uv.x);
    return mix(0.1, 0.9, Inside(min(f, 1.0 - f), 0.25, fw)) +
           0.25 * (Fbm(uv * 5.0, seed, 3, fw * 5.0, Per(vec2(5.0))) - 0.5);
  }
  if (pattern == 9) return smoothstep(0.3, 0.7, Fbm(uv * 2.0, seed, 6, fw * 2.0, Per(vec2(2.0))));   // foliage
  if (pattern == 10) {                                                                      // concrete
    float pores = step(0.96, Rand(Wrap(ivec2(floor(uv * 25.0)), Per(vec2(25.0))), seed + 9u)) *
                  clamp(2.0 - 100.0 * fw, 0.0, 1.0);
    return 0.5 + 1.2 * (Fbm(uv, seed, 6, fw, Per(vec2(1.0))) - 0.5) - 0.4 * pores;
  }
  if (pattern == kCloudsPattern) return Fbm(uv, seed, 4, fw, Per(vec2(1.0)));              // sky clouds
  if (pattern == 11)                                                                        // metal, brushed
    return Fbm(vec2(uv.x * 0.5, uv.y * 10.0), seed, 5, fw * 10.0, Per(vec2(0.5, 10.0)));
  return clamp(1.4 * (Fbm(uv, seed, 6, fw, Per(vec2(1.0))) - 0.5) + 0.5, 0.0, 1.0);      // noise
}

void main() {
  vec2 uv = gl_FragCoord.xy / u_texels * u_tile;
  float fw = u_tile / u_texels;
  o_value = vec4(clamp(Pattern(uv, u_seed, fw), 0.0, 1.0), 0.0, 0.0, 1.0);
}
)GLSL";

// The three corners of a triangle that covers the viewport, at depth 0
// (infinitely far): the sky is drawn after the scene with the depth test
// GL_EQUAL, so only sky pixels are shaded. p is the corner in viewport units.
constexpr const char kFullscreenCorner[] = R"GLSL(
vec2 FullscreenCorner() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
  return p;
}
)GLSL";

// For baking.
constexpr const char kFullscreenVertexBody[] = R"GLSL(
void main() { FullscreenCorner(); }
)GLSL";

// ---------------------------------------------------------------------------
// The scene. One vertex per triangle corner, each with its face normal:
// everything constant over a flat face (material, mapping axis, lighting) is
// computed in the vertex stage once and passed on flat, so that a fragment
// costs two texture fetches.
constexpr const char kSceneVertexBody[] = R"GLSL(
layout(location = 0) in vec3 a_position;
layout(location = 1) in uint a_object;
layout(location = 2) in uint a_material;
layout(location = 3) in vec3 a_normal;
uniform mat4 u_clip_from_world;
uniform mat4 u_world_from_model;
uniform uint u_object_override;   // != 0: the label code of a dynamic object
uniform int u_use_slots;          // != 0: a_material is a person slot
uniform int u_slot_material[5];
uniform sampler2D u_materials;    // row m: [1 / pattern tile size in m], colour a, colour b
uniform vec3 u_eye;
uniform vec3 u_sun_direction;
uniform float u_sun;
uniform float u_ambient;
out vec2 v_uv;                // in pattern tiles, on the face's mapping plane
flat out uint v_object;
flat out int v_layer;
flat out float v_macro_per_uv;  // macro variation tiles per pattern tile
flat out vec3 v_color_a;
flat out vec3 v_color_b;
flat out float v_light;
const float kMacroPerMetre = 0.025;  // the macro variation: a 40 m tile
void main() {
  vec4 world = u_world_from_model * vec4(a_position, 1.0);
  v_object = u_object_override != 0u ? u_object_override : a_object;
  int material = u_use_slots != 0 ? u_slot_material[int(a_material)] : int(a_material);
  v_layer = material;
  float inverse_tile = texelFetch(u_materials, ivec2(0, material), 0).x;
  v_color_a = texelFetch(u_materials, ivec2(1, material), 0).rgb;
  v_color_b = texelFetch(u_materials, ivec2(2, material), 0).rgb;
  vec3 n = normalize(mat3(u_world_from_model) * a_normal);
  if (dot(n, u_eye - world.xyz) < 0.0) n = -n;  // light the side that is seen
  v_light = u_ambient * (0.8 + 0.2 * n.y) + u_sun * max(dot(n, u_sun_direction), 0.0);
  vec3 an = abs(n);
  // The world plane the pattern is mapped on, chosen per face; the
  // coordinates on it are linear over the face, so they are interpolated.
  vec2 planar = an.y >= an.x && an.y >= an.z ? world.xz : (an.x >= an.z ? world.zy : world.xy);
  v_uv = planar * inverse_tile;
  v_macro_per_uv = kMacroPerMetre / inverse_tile;
  gl_Position = u_clip_from_world * world;
}
)GLSL";

constexpr const char kSceneFragmentBody[] = R"GLSL(
in vec2 v_uv;
flat in uint v_object;
flat in int v_layer;
flat in float v_macro_per_uv;
flat in vec3 v_color_a;
flat in vec3 v_color_b;
flat in float v_light;
uniform sampler2DArray u_patterns;  // one mipmapped tile per material
uniform sampler2D u_macro;          // metre-scale variation, 40 m tile
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
void main() {
  float t = texture(u_patterns, vec3(v_uv, float(v_layer))).r;
  // Stains, wear and patches on every surface: fine patterns vanish into
  // their mipmaps at a distance, and stereo still needs texture there.
  float macro = 0.78 + 0.44 * textureLod(u_macro, v_uv * v_macro_per_uv, 0.0).r;
  o_color = vec4(Sensor(mix(v_color_b, v_color_a, t) * (macro * v_light)), gl_FrontFacing ? 1.0 : 0.0);
  o_label = v_object;
}
)GLSL";

// The sky's full-viewport triangle with the world ray of each corner: the
// unnormalised ray is linear in the pixel, so it is interpolated, and a
// fragment only normalises it.
constexpr const char kSkyVertexBody[] = R"GLSL(
uniform mat3 u_world_from_camera;
uniform vec4 u_intrinsics;  // fx, fy, cx, cy
uniform vec2 u_size;        // width, height in pixels
noperspective out vec3 v_ray;
void main() {
  vec2 p = FullscreenCorner();
  vec2 pixel = p * u_size - 0.5;  // window p * size is the pixel's edge; its centre is at +0.5
  v_ray = u_world_from_camera * vec3((pixel - u_intrinsics.zw) / u_intrinsics.xy, 1.0);
}
)GLSL";

constexpr const char kSkyFragmentBody[] = R"GLSL(
uniform sampler2D u_clouds;
uniform float u_inverse_cloud_tile;
noperspective in vec3 v_ray;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
void main() {
  vec3 ray = v_ray * inversesqrt(dot(v_ray, v_ray));
  float e = ray.y;  // the sine of the elevation
  // A gradient from the horizon up, in the square root of the elevation's
  // sine (a pow() costs llvmpipe as much as the rest of the sky).
  vec3 zenith = vec3(0.36, 0.56, 0.86), horizon = vec3(0.80, 0.86, 0.92), below = vec3(0.62, 0.62, 0.60);
  vec3 color = e > 0.0 ? mix(horizon, zenith, sqrt(e)) : mix(horizon, below, clamp(-8.0 * e, 0.0, 1.0));
  if (e > 0.02) {
    // Clouds on a plane: fractal noise baked into a repeating, mipmapped
    // tile, so that the mipmaps filter it with distance.
    vec2 cloud_uv = ray.xz / e * 0.08;
    float cloud = smoothstep(0.5, 0.8, texture(u_clouds, cloud_uv * u_inverse_cloud_tile).r);
    color = mix(color, vec3(0.97), 0.8 * cloud * smoothstep(0.02, 0.2, e));
  }
  o_color = vec4(Sensor(color), 1.0);
  o_label = 0u;
}
)GLSL";

constexpr const char kBareFragmentBody[] = R"GLSL(
flat in uint v_object;
flat in vec3 v_color_a;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_label;
void main() {
  o_color = vec4(v_color_a, 1.0);
  o_label = v_object;
}
)GLSL";

std::string Header(const ShaderFeatures& features) {
  std::string header = "#version 330 core\n";
  if (features.noise) header += "#define FUTURELOC_NOISE\n";
  if (features.vignetting) header += "#define FUTURELOC_VIGNETTING\n";
  return header;
}

}  // namespace

std::string SceneVertexShader() { return std::string("#version 330 core\n") + kSceneVertexBody; }
std::string SceneFragmentShader(const ShaderFeatures& features) {
  return Header(features) + kCommon + kSceneFragmentBody;
}
std::string FullscreenVertexShader() {
  return std::string("#version 330 core\n") + kFullscreenCorner + kFullscreenVertexBody;
}
std::string SkyVertexShader() { return std::string("#version 330 core\n") + kFullscreenCorner + kSkyVertexBody; }
std::string SkyFragmentShader(const ShaderFeatures& features) {
  return Header(features) + kCommon + kSkyFragmentBody;
}
std::string BakeFragmentShader(int pattern) {
  return Header({}) + "#define FUTURELOC_PATTERN " + std::to_string(pattern) + "\n#define FUTURELOC_CLOUDS_PATTERN " +
         std::to_string(kCloudsPattern) + "\n" + kCommon + kNoise +
         kBakeFragmentBody;
}
std::string BareFragmentShader() { return std::string("#version 330 core\n") + kBareFragmentBody; }

}  // namespace futureloc::render
