// Exact occlusion labels of the ground around a camera wearer, from the
// scene's geometry and the people where they are at that instant: what the
// paper's authors judged by hand.
//
// A ground point (x, z) of the true egocentric frame is, in this order of
// precedence:
//   outside_view  its projection falls outside the left image (or behind it)
//   no_ground     the scene has no ground there (beyond its edge, a hole)
//   occupied      inside an obstacle's footprint (the ground grid's blocked
//                 cells: something below head height stands on it) or
//                 within a pedestrian's radius of their feet
//   occluded      free ground that the ray from the camera centre does not
//                 reach: a Bullet ray test hits something more than
//                 `hit_tolerance_m` before the point
//   visible       free ground the ray reaches
// The values are the uint8 codes stored in the corpus (docs/dataset.md).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "predictor/ego_frame.h"
#include "predictor/egospace.h"
#include "predictor/ground_raster.h"
#include "scenes/ground_grid.h"
#include "sim/collision_world.h"

namespace futureloc::corpus {

enum class GroundLabel : uint8_t { kOutsideView = 0, kVisible = 1, kOccluded = 2, kOccupied = 3, kNoGround = 4 };
inline constexpr int kNumGroundLabels = 5;
const char* GroundLabelName(GroundLabel label);

struct GroundLabelContext {
  const sim::CollisionWorld* world = nullptr;  // with the people of this instant set (SetAgents)
  const scenes::GroundGrid* grid = nullptr;
  std::vector<Eigen::Vector2d> people_feet;    // world (x, z) of every pedestrian
  double person_radius_m = 0.25;
  PinholeCamera camera;
  Rigid3 world_from_camera = Rigid3::Identity();
  predictor::EgoFrame ego;                     // the true frame
  double hit_tolerance_m = 0.05;
  double target_lift_m = 0.02;                 // rays aim this far above the ground point
};

struct GroundLabelStats {
  size_t rays = 0;
};

GroundLabel LabelGroundPoint(const GroundLabelContext& context, double x, double z, GroundLabelStats* stats = nullptr);

// On the EgoSpace grid: rows = radii (row 0 nearest), columns = angles, as the maps.
Image<uint8_t> LabelEgoSpaceGrid(const GroundLabelContext& context, const predictor::EgoSpaceOptions& options,
                                 GroundLabelStats* stats = nullptr);
// On a Cartesian raster laid out like psi (predictor/ground_raster.h).
Image<uint8_t> LabelGroundRaster(const GroundLabelContext& context, const predictor::GroundRaster& raster,
                                 GroundLabelStats* stats = nullptr);

// Per-pixel labels of the left image, as the corpus stores them (full mode;
// docs/dataset.md, "Layout"): the renderer's part label per pixel
// (scenes::PartLabel codes, 0 nothing), and an instance id per pixel in 16
// bits: a scene object's own id while it is below kPersonInstance16, which
// objects at or above it share (too many objects for 16 bits: external meshes
// with tens of thousands of nodes); a person kPersonInstance16 + n, n its
// instance id minus scenes::kAgentInstanceBase: the crowd member's number
// from 1 (the pedestrian tracks' id minus 1; the wearer, 0, is never seen).
// 0 is nothing.
inline constexpr uint16_t kPersonInstance16 = 32768;
Image<uint8_t> SemanticLabelImage(const LabelImage& codes);
Image<uint16_t> InstanceLabelImage(const LabelImage& codes);

}  // namespace futureloc::corpus
