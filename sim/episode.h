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

// Where the next destination lies (docs/sim.md, "Intent").
struct IntentOptions {
  // The probability that the next destination lies ahead: within
  // ahead_half_angle_deg of where the walker is looking (the wearer's head
  // yaw; the crowd's heading). The rest lie outside that cone.
  double ahead_probability = 0.8;
  double ahead_half_angle_deg = 45.0;  // half the camera's 90-degree horizontal field of view
  // Turn-backs: a Poisson rate of deliberately abandoning the current leg for
  // a destination behind (more than 90 degrees from the heading).
  double turn_back_rate_per_min = 0.2;
  // A destination with meaning (a family's point of interest) rather than a
  // random walkable point.
  double poi_probability = 0.85;

  void Check() const;  // throws InputError("episode options: ...")
};

struct EpisodeOptions {
  double duration_s = 600.0;
  double rate_hz = 30.0;
  uint64_t seed = 0;
  int crowd = 8;  // other pedestrians
  // Preferred walking speeds, drawn per walker from a normal distribution
  // (m/s), truncated to [speed_min, speed_max].
  double indoor_speed_mean = 1.1, indoor_speed_stddev = 0.15;
  double outdoor_speed_mean = 1.34, outdoor_speed_stddev = 0.2;
  double speed_min = 0.6, speed_max = 2.0;
  // Slowing in crowds: Weidmann's speed-density relation (1993),
  // v = v0 (1 - exp(-gamma (1/rho - 1/rho_jam))), with the density counted
  // within density_radius_m.
  double weidmann_gamma = 1.913;  // 1/m^2
  double jam_density = 5.4;       // people/m^2
  double density_radius_m = 2.0;
  double eye_height_min = 1.5, eye_height_max = 1.85;  // the wearer's eyes above the ground
  double crowd_height_min = 1.55, crowd_height_max = 1.9;
  SpeedLimits speed;  // accelerations; the preferred speed is drawn per walker
  GazeOptions gaze;
  IntentOptions intent;
  PlanOptions plan;                             // the seed is set per query
  Rigid3 eye_from_camera = Rigid3::Identity();  // the rig's offset from the eyes (camera axes)
  double min_leg_m = 4.0;                       // destinations at least this far away
  double dwell_max_s = 300.0;                   // longest stay at a destination
  double max_random_leg_m = 35.0;               // random destinations at most this far
  int max_leg_attempts = 12;                    // destinations tried per leg before standing still
  int max_failed_legs = 6;                      // consecutive failed legs before the episode ends early
  double personal_space_m = 0.6;                // yielding: nobody closer than this ahead
  // Passing (docs/sim.md, "Passing"): a walker steps aside off its planned
  // path, where the walkable map has room, to pass someone ahead it is
  // closing on (head on, overtaking, or standing) at passing_distance_m
  // centre to centre, starting within passing_lookahead_m; head on and when
  // overtaking it keeps to the right with passing_right_probability (so
  // overtakes on the left), past someone standing it takes the nearer side.
  double passing_distance_m = 0.8;
  double passing_lookahead_m = 4.0;
  double passing_right_probability = 0.7;
  double passing_max_offset_m = 1.2;       // furthest off the planned path
  double passing_lateral_speed_mps = 0.5;  // how fast it steps aside and back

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
  std::string kind;  // a scenes::PoiKind name, "random" (any walkable point), or "room", "doorway", "corridor_end"
                     // (derived from the map, sim/map_destinations.h)
  double length_m = 0.0;
  int layer = 0;  // the layer of the walkable map the destination lies on (sim/map_layers.h)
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
