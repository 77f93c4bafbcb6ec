// The crowd at a corpus frame, as the record stores it (`people`,
// predictor::RecordPerson; docs/dataset.md, "The crowd"): every other
// pedestrian's position, velocity and future in the world, camera and ego
// frames, how many of the left image's pixels show it, and the box its whole
// body covers in that image.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "predictor/ego_frame.h"
#include "predictor/frame_record.h"
#include "sim/episode.h"

namespace futureloc::corpus {

// The positions every 1 / kTrajectoryRateHz seconds over the horizon after
// `step` of a track sampled at kSimulationRateHz, clamped to its last step:
// the wearer's future and each crowd member's.
std::vector<Eigen::Vector3d> TrackFutureAfter(const std::vector<Eigen::Vector3d>& track, size_t step);

// Where a crowd member stands at `step` (clamped to its track) and which way
// it faces: the pose the renderer draws it at.
Rigid3 WorldFromPerson(const sim::CrowdTrack& track, size_t step);

// The box (u_min, v_min, u_max, v_max) around a person's whole body in the
// image: the person template (scenes/person.h) scaled to `height_m` and
// posed at `camera_from_person`, its triangles' edges clipped to the space
// in front of the camera, projected and clipped to the image. nullopt when
// no part of the body is in front of the camera inside the image.
std::optional<Eigen::Vector4d> PersonBoxInImage(const Rigid3& camera_from_person, double height_m,
                                                const PinholeCamera& camera);

// Every crowd member of `episode` at `step`, by id (its instance id minus
// scenes::kAgentInstanceBase). `left_labels` is the rendered left view's
// label image (scenes::EncodeLabel codes), for the visible pixels.
std::vector<predictor::RecordPerson> CrowdAnnotations(const sim::Episode& episode, size_t step,
                                                      const Rigid3& world_from_camera,
                                                      const predictor::EgoFrame& true_frame,
                                                      const PinholeCamera& camera, const LabelImage& left_labels);

}  // namespace futureloc::corpus
