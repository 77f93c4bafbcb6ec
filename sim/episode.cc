#include "sim/episode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "core/random.h"

namespace futureloc::sim {
namespace {

using scenes::PoiKind;

struct Destination {
  Eigen::Vector2d point;
  std::string kind;
  double weight = 1.0;
};

// How attractive each kind of destination is, and how long people stay.
double KindWeight(PoiKind kind) {
  switch (kind) {
    case PoiKind::kShopDoor:
      return 3.0;
    case PoiKind::kShopInterior:
      return 2.0;
    case PoiKind::kAisleEnd:
      return 3.0;
    case PoiKind::kExit:
    case PoiKind::kEntrance:
      return 1.0;
    case PoiKind::kSeat:
      return 1.5;
    case PoiKind::kBusStop:
      return 2.0;
    case PoiKind::kCorner:
    case PoiKind::kBehindOccluder:
      return 2.5;
    case PoiKind::kRoom:
    case PoiKind::kDisplay:
      return 2.0;
    case PoiKind::kCounter:
      return 1.5;
  }
  return 1.0;
}

struct PauseRule {
  double probability, min_s, max_s;
};

PauseRule PauseFor(const std::string& kind) {
  if (kind == "seat") return {0.7, 10.0, 40.0};
  if (kind == "bus_stop") return {0.8, 10.0, 45.0};
  if (kind == "shop_door" || kind == "shop_interior" || kind == "display" || kind == "aisle_end" || kind == "counter" ||
      kind == "room")
    return {0.6, 2.0, 12.0};
  return {0.2, 1.0, 4.0};
}

struct Walker {
  uint32_t priority = 0;  // lower goes first when two meet head on; the wearer is 0
  WalkerProfile profile;
  Rng rng{0};
  PathFollower follower;
  bool walking = false;
  double pause_left = 0.0;
  double blocked_s = 0.0;
  double body_yaw = 0.0;
  Leg leg;
  int consecutive_failures = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d heading_vector = Eigen::Vector2d(0, 1);
};

class Simulation {
 public:
  Simulation(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMap& map,
             const EpisodeOptions& options)
      : scene_(scene), world_(world), map_(map), options_(options), planner_(map, world) {
    for (const scenes::PointOfInterest& poi : scene.pois) {
      const auto snapped = map_.Nearest({poi.position.x(), poi.position.z()}, 1.0);
      if (snapped)
        destinations_.push_back({*snapped, std::string(scenes::PoiKindName(poi.kind)), KindWeight(poi.kind)});
    }
  }

  SpeedLimits LimitsFor(const Walker& w) const {
    SpeedLimits limits = options_.speed;
    limits.preferred_mps = w.profile.preferred_speed_mps;
    limits.min_turn_speed_mps = std::min(limits.min_turn_speed_mps, limits.preferred_mps);
    return limits;
  }

  // Picks a destination and plans to it; false after max_leg_attempts failures.
  bool StartLeg(Walker& w, double now, int& failures) {
    for (int attempt = 0; attempt < options_.max_leg_attempts; ++attempt) {
      const Destination target = ChooseDestination(w);
      PlanOptions plan = options_.plan;
      plan.seed = w.rng.NextSeed();
      const PlanResult result = planner_.Plan(w.position, target.point, plan);
      if (!result.solved()) {
        ++failures;
        LogDebug("planning from ({:.1f}, {:.1f}) to {} ({:.1f}, {:.1f}): {}: {}", w.position.x(), w.position.y(),
                 target.kind, target.point.x(), target.point.y(), PlanStatusName(result.status), result.message);
        continue;
      }
      w.follower = PathFollower(result.path, LimitsFor(w), 0.0);
      w.walking = true;
      w.blocked_s = 0.0;
      w.consecutive_failures = 0;
      w.leg = Leg{now, 0.0, 0.0, target.point, target.kind, result.length_m};
      return true;
    }
    ++w.consecutive_failures;
    w.walking = false;
    w.pause_left = 2.0;  // stand still a moment, then try again
    return false;
  }

  Destination ChooseDestination(Walker& w) {
    const int component = map_.Component(w.position);
    std::vector<const Destination*> candidates;
    double total = 0.0;
    for (const Destination& d : destinations_)
      if (map_.Component(d.point) == component && (d.point - w.position).norm() >= options_.min_leg_m) {
        candidates.push_back(&d);
        total += d.weight;
      }
    const double u = w.rng.Uniform();
    if (!candidates.empty() && u < 0.75) {
      double pick = w.rng.Uniform() * total;
      for (const Destination* d : candidates) {
        pick -= d->weight;
        if (pick <= 0.0) return *d;
      }
      return *candidates.back();
    }
    // A point out of sight (behind an occluder or round a corner), else any point.
    std::optional<Eigen::Vector2d> fallback;
    const bool want_hidden = u < 0.9;
    for (int attempt = 0; attempt < 16; ++attempt) {
      const auto sample = map_.Sample(w.rng, component);
      if (!sample) break;
      const double distance = (*sample - w.position).norm();
      if (distance < options_.min_leg_m || distance > options_.max_random_leg_m) continue;
      if (!fallback) fallback = sample;
      if (!want_hidden) return {*sample, "random", 1.0};
      const Eigen::Vector3d eye(w.position.x(), map_.GroundHeight(w.position) + w.profile.eye_height_m, w.position.y());
      const Eigen::Vector3d there(sample->x(), map_.GroundHeight(*sample) + 1.0, sample->y());
      const auto hit = world_.CastRay(eye, there);
      if (hit && hit->fraction < 0.98) return {*sample, "hidden", 1.0};
    }
    if (fallback) return {*fallback, "random", 1.0};
    if (!candidates.empty()) return *candidates[w.rng.UniformInt(static_cast<uint64_t>(candidates.size()))];
    return {w.position + Eigen::Vector2d(options_.min_leg_m, 0), "random", 1.0};  // planning will say why not
  }

  // Speed cap for `w` from the others: nobody closer than personal space
  // ahead in its lane. Head on, the lower priority yields.
  double YieldCap(const Walker& w, const std::vector<const Walker*>& everyone) const {
    double cap = std::numeric_limits<double>::infinity();
    const Eigen::Vector2d t = w.heading_vector;
    for (const Walker* other : everyone) {
      if (other == &w) continue;
      const Eigen::Vector2d d = other->position - w.position;
      const double distance = d.norm();
      if (distance > 2.5 || distance < 1e-9) continue;
      const double ahead = d.dot(t);
      const double lateral = std::abs(t.x() * d.y() - t.y() * d.x());
      if (ahead <= 0.0 || lateral > 0.7) continue;
      const Eigen::Vector2d to = other->heading_vector;
      const bool head_on = other->walking && (-d).dot(to) > 0.0 && std::abs(to.x() * d.y() - to.y() * d.x()) < 0.7;
      if (head_on && w.priority < other->priority) continue;
      cap = std::min(cap, std::max(0.0, distance - options_.personal_space_m) * w.profile.preferred_speed_mps);
    }
    return cap;
  }

  // Advances one walker by dt; returns false when it has given up.
  bool Advance(Walker& w, double dt, double now, double cap, int& failures) {
    if (!w.walking) {
      w.pause_left -= dt;
      if (w.pause_left <= 0.0) {
        StartLeg(w, now, failures);
        if (w.consecutive_failures > options_.max_failed_legs) return false;
      }
      return true;
    }
    w.follower.Step(dt, cap);
    w.position = w.follower.position();
    if (w.follower.speed() > 0.05) {
      w.heading_vector = w.follower.tangent();
      const double target = std::atan2(w.heading_vector.x(), w.heading_vector.y());
      w.body_yaw = WrapAngle(w.body_yaw + WrapAngle(target - w.body_yaw) * std::min(1.0, dt / 0.3));
    }
    // Blocked: held back by someone and (nearly) stopped, so that giving up
    // the leg stays within the deceleration bound.
    w.blocked_s = cap < 0.05 && w.follower.speed() <= options_.speed.max_deceleration * dt ? w.blocked_s + dt : 0.0;
    if (w.follower.done() || w.blocked_s > 4.0) {
      // Arrived, or blocked too long (someone standing in the way): a new destination after a pause.
      w.walking = false;
      w.leg.arrive_s = now;
      const PauseRule rule = PauseFor(w.leg.kind);
      w.pause_left =
          w.blocked_s > 4.0 ? 0.5 : (w.rng.Bernoulli(rule.probability) ? w.rng.Uniform(rule.min_s, rule.max_s) : 0.3);
      w.leg.leave_s = now + w.pause_left;
      legs_done_.push_back({&w, w.leg});
    }
    return true;
  }

  const WalkableMap& map() const { return map_; }
  const CollisionWorld& world() const { return world_; }
  std::vector<std::pair<const Walker*, Leg>> legs_done_;

 private:
  const scenes::Scene& scene_;
  const CollisionWorld& world_;
  const WalkableMap& map_;
  const EpisodeOptions& options_;
  Planner planner_;
  std::vector<Destination> destinations_;
};

}  // namespace

void EpisodeOptions::Check() const {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(duration_s, 1.0 / 30.0, 24 * 3600.0))
    throw InputError("episode options", fmt::format("duration {} s must be positive and at most a day", duration_s));
  if (bad(rate_hz, 1.0 / kMaxTimeStepS, 1000.0))
    throw InputError("episode options", fmt::format("rate {} Hz must lie in [{}, 1000]: a step of at most {} s",
                                                    rate_hz, 1.0 / kMaxTimeStepS, kMaxTimeStepS));
  if (crowd < 0 || crowd > 500)
    throw InputError("episode options", fmt::format("crowd of {} must lie in [0, 500]", crowd));
  if (bad(indoor_speed_min, 0.2, 3.0) || bad(indoor_speed_max, indoor_speed_min, 3.0) ||
      bad(outdoor_speed_min, 0.2, 3.0) || bad(outdoor_speed_max, outdoor_speed_min, 3.0))
    throw InputError("episode options", "speed ranges must lie in [0.2, 3] m/s with min <= max");
  if (bad(eye_height_min, 0.5, 2.5) || bad(eye_height_max, eye_height_min, 2.5) || bad(crowd_height_min, 0.5, 2.5) ||
      bad(crowd_height_max, crowd_height_min, 2.5))
    throw InputError("episode options", "height ranges must lie in [0.5, 2.5] m with min <= max");
  speed.Check();
  gaze.Check();
  plan.Check();
  if (!IsRigid(eye_from_camera, 1e-6) || eye_from_camera.translation().norm() > 1.0)
    throw InputError("episode options", "eye_from_camera must be a finite rigid transform within 1 m");
  if (bad(min_leg_m, 0.5, 500.0) || bad(max_random_leg_m, min_leg_m, 5000.0))
    throw InputError("episode options", "leg lengths must satisfy 0.5 <= min_leg <= max_random_leg");
  if (max_leg_attempts < 1 || max_leg_attempts > 1000 || max_failed_legs < 0 || max_failed_legs > 1000)
    throw InputError("episode options", "retry bounds must lie in [1, 1000]");
  if (bad(personal_space_m, 0.0, 5.0)) throw InputError("episode options", "personal space must lie in [0, 5] m");
}

Episode SimulateEpisode(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMap& map,
                        const EpisodeOptions& options) {
  options.Check();
  InitializeOmpl(options.seed);
  Simulation sim(scene, world, map, options);
  const bool indoor = scene.info.environment == scenes::Environment::kIndoor;
  const auto make_walker = [&](uint32_t priority, const std::string& stream, double height_min, double height_max) {
    Walker w;
    w.priority = priority;
    w.rng = Rng::Derive(options.seed, stream);
    w.profile.preferred_speed_mps = indoor ? w.rng.Uniform(options.indoor_speed_min, options.indoor_speed_max)
                                           : w.rng.Uniform(options.outdoor_speed_min, options.outdoor_speed_max);
    w.profile.height_m = w.rng.Uniform(height_min, height_max);
    w.profile.eye_height_m = w.profile.height_m - 0.11;  // eyes sit about 11 cm below the crown
    w.profile.appearance = static_cast<uint32_t>(w.rng.NextU64() & 0xFFFFu);
    w.body_yaw = w.rng.Uniform(-M_PI, M_PI);
    w.heading_vector = Eigen::Vector2d(std::sin(w.body_yaw), std::cos(w.body_yaw));
    return w;
  };
  // The wearer's eye height is drawn directly (its range is the design's).
  Walker wearer = make_walker(0, "wearer", options.eye_height_min + 0.11, options.eye_height_max + 0.11);
  const int main_component = map.largest_component();
  const auto start = map.Sample(wearer.rng, main_component);
  if (!start) throw InputError("scene has no walkable region large enough to start in");
  wearer.position = *start;
  std::vector<Walker> crowd;
  for (int i = 0; i < options.crowd; ++i) {
    Walker w = make_walker(static_cast<uint32_t>(i + 1), fmt::format("crowd/{}", i), options.crowd_height_min,
                           options.crowd_height_max);
    for (int attempt = 0; attempt < 32; ++attempt) {
      const auto p = map.Sample(w.rng, main_component);
      if (p && (*p - wearer.position).norm() > 3.0) {
        w.position = *p;
        break;
      }
      if (p) w.position = *p;
    }
    crowd.push_back(std::move(w));
  }
  Episode episode;
  episode.scene = scene.info;
  episode.seed = options.seed;
  episode.rate_hz = options.rate_hz;
  episode.wearer = wearer.profile;
  episode.eye_from_camera = options.eye_from_camera;
  for (const Walker& w : crowd) {
    CrowdTrack track;
    track.instance_id = scenes::kAgentInstanceBase + w.priority;
    track.height_m = w.profile.height_m;
    track.appearance = w.profile.appearance;
    episode.crowd.push_back(track);
  }
  int failures = 0;
  sim.StartLeg(wearer, 0.0, failures);
  for (Walker& w : crowd) sim.StartLeg(w, 0.0, failures);
  GazeModel gaze(options.gaze, MixSeed(options.seed, HashString("wearer/gaze")), wearer.body_yaw);

  const double dt = 1.0 / options.rate_hz;
  const auto frames = static_cast<size_t>(std::floor(options.duration_s * options.rate_hz + 1e-9)) + 1;
  std::vector<const Walker*> everyone;
  for (const Walker& w : crowd) everyone.push_back(&w);
  everyone.push_back(&wearer);
  for (size_t f = 0; f < frames; ++f) {
    const double now = static_cast<double>(f) * dt;
    if (f > 0) {
      // Everyone moves on the positions of the previous frame.
      std::vector<double> caps;
      for (const Walker* w : everyone) caps.push_back(sim.YieldCap(*w, everyone));
      for (size_t i = 0; i < crowd.size(); ++i) sim.Advance(crowd[i], dt, now, caps[i], failures);
      if (!sim.Advance(wearer, dt, now, caps.back(), failures)) {
        LogWarning("the wearer could not plan {} legs in a row; the episode ends at {:.1f} s",
                   options.max_failed_legs + 1, now);
        break;
      }
    }
    // The head, aiming where the wearer will be shortly.
    double target_yaw = wearer.body_yaw;
    if (wearer.walking) {
      const double lookahead =
          std::max(options.gaze.min_lookahead_m, options.gaze.anticipation_s * wearer.follower.speed());
      const Eigen::Vector2d ahead = wearer.follower.PointAhead(lookahead) - wearer.position;
      if (ahead.norm() > 0.3) target_yaw = std::atan2(ahead.x(), ahead.y());
    }
    const bool paused = !wearer.walking;
    const double speed = wearer.walking ? wearer.follower.speed() : 0.0;
    const HeadState head = gaze.Step(dt, target_yaw, wearer.body_yaw, speed, paused);
    const double ground = map.GroundHeight(wearer.position);
    const Eigen::Vector3d feet(wearer.position.x(), ground, wearer.position.y());
    const Eigen::Vector3d eye = feet + Eigen::Vector3d(0, wearer.profile.eye_height_m, 0) + head.bob;
    const Rigid3 world_from_eye = MakeRigid(WorldFromCameraRotation(head.yaw, head.pitch, head.roll), eye);
    episode.times.push_back(now);
    episode.feet.push_back(feet);
    episode.body_yaw.push_back(wearer.body_yaw);
    episode.gaze_yaw.push_back(head.yaw);
    episode.gaze_pitch.push_back(head.pitch);
    episode.gaze_roll.push_back(head.roll);
    episode.speed.push_back(speed);
    episode.paused.push_back(paused ? 1 : 0);
    episode.pitch_bin.push_back(static_cast<uint8_t>(gaze.pitch_bin()));
    episode.world_from_eye.push_back(world_from_eye);
    episode.world_from_camera.push_back(world_from_eye * options.eye_from_camera);
    for (size_t i = 0; i < crowd.size(); ++i) {
      const Eigen::Vector2d p = crowd[i].position;
      episode.crowd[i].feet.emplace_back(p.x(), map.GroundHeight(p), p.y());
      episode.crowd[i].heading.push_back(crowd[i].body_yaw);
    }
  }
  for (const auto& [walker, leg] : sim.legs_done_)
    if (walker == &wearer) episode.legs.push_back(leg);
  if (wearer.walking) {
    Leg open = wearer.leg;
    open.arrive_s = open.leave_s = std::numeric_limits<double>::quiet_NaN();
    episode.legs.push_back(open);
  }
  episode.planning_failures = failures;
  return episode;
}

}  // namespace futureloc::sim
