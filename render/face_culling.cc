#include "render/face_culling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <unordered_map>

namespace futureloc::render {
namespace {

// Exact position equality, with -0 and +0 the same corner.
struct PositionKey {
  std::array<float, 3> xyz;
  bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
  size_t operator()(const PositionKey& k) const {
    size_t h = 0;
    for (float v : k.xyz) {
      uint32_t bits = 0;
      static_assert(sizeof(bits) == sizeof(v));
      std::memcpy(&bits, &v, sizeof(bits));
      h = (h ^ bits) * 0x100000001b3ull;
    }
    return h;
  }
};

uint32_t Find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

std::vector<MeshPart> SplitIntoParts(const scenes::Mesh& mesh) {
  // Weld corners by position: generated and imported meshes often repeat a
  // corner per face (for per-face normals), which must not open the solid.
  std::unordered_map<PositionKey, uint32_t, PositionHash> corner_of;
  std::vector<uint32_t> corner(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector3f& p = mesh.positions[v];
    const PositionKey key{{p.x() + 0.0f, p.y() + 0.0f, p.z() + 0.0f}};
    corner[v] = corner_of.emplace(key, static_cast<uint32_t>(corner_of.size())).first->second;
  }
  // Union the triangles that share an edge. Edge-connected, so that a
  // component's orientation is one thing: two solids touching at a corner
  // stay two parts.
  std::vector<uint32_t> kept;  // non-degenerate triangles
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
    const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
    if ((b - a).cross(c - a).norm() > 0.0f) kept.push_back(t);  // the renderer skips the others too
  }
  const auto edge_key = [&](uint32_t t, int k) {
    const uint32_t from = corner[mesh.indices[3 * t + k]], to = corner[mesh.indices[3 * t + (k + 1) % 3]];
    return (static_cast<uint64_t>(std::min(from, to)) << 32) | std::max(from, to);
  };
  std::vector<uint32_t> parent(kept.size());
  std::iota(parent.begin(), parent.end(), 0u);
  std::unordered_map<uint64_t, uint32_t> first_with_edge;
  for (uint32_t i = 0; i < kept.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const auto [it, added] = first_with_edge.emplace(edge_key(kept[i], k), i);
      if (!added) parent[Find(parent, i)] = Find(parent, it->second);
    }
  std::unordered_map<uint32_t, size_t> part_of_root;
  std::vector<MeshPart> parts;
  for (uint32_t i = 0; i < kept.size(); ++i) {
    const uint32_t t = kept[i];
    const auto [it, added] = part_of_root.emplace(Find(parent, i), parts.size());
    if (added) parts.emplace_back();
    MeshPart& part = parts[it->second];
    part.triangles.push_back(t);
    for (int k = 0; k < 3; ++k) part.bounds.extend(mesh.positions[mesh.indices[3 * t + k]]);
  }
  // Closed and outward: each undirected edge once each way; positive volume
  // (divergence theorem: V = sum over triangles of a . (b x c) / 6).
  for (MeshPart& part : parts) {
    // Per undirected edge: how often it runs from its lower corner up, and down.
    std::unordered_map<uint64_t, std::array<int, 2>> runs;
    double six_volume = 0.0;
    const Eigen::Vector3d origin = part.bounds.center().cast<double>();  // keeps the sum well conditioned
    for (uint32_t t : part.triangles) {
      std::array<uint32_t, 3> c{};
      std::array<Eigen::Vector3d, 3> p;
      for (int k = 0; k < 3; ++k) {
        c[k] = corner[mesh.indices[3 * t + k]];
        p[k] = mesh.positions[mesh.indices[3 * t + k]].cast<double>() - origin;
      }
      six_volume += p[0].dot(p[1].cross(p[2]));
      for (int k = 0; k < 3; ++k) {
        ++runs[edge_key(t, k)][c[k] < c[(k + 1) % 3] ? 0 : 1];
      }
    }
    part.closed = six_volume > 0.0 && std::all_of(runs.begin(), runs.end(), [](const auto& e) {
                    return e.second[0] == 1 && e.second[1] == 1;
                  });
  }
  return parts;
}

double NearPlaneReach(const PinholeCamera& c, double near) {
  // The near-plane rectangle spans pixel edges -0.5 .. width - 0.5.
  const double x = std::max(c.cx + 0.5, c.width - 0.5 - c.cx) / c.fx;
  const double y = std::max(c.cy + 0.5, c.height - 0.5 - c.cy) / c.fy;
  return near * std::sqrt(1.0 + x * x + y * y);
}

}  // namespace futureloc::render
