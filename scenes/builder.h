// Building scenes from primitives: boxes, cylinders, frusta, ellipsoids and
// horizontal rectangles, grouped into labelled object instances.
//
// All primitives are convex and emitted with outward (counter-clockwise)
// winding. An object may have a local placement (x, z, yaw) that applies to
// every shape added to it, so compound objects (a car, a bench) are described
// in their own frame.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "scenes/scene.h"

namespace futureloc::scenes {

class SceneBuilder;

class ObjectBuilder {
 public:
  uint32_t instance_id() const { return instance_id_; }
  PartLabel label() const { return label_; }

  // Shapes below take coordinates in the object's local frame (see Place).
  // `center_bottom` is the centre of the footprint at the shape's lowest y.
  ObjectBuilder& Box(uint32_t material, const Eigen::Vector3f& center_bottom, const Eigen::Vector3f& size,
                     float yaw = 0.0f);
  ObjectBuilder& Cylinder(uint32_t material, const Eigen::Vector3f& center_bottom, float radius, float height,
                          int sides = 12);
  ObjectBuilder& Frustum(uint32_t material, const Eigen::Vector3f& center_bottom, float bottom_radius, float top_radius,
                         float height, int sides = 12);
  ObjectBuilder& Ellipsoid(uint32_t material, const Eigen::Vector3f& center, const Eigen::Vector3f& radii,
                           int slices = 12, int stacks = 7);
  // An up-facing rectangle [x0, x1] x [z0, z1] at height y.
  ObjectBuilder& HorizontalRect(uint32_t material, float x0, float z0, float x1, float z1, float y);

  // Sets the local frame: local (x, z) rotate by yaw about +Y, then translate to (x, z).
  ObjectBuilder& Place(float x, float z, float yaw);

 private:
  friend class SceneBuilder;
  ObjectBuilder(SceneBuilder* scene, PartLabel label, uint32_t instance_id, std::string name)
      : scene_(scene), label_(label), instance_id_(instance_id), name_(std::move(name)) {}
  Eigen::Vector3f ToWorld(const Eigen::Vector3f& local) const;
  void AddConvex(uint32_t material, const std::vector<Eigen::Vector3f>& local_vertices,
                 const std::vector<std::array<uint32_t, 3>>& triangles);

  SceneBuilder* scene_;
  PartLabel label_;
  uint32_t instance_id_;
  std::string name_;
  float place_x_ = 0.0f, place_z_ = 0.0f, place_cos_ = 1.0f, place_sin_ = 0.0f;
};

class SceneBuilder {
 public:
  SceneBuilder(std::string family, uint64_t seed, Environment environment);

  uint32_t AddMaterial(Material material);
  ObjectBuilder NewObject(PartLabel label, std::string name);
  void AddPoi(PoiKind kind, float x, float z, float y = 0.0f);

  const Scene& scene() const { return scene_; }
  // The scene, keeping only used materials, numbered in order of first use.
  Scene Finish() &&;

 private:
  friend class ObjectBuilder;
  Mesh& MeshFor(const ObjectBuilder& object, uint32_t material);

  Scene scene_;
  uint32_t next_instance_ = 1;
  std::map<std::pair<uint32_t, uint32_t>, size_t> mesh_index_;  // (instance, material) -> mesh
};

}  // namespace futureloc::scenes
