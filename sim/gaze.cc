#include "sim/gaze.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/geometry.h"
#include "sim/motion.h"

namespace futureloc::sim {

void GazeOptions::Check() const {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(anticipation_s, 0.0, 10.0) || bad(min_lookahead_m, 0.0, 20.0))
    throw InputError("gaze options", "anticipation must lie in [0, 10] s and the lookahead in [0, 20] m");
  if (bad(yaw_time_constant_s, 0.01, 5.0) || bad(pitch_time_constant_s, 0.01, 5.0) ||
      bad(roll_time_constant_s, 0.01, 30.0))
    throw InputError("gaze options", "time constants must lie in [0.01, 5] s (roll: 30 s)");
  if (bad(glance_rate_hz, 0.0, 5.0) || bad(glance_amplitude_deg, 0.0, 90.0) || bad(glance_duration_s, 0.05, 10.0))
    throw InputError("gaze options", "glances: rate in [0, 5] Hz, amplitude in [0, 90] deg, duration in [0.05, 10] s");
  double total = 0.0;
  for (int b = 0; b < 3; ++b) {
    if (bad(pitch_mean_deg[b], -30.0, 80.0) || bad(pitch_stddev_deg[b], 0.0, 30.0) ||
        bad(pitch_probability[b], 0.0, 1.0))
      throw InputError("gaze options",
                       fmt::format("pitch bin {}: mean in [-30, 80] deg, stddev in [0, 30], probability in [0, 1]", b));
    total += pitch_probability[b];
  }
  if (std::abs(total - 1.0) > 1e-6)
    throw InputError("gaze options", fmt::format("pitch probabilities sum to {}, not 1", total));
  if (bad(pitch_dwell_s, 0.1, 600.0) || bad(roll_stddev_deg, 0.0, 30.0) || bad(bob_amplitude_m, 0.0, 0.2) ||
      bad(sway_amplitude_m, 0.0, 0.2) || bad(bob_pitch_deg, 0.0, 10.0) || bad(step_length_m, 0.2, 2.0) ||
      bad(look_around_amplitude_deg, 0.0, 120.0) || bad(look_around_rate_hz, 0.0, 5.0))
    throw InputError("gaze options", "a dwell, roll, bob, sway, step or look-around parameter is out of range");
}

GazeModel::GazeModel(const GazeOptions& options, uint64_t seed, double initial_yaw)
    : options_(options), rng_(Rng::Derive(seed, "gaze")) {
  options_.Check();
  head_.yaw = initial_yaw;
  DrawPitch();
  head_.pitch = pitch_target_;
  head_.roll = DegToRad(rng_.Normal(0.0, options_.roll_stddev_deg));
}

void GazeModel::DrawPitch() {
  const double u = rng_.Uniform();
  pitch_bin_ = u < options_.pitch_probability[0]
                   ? 0
                   : (u < options_.pitch_probability[0] + options_.pitch_probability[1] ? 1 : 2);
  pitch_target_ = DegToRad(rng_.Normal(options_.pitch_mean_deg[pitch_bin_], options_.pitch_stddev_deg[pitch_bin_]));
  // Exponential dwell time.
  pitch_left_s_ = -options_.pitch_dwell_s * std::log(1.0 - rng_.Uniform());
}

HeadState GazeModel::Step(double dt, double target_yaw, double body_yaw, double speed, bool paused) {
  CheckTimeStep(dt, "gaze model");
  if (!std::isfinite(target_yaw) || !std::isfinite(body_yaw) || !std::isfinite(speed) || speed < 0.0)
    throw InputError("gaze model", fmt::format("target yaw {}, body yaw {} and speed {} must be finite (speed >= 0)",
                                               target_yaw, body_yaw, speed));
  // Glances aside (not while paused: then the head looks around instead).
  if (glance_left_s_ > 0.0) {
    glance_left_s_ -= dt;
    if (glance_left_s_ <= 0.0) glance_offset_ = 0.0;
  } else if (!paused && rng_.Bernoulli(options_.glance_rate_hz * dt)) {
    glance_left_s_ = options_.glance_duration_s * rng_.Uniform(0.6, 1.4);
    glance_offset_ = DegToRad(options_.glance_amplitude_deg) * rng_.Uniform(0.4, 1.0) * (rng_.Bernoulli(0.5) ? 1 : -1);
  }
  if (paused) {
    look_left_s_ -= dt;
    if (look_left_s_ <= 0.0) {
      look_target_ = DegToRad(options_.look_around_amplitude_deg) * rng_.Uniform(-1.0, 1.0);
      look_left_s_ =
          options_.look_around_rate_hz > 0 ? -std::log(1.0 - rng_.Uniform()) / options_.look_around_rate_hz : 1e9;
    }
  } else {
    look_target_ = 0.0;
  }
  look_offset_ += (look_target_ - look_offset_) * std::min(1.0, dt / 0.5);
  const double desired = target_yaw + glance_offset_ + look_offset_;
  head_.yaw = WrapAngle(head_.yaw + WrapAngle(desired - head_.yaw) * std::min(1.0, dt / options_.yaw_time_constant_s));

  pitch_left_s_ -= dt;
  if (pitch_left_s_ <= 0.0) DrawPitch();
  head_.pitch += (pitch_target_ - head_.pitch) * std::min(1.0, dt / options_.pitch_time_constant_s);
  // Roll: Ornstein-Uhlenbeck around 0 with the stated stationary deviation,
  // stepped exactly (decay exp(-dt/tau), noise keeping the variance at
  // sigma^2) so that it stays bounded for any step; the Euler step
  // roll -= roll * dt / tau diverges once dt > 2 tau.
  const double decay = std::exp(-dt / options_.roll_time_constant_s);
  head_.roll = decay * head_.roll + DegToRad(options_.roll_stddev_deg) * std::sqrt(1.0 - decay * decay) * rng_.Normal();
  // Head bob at step frequency (two steps per stride).
  step_phase_ += 2.0 * M_PI * speed / options_.step_length_m * dt;
  const double walking = std::min(1.0, speed / 0.5);
  const Eigen::Vector3d lateral(std::cos(body_yaw), 0.0, -std::sin(body_yaw));  // perpendicular to the heading
  head_.bob = walking * (Eigen::Vector3d(0.0, options_.bob_amplitude_m * std::cos(step_phase_), 0.0) +
                         options_.sway_amplitude_m * std::sin(0.5 * step_phase_) * lateral);
  HeadState out = head_;
  out.pitch += walking * DegToRad(options_.bob_pitch_deg) * std::sin(step_phase_);
  return out;
}

}  // namespace futureloc::sim
