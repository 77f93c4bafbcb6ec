// An episode: a camera wearer walking a route of destinations through a
// scene among a crowd, sampled at a fixed rate (docs/sim.md).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenes/scene.h"
#include "sim/collision_world.h"
#include "sim/gaze.h"
#include "sim/motion.h"
#include "sim/planner.h"
#include "sim/walkable_map.h"

namespace futureloc::sim {

struct EpisodeOptions {
  double duration_s = 600.0;
  double rate_hz = 30.0;
  uint64_t seed = 0;
  int crowd = 8;  // other pedestrians
  // Preferred walking speeds, drawn per walker (m/s).
  double indoor_speed_min = 0.9, indoor_speed_max = 1.2;
  double outdoor_speed_min = 1.2, outdoor_speed_max = 1.5;
  double eye_height_min = 1.5, eye_height_max = 1.85;  // the wearer's eyes above the ground
  double crowd_height_min = 1.55, crowd_height_max = 1.9;
  SpeedLimits speed;  // accelerations; the preferred speed is drawn per walker
  GazeOptions gaze;
  PlanOptions plan;                             // the seed is set per query
  Rigid3 eye_from_camera = Rigid3::Identity();  // the rig's offset from the eyes (camera axes)
  double min_leg_m = 4.0;                       // destinations at least this far away
  double max_random_leg_m = 35.0;               // random destinations at most this far
  int max_leg_attempts = 12;                    // destinations tried per leg before standing still
  int max_failed_legs = 6;                      // consecutive failed legs before the episode ends early
  double personal_space_m = 0.6;                // yielding: nobody closer than this ahead

  void Check() const;  // throws InputError("episode options: ...")
};

struct WalkerProfile {
  double preferred_speed_mps = 1.1;
  double eye_height_m = 1.65;
  double height_m = 1.75;
  uint32_t appearance = 0;
};

struct Leg {
  double depart_s = 0.0, arrive_s = 0.0, leave_s = 0.0;
  Eigen::Vector2d destination = Eigen::Vector2d::Zero();
  std::string kind;  // a scenes::PoiKind name, "hidden" (out of sight) or "random"
  double length_m = 0.0;
};

struct CrowdTrack {
  uint32_t instance_id = scenes::kAgentInstanceBase;
  double height_m = 1.75;
  uint32_t appearance = 0;
  std::vector<Eigen::Vector3d> feet;  // per frame
  std::vector<double> heading;        // per frame, radians
};

struct Episode {
  scenes::SceneInfo scene;
  std::string scene_file;
  uint64_t seed = 0;
  double rate_hz = 30.0;
  WalkerProfile wearer;
  Rigid3 eye_from_camera = Rigid3::Identity();
  // The wearer, per frame.
  std::vector<double> times;
  std::vector<Eigen::Vector3d> feet;  // ground point under the eyes
  std::vector<double> body_yaw, gaze_yaw, gaze_pitch, gaze_roll, speed;
  std::vector<uint8_t> paused, pitch_bin;
  std::vector<Rigid3> world_from_eye, world_from_camera;
  std::vector<Leg> legs;
  std::vector<CrowdTrack> crowd;
  int planning_failures = 0;

  size_t frame_count() const { return times.size(); }
};

// Simulates an episode. Throws InputError for bad options or a scene where
// nobody can walk; planning failures are counted and retried within bounds.
Episode SimulateEpisode(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMap& map,
                        const EpisodeOptions& options);

// The episode at another rate: positions and speeds interpolated linearly,
// angles the short way round, poses with slerp; flags from the nearest frame.
Episode Resample(const Episode& episode, double rate_hz);

// JSON in the documented format (docs/sim.md); numbers rounded to 1e-4.
std::string EpisodeToJson(const Episode& episode);
void WriteEpisode(const std::filesystem::path& path, const Episode& episode);
// Validates everything. Throws InputError("<path>: ...").
Episode ReadEpisode(const std::filesystem::path& path);
Episode EpisodeFromJson(const std::string& text, const std::string& source);

}  // namespace futureloc::sim
