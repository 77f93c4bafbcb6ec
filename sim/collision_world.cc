#include "sim/collision_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace futureloc::sim {
namespace {

// Collision groups: what each query may touch.
constexpr int kGroundGroup = 1 << 0;
constexpr int kObstacleGroup = 1 << 1;
constexpr int kAgentGroup = 1 << 2;
constexpr int kProbeGroup = 1 << 3;

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Eig(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

// One triangle mesh (all ground, or all obstacles) with the label code of each part.
struct MeshPart {
  std::vector<btScalar> vertices;  // x y z per vertex, double precision
  std::vector<int> indices;
  uint32_t label_code = 0;
};

struct StaticMesh {
  std::vector<MeshPart> parts;
  std::unique_ptr<btTriangleIndexVertexArray> array;
  std::unique_ptr<btBvhTriangleMeshShape> shape;
  std::unique_ptr<btCollisionObject> object;
};

// The closest hit, with the label of the triangle or agent that was hit.
struct LabelledRayCallback : btCollisionWorld::ClosestRayResultCallback {
  LabelledRayCallback(const btVector3& from, const btVector3& to) : ClosestRayResultCallback(from, to) {}
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result, bool normal_in_world) override {
    const btScalar fraction = ClosestRayResultCallback::addSingleResult(result, normal_in_world);
    const auto* parts = static_cast<const std::vector<MeshPart>*>(result.m_collisionObject->getUserPointer());
    if (parts && result.m_localShapeInfo) {
      const int part = result.m_localShapeInfo->m_shapePart;
      label_code = part >= 0 && part < static_cast<int>(parts->size()) ? (*parts)[part].label_code : 0;
    } else {
      label_code = static_cast<uint32_t>(result.m_collisionObject->getUserIndex());
    }
    return fraction;
  }
  uint32_t label_code = 0;
};

// The first intersection of the segment from + t (to - from), t in [0, 1],
// with a vertical capsule (segment from a to b, radius r); exact, unlike
// Bullet's convex cast (millimetres off).
std::optional<double> SegmentCapsule(const Eigen::Vector3d& from, const Eigen::Vector3d& to, const Eigen::Vector3d& a,
                                     const Eigen::Vector3d& b, double r) {
  const Eigen::Vector3d d = to - from, axis = b - a;
  const double axis_length2 = axis.squaredNorm();
  std::optional<double> best;
  const auto keep = [&](double t) {
    if (t >= 0.0 && t <= 1.0 && (!best || t < *best)) best = t;
  };
  // The cylinder part: solve |(p - a) x axis|^2 = r^2 |axis|^2 for p = from + t d.
  const Eigen::Vector3d m = (from - a).cross(axis), n = d.cross(axis);
  const double qa = n.squaredNorm(), qb = 2.0 * m.dot(n), qc = m.squaredNorm() - r * r * axis_length2;
  if (qa > 1e-18) {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      for (double t : {(-qb - std::sqrt(disc)) / (2.0 * qa), (-qb + std::sqrt(disc)) / (2.0 * qa)}) {
        const double along = (from + t * d - a).dot(axis) / axis_length2;
        if (along >= 0.0 && along <= 1.0) keep(t);
      }
    }
  }
  // The two end spheres.
  for (const Eigen::Vector3d& centre : {a, b}) {
    const Eigen::Vector3d f = from - centre;
    const double sa = d.squaredNorm(), sb = 2.0 * f.dot(d), sc = f.squaredNorm() - r * r;
    const double disc = sb * sb - 4.0 * sa * sc;
    if (sa > 1e-18 && disc >= 0.0)
      for (double t : {(-sb - std::sqrt(disc)) / (2.0 * sa), (-sb + std::sqrt(disc)) / (2.0 * sa)}) keep(t);
  }
  // Starting inside counts as a hit at the start.
  const double along = std::clamp((from - a).dot(axis) / axis_length2, 0.0, 1.0);
  if ((from - (a + along * axis)).norm() <= r) best = 0.0;
  return best;
}

struct PenetrationCallback : btCollisionWorld::ContactResultCallback {
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (point.getDistance() < -1e-4) touched = true;
    return 0;
  }
  bool touched = false;
};

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  StaticMesh ground, obstacles;
  std::vector<std::unique_ptr<btCapsuleShape>> agent_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> agent_objects;
  std::vector<AgentCapsule> agents;
  size_t triangles = 0;

  void AddStatic(StaticMesh& mesh, int group, int mask) {
    if (mesh.parts.empty()) return;
    mesh.array = std::make_unique<btTriangleIndexVertexArray>();
    for (MeshPart& part : mesh.parts) {
      btIndexedMesh indexed;
      indexed.m_numTriangles = static_cast<int>(part.indices.size() / 3);
      indexed.m_triangleIndexBase = reinterpret_cast<const unsigned char*>(part.indices.data());
      indexed.m_triangleIndexStride = 3 * sizeof(int);
      indexed.m_numVertices = static_cast<int>(part.vertices.size() / 3);
      indexed.m_vertexBase = reinterpret_cast<const unsigned char*>(part.vertices.data());
      indexed.m_vertexStride = 3 * sizeof(btScalar);
      indexed.m_vertexType = PHY_DOUBLE;
      mesh.array->addIndexedMesh(indexed, PHY_INTEGER);
    }
    mesh.shape = std::make_unique<btBvhTriangleMeshShape>(mesh.array.get(), true);
    mesh.object = std::make_unique<btCollisionObject>();
    mesh.object->setCollisionShape(mesh.shape.get());
    mesh.object->setUserPointer(&mesh.parts);
    world.addCollisionObject(mesh.object.get(), group, mask);
  }
};

CollisionWorld::CollisionWorld(const scenes::Scene& scene) : impl_(std::make_unique<Impl>()) {
  scenes::ValidateScene(scene, "scene for the collision world");
  for (const scenes::Mesh& mesh : scene.meshes) {
    if (mesh.label == scenes::PartLabel::kAgent) continue;
    MeshPart part;
    part.label_code = scenes::EncodeLabel(mesh.label, mesh.instance_id);
    for (const auto& p : mesh.positions) part.vertices.insert(part.vertices.end(), {p.x(), p.y(), p.z()});
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
      const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
      const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
      if (!((b - a).cross(c - a).squaredNorm() > 1e-16f)) continue;  // degenerate: Bullet must not see it
      for (int k = 0; k < 3; ++k) part.indices.push_back(static_cast<int>(mesh.indices[3 * t + k]));
    }
    if (part.indices.empty()) continue;
    impl_->triangles += part.indices.size() / 3;
    (mesh.label == scenes::PartLabel::kGround ? impl_->ground : impl_->obstacles).parts.push_back(std::move(part));
  }
  impl_->AddStatic(impl_->ground, kGroundGroup, kProbeGroup);
  impl_->AddStatic(impl_->obstacles, kObstacleGroup, kProbeGroup);
}

CollisionWorld::~CollisionWorld() {
  for (auto& object : impl_->agent_objects) impl_->world.removeCollisionObject(object.get());
  for (StaticMesh* mesh : {&impl_->ground, &impl_->obstacles})
    if (mesh->object) impl_->world.removeCollisionObject(mesh->object.get());
}

size_t CollisionWorld::static_triangles() const { return impl_->triangles; }

bool CollisionWorld::CapsuleFree(const Eigen::Vector3d& feet, double radius, double height, double step_height) const {
  if (!feet.allFinite() || !std::isfinite(radius) || !std::isfinite(height) || !std::isfinite(step_height) ||
      radius <= 0.0 || height <= step_height + 2.0 * radius || step_height < 0.0)
    throw InputError("capsule query", fmt::format("invalid capsule at ({}, {}, {}), radius {}, height {}", feet.x(),
                                                  feet.y(), feet.z(), radius, height));
  // btCapsuleShape(radius, h) spans h + 2 radius along Y, centred on its origin.
  const double total = height - step_height;
  btCapsuleShape shape(radius, total - 2.0 * radius);
  btCollisionObject probe;
  probe.setCollisionShape(&shape);
  btTransform transform;
  transform.setIdentity();
  transform.setOrigin(btVector3(feet.x(), feet.y() + step_height + 0.5 * total, feet.z()));
  probe.setWorldTransform(transform);
  PenetrationCallback callback;
  callback.m_collisionFilterGroup = kProbeGroup;
  callback.m_collisionFilterMask = kObstacleGroup;
  impl_->world.contactTest(&probe, callback);
  return !callback.touched;
}

std::optional<RayHit> CollisionWorld::CastRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  if (!from.allFinite() || !to.allFinite()) throw InputError("ray query", "the ray's end points are not finite");
  LabelledRayCallback callback(Bt(from), Bt(to));
  callback.m_collisionFilterGroup = kProbeGroup;
  callback.m_collisionFilterMask = kGroundGroup | kObstacleGroup;
  impl_->world.rayTest(Bt(from), Bt(to), callback);
  std::optional<RayHit> hit;
  if (callback.hasHit()) {
    hit = RayHit{Eig(callback.m_hitPointWorld), Eig(callback.m_hitNormalWorld), callback.m_closestHitFraction,
                 callback.label_code};
  }
  // People, exactly (there are few of them).
  for (const AgentCapsule& agent : impl_->agents) {
    const Eigen::Vector3d a = agent.feet + Eigen::Vector3d(0, agent.radius, 0);
    const Eigen::Vector3d b = agent.feet + Eigen::Vector3d(0, agent.height - agent.radius, 0);
    const auto t = SegmentCapsule(from, to, a, b, agent.radius);
    if (!t || (hit && *t >= hit->fraction)) continue;
    RayHit h;
    h.fraction = *t;
    h.point = from + *t * (to - from);
    const double along = std::clamp((h.point - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d axis_point = a + along * (b - a);
    h.normal = (h.point - axis_point).normalized();
    h.label_code = scenes::EncodeLabel(scenes::PartLabel::kAgent, agent.instance_id);
    hit = h;
  }
  return hit;
}

void CollisionWorld::SetAgents(const std::vector<AgentCapsule>& agents) {
  for (auto& object : impl_->agent_objects) impl_->world.removeCollisionObject(object.get());
  impl_->agent_objects.clear();
  impl_->agent_shapes.clear();
  for (const AgentCapsule& agent : agents) {
    if (!agent.feet.allFinite() || !std::isfinite(agent.radius) || !std::isfinite(agent.height) ||
        agent.radius <= 0.0 || agent.height <= 2.0 * agent.radius)
      throw InputError("agent", fmt::format("person {} has a non-finite or impossible capsule", agent.instance_id));
    auto shape = std::make_unique<btCapsuleShape>(agent.radius, agent.height - 2.0 * agent.radius);
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(shape.get());
    btTransform transform;
    transform.setIdentity();
    transform.setOrigin(btVector3(agent.feet.x(), agent.feet.y() + 0.5 * agent.height, agent.feet.z()));
    object->setWorldTransform(transform);
    object->setUserIndex(static_cast<int>(scenes::EncodeLabel(scenes::PartLabel::kAgent, agent.instance_id)));
    impl_->world.addCollisionObject(object.get(), kAgentGroup, kProbeGroup);
    impl_->agent_shapes.push_back(std::move(shape));
    impl_->agent_objects.push_back(std::move(object));
  }
  impl_->agents = agents;
}

}  // namespace futureloc::sim
