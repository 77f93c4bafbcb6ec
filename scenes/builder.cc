#include "scenes/builder.h"

#include <cmath>

#include "core/error.h"

namespace futureloc::scenes {

SceneBuilder::SceneBuilder(std::string family, uint64_t seed, Environment environment) {
  scene_.info.family = std::move(family);
  scene_.info.seed = seed;
  scene_.info.environment = environment;
}

uint32_t SceneBuilder::AddMaterial(Material material) {
  scene_.materials.push_back(std::move(material));
  return static_cast<uint32_t>(scene_.materials.size() - 1);
}

ObjectBuilder SceneBuilder::NewObject(PartLabel label, std::string name) {
  return ObjectBuilder(this, label, next_instance_++, std::move(name));
}

void SceneBuilder::AddPoi(PoiKind kind, float x, float z, float y) {
  scene_.pois.push_back({kind, Eigen::Vector3f(x, y, z)});
}

Mesh& SceneBuilder::MeshFor(const ObjectBuilder& object, uint32_t material) {
  FL_CHECK(material < scene_.materials.size());
  const auto key = std::make_pair(object.instance_id_, material);
  auto it = mesh_index_.find(key);
  if (it == mesh_index_.end()) {
    Mesh mesh;
    mesh.name = object.name_;
    mesh.label = object.label_;
    mesh.instance_id = object.instance_id_;
    mesh.material = material;
    scene_.meshes.push_back(std::move(mesh));
    it = mesh_index_.emplace(key, scene_.meshes.size() - 1).first;
  }
  return scene_.meshes[it->second];
}

Scene SceneBuilder::Finish() && {
  // Canonical form: only the materials a mesh uses, numbered in order of
  // first use (what glTF exporters write, so a round trip is exact).
  std::vector<int64_t> remap(scene_.materials.size(), -1);
  std::vector<Material> used;
  for (Mesh& mesh : scene_.meshes) {
    if (remap[mesh.material] < 0) {
      remap[mesh.material] = static_cast<int64_t>(used.size());
      used.push_back(scene_.materials[mesh.material]);
    }
    mesh.material = static_cast<uint32_t>(remap[mesh.material]);
  }
  scene_.materials = std::move(used);
  return std::move(scene_);
}

ObjectBuilder& ObjectBuilder::Place(float x, float z, float yaw) {
  place_x_ = x;
  place_z_ = z;
  place_cos_ = std::cos(yaw);
  place_sin_ = std::sin(yaw);
  return *this;
}

Eigen::Vector3f ObjectBuilder::ToWorld(const Eigen::Vector3f& p) const {
  // Rotation about +Y by yaw: x' = cos x + sin z, z' = -sin x + cos z.
  return {place_x_ + place_cos_ * p.x() + place_sin_ * p.z(), p.y(),
          place_z_ - place_sin_ * p.x() + place_cos_ * p.z()};
}

void ObjectBuilder::AddConvex(uint32_t material, const std::vector<Eigen::Vector3f>& local_vertices,
                              const std::vector<std::array<uint32_t, 3>>& triangles) {
  Mesh& mesh = scene_->MeshFor(*this, material);
  const auto base = static_cast<uint32_t>(mesh.positions.size());
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& v : local_vertices) {
    mesh.positions.push_back(ToWorld(v));
    centroid += mesh.positions.back();
  }
  centroid /= static_cast<float>(local_vertices.size());
  for (const auto& t : triangles) {
    const Eigen::Vector3f& a = mesh.positions[base + t[0]];
    const Eigen::Vector3f& b = mesh.positions[base + t[1]];
    const Eigen::Vector3f& c = mesh.positions[base + t[2]];
    const Eigen::Vector3f normal = (b - a).cross(c - a);
    // Convex shape: the outward normal points away from the centroid.
    const bool flip = normal.dot((a + b + c) / 3.0f - centroid) < 0.0f;
    mesh.indices.push_back(base + t[0]);
    mesh.indices.push_back(base + (flip ? t[2] : t[1]));
    mesh.indices.push_back(base + (flip ? t[1] : t[2]));
  }
}

ObjectBuilder& ObjectBuilder::Box(uint32_t material, const Eigen::Vector3f& c, const Eigen::Vector3f& size, float yaw) {
  FL_CHECK(size.minCoeff() > 0.0f);
  const float hx = 0.5f * size.x(), hz = 0.5f * size.z();
  const float cs = std::cos(yaw), sn = std::sin(yaw);
  std::vector<Eigen::Vector3f> v;
  v.reserve(8);
  for (int k = 0; k < 8; ++k) {
    const float lx = (k & 1) ? hx : -hx;
    const float lz = (k & 2) ? hz : -hz;
    const float y = (k & 4) ? c.y() + size.y() : c.y();
    v.emplace_back(c.x() + cs * lx + sn * lz, y, c.z() - sn * lx + cs * lz);
  }
  static const std::vector<std::array<uint32_t, 3>> kTriangles = {
      {0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5},   // bottom, top
      {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},   // -z, +z
      {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};  // -x, +x
  AddConvex(material, v, kTriangles);
  return *this;
}

ObjectBuilder& ObjectBuilder::Frustum(uint32_t material, const Eigen::Vector3f& c, float bottom_radius,
                                      float top_radius, float height, int sides) {
  FL_CHECK(sides >= 3 && height > 0.0f && bottom_radius > 0.0f && top_radius >= 0.0f);
  std::vector<Eigen::Vector3f> v;
  std::vector<std::array<uint32_t, 3>> t;
  const auto n = static_cast<uint32_t>(sides);
  for (uint32_t i = 0; i < n; ++i) {
    const float a = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(n);
    v.emplace_back(c.x() + bottom_radius * std::cos(a), c.y(), c.z() + bottom_radius * std::sin(a));
  }
  const bool apex = top_radius <= 0.0f;
  if (!apex) {
    for (uint32_t i = 0; i < n; ++i) {
      const float a = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(n);
      v.emplace_back(c.x() + top_radius * std::cos(a), c.y() + height, c.z() + top_radius * std::sin(a));
    }
  }
  const uint32_t bottom_center = static_cast<uint32_t>(v.size());
  v.emplace_back(c.x(), c.y(), c.z());
  const uint32_t top_center = static_cast<uint32_t>(v.size());
  v.emplace_back(c.x(), c.y() + height, c.z());
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = (i + 1) % n;
    t.push_back({bottom_center, i, j});
    if (apex) {
      t.push_back({i, j, top_center});
    } else {
      t.push_back({i, j, n + j});
      t.push_back({i, n + j, n + i});
      t.push_back({top_center, n + i, n + j});
    }
  }
  AddConvex(material, v, t);
  return *this;
}

ObjectBuilder& ObjectBuilder::Cylinder(uint32_t material, const Eigen::Vector3f& c, float radius, float height,
                                       int sides) {
  return Frustum(material, c, radius, radius, height, sides);
}

ObjectBuilder& ObjectBuilder::Ellipsoid(uint32_t material, const Eigen::Vector3f& c, const Eigen::Vector3f& r,
                                        int slices, int stacks) {
  FL_CHECK(slices >= 3 && stacks >= 2 && r.minCoeff() > 0.0f);
  std::vector<Eigen::Vector3f> v;
  std::vector<std::array<uint32_t, 3>> t;
  v.emplace_back(c.x(), c.y() - r.y(), c.z());  // south pole
  for (int s = 1; s < stacks; ++s) {
    const float phi = static_cast<float>(M_PI) * (static_cast<float>(s) / static_cast<float>(stacks) - 0.5f);
    for (int i = 0; i < slices; ++i) {
      const float a = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(slices);
      v.emplace_back(c.x() + r.x() * std::cos(phi) * std::cos(a), c.y() + r.y() * std::sin(phi),
                     c.z() + r.z() * std::cos(phi) * std::sin(a));
    }
  }
  const auto north = static_cast<uint32_t>(v.size());
  v.emplace_back(c.x(), c.y() + r.y(), c.z());
  const auto ring = [&](int s, int i) { return 1u + static_cast<uint32_t>((s - 1) * slices + (i % slices)); };
  for (int i = 0; i < slices; ++i) t.push_back({0u, ring(1, i), ring(1, i + 1)});
  for (int s = 1; s < stacks - 1; ++s)
    for (int i = 0; i < slices; ++i) {
      t.push_back({ring(s, i), ring(s + 1, i), ring(s + 1, i + 1)});
      t.push_back({ring(s, i), ring(s + 1, i + 1), ring(s, i + 1)});
    }
  for (int i = 0; i < slices; ++i) t.push_back({north, ring(stacks - 1, i), ring(stacks - 1, i + 1)});
  AddConvex(material, v, t);
  return *this;
}

ObjectBuilder& ObjectBuilder::HorizontalRect(uint32_t material, float x0, float z0, float x1, float z1, float y) {
  FL_CHECK(x1 > x0 && z1 > z0);
  Mesh& mesh = scene_->MeshFor(*this, material);
  const auto base = static_cast<uint32_t>(mesh.positions.size());
  mesh.positions.push_back(ToWorld({x0, y, z0}));
  mesh.positions.push_back(ToWorld({x1, y, z0}));
  mesh.positions.push_back(ToWorld({x1, y, z1}));
  mesh.positions.push_back(ToWorld({x0, y, z1}));
  // Up-facing: (z1 - z0) x (x1 - x0) ordering, see the winding note in scene.h.
  for (uint32_t i : {0u, 3u, 2u, 0u, 2u, 1u}) mesh.indices.push_back(base + i);
  return *this;
}

}  // namespace futureloc::scenes
