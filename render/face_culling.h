// Which triangles may skip their back faces.
//
// The renderer draws every surface two-sided, because meshes from outside
// may be open (a single-sided wall, a ground quad) and because the back-face
// count is how a camera inside geometry is found. But half the triangles of
// a closed solid face away from any camera outside it, and on llvmpipe
// rasterising and shading them is a quarter to a third of the frame
// (docs/performance.md).
//
// A part of a mesh (a connected component) that is closed and oriented
// outward can skip its back faces for a view whose near-plane rectangle
// cannot reach it: every ray from such a camera that meets a back face of a
// closed solid has first entered it through a front face of the same solid,
// strictly nearer and not clipped, so the image is the same as drawn
// two-sided. Parts the near plane might cut, or that contain the eye, are
// drawn two-sided for that view.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera.h"
#include "scenes/scene.h"

namespace futureloc::render {

struct MeshPart {
  std::vector<uint32_t> triangles;  // triangle numbers in the mesh, in mesh order
  Eigen::AlignedBox3f bounds;
  // Every edge (corners matched by exact position) is shared by exactly two
  // triangles that traverse it in opposite directions, and the enclosed
  // volume is positive: counter-clockwise seen from outside, as
  // scenes::Mesh promises.
  bool closed = false;
};

// The connected components of `mesh` (triangles sharing a corner position),
// ordered by their first triangle. Zero-area triangles are left out.
std::vector<MeshPart> SplitIntoParts(const scenes::Mesh& mesh);

// The farthest a point of the near-plane rectangle (the view's pixels at
// depth `near`) lies from the eye: nothing farther than this from the eye
// can be cut by the near plane.
double NearPlaneReach(const PinholeCamera& camera, double near);

// True when back faces of a closed part with these bounds can be skipped
// for an eye at `eye`.
inline bool CanCullBackFaces(const Eigen::AlignedBox3f& closed_part_bounds, const Eigen::Vector3f& eye,
                             float near_plane_reach) {
  return closed_part_bounds.squaredExteriorDistance(eye) > near_plane_reach * near_plane_reach;
}

}  // namespace futureloc::render
