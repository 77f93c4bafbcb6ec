// The head: where a walker looks ("we look where we go", the paper's
// Section 5.2), with the parameters documented in docs/sim.md.
//
//  - Yaw aims at the point of the path the walker will reach
//    `anticipation_s` seconds ahead (at least `min_lookahead_m` away), so the
//    head turns into a corner before the body does; it follows that target
//    with a first-order lag.
//  - Glances aside: a Poisson process of short head turns.
//  - Pitch: a mixture over the paper's three gaze bins (ahead, slightly down,
//    down), held for an exponential dwell time, approached smoothly.
//  - Roll: small, slowly varying (Ornstein-Uhlenbeck).
//  - Head bob at step frequency while walking: vertical, lateral sway and a
//    little pitch.
//  - While paused (browsing, waiting), the head looks around.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/random.h"

namespace futureloc::sim {

struct GazeOptions {
  double anticipation_s = 1.2;
  double min_lookahead_m = 1.5;
  double yaw_time_constant_s = 0.25;
  double glance_rate_hz = 0.08;
  double glance_amplitude_deg = 30.0;
  double glance_duration_s = 0.9;
  std::array<double, 3> pitch_mean_deg = {4.0, 14.0, 28.0};  // ahead, slightly down, down
  std::array<double, 3> pitch_stddev_deg = {3.0, 3.0, 5.0};
  std::array<double, 3> pitch_probability = {0.5, 0.33, 0.17};
  double pitch_dwell_s = 5.0;
  double pitch_time_constant_s = 0.6;
  double roll_stddev_deg = 2.0;
  double roll_time_constant_s = 2.0;
  double bob_amplitude_m = 0.02;
  double sway_amplitude_m = 0.01;
  double bob_pitch_deg = 0.6;
  double step_length_m = 0.7;
  double look_around_amplitude_deg = 50.0;
  double look_around_rate_hz = 0.25;

  void Check() const;  // throws InputError("gaze options: ...")
};

struct HeadState {
  double yaw = 0.0;    // radians, core/geometry.h's heading convention
  double pitch = 0.0;  // radians, positive looks down
  double roll = 0.0;
  Eigen::Vector3d bob = Eigen::Vector3d::Zero();  // eye offset in the world: vertical and lateral
};

class GazeModel {
 public:
  GazeModel(const GazeOptions& options, uint64_t seed, double initial_yaw);
  // One step: `target_yaw` is the heading of the anticipated path point;
  // `body_yaw` the walking direction (for sway); `paused` when standing at a destination.
  HeadState Step(double dt, double target_yaw, double body_yaw, double speed, bool paused);
  // The pitch bin (0 ahead, 1 slightly down, 2 down) the model is in.
  int pitch_bin() const { return pitch_bin_; }

 private:
  GazeOptions options_;
  Rng rng_;
  HeadState head_;
  double glance_left_s_ = 0.0, glance_offset_ = 0.0;
  double pitch_target_ = 0.0, pitch_left_s_ = 0.0;
  int pitch_bin_ = 0;
  double look_offset_ = 0.0, look_target_ = 0.0, look_left_s_ = 0.0;
  double step_phase_ = 0.0;

  void DrawPitch();
};

}  // namespace futureloc::sim
