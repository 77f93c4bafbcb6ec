#include "corpus/labels.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace futureloc::corpus {

const char* GroundLabelName(GroundLabel label) {
  switch (label) {
    case GroundLabel::kOutsideView: return "outside_view";
    case GroundLabel::kVisible: return "visible";
    case GroundLabel::kOccluded: return "occluded";
    case GroundLabel::kOccupied: return "occupied";
    case GroundLabel::kNoGround: return "no_ground";
  }
  return "?";
}

GroundLabel LabelGroundPoint(const GroundLabelContext& c, double x, double z, GroundLabelStats* stats) {
  FL_CHECK(c.world != nullptr && c.grid != nullptr);
  const Eigen::Vector3d point_camera = c.ego.CameraFromGround(x, z);
  // Pixel centres sit at integer coordinates: the image spans [-0.5, size - 0.5).
  if (!(point_camera.z() > 1e-6)) return GroundLabel::kOutsideView;
  const Eigen::Vector2d pixel = c.camera.Project(point_camera);
  if (!(pixel.x() >= -0.5 && pixel.x() < c.camera.width - 0.5 && pixel.y() >= -0.5 && pixel.y() < c.camera.height - 0.5))
    return GroundLabel::kOutsideView;

  const Eigen::Vector3d on_plane_world = c.world_from_camera * point_camera;
  int column = 0, row = 0;
  if (!c.grid->CellOf(static_cast<float>(on_plane_world.x()), static_cast<float>(on_plane_world.z()), column, row))
    return GroundLabel::kNoGround;
  const size_t cell = c.grid->Index(column, row);
  const auto state = static_cast<scenes::CellState>(c.grid->state[cell]);
  if (state == scenes::CellState::kNoGround) return GroundLabel::kNoGround;
  if (state == scenes::CellState::kBlocked) return GroundLabel::kOccupied;
  const Eigen::Vector2d ground_xz(on_plane_world.x(), on_plane_world.z());
  for (const Eigen::Vector2d& feet : c.people_feet)
    if ((feet - ground_xz).squaredNorm() < c.person_radius_m * c.person_radius_m) return GroundLabel::kOccupied;

  // The ground itself where the scene has it (kerbs, ramps), not the ego
  // frame's plane, which is only the ground under the wearer's feet.
  const double ground_y = c.grid->ground_height[cell];
  const Eigen::Vector3d target(on_plane_world.x(), (std::isfinite(ground_y) ? ground_y : on_plane_world.y()) + c.target_lift_m,
                               on_plane_world.z());
  const Eigen::Vector3d eye = c.world_from_camera.translation();
  if (stats) ++stats->rays;
  const auto hit = c.world->CastRay(eye, target);
  if (hit && (hit->point - target).norm() > c.hit_tolerance_m) return GroundLabel::kOccluded;
  return GroundLabel::kVisible;
}

Image<uint8_t> LabelEgoSpaceGrid(const GroundLabelContext& context, const predictor::EgoSpaceOptions& options,
                                 GroundLabelStats* stats) {
  Image<uint8_t> labels(options.angular_samples, options.radial_samples);
  for (int i = 0; i < options.radial_samples; ++i)
    for (int j = 0; j < options.angular_samples; ++j) {
      const Eigen::Vector2d p = options.GroundPoint(i, j);
      labels.at(j, i) = static_cast<uint8_t>(LabelGroundPoint(context, p.x(), p.y(), stats));
    }
  return labels;
}

Image<uint8_t> LabelGroundRaster(const GroundLabelContext& context, const predictor::GroundRaster& raster,
                                 GroundLabelStats* stats) {
  Image<uint8_t> labels(raster.columns(), raster.rows());
  for (int r = 0; r < raster.rows(); ++r)
    for (int c = 0; c < raster.columns(); ++c) {
      const Eigen::Vector2d p = raster.CellCentre(c, r);
      labels.at(c, r) = static_cast<uint8_t>(LabelGroundPoint(context, p.x(), p.y(), stats));
    }
  return labels;
}

Image<uint8_t> SemanticLabelImage(const LabelImage& codes) {
  Image<uint8_t> out(codes.width(), codes.height());
  for (size_t i = 0; i < codes.size(); ++i) out.data()[i] = static_cast<uint8_t>(scenes::LabelOf(codes.data()[i]));
  return out;
}

Image<uint16_t> InstanceLabelImage(const LabelImage& codes) {
  Image<uint16_t> out(codes.width(), codes.height());
  for (size_t i = 0; i < codes.size(); ++i) {
    const uint32_t code = codes.data()[i];
    const uint32_t instance = scenes::InstanceOf(code);
    uint32_t value = 0;
    if (code != 0 && scenes::LabelOf(code) == scenes::PartLabel::kAgent && instance >= scenes::kAgentInstanceBase)
      value = std::min<uint32_t>(kPersonInstance16 + (instance - scenes::kAgentInstanceBase), 0xFFFFu);
    else if (code != 0)
      value = std::min<uint32_t>(instance, kPersonInstance16 - 1u);
    out.data()[i] = static_cast<uint16_t>(value);
  }
  return out;
}

}  // namespace futureloc::corpus
