#include "sim/episode.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/geometry.h"
#include "core/log.h"
#include "core/random.h"
#include "scenes/destinations.h"
#include "sim/destination_choice.h"

namespace futureloc::sim {
namespace {

enum class LegIntent { kNext, kTurnBack };

constexpr double kContactM = 0.55;  // two bodies of 0.25 m radius and a little room
constexpr double kBodiesM = 0.5;    // two bodies of 0.25 m radius touch
constexpr double kOrientS = 1.5;
constexpr double kContactGiveUpS = 1.5;  // stopped dead by someone this long: turn back    // the head turns to the
                                         // next leg this long before setting off

struct Walker {
  WalkerProfile profile;
  Rng rng{0};
  PathFollower follower;
  Leg leg;
  scenes::DestinationMeaning meaning;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  // The map layer it walks on (sim/walkable_map.h), and its ground there;
  // the path's layer changes: from this arc length on, that layer.
  int layer = 0;
  double ground_m = 0.0;
  int path_start_layer = 0;
  std::vector<std::pair<double, int>> layer_changes;
  Eigen::Vector2d heading_vector = Eigen::Vector2d(0, 1);
  double pause_left = 0.0;
  double blocked_s = 0.0;
  double body_yaw = 0.0;
  double look_yaw = 0.0;        // where the walker looks: the wearer's head yaw, the crowd's heading
  double standing_pitch = 0.0;  // the fixation while standing at the current destination
  // Passing: the walker's offset to the right of its planned path (m, the
  // follower keeps the path's arc length), and the one it is passing.
  double lateral_offset = 0.0;
  const Walker* passing = nullptr;
  uint32_t priority = 0;  // lower goes first when two meet head on; the wearer is 0
  int consecutive_failures = 0;
  bool walking = false;
  bool turning_back = false;  // braking to turn back
  bool leg_ready = false;     // standing, with the next leg planned (chosen on arrival)
  bool passing_right = true;  // keeps the one passed on its left

  // The layer of the path at arc length s.
  int LayerAtArc(double s) const {
    int k = path_start_layer;
    for (const auto& [from, into] : layer_changes)
      if (s >= from) k = into;
    return k;
  }
};

class Simulation {
 public:
  Simulation(const scenes::Scene& scene, const CollisionWorld& world, const WalkableMap& map,
             const EpisodeOptions& options)
      : world_(world), map_(map), options_(options), planner_(map, world), layered_(map.layer_count() > 1) {
    destinations_ = SceneDestinations(scene, map_);
  }

  // Whether two walkers can meet: on one floor (their ground within 1 m).
  // On a map of one layer, always, as before layers existed.
  bool SameFloor(const Walker& a, const Walker& b) const {
    return !layered_ || !(std::abs(a.ground_m - b.ground_m) >= 1.0);
  }
  // Where the walker stands now: its layer from the path, its ground there.
  // (The ground is read only where SameFloor reads it: on maps of several layers.)
  void SettleLayer(Walker& w) const {
    w.layer = w.LayerAtArc(w.follower.arc_length());
    if (layered_) w.ground_m = map_.layer(w.layer).GroundHeight(w.position);
  }

  const std::vector<Destination>& destinations() const { return destinations_; }

  SpeedLimits LimitsFor(const Walker& w) const {
    SpeedLimits limits = options_.speed;
    limits.preferred_mps = w.profile.preferred_speed_mps;
    limits.min_turn_speed_mps = std::min(limits.min_turn_speed_mps, limits.preferred_mps);
    return limits;
  }

  // A plan from where `w` stands. A path keeps the bare radius everywhere
  // but the planner's margin only where it was checked; on stairs, where the
  // ground under a capsule changes tread by tread, a walker who stops between
  // two checks can stand where a plan may not start. It then plans from the
  // nearest place within 0.3 m where one may, and steps there first. (Only
  // on maps of several layers: a map of one layer keeps its episodes.)
  PlanResult PlanFromHere(const Walker& w, const MapPoint& goal, const PlanOptions& plan) const {
    MapPoint from{w.position, w.layer};
    if (layered_ && !planner_.IsFree(w.position, w.layer)) {
      for (int ring = 1; ring <= 6 && from.point == w.position; ++ring)
        for (int k = 0; k < 16; ++k) {
          const double angle = 2.0 * M_PI * k / 16.0, r = 0.05 * ring;
          const Eigen::Vector2d p = w.position + r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
          if (planner_.IsFree(p, w.layer)) {
            from.point = p;
            break;
          }
        }
    }
    PlanResult result = planner_.Plan(from, goal, plan);
    if (result.solved() && from.point != w.position) {
      result.path.insert(result.path.begin(), w.position);
      result.layers.insert(result.layers.begin(), w.layer);
      result.length_m += (from.point - w.position).norm();
    }
    return result;
  }

  // Whether a crowd member's path sets off towards the wearer within a
  // metre on the same floor (its first half metre within 60 degrees of
  // them). On a staircase nobody can pass (the walkable strip of a 1 m
  // flight is narrower than two bodies), and the wearer and the crowd do not
  // brush past each other: a crowd member that turns back from the wearer,
  // or leaves after standing blocked, must take a way that does not go
  // through the wearer, or both would stand there for good. The wearer goes
  // first, as when two meet head on. (Only on maps of several layers, for
  // now: docs/sim.md.)
  bool SetsOffIntoTheWearer(const Walker& w, const std::vector<Eigen::Vector2d>& path) const {
    if (everyone_ == nullptr || w.priority == 0 || path.size() < 2) return false;
    Eigen::Vector2d ahead = path.back();
    double left = 0.5;
    for (size_t i = 1; i < path.size(); ++i) {
      const double length = (path[i] - path[i - 1]).norm();
      if (length >= left) {
        ahead = path[i - 1] + (path[i] - path[i - 1]) * (left / length);
        break;
      }
      left -= length;
    }
    const Eigen::Vector2d way = ahead - w.position;
    if (way.norm() < 1e-6) return false;
    for (const Walker* other : *everyone_) {
      if (other->priority != 0 || !SameFloor(w, *other)) continue;
      const Eigen::Vector2d to = other->position - w.position;
      if (to.norm() < 1.0 && way.dot(to) > 0.5 * way.norm() * to.norm()) return true;
    }
    return false;
  }
  void SetEveryone(const std::vector<const Walker*>* everyone) { everyone_ = everyone; }

  // Picks a destination and plans to it; false after max_leg_attempts failures.
  bool StartLeg(Walker& w, double now, int& failures, LegIntent intent = LegIntent::kNext) {
    for (int attempt = 0; attempt < options_.max_leg_attempts; ++attempt) {
      const Destination target = ChooseDestination(w, intent);
      PlanOptions plan = options_.plan;
      plan.seed = w.rng.NextSeed();
      const PlanResult result = PlanFromHere(w, MapPoint{target.point, target.layer}, plan);
      if (!result.solved()) {
        ++failures;
        LogDebug("planning from ({:.1f}, {:.1f}) to {} ({:.1f}, {:.1f}): {}: {}", w.position.x(), w.position.y(),
                 target.kind, target.point.x(), target.point.y(), PlanStatusName(result.status), result.message);
        continue;
      }
      // Someone of the crowd turning back from the wearer, or leaving after
      // standing blocked by it: not through the wearer.
      if ((intent == LegIntent::kTurnBack || w.blocked_s > 0.0) && layered_ && SetsOffIntoTheWearer(w, result.path)) {
        LogDebug("walker {} at ({:.1f}, {:.1f}): the way to {} ({:.1f}, {:.1f}) goes through the wearer", w.priority,
                 w.position.x(), w.position.y(), target.kind, target.point.x(), target.point.y());
        continue;
      }
      w.follower = PathFollower(result.path, LimitsFor(w), 0.0);
      w.path_start_layer = result.layers.empty() ? w.layer : result.layers.front();
      w.layer_changes.clear();
      double along = 0.0;  // the path's arc length at point i - 1, where a portal ends a layer's stretch
      for (size_t i = 1; i < result.layers.size(); ++i) {
        if (result.layers[i] != result.layers[i - 1]) w.layer_changes.emplace_back(along, result.layers[i]);
        along += (result.path[i] - result.path[i - 1]).norm();
      }
      w.lateral_offset = 0.0;  // the new path starts where the walker stands
      w.passing = nullptr;
      w.walking = true;
      w.turning_back = false;
      w.blocked_s = 0.0;
      w.consecutive_failures = 0;
      w.leg = Leg{now, 0.0, 0.0, target.point, target.kind, result.length_m, target.layer};
      w.meaning = target.meaning;
      return true;
    }
    ++w.consecutive_failures;
    w.walking = false;
    w.pause_left = 2.0;  // stand still a moment, then try again
    return false;
  }

  // The next destination: ahead (within the cone around where the walker
  // looks) with the intent's ahead probability, else outside it; a turn-back
  // goes behind the heading. A destination with meaning with the POI
  // probability, else a random walkable point; when the wanted side has
  // neither, any destination.
  Destination ChooseDestination(Walker& w, LegIntent intent) {
    const IntentOptions& o = options_.intent;
    const WalkableMap& here = map_.layer(w.layer);
    int component = here.Component(w.position);
    if (component < 0 && layered_)  // between two checked points on a staircase (PlanFromHere)
      if (const auto near = here.Nearest(w.position, 0.3)) component = here.Component(*near);
    const int region = map_.Region(w.layer, component);
    const bool turn_back = intent == LegIntent::kTurnBack;
    const bool want_ahead = !turn_back && w.rng.Bernoulli(o.ahead_probability);
    const double half_angle = DegToRad(o.ahead_half_angle_deg);
    const double eye_height = here.GroundHeight(w.position) + w.profile.eye_height_m;
    // In view: inside the cone and visible (a ray from the eyes to 1 m above
    // the destination's ground is not blocked), so that the way there starts
    // straight ahead.
    const auto in_view = [&](const Eigen::Vector2d& p, int layer) {
      return DestinationInView(world_, map_.layer(layer), w.position, w.look_yaw, eye_height, half_angle, p);
    };
    const auto on_wanted_side = [&](const Eigen::Vector2d& p, int layer) {
      if (turn_back) {
        const Eigen::Vector2d d = p - w.position;
        return std::abs(WrapAngle(std::atan2(d.x(), d.y()) - w.body_yaw)) > 0.5 * M_PI;
      }
      return in_view(p, layer) == want_ahead;
    };
    const auto reachable = [&](const Destination& d) {
      return map_.Region(d.layer, map_.layer(d.layer).Component(d.point)) == region &&
             (d.point - w.position).norm() >= options_.min_leg_m;
    };
    const auto pick_weighted = [&](bool side_matters) -> std::optional<Destination> {
      double total = 0.0;
      for (const Destination& d : destinations_)
        if (reachable(d) && (!side_matters || on_wanted_side(d.point, d.layer))) total += d.meaning.weight;
      if (total <= 0.0) return std::nullopt;
      double pick = w.rng.Uniform() * total;
      const Destination* last = nullptr;
      for (const Destination& d : destinations_)
        if (reachable(d) && (!side_matters || on_wanted_side(d.point, d.layer))) {
          last = &d;
          pick -= d.meaning.weight;
          if (pick <= 0.0) return d;
        }
      if (last == nullptr) return std::nullopt;  // rounding left nothing to pick
      return *last;
    };
    const auto pick_random = [&](bool side_matters) -> std::optional<Destination> {
      for (int attempt = 0; attempt < 48; ++attempt) {
        const auto sample = map_.SampleRegion(w.rng, region);
        if (!sample) break;
        const double distance = (sample->point - w.position).norm();
        if (distance < options_.min_leg_m || distance > options_.max_random_leg_m) continue;
        if (!side_matters || on_wanted_side(sample->point, sample->layer))
          return Destination{sample->point, "random", PassingMeaning(), sample->layer};
      }
      return std::nullopt;
    };
    const bool poi_first = w.rng.Bernoulli(o.poi_probability);
    for (const bool side_matters : {true, false}) {
      auto first = poi_first ? pick_weighted(side_matters) : pick_random(side_matters);
      if (first) return *first;
      auto second = poi_first ? pick_random(side_matters) : pick_weighted(side_matters);
      if (second) return *second;
    }
    return {w.position + Eigen::Vector2d(options_.min_leg_m, 0), "random", PassingMeaning(),
            w.layer};  // planning will say why not
  }

  // Speed cap for `w` from the others: nobody closer than personal space
  // ahead in its lane (head on, the lower priority yields), and Weidmann's
  // speed-density relation for the local crowd.
  double YieldCap(const Walker& w, const std::vector<const Walker*>& everyone) const {
    double cap = std::numeric_limits<double>::infinity();
    // Ahead along the path where one is walked, not along the heading, which
    // lags while standing: a walker that turned back from someone at the
    // foot of a flight, or in a narrow corridor, would otherwise yield for
    // good to the one now behind it.
    const Eigen::Vector2d t = w.walking && w.follower.tangent().norm() > 1e-9 ? w.follower.tangent() : w.heading_vector;
    int near = 0;
    for (const Walker* other : everyone) {
      if (other == &w || !SameFloor(w, *other)) continue;
      const Eigen::Vector2d d = other->position - w.position;
      const double distance = d.norm();
      if (distance <= options_.density_radius_m) ++near;
      if (distance > 2.5 || distance < 1e-9) continue;
      const double ahead = d.dot(t);
      const double lateral = std::abs(t.x() * d.y() - t.y() * d.x());
      if (ahead <= 0.0 || lateral > 0.7) continue;
      const Eigen::Vector2d to = other->heading_vector;
      const bool head_on = other->walking && (-d).dot(to) > 0.0 && std::abs(to.x() * d.y() - to.y() * d.x()) < 0.7;
      if (head_on && w.priority < other->priority) continue;
      cap = std::min(cap, std::max(0.0, distance - options_.personal_space_m) * w.profile.preferred_speed_mps);
    }
    if (near > 0) {
      const double density = near / (M_PI * options_.density_radius_m * options_.density_radius_m);
      const double free = 1.0 - std::exp(-options_.weidmann_gamma * (1.0 / density - 1.0 / options_.jam_density));
      cap = std::min(cap, std::max(0.0, free) * w.profile.preferred_speed_mps);
    }
    return cap;
  }

  // The speed from which `w` can still brake, within the deceleration bound,
  // before it comes within kContactM (plus a margin for the other's own
  // motion) of anyone the contact rule below would stop it for: so that the
  // rule's dead stop stays a last resort, not an acceleration of 20 m/s^2.
  double ContactBrakingCap(const Walker& w, const std::vector<const Walker*>& everyone) const {
    constexpr double kMarginM = 0.3;
    double cap = std::numeric_limits<double>::infinity();
    // The path's direction where the walker is, not the body's heading, which
    // lags while standing (a new leg may set off the other way).
    const Eigen::Vector2d t = w.follower.tangent();
    for (const Walker* other : everyone) {
      if (other == &w || (w.priority != 0 && other->priority != 0) || !SameFloor(w, *other)) continue;
      const Eigen::Vector2d d = other->position - w.position;
      const double distance = d.norm();
      if (distance > 4.0 || distance < 1e-9 || t.norm() < 1e-9) continue;
      // Only someone the walker would actually come within kContactM of on
      // its present heading: ahead, and less than kContactM to the side.
      const double ahead = d.dot(t), lateral = std::abs(t.x() * d.y() - t.y() * d.x());
      if (ahead <= 0.5 * distance || lateral >= kContactM) continue;
      // Someone walking the same way is followed (YieldCap), not braked for.
      if (other->walking && other->heading_vector.dot(t) > 0.0) continue;
      const double room = std::max(0.0, ahead - std::sqrt(kContactM * kContactM - lateral * lateral) - kMarginM);
      cap = std::min(cap, std::sqrt(2.0 * options_.speed.max_deceleration * room));
    }
    return cap;
  }

  // Where the walker wants to be across its path (docs/sim.md, "Passing"):
  // beside the one it is closing on, at the passing distance, on the side
  // the encounter decided, as far as the walkable map has room; on the path
  // when nobody is to be passed.
  double PassingTarget(Walker& w, const std::vector<const Walker*>& everyone) const {
    const double pass = options_.passing_distance_m;
    if (pass <= 0.0 || options_.passing_max_offset_m <= 0.0) return 0.0;
    const Eigen::Vector2d on_path = w.follower.position(), t = w.follower.tangent();
    const Eigen::Vector2d right = GroundRightOf(t);
    const auto relative = [&](const Walker& other) {
      const Eigen::Vector2d d = other.position - on_path;
      return Eigen::Vector2d(d.dot(t), d.dot(right));  // (ahead, to the right)
    };
    const auto closing = [&](const Walker& other) {
      const double along = other.walking ? other.follower.speed() * other.heading_vector.dot(t) : 0.0;
      return w.follower.speed() - along > 0.1;
    };
    // Keep to the one being passed until it is behind; else the nearest one
    // ahead that the walker is closing on and would pass too close to.
    if (w.passing != nullptr) {
      const Eigen::Vector2d r = relative(*w.passing);
      if (r.x() < -0.8 || std::abs(r.y() - w.lateral_offset) > pass + 1.0 || r.x() > options_.passing_lookahead_m)
        w.passing = nullptr;
    }
    if (w.passing == nullptr) {
      // A pass starts only on a straight stretch: round a bend the offset
      // point would swing wide of the path (and round inside corners). One
      // under way goes on until the other is behind.
      if (w.follower.DistanceToTurn(options_.gaze.turn_curvature, 2.0)) return 0.0;
      double nearest = options_.passing_lookahead_m;
      for (const Walker* other : everyone) {
        if (other == &w || !SameFloor(w, *other)) continue;
        const Eigen::Vector2d r = relative(*other);
        if (r.x() <= 0.0 || r.x() >= nearest || std::abs(r.y() - w.lateral_offset) >= pass || !closing(*other))
          continue;
        nearest = r.x();
        w.passing = other;
      }
      if (w.passing == nullptr) return 0.0;
      // The side: past someone standing, the nearer one; past someone
      // walking, by the keep-right preference (overtakes on the left).
      const Eigen::Vector2d r = relative(*w.passing);
      const bool head_on = w.passing->walking && w.passing->heading_vector.dot(t) < 0.0;
      if (!w.passing->walking)
        w.passing_right = r.y() < w.lateral_offset;
      else if (head_on && w.passing->passing == &w)
        w.passing_right = w.passing->passing_right;  // the other has chosen: both keep to their own same side
      else
        w.passing_right = w.rng.Bernoulli(options_.passing_right_probability) == head_on;
    }
    const double beside = relative(*w.passing).y();
    const auto room_for = [&](double offset) {
      // Free where the walker would stand, and 1 m further along.
      return planner_.IsFree(on_path + offset * right, w.layer) &&
             planner_.IsFree(w.follower.PointAhead(1.0) + offset * right, w.LayerAtArc(w.follower.arc_length() + 1.0));
    };
    for (const bool right_side : {w.passing_right, !w.passing_right}) {
      const double wanted = std::clamp(beside + (right_side ? pass : -pass), -options_.passing_max_offset_m,
                                       options_.passing_max_offset_m);
      // As far towards the wanted offset as there is room, in 0.1 m steps.
      double offset = wanted;
      while (std::abs(offset) > 0.05 && !room_for(offset)) offset -= std::copysign(0.1, offset);
      if (std::abs(offset - beside) >= kContactM + 0.1 && room_for(offset)) {
        w.passing_right = right_side;
        return offset;
      }
    }
    return 0.0;  // no room on either side: yielding and braking deal with it
  }

  // How fast `w` steps across its path this step (m/s, + to the right):
  // towards its passing target at the lateral speed, no faster than 0.6 of
  // its walking speed, and only while it walks.
  double LateralRate(Walker& w, double dt, const std::vector<const Walker*>& everyone) const {
    if (w.follower.speed() <= 0.1) return 0.0;
    const double fastest = std::min(options_.passing_lateral_speed_mps, 0.6 * w.follower.speed());
    return std::clamp((PassingTarget(w, everyone) - w.lateral_offset) / dt, -fastest, fastest);
  }

  // Places `w` at its offset from the path point the follower reached, no
  // further from where it stood (`before`) than its preferred speed allows
  // (where the path turns, the offset point swings round faster than the
  // path point), and where a person can stand (as the planner judges it): an
  // offset without room shrinks towards the path. Held back along the path
  // by that bound, the follower falls back with it, so that the walker never
  // trails its own path point; with nowhere free within reach, it waits
  // where it stood (the path point, when within reach, is the planner's).
  void PlaceAtOffset(Walker& w, const Eigen::Vector2d& before, double along_before, double dt) const {
    const double reach = w.profile.preferred_speed_mps * dt;
    const Eigen::Vector2d on_path = w.follower.position();
    if (w.lateral_offset == 0.0 && (on_path - before).norm() <= reach + 1e-9) {
      w.position = on_path;  // on the path: the planner checked it
      return;
    }
    const Eigen::Vector2d right = GroundRightOf(w.follower.tangent());
    const auto within_reach = [&](const Eigen::Vector2d& target) -> Eigen::Vector2d {
      const Eigen::Vector2d step = target - before;
      return step.norm() > reach ? Eigen::Vector2d(before + step * (reach / step.norm())) : target;
    };
    std::optional<Eigen::Vector2d> placed;
    for (double offset = w.lateral_offset;;
         offset = std::abs(offset) <= 0.05 ? 0.0 : offset - std::copysign(0.05, offset)) {
      const Eigen::Vector2d p = within_reach(on_path + offset * right);
      if (planner_.IsFree(p, w.LayerAtArc(w.follower.arc_length()))) {
        placed = p;
        break;
      }
      if (offset == 0.0) break;
    }
    if (!placed && (on_path - before).norm() <= reach + 1e-9) placed = on_path;
    // Wedged at the edge of the free space: within reach, every point
    // towards the target falls in nearly one direction, and that direction
    // leaves the free space, though the walker stands free. It then takes
    // the free point within reach nearest its path point, when that is
    // nearer than it stands, and works its way back round the edge; standing
    // there, its path point never moves and it would stand for good (a
    // crowd member beside a stair head stood 250 s so).
    if (!placed) {
      const int layer = w.LayerAtArc(w.follower.arc_length());
      double nearest = (on_path - before).norm() - 1e-6;
      for (int k = 0; k < 16; ++k) {
        const double angle = M_PI * k / 8.0;
        const Eigen::Vector2d p = before + reach * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        if ((on_path - p).norm() < nearest && planner_.IsFree(p, layer)) {
          nearest = (on_path - p).norm();
          placed = p;
        }
      }
    }
    if (!placed) {
      w.follower.StopAt(along_before);
      w.position = before;
    } else {
      w.position = *placed;
      const double behind = -(w.position - on_path).dot(w.follower.tangent());
      if (behind > 1e-9) w.follower.FallBack(behind);
    }
    w.lateral_offset = (w.position - w.follower.position()).dot(GroundRightOf(w.follower.tangent()));
  }

  // Advances one walker by dt; returns false when it has given up.
  bool Advance(Walker& w, double dt, double now, double cap, const std::vector<const Walker*>& everyone,
               int& failures) {
    if (!w.walking) {
      w.pause_left -= dt;
      if (w.pause_left <= 0.0) {
        if (w.leg_ready) {
          w.walking = true;
          w.leg_ready = false;
          w.leg.depart_s = now;
        } else {
          StartLeg(w, now, failures);
          if (w.consecutive_failures > options_.max_failed_legs) return false;
        }
      }
      return true;
    }
    // A turn-back: a deliberate event (Poisson), braking to a stop first.
    if (!w.turning_back && w.rng.Bernoulli(options_.intent.turn_back_rate_per_min / 60.0 * dt)) w.turning_back = true;
    const Eigen::Vector2d before = w.position;
    const double along_before = w.follower.arc_length(), offset_before = w.lateral_offset;
    const double braking_cap = ContactBrakingCap(w, everyone);
    cap = std::min(cap, braking_cap);
    // Stepping aside takes its share of the walking speed.
    const double lateral_rate = LateralRate(w, dt, everyone);
    const double preferred = w.profile.preferred_speed_mps;
    cap = std::min(cap, std::sqrt(std::max(0.0, preferred * preferred - lateral_rate * lateral_rate)));
    w.follower.Step(dt, w.turning_back ? 0.0 : cap);
    w.lateral_offset += lateral_rate * dt;
    PlaceAtOffset(w, before, along_before, dt);
    // The wearer's body and another's never overlap (the camera never enters
    // a person): a step towards the other that would bring the two nearer
    // than kContactM (centre to centre) is not taken; the walker stops dead.
    // Among the crowd, yielding alone keeps people apart, so that three in a
    // corridor cannot lock each other in place.
    // Stopped short of someone in the way counts as contact (below).
    bool contact = braking_cap < 0.05;
    for (const Walker* other : everyone) {
      // The crowd may brush past each other; people on another floor are not in the way.
      if (other == &w || (w.priority != 0 && other->priority != 0) || !SameFloor(w, *other)) continue;
      // Only a step towards the other (within 60 degrees) is refused, so
      // that someone who stands close can still be walked away from; and,
      // whatever its direction (a step aside while passing), one that brings
      // the two bodies into each other (kBodiesM).
      const Eigen::Vector2d step = w.position - before, to_other = other->position - before;
      const double after = (w.position - other->position).norm();
      const bool towards = step.dot(to_other) > 0.5 * step.norm() * to_other.norm();
      if (after < kContactM && (towards || (after < kBodiesM && after < to_other.norm()))) {
        w.follower.StopAt(along_before);
        w.lateral_offset = offset_before;
        w.position = before;
        contact = true;
        break;
      }
    }
    SettleLayer(w);
    if (w.follower.speed() > 0.05) {
      w.heading_vector = w.follower.tangent();
      const double target = std::atan2(w.heading_vector.x(), w.heading_vector.y());
      w.body_yaw = WrapAngle(w.body_yaw + WrapAngle(target - w.body_yaw) * std::min(1.0, dt / 0.3));
    }
    // Blocked: held back by someone and (nearly) stopped, so that giving up
    // the leg stays within the deceleration bound.
    w.blocked_s =
        (cap < 0.05 || contact) && w.follower.speed() <= options_.speed.max_deceleration * dt ? w.blocked_s + dt : 0.0;
    // A turn-back, once stopped; or face to face with someone who does not
    // give way either: turn back.
    if ((w.turning_back && w.follower.speed() <= 1e-9) || (contact && w.blocked_s > kContactGiveUpS)) {
      w.leg.arrive_s = w.leg.leave_s = now;
      w.leg.length_m = w.follower.arc_length();
      legs_done_.push_back({&w, w.leg});
      return StartLeg(w, now, failures, LegIntent::kTurnBack) || w.consecutive_failures <= options_.max_failed_legs;
    }
    // Someone stands at the goal: arrived, as near as one gets.
    const bool arrived = w.follower.done() || (w.blocked_s > 1.0 && w.follower.remaining() < 2.5);
    if (arrived || w.blocked_s > 4.0) {
      // Arrived, or blocked too long (someone standing in the way): a new
      // destination after a stay drawn from the destination's dwell.
      w.walking = false;
      w.leg.arrive_s = now;
      const scenes::DestinationMeaning& m = w.meaning;
      if (w.blocked_s > 4.0)
        w.pause_left = 0.5;
      else if (w.rng.Bernoulli(m.stop_probability))
        w.pause_left =
            std::clamp(m.dwell_median_s * std::exp(m.dwell_log_sd * w.rng.Normal()), 0.5, options_.dwell_max_s);
      else
        w.pause_left = 0.3;
      w.standing_pitch =
          DegToRad(w.rng.Normal(options_.gaze.standing_pitch_mean_deg, options_.gaze.standing_pitch_stddev_deg));
      w.leg.leave_s = now + w.pause_left;
      legs_done_.push_back({&w, w.leg});
      // The next destination is chosen on arrival, from where the walker
      // looks then; the head turns to it before leaving (kOrientS).
      if (w.blocked_s <= 4.0) {
        const double pause = w.pause_left;
        if (StartLeg(w, now + pause, failures)) {
          w.walking = false;
          w.leg_ready = true;
          w.pause_left = pause;
        } else {
          w.pause_left = std::max(pause, w.pause_left);
        }
      }
    }
    return true;
  }

  // What the wearer's eyes seek (docs/sim.md, "The head"): the pitch down to
  // the fixation point, and a person or destination worth a glance.
  GazeSituation Situation(const Walker& w, const std::vector<const Walker*>& everyone, bool indoor) const {
    const GazeOptions& g = options_.gaze;
    GazeSituation s;
    s.body_yaw = w.body_yaw;
    s.paused = !w.walking;
    s.speed = w.walking ? w.follower.speed() : 0.0;
    s.target_yaw = w.body_yaw;
    const bool orienting = !w.walking && w.leg_ready && w.pause_left < kOrientS;
    if (!w.walking && !orienting) {
      s.fixation_pitch = w.standing_pitch;
      return s;
    }
    s.paused = false;  // walking, or turning to the next leg before setting off
    const double lookahead = std::max(g.min_lookahead_m, g.anticipation_s * w.follower.speed());
    // Where the walker goes: its path, at the offset it keeps while passing.
    const Eigen::Vector2d ahead =
        w.follower.PointAhead(lookahead) + w.lateral_offset * GroundRightOf(w.follower.tangent()) - w.position;
    if (ahead.norm() > 0.3) s.target_yaw = std::atan2(ahead.x(), ahead.y());
    // The fixation distance along the path: far in open space, the next
    // bend or the goal when nearer, two steps ahead at kerbs and in clutter.
    double distance = indoor ? g.open_fixation_indoor_m : g.open_fixation_outdoor_m;
    if (const auto turn = w.follower.DistanceToTurn(g.turn_curvature, g.fixation_horizon_m))
      distance = std::min(distance, std::max(g.near_fixation_m, *turn));
    distance = std::min(distance, std::max(g.near_fixation_m, w.follower.remaining()));
    const double ground_here = map_.layer(w.layer).GroundHeight(w.position);
    const double probe_limit_m = std::min(distance, 4.0);
    for (int step_index = 1; 0.5 * step_index <= probe_limit_m; ++step_index) {
      const double along = 0.5 * step_index;  // every half metre, as exact as the old sum
      const Eigen::Vector2d p = w.follower.PointAhead(along);
      const WalkableMap& there = map_.layer(w.LayerAtArc(w.follower.arc_length() + along));
      const double step = std::abs(there.GroundHeight(p) - ground_here);
      if ((std::isfinite(step) && step > g.kerb_height_m) || there.Clearance(p) < g.clutter_clearance_m) {
        distance = std::min(distance, std::max(g.near_fixation_m, along));
        break;
      }
    }
    s.fixation_pitch = std::atan2(w.profile.eye_height_m, distance);
    // Someone ahead, nearer than the fixation: the eyes go to them. Glances
    // go to the nearest person within 8 m, else the nearest destination
    // within 12 m other than the goal.
    double nearest_person = 8.0;
    for (const Walker* other : everyone) {
      if (other == &w || !SameFloor(w, *other)) continue;
      const Eigen::Vector2d d = other->position - w.position;
      const double r = d.norm();
      if (r < 1e-6) continue;
      const double bearing = std::atan2(d.x(), d.y());
      if (r < distance && std::abs(WrapAngle(bearing - s.target_yaw)) < DegToRad(20.0)) {
        distance = r;
        s.fixation_pitch = std::atan2(w.profile.eye_height_m - g.person_fixation_height_m, r);
      }
      if (r < nearest_person) {
        nearest_person = r;
        s.glance_target_yaw = bearing;
      }
    }
    if (!s.glance_target_yaw) {
      double nearest = 12.0;
      for (const Destination& d : destinations_) {
        if (d.layer != w.layer) continue;
        const Eigen::Vector2d v = d.point - w.position;
        const double r = v.norm();
        if (r < nearest && r > 1.0 && (d.point - w.leg.destination).norm() > 0.5) {
          nearest = r;
          s.glance_target_yaw = std::atan2(v.x(), v.y());
        }
      }
    }
    return s;
  }

  const WalkableMap& map() const { return map_; }
  const CollisionWorld& world() const { return world_; }
  std::vector<std::pair<const Walker*, Leg>> legs_done_;

 private:
  const CollisionWorld& world_;
  const WalkableMap& map_;
  const EpisodeOptions& options_;
  Planner planner_;
  bool layered_ = false;
  const std::vector<const Walker*>* everyone_ = nullptr;  // for turn-backs (SetsOffIntoSomeone)
  std::vector<Destination> destinations_;
};

}  // namespace

void IntentOptions::Check() const {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(ahead_probability, 0.0, 1.0) || bad(poi_probability, 0.0, 1.0))
    throw InputError("episode options", "the ahead and POI probabilities must lie in [0, 1]");
  if (bad(ahead_half_angle_deg, 1.0, 179.0))
    throw InputError("episode options", "the ahead half-angle must lie in [1, 179] degrees");
  if (bad(turn_back_rate_per_min, 0.0, 60.0))
    throw InputError("episode options", "the turn-back rate must lie in [0, 60] per minute");
}

void EpisodeOptions::Check() const {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(duration_s, 1.0 / 30.0, 24 * 3600.0))
    throw InputError("episode options", fmt::format("duration {} s must be positive and at most a day", duration_s));
  if (bad(rate_hz, 1.0 / kMaxTimeStepS, 1000.0))
    throw InputError("episode options", fmt::format("rate {} Hz must lie in [{}, 1000]: a step of at most {} s",
                                                    rate_hz, 1.0 / kMaxTimeStepS, kMaxTimeStepS));
  if (crowd < 0 || crowd > 500)
    throw InputError("episode options", fmt::format("crowd of {} must lie in [0, 500]", crowd));
  if (bad(speed_min, 0.2, 3.0) || bad(speed_max, speed_min, 3.0) || bad(indoor_speed_mean, speed_min, speed_max) ||
      bad(outdoor_speed_mean, speed_min, speed_max) || bad(indoor_speed_stddev, 0.0, 1.0) ||
      bad(outdoor_speed_stddev, 0.0, 1.0))
    throw InputError("episode options",
                     "speeds: 0.2 <= speed_min <= means <= speed_max <= 3 m/s, standard deviations in [0, 1] m/s");
  if (bad(weidmann_gamma, 0.1, 10.0) || bad(jam_density, 1.0, 10.0) || bad(density_radius_m, 0.5, 10.0))
    throw InputError("episode options",
                     "crowd speed: gamma in [0.1, 10] 1/m^2, jam density in [1, 10] /m^2, radius in [0.5, 10] m");
  if (bad(dwell_max_s, 1.0, 3600.0)) throw InputError("episode options", "the longest stay must lie in [1, 3600] s");
  intent.Check();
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
  if (bad(passing_distance_m, 0.0, 3.0) || bad(passing_lookahead_m, 0.5, 20.0) ||
      bad(passing_right_probability, 0.0, 1.0) || bad(passing_max_offset_m, 0.0, 5.0) ||
      bad(passing_lateral_speed_mps, 0.05, 3.0))
    throw InputError("episode options",
                     "passing: distance in [0, 3] m, look-ahead in [0.5, 20] m, right probability in [0, 1], "
                     "offset in [0, 5] m, lateral speed in [0.05, 3] m/s");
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
    w.profile.preferred_speed_mps =
        std::clamp(indoor ? w.rng.Normal(options.indoor_speed_mean, options.indoor_speed_stddev)
                          : w.rng.Normal(options.outdoor_speed_mean, options.outdoor_speed_stddev),
                   options.speed_min, options.speed_max);
    w.profile.height_m = w.rng.Uniform(height_min, height_max);
    w.profile.eye_height_m = w.profile.height_m - 0.11;  // eyes sit about 11 cm below the crown
    w.profile.appearance = static_cast<uint32_t>(w.rng.NextU64() & 0xFFFFu);
    w.body_yaw = w.rng.Uniform(-M_PI, M_PI);
    w.heading_vector = Eigen::Vector2d(std::sin(w.body_yaw), std::cos(w.body_yaw));
    w.look_yaw = w.body_yaw;
    return w;
  };
  // The wearer's eye height is drawn directly (its range is the design's).
  Walker wearer = make_walker(0, "wearer", options.eye_height_min + 0.11, options.eye_height_max + 0.11);
  // Everyone starts in the largest region (with one layer, the largest component).
  const int main_region = map.largest_region();
  const auto start = map.SampleRegion(wearer.rng, main_region);
  if (!start) throw InputError("scene has no walkable region large enough to start in");
  const auto place = [&](Walker& w, const MapPoint& p) {
    w.position = p.point;
    w.layer = w.path_start_layer = p.layer;
    w.ground_m = map.layer(p.layer).GroundHeight(p.point);
  };
  place(wearer, *start);
  std::vector<Walker> crowd;
  for (int i = 0; i < options.crowd; ++i) {
    Walker w = make_walker(static_cast<uint32_t>(i + 1), fmt::format("crowd/{}", i), options.crowd_height_min,
                           options.crowd_height_max);
    for (int attempt = 0; attempt < 32; ++attempt) {
      const auto p = map.SampleRegion(w.rng, main_region);
      if (p && ((p->point - wearer.position).norm() > 3.0 || p->layer != wearer.layer)) {
        place(w, *p);
        break;
      }
      if (p) place(w, *p);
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
  GazeModel gaze(options.gaze, MixSeed(options.seed, HashString("wearer/gaze")), wearer.body_yaw,
                 sim.Situation(wearer, {}, indoor).fixation_pitch);

  const double dt = 1.0 / options.rate_hz;
  const auto frames = static_cast<size_t>(std::floor(options.duration_s * options.rate_hz + 1e-9)) + 1;
  std::vector<const Walker*> everyone;
  for (const Walker& w : crowd) everyone.push_back(&w);
  everyone.push_back(&wearer);
  sim.SetEveryone(&everyone);
  for (size_t f = 0; f < frames; ++f) {
    const double now = static_cast<double>(f) * dt;
    if (f > 0) {
      // Everyone moves on the positions of the previous frame.
      std::vector<double> caps;
      for (const Walker* w : everyone) caps.push_back(sim.YieldCap(*w, everyone));
      for (size_t i = 0; i < crowd.size(); ++i) sim.Advance(crowd[i], dt, now, caps[i], everyone, failures);
      if (!sim.Advance(wearer, dt, now, caps.back(), everyone, failures)) {
        LogWarning("the wearer could not plan {} legs in a row; the episode ends at {:.1f} s",
                   options.max_failed_legs + 1, now);
        break;
      }
    }
    // The head, aiming where the wearer will be shortly and fixating what the situation asks for.
    const GazeSituation situation = sim.Situation(wearer, everyone, indoor);
    const HeadState head = gaze.Step(dt, situation);
    wearer.look_yaw = head.yaw;
    for (Walker& w : crowd) w.look_yaw = w.body_yaw;
    const bool paused = !wearer.walking;
    const double speed = situation.speed;
    const double ground = map.layer(wearer.layer).GroundHeight(wearer.position);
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
    episode.pitch_bin.push_back(static_cast<uint8_t>(PitchBinOf(head.pitch)));
    episode.world_from_eye.push_back(world_from_eye);
    episode.world_from_camera.push_back(world_from_eye * options.eye_from_camera);
    for (size_t i = 0; i < crowd.size(); ++i) {
      const Eigen::Vector2d p = crowd[i].position;
      episode.crowd[i].feet.emplace_back(p.x(), map.layer(crowd[i].layer).GroundHeight(p), p.y());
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
