// Readable gtest output for scene types (instead of byte dumps).
#pragma once

#include <ostream>

#include "scenes/scene.h"

namespace futureloc::scenes {

inline void PrintTo(const Material& m, std::ostream* os) { *os << EncodeMaterialName(m); }
inline void PrintTo(const Mesh& m, std::ostream* os) {
  *os << LabelName(m.label) << ":" << m.instance_id << ":" << m.name << " (material " << m.material << ", "
      << m.positions.size() << " vertices, " << m.triangle_count() << " triangles)";
}
inline void PrintTo(const PointOfInterest& p, std::ostream* os) {
  *os << PoiKindName(p.kind) << " at (" << p.position.x() << ", " << p.position.y() << ", " << p.position.z() << ")";
}
inline void PrintTo(const SceneInfo& i, std::ostream* os) {
  *os << i.family << " seed " << i.seed << " " << EnvironmentName(i.environment);
}
inline void PrintTo(const Scene& s, std::ostream* os) {
  PrintTo(s.info, os);
  *os << ": " << s.meshes.size() << " meshes, " << s.materials.size() << " materials, " << s.TriangleCount()
      << " triangles, " << s.pois.size() << " points of interest";
}

}  // namespace futureloc::scenes
