#include "render/stereo_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include <fmt/format.h>

#include "core/error.h"
#include "core/random.h"
#include "render/face_culling.h"
#include "render/shaders.h"
#include "scenes/person.h"

namespace futureloc::render {
namespace {

// OpenGL takes offsets into the bound buffer as pointers; this is the one
// place the integer becomes one.
void* BufferOffset(size_t bytes) {
  return reinterpret_cast<void*>(bytes);  // NOLINT(performance-no-int-to-ptr): the GL API's convention
}

// One vertex per triangle corner: the face normal rides along so that the
// vertex stage can light and map each flat face once (see shaders.cc).
struct Vertex {
  float x, y, z;
  uint32_t object;    // scenes::EncodeLabel code
  uint32_t material;  // row in the material texture (or a person slot)
  float nx, ny, nz;   // face normal
};

// Appends triangles of a mesh (`triangles`: their numbers) as separate
// triangles with their face normals.
void AppendTriangles(const scenes::Mesh& mesh, const std::vector<uint32_t>& triangles, uint32_t object,
                     std::vector<Vertex>& vertices, std::vector<uint32_t>& indices) {
  for (const uint32_t t : triangles) {
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
    Eigen::Vector3f n = (b - a).cross(c - a);
    const float length = n.norm();
    if (!(length > 0.0f)) continue;  // degenerate: nothing to draw
    n /= length;
    for (const Eigen::Vector3f* p : {&a, &b, &c}) {
      indices.push_back(static_cast<uint32_t>(vertices.size()));
      vertices.push_back({p->x(), p->y(), p->z(), object, mesh.material, n.x(), n.y(), n.z()});
    }
  }
}

// A run of indices drawn with one call.
struct IndexRange {
  size_t first_index = 0;
  size_t index_count = 0;
};

// A closed part of a mesh (face_culling.h), drawn without its back faces
// unless the near plane can reach it.
struct ClosedPart {
  IndexRange range;
  Eigen::AlignedBox3f bounds;
};

// One mesh of the static scene: its open parts first, then its closed parts,
// contiguous in the index buffer.
struct MeshDraw {
  IndexRange open;
  IndexRange closed;  // all closed parts
  Eigen::AlignedBox3f closed_bounds;
  std::vector<ClosedPart> closed_parts;
  Eigen::AlignedBox3f bounds;
};

struct Program {
  GLuint id = 0;
  GLint clip_from_world = -1, world_from_model = -1, object_override = -1, use_slots = -1, slot_material = -1;
  GLint materials = -1, eye = -1, sun_direction = -1, sun = -1, ambient = -1;
  GLint noise_sigma = -1, noise_seed = -1, vignetting = -1, principal = -1, half_diagonal = -1;
  GLint world_from_camera = -1, intrinsics = -1, size = -1;
  GLint patterns = -1, macro = -1, clouds = -1, inverse_cloud_tile = -1;
  GLint bake_seed = -1, bake_tile = -1, bake_texels = -1;
};

void CheckGl(const GlApi& gl, const char* where) {
  const GLenum error = gl.GetError();
  if (error != GL_NO_ERROR) throw InternalError(fmt::format("OpenGL error 0x{:x} in {}", error, where));
}

GLuint CompileShader(const GlApi& gl, GLenum type, const char* source) {
  const GLuint shader = gl.CreateShader(type);
  gl.ShaderSource(shader, 1, &source, nullptr);
  gl.CompileShader(shader);
  GLint ok = 0;
  gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetShaderInfoLog(shader, sizeof(log), nullptr, log);
    gl.DeleteShader(shader);
    throw InternalError(std::string("shader does not compile: ") + log);
  }
  return shader;
}

Program LinkProgram(const GlApi& gl, const char* vertex, const char* fragment) {
  Program p;
  const GLuint vs = CompileShader(gl, GL_VERTEX_SHADER, vertex);
  const GLuint fs = CompileShader(gl, GL_FRAGMENT_SHADER, fragment);
  p.id = gl.CreateProgram();
  gl.AttachShader(p.id, vs);
  gl.AttachShader(p.id, fs);
  gl.LinkProgram(p.id);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {};
    gl.GetProgramInfoLog(p.id, sizeof(log), nullptr, log);
    throw InternalError(std::string("shader program does not link: ") + log);
  }
  const auto at = [&](const char* name) { return gl.GetUniformLocation(p.id, name); };
  p.clip_from_world = at("u_clip_from_world");
  p.world_from_model = at("u_world_from_model");
  p.object_override = at("u_object_override");
  p.use_slots = at("u_use_slots");
  p.slot_material = at("u_slot_material");
  p.materials = at("u_materials");
  p.eye = at("u_eye");
  p.sun_direction = at("u_sun_direction");
  p.sun = at("u_sun");
  p.ambient = at("u_ambient");
  p.noise_sigma = at("u_noise_sigma");
  p.noise_seed = at("u_noise_seed");
  p.vignetting = at("u_vignetting");
  p.principal = at("u_principal");
  p.half_diagonal = at("u_half_diagonal");
  p.world_from_camera = at("u_world_from_camera");
  p.intrinsics = at("u_intrinsics");
  p.size = at("u_size");
  p.patterns = at("u_patterns");
  p.macro = at("u_macro");
  p.clouds = at("u_clouds");
  p.inverse_cloud_tile = at("u_inverse_cloud_tile");
  p.bake_seed = at("u_seed");
  p.bake_tile = at("u_tile");
  p.bake_texels = at("u_texels");
  return p;
}

// clip_from_camera for OpenCV intrinsics with pixel centres at integers:
// window x = u + 0.5 and window y = v + 0.5 (so rows read back top first),
// and window depth = near / z (reversed, infinite far, glClipControl
// GL_ZERO_TO_ONE): depth 1 at the near plane, 0 at infinity.
Eigen::Matrix4d ClipFromCamera(const PinholeCamera& c, double near) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = 2.0 * c.fx / c.width;
  m(0, 2) = 2.0 * (c.cx + 0.5) / c.width - 1.0;
  m(1, 1) = 2.0 * c.fy / c.height;
  m(1, 2) = 2.0 * (c.cy + 0.5) / c.height - 1.0;
  m(2, 3) = near;
  m(3, 2) = 1.0;
  return m;
}

// False when the box lies entirely outside the view frustum of `camera`.
bool InFrustum(const Eigen::AlignedBox3f& box, const Eigen::Matrix4d& camera_from_world, const PinholeCamera& c,
               double near) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3f p = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(k));
    corners[k] = (camera_from_world * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0)).head<3>();
  }
  const auto all_outside = [&](auto outside) { return std::all_of(corners.begin(), corners.end(), outside); };
  const double left = -0.5 - c.cx, right = c.width - 0.5 - c.cx, top = -0.5 - c.cy, bottom = c.height - 0.5 - c.cy;
  if (all_outside([&](const Eigen::Vector3d& p) { return p.z() < near; })) return false;
  if (all_outside([&](const Eigen::Vector3d& p) { return c.fx * p.x() < left * p.z(); })) return false;
  if (all_outside([&](const Eigen::Vector3d& p) { return c.fx * p.x() > right * p.z(); })) return false;
  if (all_outside([&](const Eigen::Vector3d& p) { return c.fy * p.y() < top * p.z(); })) return false;
  if (all_outside([&](const Eigen::Vector3d& p) { return c.fy * p.y() > bottom * p.z(); })) return false;
  return true;
}

// (Re)creates a vertex array with its vertex and index buffers.
void UploadTriangles(const GlApi& gl, GLuint& vao, GLuint& vbo, GLuint& ibo, const std::vector<Vertex>& vertices,
                     const std::vector<uint32_t>& indices) {
  if (vao) {
    gl.DeleteVertexArrays(1, &vao);
    gl.DeleteBuffers(1, &vbo);
    gl.DeleteBuffers(1, &ibo);
  }
  gl.GenVertexArrays(1, &vao);
  gl.BindVertexArray(vao);
  gl.GenBuffers(1, &vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
                GL_STATIC_DRAW);
  gl.GenBuffers(1, &ibo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(),
                GL_STATIC_DRAW);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribIPointer(1, 1, GL_UNSIGNED_INT, sizeof(Vertex), BufferOffset(offsetof(Vertex, object)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(Vertex), BufferOffset(offsetof(Vertex, material)));
  gl.EnableVertexAttribArray(3);
  gl.VertexAttribPointer(3, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), BufferOffset(offsetof(Vertex, nx)));
  gl.BindVertexArray(0);
}

std::array<float, 16> ToGl(const Eigen::Matrix4d& m) {
  std::array<float, 16> out;
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) out[static_cast<size_t>(col * 4 + row)] = static_cast<float>(m(row, col));
  return out;
}

}  // namespace

struct StereoRenderer::State {
  std::unique_ptr<GlContext> context;
  PinholeCamera camera;
  Program scene, sky, bare;
  std::map<int, Program> bake;  // per pattern, compiled on first use
  GLuint fbo = 0, color_rb = 0, label_rb = 0, depth_rb = 0;
  GLuint scene_vao = 0, scene_vbo = 0, scene_ibo = 0;
  GLuint person_vao = 0, person_vbo = 0, person_ibo = 0, empty_vao = 0;
  GLsizei person_index_count = 0;
  GLuint materials_texture = 0, patterns_texture = 0, macro_texture = 0, clouds_texture = 0, bake_fbo = 0;
  std::vector<MeshDraw> draws;
  size_t triangles = 0;
  uint32_t person_slot_base[scenes::kNumPersonSlots] = {};
  bool have_scene = false;
  bool skip_hidden_back_faces = true;
  std::vector<uint8_t> rgba;
  std::vector<float> depth_buffer;
  std::vector<uint32_t> labels_buffer;
  std::vector<std::pair<double, const MeshDraw*>> order;

  const GlApi& gl() const { return context->gl(); }
};

PinholeCamera StereoRigOptions::Camera() const {
  return intrinsics ? *intrinsics : PinholeCamera::FromHorizontalFov(width, height, horizontal_fov_deg);
}

void StereoRigOptions::Check() const {
  if (!intrinsics) {
    if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
      throw InputError("stereo rig", fmt::format("resolution {}x{} must be positive and at most {} per side", width,
                                                 height, kMaxImageSide));
    if (!std::isfinite(horizontal_fov_deg) || horizontal_fov_deg <= 1.0 || horizontal_fov_deg >= 179.0)
      throw InputError("stereo rig",
                       fmt::format("horizontal field of view {} deg must lie in (1, 179)", horizontal_fov_deg));
  }
  Camera().Check("stereo rig intrinsics");
  if (!std::isfinite(baseline_m) || baseline_m <= 0.0 || baseline_m > 10.0)
    throw InputError("stereo rig", fmt::format("baseline {} m must be positive and at most 10 m", baseline_m));
  if (!std::isfinite(near_m) || near_m <= 0.0 || near_m > 10.0)
    throw InputError("stereo rig", fmt::format("near plane {} m must be positive and at most 10 m", near_m));
}

void ImagingOptions::Check() const {
  if (!std::isfinite(noise_sigma) || noise_sigma < 0.0 || noise_sigma > 100.0)
    throw InputError("imaging options", fmt::format("noise sigma {} must lie in [0, 100] levels", noise_sigma));
  if (!std::isfinite(vignetting) || vignetting < 0.0 || vignetting > 1.0)
    throw InputError("imaging options", fmt::format("vignetting {} must lie in [0, 1]", vignetting));
  if (!sun_direction.allFinite() || sun_direction.norm() < 1e-9)
    throw InputError("imaging options", "the sun direction must be a finite non-zero vector");
  if (!std::isfinite(sun) || !std::isfinite(ambient) || sun < 0.0 || ambient < 0.0 || sun + ambient > 4.0)
    throw InputError("imaging options", "sun and ambient intensities must be non-negative and sum to at most 4");
}

void RendererOptions::Check() const {
  rig.Check();
  imaging.Check();
}

StereoRenderer::StereoRenderer(const RendererOptions& options) : options_(options), state_(std::make_unique<State>()) {
  options_.Check();
  State& s = *state_;
  s.camera = options_.rig.Camera();
  s.skip_hidden_back_faces = options_.skip_hidden_back_faces;
  s.context = CreateGlContext(options_.backend, options_.backend_explicit);
  if (s.camera.width > s.context->max_size() || s.camera.height > s.context->max_size())
    throw InputError("stereo rig",
                     fmt::format("resolution {}x{} exceeds the largest framebuffer of this GL context, {}",
                                 s.camera.width, s.camera.height, s.context->max_size()));
  const GlApi& gl = s.gl();
  ShaderFeatures features;
  features.noise = options_.imaging.noise_sigma > 0.0;
  features.vignetting = options_.imaging.vignetting > 0.0;
  s.scene = LinkProgram(gl, SceneVertexShader().c_str(), SceneFragmentShader(features).c_str());
  s.sky = LinkProgram(gl, SkyVertexShader().c_str(), SkyFragmentShader(features).c_str());
  s.bare = LinkProgram(gl, SceneVertexShader().c_str(), BareFragmentShader().c_str());

  gl.GenFramebuffers(1, &s.fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  const auto make_rb = [&](GLenum format, GLenum attachment) {
    GLuint rb = 0;
    gl.GenRenderbuffers(1, &rb);
    gl.BindRenderbuffer(GL_RENDERBUFFER, rb);
    gl.RenderbufferStorage(GL_RENDERBUFFER, format, s.camera.width, s.camera.height);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    return rb;
  };
  s.color_rb = make_rb(GL_RGBA8, GL_COLOR_ATTACHMENT0);
  s.label_rb = make_rb(GL_R32UI, GL_COLOR_ATTACHMENT1);
  s.depth_rb = make_rb(GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw Error(fmt::format("{}: the framebuffer (RGBA8 + R32UI + float depth) is not complete",
                            GlBackendName(s.context->backend())));
  gl.ClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_GREATER);
  // The projection maps camera y (down) to window y up, which mirrors the
  // winding: outward (counter-clockwise) faces arrive clockwise.
  gl.FrontFace(GL_CW);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.GenVertexArrays(1, &s.empty_vao);

  // The person template, drawn per person with its own pose and clothes.
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  // People are drawn two-sided: they are few, and move close to the camera.
  for (const scenes::Mesh& mesh : scenes::PersonTemplate()) {
    std::vector<uint32_t> all(mesh.triangle_count());
    std::iota(all.begin(), all.end(), 0u);
    AppendTriangles(mesh, all, 0u, vertices, indices);
  }
  UploadTriangles(gl, s.person_vao, s.person_vbo, s.person_ibo, vertices, indices);
  s.person_index_count = static_cast<GLsizei>(indices.size());
  CheckGl(gl, "renderer setup");
}

StereoRenderer::~StereoRenderer() {
  if (!state_ || !state_->context) return;
  const GlApi& gl = state_->gl();
  state_->context->MakeCurrent();
  for (GLuint vao : {state_->scene_vao, state_->person_vao, state_->empty_vao})
    if (vao) gl.DeleteVertexArrays(1, &vao);
  for (GLuint buffer : {state_->scene_vbo, state_->scene_ibo, state_->person_vbo, state_->person_ibo})
    if (buffer) gl.DeleteBuffers(1, &buffer);
  for (GLuint rb : {state_->color_rb, state_->label_rb, state_->depth_rb}) gl.DeleteRenderbuffers(1, &rb);
  gl.DeleteFramebuffers(1, &state_->fbo);
  for (GLuint texture :
       {state_->materials_texture, state_->patterns_texture, state_->macro_texture, state_->clouds_texture})
    if (texture) gl.DeleteTextures(1, &texture);
  if (state_->bake_fbo) gl.DeleteFramebuffers(1, &state_->bake_fbo);
  for (GLuint program : {state_->scene.id, state_->sky.id, state_->bare.id}) gl.DeleteProgram(program);
  for (const auto& [pattern, program] : state_->bake) gl.DeleteProgram(program.id);
}

GlBackend StereoRenderer::backend() const { return state_->context->backend(); }
std::string StereoRenderer::renderer_string() const { return state_->context->renderer(); }
size_t StereoRenderer::scene_triangles() const { return state_->triangles; }

void StereoRenderer::SetScene(const scenes::Scene& scene) {
  scenes::ValidateScene(scene, "scene to render");
  State& s = *state_;
  const GlApi& gl = s.gl();
  s.context->MakeCurrent();
  // Materials: the scene's, then each person slot's palette.
  std::vector<scenes::Material> materials = scene.materials;
  for (int slot = 0; slot < scenes::kNumPersonSlots; ++slot) {
    s.person_slot_base[slot] = static_cast<uint32_t>(materials.size());
    const auto& palette = scenes::PersonPalette(static_cast<scenes::PersonSlot>(slot));
    materials.insert(materials.end(), palette.begin(), palette.end());
  }
  std::vector<float> texels(materials.size() * 4 * 4, 0.0f);
  for (size_t m = 0; m < materials.size(); ++m) {
    float* row = &texels[m * 16];
    row[0] = 1.0f / (kPatternTileUnits * materials[m].scale_m);  // tiles per metre
    for (int c = 0; c < 3; ++c) {
      row[4 + c] = materials[m].color_a[c];
      row[8 + c] = materials[m].color_b[c];
    }
  }
  if (!s.materials_texture) gl.GenTextures(1, &s.materials_texture);
  gl.BindTexture(GL_TEXTURE_2D, s.materials_texture);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 4, static_cast<GLsizei>(materials.size()), 0, GL_RGBA, GL_FLOAT,
                texels.data());

  BakePatterns(s, materials);

  // Static geometry, one draw per mesh (for culling and front-to-back order).
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  s.draws.clear();
  s.triangles = 0;
  for (const scenes::Mesh& mesh : scene.meshes) {
    if (mesh.label == scenes::PartLabel::kAgent) continue;  // people are drawn per frame
    const uint32_t object = scenes::EncodeLabel(mesh.label, mesh.instance_id);
    const std::vector<MeshPart> parts = SplitIntoParts(mesh);
    MeshDraw draw;
    for (const auto& p : mesh.positions) draw.bounds.extend(p);
    draw.open.first_index = indices.size();
    for (const MeshPart& part : parts)
      if (!part.closed) AppendTriangles(mesh, part.triangles, object, vertices, indices);
    draw.open.index_count = indices.size() - draw.open.first_index;
    draw.closed.first_index = indices.size();
    for (const MeshPart& part : parts) {
      if (!part.closed) continue;
      ClosedPart closed{{indices.size(), 0}, part.bounds};
      AppendTriangles(mesh, part.triangles, object, vertices, indices);
      closed.range.index_count = indices.size() - closed.range.first_index;
      draw.closed_bounds.extend(part.bounds);
      draw.closed_parts.push_back(closed);
    }
    draw.closed.index_count = indices.size() - draw.closed.first_index;
    s.triangles += mesh.triangle_count();
    s.draws.push_back(std::move(draw));
  }
  UploadTriangles(gl, s.scene_vao, s.scene_vbo, s.scene_ibo, vertices, indices);
  CheckGl(gl, "scene upload");
  s.have_scene = true;
}

namespace {

struct ViewSetup {
  Eigen::Matrix4d camera_from_world;
  Eigen::Matrix4d clip_from_world;
  Eigen::Vector3d eye;
  uint32_t noise_seed;
};

ViewSetup MakeView(const Rigid3& world_from_camera, const PinholeCamera& camera, double near, uint64_t seed) {
  ViewSetup v;
  v.camera_from_world = world_from_camera.inverse().matrix();
  v.clip_from_world = ClipFromCamera(camera, near) * v.camera_from_world;
  v.eye = world_from_camera.translation();
  v.noise_seed = static_cast<uint32_t>(seed ^ (seed >> 32));
  return v;
}

void SetViewUniforms(const GlApi& gl, const Program& p, const ViewSetup& view, const PinholeCamera& camera,
                     const ImagingOptions& imaging) {
  gl.Uniform1i(p.patterns, 1);
  gl.Uniform1i(p.macro, 2);
  gl.Uniform1i(p.clouds, 3);
  gl.Uniform1f(p.inverse_cloud_tile, 1.0f / kCloudTileUnits);
  const auto clip = ToGl(view.clip_from_world);
  gl.UniformMatrix4fv(p.clip_from_world, 1, GL_FALSE, clip.data());
  const auto identity = ToGl(Eigen::Matrix4d::Identity());
  gl.UniformMatrix4fv(p.world_from_model, 1, GL_FALSE, identity.data());
  gl.Uniform1ui(p.object_override, 0u);
  gl.Uniform1i(p.use_slots, 0);
  gl.Uniform1i(p.materials, 0);
  gl.Uniform3f(p.eye, static_cast<float>(view.eye.x()), static_cast<float>(view.eye.y()),
               static_cast<float>(view.eye.z()));
  const Eigen::Vector3d sun = imaging.sun_direction.normalized();
  gl.Uniform3f(p.sun_direction, static_cast<float>(sun.x()), static_cast<float>(sun.y()), static_cast<float>(sun.z()));
  gl.Uniform1f(p.sun, static_cast<float>(imaging.sun));
  gl.Uniform1f(p.ambient, static_cast<float>(imaging.ambient));
  gl.Uniform1f(p.noise_sigma, static_cast<float>(imaging.noise_sigma));
  gl.Uniform1ui(p.noise_seed, view.noise_seed);
  gl.Uniform1f(p.vignetting, static_cast<float>(imaging.vignetting));
  gl.Uniform2f(p.principal, static_cast<float>(camera.cx), static_cast<float>(camera.cy));
  gl.Uniform1f(p.half_diagonal, static_cast<float>(0.5 * std::hypot(camera.width, camera.height)));
}

}  // namespace

// Bakes every material's pattern into one mipmapped layer of a texture
// array, and the macro variation into its own texture, with the same GLSL
// the patterns are written in (shaders.cc).
void StereoRenderer::BakePatterns(State& s, const std::vector<scenes::Material>& materials) {
  const GlApi& gl = s.gl();
  if (!s.bake_fbo) gl.GenFramebuffers(1, &s.bake_fbo);
  gl.BindFramebuffer(GL_FRAMEBUFFER, s.bake_fbo);
  gl.Disable(GL_DEPTH_TEST);
  gl.BindVertexArray(s.empty_vao);
  const GLenum buffers[1] = {GL_COLOR_ATTACHMENT0};
  gl.DrawBuffers(1, buffers);
  const auto draw_tile = [&](int pattern, uint32_t seed, float tile_units, int texels) {
    auto it = s.bake.find(pattern);
    if (it == s.bake.end())
      it = s.bake
               .emplace(pattern, LinkProgram(gl, FullscreenVertexShader().c_str(), BakeFragmentShader(pattern).c_str()))
               .first;
    const Program& program = it->second;
    gl.UseProgram(program.id);
    gl.Viewport(0, 0, texels, texels);
    gl.Uniform1ui(program.bake_seed, seed);
    gl.Uniform1f(program.bake_tile, tile_units);
    gl.Uniform1f(program.bake_texels, static_cast<float>(texels));
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
  };
  // Sampling is most of a fragment's cost on llvmpipe (docs/performance.md):
  // patterns are bilinear within the nearest mip level; the macro variation,
  // sampled at level 0 only, takes the nearest texel.
  const auto finish = [&](GLenum target, GLenum min_filter, GLenum mag_filter) {
    gl.TexParameteri(target, GL_TEXTURE_MIN_FILTER, min_filter);
    gl.TexParameteri(target, GL_TEXTURE_MAG_FILTER, mag_filter);
    gl.TexParameteri(target, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl.TexParameteri(target, GL_TEXTURE_WRAP_T, GL_REPEAT);
    gl.GenerateMipmap(target);
  };
  if (s.patterns_texture) gl.DeleteTextures(1, &s.patterns_texture);
  gl.GenTextures(1, &s.patterns_texture);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, s.patterns_texture);
  gl.TexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R8, kPatternTexels, kPatternTexels, static_cast<GLsizei>(materials.size()),
                0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
  for (size_t m = 0; m < materials.size(); ++m) {
    gl.FramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, s.patterns_texture, 0, static_cast<GLint>(m));
    draw_tile(static_cast<int>(materials[m].pattern), materials[m].seed & 0xFFFFFFu, kPatternTileUnits, kPatternTexels);
  }
  finish(GL_TEXTURE_2D_ARRAY, GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR);
  if (!s.macro_texture) {
    gl.GenTextures(1, &s.macro_texture);
    gl.BindTexture(GL_TEXTURE_2D, s.macro_texture);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, kMacroTexels, kMacroTexels, 0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.macro_texture, 0);
    draw_tile(static_cast<int>(scenes::TexturePattern::kNoise), 4099u, kMacroTileUnits, kMacroTexels);
    finish(GL_TEXTURE_2D, GL_NEAREST, GL_NEAREST);
  }
  if (!s.clouds_texture) {
    gl.GenTextures(1, &s.clouds_texture);
    gl.BindTexture(GL_TEXTURE_2D, s.clouds_texture);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, kCloudTexels, kCloudTexels, 0, GL_RED, GL_UNSIGNED_BYTE, nullptr);
    gl.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, s.clouds_texture, 0);
    draw_tile(kCloudsPattern, 77u, kCloudTileUnits, kCloudTexels);
    finish(GL_TEXTURE_2D, GL_LINEAR_MIPMAP_NEAREST, GL_LINEAR);
  }
  gl.Enable(GL_DEPTH_TEST);
  gl.BindVertexArray(0);
  gl.BindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  CheckGl(gl, "pattern baking");
}

void StereoRenderer::BindTextures(State& s) {
  const GlApi& gl = s.gl();
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, s.materials_texture);
  gl.ActiveTexture(GL_TEXTURE1);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, s.patterns_texture);
  gl.ActiveTexture(GL_TEXTURE2);
  gl.BindTexture(GL_TEXTURE_2D, s.macro_texture);
  gl.ActiveTexture(GL_TEXTURE3);
  gl.BindTexture(GL_TEXTURE_2D, s.clouds_texture);
  gl.ActiveTexture(GL_TEXTURE0);
}

// Draws the static scene for one view: culled to the frustum, front to back.
void StereoRenderer::DrawStatic(State& s, const void* view_ptr, double near) {
  const ViewSetup& view = *static_cast<const ViewSetup*>(view_ptr);
  const GlApi& gl = s.gl();
  s.order.clear();
  for (const MeshDraw& draw : s.draws) {
    if (!InFrustum(draw.bounds, view.camera_from_world, s.camera, near)) continue;
    const Eigen::Vector3f c = draw.bounds.center();
    s.order.push_back({(Eigen::Vector3d(c.x(), c.y(), c.z()) - view.eye).squaredNorm(), &draw});
  }
  std::sort(s.order.begin(), s.order.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  gl.BindVertexArray(s.scene_vao);
  // Back faces of closed parts are skipped where that leaves the image as it
  // would be two-sided (face_culling.h); GL state changes only when needed.
  const auto reach = static_cast<float>(NearPlaneReach(s.camera, near));
  const Eigen::Vector3f eye = view.eye.cast<float>();
  bool culling = false;
  const auto draw_range = [&](const IndexRange& range, bool cull) {
    if (range.index_count == 0) return;
    if (cull != culling) {
      if (cull) gl.Enable(GL_CULL_FACE);
      else gl.Disable(GL_CULL_FACE);
      culling = cull;
    }
    gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(range.index_count), GL_UNSIGNED_INT,
                    BufferOffset(range.first_index * sizeof(uint32_t)));
  };
  for (const auto& [distance, draw] : s.order) {
    draw_range(draw->open, false);
    if (!s.skip_hidden_back_faces) {
      draw_range(draw->closed, false);
      continue;
    }
    if (CanCullBackFaces(draw->closed_bounds, eye, reach)) {
      draw_range(draw->closed, true);
      continue;
    }
    // Near the eye: part by part, merging neighbours that agree.
    IndexRange run;
    bool run_cull = false;
    for (const ClosedPart& part : draw->closed_parts) {
      const bool cull = CanCullBackFaces(part.bounds, eye, reach);
      if (run.index_count > 0 && cull == run_cull) {
        run.index_count += part.range.index_count;
        continue;
      }
      draw_range(run, run_cull);
      run = part.range;
      run_cull = cull;
    }
    draw_range(run, run_cull);
  }
  if (culling) gl.Disable(GL_CULL_FACE);
}

StereoFrame StereoRenderer::Render(const Rigid3& world_from_left_camera, const std::vector<PersonInstance>& people,
                                   uint64_t frame_index) {
  State& s = *state_;
  FL_CHECK_MSG(s.have_scene, "StereoRenderer::Render before SetScene");
  if (!IsRigid(world_from_left_camera, 1e-5))
    throw InputError("camera pose", "world_from_camera is not a finite rigid transform (NaN, Inf or not a rotation)");
  for (const PersonInstance& person : people) {
    if (!IsRigid(person.world_from_person, 1e-5) || !std::isfinite(person.height_m) || person.height_m <= 0.3f ||
        person.height_m > 2.5f || person.instance_id < scenes::kAgentInstanceBase ||
        person.instance_id > scenes::kMaxInstanceId)
      throw InputError("person pose", fmt::format("person {} has a non-finite pose, a height outside (0.3, 2.5] m or "
                                                  "an instance id outside the agent range",
                                                  person.instance_id));
  }
  const GlApi& gl = s.gl();
  s.context->MakeCurrent();
  const PinholeCamera& camera = s.camera;
  const int w = camera.width, h = camera.height;
  const size_t pixels = static_cast<size_t>(w) * h;
  StereoFrame frame;
  frame.camera = camera;
  frame.baseline_m = options_.rig.baseline_m;
  frame.world_from_left = world_from_left_camera;
  frame.world_from_right = world_from_left_camera * Eigen::Translation3d(options_.rig.baseline_m, 0.0, 0.0);

  gl.BindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  gl.Viewport(0, 0, w, h);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(2, buffers);
  BindTextures(s);
  const double near = options_.rig.near_m;

  for (int view_index = 0; view_index < 2; ++view_index) {
    const bool left = view_index == 0;
    const Rigid3& world_from_camera = left ? frame.world_from_left : frame.world_from_right;
    const uint64_t seed = MixSeed(MixSeed(options_.imaging.noise_seed, frame_index), static_cast<uint64_t>(view_index));
    const ViewSetup view = MakeView(world_from_camera, camera, near, seed);
    const float zero[4] = {0, 0, 0, 0};
    const GLuint zero_u[4] = {0, 0, 0, 0};
    const float far_depth = 0.0f;
    gl.ClearBufferfv(GL_COLOR, 0, zero);
    gl.ClearBufferuiv(GL_COLOR, 1, zero_u);
    gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);

    // The scene, front to back, skipping what is outside the view.
    gl.UseProgram(s.scene.id);
    SetViewUniforms(gl, s.scene, view, camera, options_.imaging);
    DrawStatic(s, &view, near);

    // People at this frame's poses.
    if (!people.empty()) {
      gl.BindVertexArray(s.person_vao);
      gl.Uniform1i(s.scene.use_slots, 1);
      for (const PersonInstance& person : people) {
        const double scale = person.height_m / scenes::kPersonTemplateHeight;
        Eigen::Matrix4d world_from_model = person.world_from_person.matrix();
        world_from_model.block<3, 3>(0, 0) *= scale;
        const auto model = ToGl(world_from_model);
        gl.UniformMatrix4fv(s.scene.world_from_model, 1, GL_FALSE, model.data());
        gl.Uniform1ui(s.scene.object_override, scenes::EncodeLabel(scenes::PartLabel::kAgent, person.instance_id));
        GLint slots[scenes::kNumPersonSlots];
        for (int slot = 0; slot < scenes::kNumPersonSlots; ++slot)
          slots[slot] =
              static_cast<GLint>(s.person_slot_base[slot] +
                                 scenes::PersonPaletteIndex(static_cast<scenes::PersonSlot>(slot), person.appearance));
        gl.Uniform1iv(s.scene.slot_material, scenes::kNumPersonSlots, slots);
        gl.DrawElements(GL_TRIANGLES, s.person_index_count, GL_UNSIGNED_INT, nullptr);
      }
      gl.Uniform1i(s.scene.use_slots, 0);
    }
    // The sky last, only where nothing was drawn: its triangle lies at depth
    // 0 (infinitely far) and passes the depth test only where depth is still 0.
    gl.DepthMask(GL_FALSE);
    gl.DepthFunc(GL_EQUAL);
    gl.UseProgram(s.sky.id);
    SetViewUniforms(gl, s.sky, view, camera, options_.imaging);
    Eigen::Matrix3f rotation = world_from_camera.linear().cast<float>();
    gl.UniformMatrix3fv(s.sky.world_from_camera, 1, GL_FALSE, rotation.data());
    gl.Uniform4f(s.sky.intrinsics, static_cast<float>(camera.fx), static_cast<float>(camera.fy),
                 static_cast<float>(camera.cx), static_cast<float>(camera.cy));
    gl.Uniform2f(s.sky.size, static_cast<float>(camera.width), static_cast<float>(camera.height));
    gl.BindVertexArray(s.empty_vao);
    gl.DrawArrays(GL_TRIANGLES, 0, 3);
    gl.DepthMask(GL_TRUE);
    gl.DepthFunc(GL_GREATER);
    gl.BindVertexArray(0);

    // Read back. Rows come out top first (see ClipFromCamera).
    ImageRgb8& rgb = left ? frame.left : frame.right;
    rgb = ImageRgb8(w, h, 3);
    s.rgba.resize(pixels * 4);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, s.rgba.data());
    const uint8_t* in = s.rgba.data();
    uint8_t* out = rgb.data();
    for (size_t i = 0; i < pixels; ++i, in += 4, out += 3) {
      out[0] = in[0];
      out[1] = in[1];
      out[2] = in[2];
    }
    if (left) {
      // Alpha is 0 where a back face was drawn (shaders.h).
      size_t back_faces = 0;
      for (size_t i = 0; i < pixels; ++i) back_faces += s.rgba[4 * i + 3] == 0;
      frame.back_face_fraction = static_cast<double>(back_faces) / static_cast<double>(pixels);
      frame.left_labels = LabelImage(w, h);
      gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
      gl.ReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, frame.left_labels.data());
    }
    if (left || options_.right_depth) {
      DepthImage& depth = left ? frame.left_depth : frame.right_depth;
      depth = DepthImage(w, h);
      gl.ReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
      // Window depth is near / z; 0 (cleared) means no surface.
      float* d = depth.data();
      const auto nearf = static_cast<float>(near);
      for (size_t i = 0; i < pixels; ++i) d[i] = d[i] > 0.0f ? nearf / d[i] : 0.0f;
    }
  }
  CheckGl(gl, "stereo render");
  // Never hand back a blank image as if it were good.
  const uint8_t* l = frame.left.data();
  if (std::all_of(l, l + frame.left.size(), [&](uint8_t v) { return v == l[0]; }))
    throw InternalError("the renderer produced a uniform image (a GL driver problem?)");
  if (options_.refuse_inside_geometry && frame.back_face_fraction > 0.5) {
    const Eigen::Vector3d p = world_from_left_camera.translation();
    throw InputError("camera pose", fmt::format("the camera at ({:.2f}, {:.2f}, {:.2f}) is inside geometry: {:.0f}% of "
                                                "the view shows the inside of surfaces",
                                                p.x(), p.y(), p.z(), 100.0 * frame.back_face_fraction));
  }
  return frame;
}

void StereoRenderer::RenderBare(const Rigid3& world_from_left_camera) {
  State& s = *state_;
  FL_CHECK_MSG(s.have_scene, "StereoRenderer::RenderBare before SetScene");
  const GlApi& gl = s.gl();
  s.context->MakeCurrent();
  const PinholeCamera& camera = s.camera;
  const int w = camera.width, h = camera.height;
  const size_t pixels = static_cast<size_t>(w) * h;
  gl.BindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  gl.Viewport(0, 0, w, h);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  gl.DrawBuffers(2, buffers);
  BindTextures(s);
  gl.UseProgram(s.bare.id);
  s.rgba.resize(pixels * 4);
  s.depth_buffer.resize(pixels);
  s.labels_buffer.resize(pixels);
  for (int view_index = 0; view_index < 2; ++view_index) {
    const Rigid3 world_from_camera = view_index == 0
                                         ? world_from_left_camera
                                         : world_from_left_camera * Eigen::Translation3d(options_.rig.baseline_m, 0, 0);
    const ViewSetup view = MakeView(world_from_camera, camera, options_.rig.near_m, 0);
    const float zero[4] = {0, 0, 0, 0};
    const GLuint zero_u[4] = {0, 0, 0, 0};
    const float far_depth = 0.0f;
    gl.ClearBufferfv(GL_COLOR, 0, zero);
    gl.ClearBufferuiv(GL_COLOR, 1, zero_u);
    gl.ClearBufferfv(GL_DEPTH, 0, &far_depth);
    SetViewUniforms(gl, s.bare, view, camera, options_.imaging);
    DrawStatic(s, &view, options_.rig.near_m);
    gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, s.rgba.data());
    gl.ReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, s.depth_buffer.data());
    if (view_index == 0) {
      gl.ReadBuffer(GL_COLOR_ATTACHMENT1);
      gl.ReadPixels(0, 0, w, h, GL_RED_INTEGER, GL_UNSIGNED_INT, s.labels_buffer.data());
    }
  }
  gl.BindVertexArray(0);
  CheckGl(gl, "bare render");
}

}  // namespace futureloc::render
