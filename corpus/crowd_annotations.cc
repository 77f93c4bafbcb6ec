#include "corpus/crowd_annotations.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "corpus/layout.h"
#include "predictor/trajectory.h"
#include "scenes/person.h"
#include "scenes/scene.h"

namespace futureloc::corpus {

namespace {

// Points closer than this to the camera plane are cut off: a body part that
// touches the lens has no meaningful projection.
constexpr double kNearPlaneM = 0.05;

// The template's triangle edges, once: (a, b) vertex pairs in template coordinates.
const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& TemplateEdges() {
  static const auto edges = [] {
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
    for (const scenes::Mesh& mesh : scenes::PersonTemplate())
      for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
        for (int e = 0; e < 3; ++e)
          out.emplace_back(mesh.positions[mesh.indices[t + e]].cast<double>(),
                           mesh.positions[mesh.indices[t + (e + 1) % 3]].cast<double>());
    return out;
  }();
  return edges;
}

// The step's velocity by central difference (one-sided at the ends), m/s.
Eigen::Vector3d VelocityAt(const std::vector<Eigen::Vector3d>& track, size_t step, double rate_hz) {
  if (track.size() < 2) return Eigen::Vector3d::Zero();
  const size_t before = step == 0 ? 0 : std::min(step, track.size() - 1) - 1;
  const size_t after = std::min(step + 1, track.size() - 1);
  if (after <= before) return Eigen::Vector3d::Zero();
  return (track[after] - track[before]) * rate_hz / static_cast<double>(after - before);
}

}  // namespace

Rigid3 WorldFromPerson(const sim::CrowdTrack& track, size_t step) {
  const size_t at = std::min(step, track.feet.size() - 1);
  return MakeRigid(Eigen::AngleAxisd(track.heading[at], Eigen::Vector3d::UnitY()).toRotationMatrix(), track.feet[at]);
}

std::vector<Eigen::Vector3d> TrackFutureAfter(const std::vector<Eigen::Vector3d>& track, size_t step) {
  FL_CHECK(!track.empty());
  const int points = static_cast<int>(std::lround(predictor::kTrajectoryHorizonS * predictor::kTrajectoryRateHz));
  const auto stride = static_cast<size_t>(std::lround(kSimulationRateHz / predictor::kTrajectoryRateHz));
  std::vector<Eigen::Vector3d> future;
  future.reserve(static_cast<size_t>(points));
  for (int j = 1; j <= points; ++j)
    future.push_back(track[std::min(step + static_cast<size_t>(j) * stride, track.size() - 1)]);
  return future;
}

std::optional<Eigen::Vector4d> PersonBoxInImage(const Rigid3& camera_from_person, double height_m,
                                                const PinholeCamera& camera) {
  const double scale = height_m / scenes::kPersonTemplateHeight;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  const auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d pixel = camera.Project(p);
    low = low.cwiseMin(pixel);
    high = high.cwiseMax(pixel);
  };
  for (const auto& [a_person, b_person] : TemplateEdges()) {
    const Eigen::Vector3d a = camera_from_person * (a_person * scale);
    const Eigen::Vector3d b = camera_from_person * (b_person * scale);
    const bool a_in = a.z() >= kNearPlaneM, b_in = b.z() >= kNearPlaneM;
    if (a_in) add(a);
    if (a_in != b_in) add(a + (b - a) * ((kNearPlaneM - a.z()) / (b.z() - a.z())));  // where the edge crosses
  }
  if (!low.allFinite() || !high.allFinite()) return std::nullopt;
  const Eigen::Vector2d image_low(-0.5, -0.5), image_high(camera.width - 0.5, camera.height - 0.5);
  low = low.cwiseMax(image_low);
  high = high.cwiseMin(image_high);
  if (low.x() > high.x() || low.y() > high.y()) return std::nullopt;
  return Eigen::Vector4d(low.x(), low.y(), high.x(), high.y());
}

std::vector<predictor::RecordPerson> CrowdAnnotations(const sim::Episode& episode, size_t step,
                                                      const Rigid3& world_from_camera,
                                                      const predictor::EgoFrame& true_frame,
                                                      const PinholeCamera& camera, const LabelImage& left_labels) {
  // Pixels per person instance, in one pass over the label image.
  std::map<uint32_t, uint64_t> pixels_by_instance;
  for (const uint32_t code : left_labels.values())
    if (code != 0 && scenes::LabelOf(code) == scenes::PartLabel::kAgent) ++pixels_by_instance[scenes::InstanceOf(code)];

  const Rigid3 camera_from_world = world_from_camera.inverse();
  const Rigid3 ego_from_world = true_frame.ego_from_camera() * camera_from_world;
  const auto ego_point = [&](const Eigen::Vector3d& world) {
    const Eigen::Vector3d p = ego_from_world * world;
    return Eigen::Vector2d(p.x(), p.z());
  };
  std::vector<predictor::RecordPerson> people;
  people.reserve(episode.crowd.size());
  for (const sim::CrowdTrack& track : episode.crowd) {
    const size_t at = std::min(step, track.feet.size() - 1);
    predictor::RecordPerson person;
    person.id = static_cast<int>(track.instance_id - scenes::kAgentInstanceBase);
    person.height_m = track.height_m;
    person.position_world = track.feet[at];
    person.velocity_world = VelocityAt(track.feet, at, episode.rate_hz);
    person.future_world = TrackFutureAfter(track.feet, at);
    person.position_camera = camera_from_world * person.position_world;
    person.velocity_camera = camera_from_world.linear() * person.velocity_world;
    for (const Eigen::Vector3d& p : person.future_world) person.future_camera.push_back(camera_from_world * p);
    person.position_ego = ego_point(person.position_world);
    // The ego frame is rigid: a velocity is the difference of two positions a second apart.
    person.velocity_ego = ego_point(person.position_world + person.velocity_world) - person.position_ego;
    for (const Eigen::Vector3d& p : person.future_world) person.future_ego.push_back(ego_point(p));
    if (const auto it = pixels_by_instance.find(track.instance_id); it != pixels_by_instance.end()) {
      person.visible_pixels = it->second;
      person.bbox = PersonBoxInImage(camera_from_world * WorldFromPerson(track, at), track.height_m, camera);
    }
    people.push_back(std::move(person));
  }
  std::sort(people.begin(), people.end(),
            [](const predictor::RecordPerson& a, const predictor::RecordPerson& b) { return a.id < b.id; });
  return people;
}

}  // namespace futureloc::corpus
