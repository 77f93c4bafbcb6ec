#include "sim/planner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/LazyPRMstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "core/error.h"
#include "core/log.h"
#include "core/random.h"
#include "core/stopwatch.h"

namespace futureloc::sim {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

// OMPL's messages go to futureloc's log (debug level): statuses say what matters.
class OmplToLog : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char*, int) override {
    if (level >= ompl::msg::LOG_ERROR)
      LogDebug("OMPL error: {}", text);
    else
      LogDebug("OMPL: {}", text);
  }
};

Eigen::Vector2d Point(const ob::State* state) {
  const auto* v = state->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1]};
}

class MapValidityChecker : public ob::StateValidityChecker {
 public:
  MapValidityChecker(const ob::SpaceInformationPtr& si, const Planner& planner, const WalkableMap& map,
                     std::atomic<size_t>& checks)
      : ob::StateValidityChecker(si), planner_(planner), map_(map), checks_(checks) {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::APPROXIMATE;
  }
  bool isValid(const ob::State* state) const override {
    ++checks_;
    return planner_.IsFree(Point(state));
  }
  double clearance(const ob::State* state) const override {
    return map_.Clearance(Point(state)) - map_.options().radius_m;
  }

 private:
  const Planner& planner_;
  const WalkableMap& map_;
  std::atomic<size_t>& checks_;
};

// Checks motions every `resolution` metres with the validity checker.
class FineMotionValidator : public ob::MotionValidator {
 public:
  FineMotionValidator(const ob::SpaceInformationPtr& si, const Planner& planner, double resolution)
      : ob::MotionValidator(si), planner_(planner), resolution_(resolution) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = si_->isValid(b) && planner_.SegmentFree(Point(a), Point(b), resolution_);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector2d pa = Point(a), pb = Point(b);
    const double length = (pb - pa).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution_)));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      if (!planner_.IsFree(pa + t * (pb - pa))) {
        const double t_ok = static_cast<double>(k - 1) / steps;
        if (last_valid.first) si_->getStateSpace()->interpolate(a, b, t_ok, last_valid.first);
        last_valid.second = t_ok;
        invalid_++;
        return false;
      }
    }
    valid_++;
    return true;
  }

 private:
  const Planner& planner_;
  double resolution_;
};

// Samples walkable cells uniformly by area (jittered within the cell), with
// its own seed: narrow doorways get their share of samples, and a query
// repeats whatever ran before it.
class WalkableSampler : public ob::RealVectorStateSampler {
 public:
  WalkableSampler(const ob::StateSpace* space, const WalkableMap& map, uint32_t seed)
      : ob::RealVectorStateSampler(space), map_(map) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    auto* v = state->as<ob::RealVectorStateSpace::StateType>();
    const size_t n = map_.walkable_cell_count();
    const Eigen::Vector2d centre =
        map_.WalkableCellCenter(static_cast<size_t>(rng_.uniformInt(0, static_cast<int>(n) - 1)));
    const double half = 0.5 * map_.options().cell_m;
    v->values[0] = centre.x() + rng_.uniformReal(-half, half);
    v->values[1] = centre.y() + rng_.uniformReal(-half, half);
  }

 private:
  const WalkableMap& map_;
};

std::once_flag g_ompl_once;

}  // namespace

std::string_view PlannerName(PlannerKind kind) {
  switch (kind) {
    case PlannerKind::kRrtConnect:
      return "rrtconnect";
    case PlannerKind::kRrtStar:
      return "rrtstar";
    case PlannerKind::kPrmStar:
      return "prmstar";
    case PlannerKind::kLazyPrmStar:
      return "lazyprmstar";
  }
  return "unknown";
}

std::optional<PlannerKind> ParsePlanner(std::string_view name) {
  for (PlannerKind kind : {PlannerKind::kRrtConnect, PlannerKind::kRrtStar, PlannerKind::kPrmStar, PlannerKind::kLazyPrmStar})
    if (PlannerName(kind) == name) return kind;
  return std::nullopt;
}

std::string_view PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kInvalidStart:
      return "invalid start";
    case PlanStatus::kInvalidGoal:
      return "invalid goal";
    case PlanStatus::kUnreachable:
      return "unreachable";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kApproximate:
      return "approximate solution only";
    case PlanStatus::kVerificationFailed:
      return "failed the Bullet re-check";
  }
  return "unknown";
}

void PlanOptions::Check() const {
  if (max_iterations < 1 || max_iterations > 10'000'000)
    throw InputError("plan options", fmt::format("max_iterations {} must lie in [1, 1e7]", max_iterations));
  if (optimize_iterations < 0 || optimize_iterations > 10'000'000)
    throw InputError("plan options", "optimize_iterations must lie in [0, 1e7]");
  if (!std::isfinite(time_limit_s) || time_limit_s <= 0.0 || time_limit_s > 3600.0)
    throw InputError("plan options", fmt::format("time limit {} s must lie in (0, 3600]", time_limit_s));
  if (!std::isfinite(check_resolution_m) || check_resolution_m < 0.005 || check_resolution_m > 1.0)
    throw InputError("plan options", fmt::format("check resolution {} m must lie in [0.005, 1]", check_resolution_m));
  if (!std::isfinite(range_m) || range_m <= 0.0 || range_m > 100.0)
    throw InputError("plan options", fmt::format("range {} m must lie in (0, 100]", range_m));
}

void InitializeOmpl(uint64_t seed) {
  std::call_once(g_ompl_once, [seed] {
    static OmplToLog handler;
    ompl::msg::useOutputHandler(&handler);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // Before any RNG exists, or OMPL ignores it (docs/reliability.md). Every
    // sampler futureloc uses is seeded per query anyway (SeededSampler).
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(MixSeed(seed, 0x6F6D706C) & 0xFFFFFFFFu) | 1u);
  });
}

double PathLength(const std::vector<Eigen::Vector2d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

Planner::Planner(const WalkableMap& map, const CollisionWorld& world) : map_(map), world_(world) {
  InitializeOmpl();
  for (int k = 1; k < map.layer_count(); ++k) upper_layers_.push_back(std::make_unique<Planner>(map.layer(k), world));
}

Planner::~Planner() = default;

const Planner& Planner::ForLayer(int k) const {
  if (k == 0) return *this;
  if (k < 0 || k > static_cast<int>(upper_layers_.size()))
    throw std::out_of_range(fmt::format("planner layer {} of {}", k, 1 + upper_layers_.size()));
  return *upper_layers_[static_cast<size_t>(k - 1)];
}

PlanResult Planner::Plan(const MapPoint& start, const MapPoint& goal, const PlanOptions& options) const {
  const auto on_one_layer = [&](const MapPoint& from, const MapPoint& to, const PlanOptions& o) {
    PlanResult r = ForLayer(from.layer).Plan(from.point, to.point, o);
    r.layers.assign(r.path.size(), from.layer);
    return r;
  };
  const int layers = map_.layer_count();
  const auto bad_layer = [&](const MapPoint& p) { return p.layer < 0 || p.layer >= layers; };
  if (bad_layer(start) || bad_layer(goal)) {
    PlanResult r;
    r.status = bad_layer(start) ? PlanStatus::kInvalidStart : PlanStatus::kInvalidGoal;
    r.message =
        fmt::format("layer {} does not exist: the map has {}", bad_layer(start) ? start.layer : goal.layer, layers);
    return r;
  }
  const int start_component = map_.layer(start.layer).Component(start.point);
  const int goal_component = map_.layer(goal.layer).Component(goal.point);
  if (start.layer == goal.layer && (start_component == goal_component || layers == 1 || start_component < 0 ||
                                    goal_component < 0 || map_.Region(start) != map_.Region(goal)))
    return on_one_layer(start, goal, options);  // solved, or the single layer's reason why not
  if (start_component < 0 || goal_component < 0 || map_.Region(start) != map_.Region(goal)) {
    // Not walkable, or unreachable: the layer's own checks say which.
    if (start_component < 0 || !IsFree(start.point, start.layer)) return on_one_layer(start, start, options);
    PlanResult r;
    if (goal_component < 0 || !IsFree(goal.point, goal.layer)) {
      r.status = PlanStatus::kInvalidGoal;
      r.message = fmt::format("goal ({:.2f}, {:.2f}) on layer {} is not where a person can stand", goal.point.x(),
                              goal.point.y(), goal.layer);
      return r;
    }
    r.status = PlanStatus::kUnreachable;
    r.message = fmt::format("goal ({:.2f}, {:.2f}) on layer {} lies in another walkable region than the start",
                            goal.point.x(), goal.point.y(), goal.layer);
    return r;
  }
  // Dijkstra over portal crossings: a state is standing at a portal, having
  // crossed into one of its sides; the start and the goal are states of their own.
  const std::vector<LayerPortal>& portals = map_.portals();
  struct Side {
    int layer, component;
  };
  const auto side = [&](size_t portal, int s) {
    const LayerPortal& p = portals[portal];
    return s == 0 ? Side{p.layer_a, p.component_a} : Side{p.layer_b, p.component_b};
  };
  const size_t states = 2 * portals.size() + 1;  // 2p + s: at portal p, now on side s; the last: the goal
  const size_t goal_state = states - 1;
  std::vector<double> cost(states, std::numeric_limits<double>::infinity());
  std::vector<long> previous(states, -2);  // -1: from the start
  std::vector<uint8_t> done(states, 0);
  const auto relax = [&](const Side& here, const Eigen::Vector2d& from, double base, long from_state) {
    for (size_t p = 0; p < portals.size(); ++p)
      for (int s = 0; s < 2; ++s) {
        const Side entry = side(p, s);
        if (entry.layer != here.layer || entry.component != here.component) continue;
        const size_t state = 2 * p + static_cast<size_t>(1 - s);  // crossed from side s into the other
        const double c = base + (portals[p].point - from).norm();
        if (c < cost[state]) {
          cost[state] = c;
          previous[state] = from_state;
        }
      }
    if (here.layer == goal.layer && here.component == goal_component) {
      const double c = base + (goal.point - from).norm();
      if (c < cost[goal_state]) {
        cost[goal_state] = c;
        previous[goal_state] = from_state;
      }
    }
  };
  relax({start.layer, start_component}, start.point, 0.0, -1);
  for (;;) {
    size_t best = states;
    for (size_t k = 0; k < states; ++k)
      if (!done[k] && std::isfinite(cost[k]) && (best == states || cost[k] < cost[best])) best = k;
    if (best == states || best == goal_state) break;
    done[best] = 1;
    relax(side(best / 2, static_cast<int>(best % 2)), portals[best / 2].point, cost[best], static_cast<long>(best));
  }
  if (!std::isfinite(cost[goal_state])) {
    PlanResult r;
    r.status = PlanStatus::kUnreachable;
    r.message = "no chain of portals joins the start's layer to the goal's";
    return r;
  }
  // The stretches, start to goal: each ends at a portal (or the goal) on the layer it was walked on.
  std::vector<size_t> chain;
  for (long k = previous[goal_state]; k >= 0; k = previous[static_cast<size_t>(k)])
    chain.push_back(static_cast<size_t>(k));
  std::reverse(chain.begin(), chain.end());
  std::vector<std::pair<MapPoint, MapPoint>> stretches;
  MapPoint from = start;
  for (const size_t state : chain) {
    const LayerPortal& portal = portals[state / 2];
    const Side into = side(state / 2, static_cast<int>(state % 2));
    const int out_of = into.layer == portal.layer_a ? portal.layer_b : portal.layer_a;
    stretches.push_back({from, MapPoint{portal.point, out_of}});
    from = MapPoint{portal.point, into.layer};
  }
  stretches.push_back({from, goal});
  PlanResult result;
  result.status = PlanStatus::kSolved;
  for (size_t k = 0; k < stretches.size(); ++k) {
    PlanOptions stretch_options = options;
    if (k > 0) stretch_options.seed = MixSeed(options.seed, k);
    const auto& [a, b] = stretches[k];
    PlanResult part = on_one_layer(a, b, stretch_options);
    result.seconds += part.seconds;
    result.validity_checks += part.validity_checks;
    if (!part.solved()) {
      part.message = fmt::format("stretch {} of {} (layer {}, to ({:.2f}, {:.2f})): {}", k + 1, stretches.size(),
                                 a.layer, b.point.x(), b.point.y(), part.message);
      part.seconds = result.seconds;
      part.validity_checks = result.validity_checks;
      return part;
    }
    // The portal's point ends one stretch and starts the next: kept once, as the way in.
    const size_t skip = result.path.empty() ? 0 : 1;
    result.path.insert(result.path.end(), part.path.begin() + static_cast<long>(skip), part.path.end());
    result.layers.insert(result.layers.end(), part.layers.begin() + static_cast<long>(skip), part.layers.end());
  }
  result.length_m = PathLength(result.path);
  return result;
}

bool Planner::IsFree(const Eigen::Vector2d& p) const {
  if (!map_.IsWalkable(p)) return false;
  // The map's margin over the radius lets a path checked every few
  // centimetres pass the final check (the bare radius) at any other spacing.
  const double radius = map_.options().radius_m + map_.options().margin_m;
  const double margin = map_.Clearance(p) - radius;
  if (margin >= 2.0 * map_.options().cell_m) return true;
  // Near the boundary the map is only as fine as its cells: ask Bullet.
  static std::mutex bullet_mutex;  // Bullet's dispatcher is not thread-safe; PRM* checks from two threads
  std::lock_guard<std::mutex> lock(bullet_mutex);
  return world_.CapsuleFree({p.x(), map_.GroundHeight(p), p.y()}, radius, map_.options().height_m,
                            map_.options().step_height_m);
}

bool Planner::SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double resolution) const {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution)));
  for (int k = 0; k <= steps; ++k)
    if (!IsFree(a + (static_cast<double>(k) / steps) * (b - a))) return false;
  return true;
}

bool Planner::VerifyWithBullet(const std::vector<Eigen::Vector2d>& path, double resolution, std::string* why) const {
  const WalkableMapOptions& o = map_.options();
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double length = (path[i + 1] - path[i]).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / resolution)));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p = path[i] + (static_cast<double>(k) / steps) * (path[i + 1] - path[i]);
      const double ground = map_.GroundHeight(p);
      if (std::isnan(ground) || !world_.CapsuleFree({p.x(), ground, p.y()}, o.radius_m, o.height_m, o.step_height_m)) {
        if (why)
          *why = fmt::format("the capsule at ({:.2f}, {:.2f}) {}", p.x(), p.y(),
                             std::isnan(ground) ? "has no ground under it" : "touches an obstacle");
        return false;
      }
    }
  }
  return true;
}

PlanResult Planner::Plan(const Eigen::Vector2d& start, const Eigen::Vector2d& goal, const PlanOptions& options) const {
  options.Check();
  const Stopwatch clock;
  PlanResult result;
  const auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.seconds = clock.Seconds();
    if (status != PlanStatus::kSolved) result.path.clear();
    return result;
  };
  if (!start.allFinite() || !goal.allFinite()) return finish(PlanStatus::kInvalidStart, "start or goal is not finite");
  if (!IsFree(start))
    return finish(PlanStatus::kInvalidStart,
                  fmt::format("start ({:.2f}, {:.2f}) is not where a person can stand (clearance {:.2f} m)", start.x(),
                              start.y(), map_.Clearance(start)));
  if (!IsFree(goal))
    return finish(PlanStatus::kInvalidGoal,
                  fmt::format("goal ({:.2f}, {:.2f}) is not where a person can stand (clearance {:.2f} m)", goal.x(),
                              goal.y(), map_.Clearance(goal)));
  if (map_.Component(start) != map_.Component(goal))
    return finish(
        PlanStatus::kUnreachable,
        fmt::format("goal ({:.2f}, {:.2f}) lies in another walkable region than the start", goal.x(), goal.y()));

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, map_.min_corner().x());
  bounds.setLow(1, map_.min_corner().y());
  bounds.setHigh(0, map_.max_corner().x());
  bounds.setHigh(1, map_.max_corner().y());
  space->setBounds(bounds);
  Rng rng = Rng::Derive(options.seed, "plan");
  const auto sampler_seed = static_cast<uint32_t>(rng.NextU64() & 0xFFFFFFFFu) | 1u;
  space->setStateSamplerAllocator([this, sampler_seed](const ob::StateSpace* s) {
    return std::make_shared<WalkableSampler>(s, map_, sampler_seed);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  std::atomic<size_t> checks{0};
  si->setStateValidityChecker(std::make_shared<MapValidityChecker>(si, *this, map_, checks));
  si->setMotionValidator(std::make_shared<FineMotionValidator>(si, *this, options.check_resolution_m));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> s(space), g(space);
  s[0] = start.x();
  s[1] = start.y();
  g[0] = goal.x();
  g[1] = goal.y();
  pdef->setStartAndGoalStates(s, g, 1e-6);
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  // PRM* stops when a solution satisfies the objective: any path does. (RRT*
  // improves for its own budget below.)
  if (options.planner == PlannerKind::kPrmStar || options.planner == PlannerKind::kLazyPrmStar)
    objective->setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  pdef->setOptimizationObjective(objective);

  ob::PlannerPtr planner;
  og::RRTstar* rrt_star = nullptr;
  switch (options.planner) {
    case PlannerKind::kRrtConnect: {
      auto p = std::make_shared<og::RRTConnect>(si);
      p->setRange(options.range_m);
      planner = p;
      break;
    }
    case PlannerKind::kRrtStar: {
      auto p = std::make_shared<og::RRTstar>(si);
      p->setRange(options.range_m);
      p->setGoalBias(0.05);
      rrt_star = p.get();
      planner = p;
      break;
    }
    case PlannerKind::kPrmStar:
      planner = std::make_shared<og::PRMstar>(si);
      break;
    case PlannerKind::kLazyPrmStar:
      // PRM* with lazy collision checking, asymptotically optimal like it, and
      // built in the calling thread: the repeatable PRM*.
      planner = std::make_shared<og::LazyPRMstar>(si);
      break;
  }
  planner->setProblemDefinition(pdef);
  planner->setup();
  // Termination: the iteration budget; for RRT*, a further budget after its
  // first solution (which it only hands to the problem definition at the
  // end, hence bestCost); the wall clock only as a safety net.
  std::atomic<int> iterations{0}, after_solution{0};
  const double time_limit = options.time_limit_s;
  const int max_iterations = options.max_iterations, optimize = options.optimize_iterations;
  ob::PlannerTerminationCondition ptc([&] {
    if (++iterations > max_iterations) return true;
    if (clock.Seconds() > time_limit) return true;
    if (rrt_star) return std::isfinite(rrt_star->bestCost().value()) && ++after_solution > optimize;
    return pdef->hasExactSolution();
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  result.validity_checks = checks;
  // Only EXACT_SOLUTION is a path: PlannerStatus converts to true for approximate ones too.
  if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
    return finish(PlanStatus::kApproximate,
                  fmt::format("no exact path within {} iterations ({:.2f} s); the best one ends {:.2f} m from the goal",
                              std::min(iterations.load(), max_iterations),
                              clock.Seconds(),
                              pdef->getSolutionDifference()));
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    return finish(PlanStatus::kTimeout,
                  fmt::format("no path after {} iterations ({:.2f} s): {}", iterations.load(),
                              clock.Seconds(),
                              status.asString()));
  auto* geometric = pdef->getSolutionPath()->as<og::PathGeometric>();
  std::vector<Eigen::Vector2d> path;
  for (const ob::State* state : geometric->getStates()) path.push_back(Point(state));
  if (path.empty() || (path.front() - start).norm() > 1e-6 || (path.back() - goal).norm() > 1e-3)
    return finish(PlanStatus::kApproximate, "the solution does not join the start and the goal");
  path.back() = goal;

  const double resolution = options.check_resolution_m;
  if (options.simplify && path.size() > 2) {
    // Shortcuts between random pairs of vertices, kept when the straight segment is free.
    const int attempts = 8 * static_cast<int>(path.size());
    for (int a = 0; a < attempts && path.size() > 2; ++a) {
      const size_t i = rng.UniformInt(static_cast<uint64_t>(path.size() - 2));
      const size_t j = i + 2 + rng.UniformInt(static_cast<uint64_t>(path.size() - i - 2));
      if (SegmentFree(path[i], path[j], resolution))
        path.erase(path.begin() + static_cast<long>(i) + 1, path.begin() + static_cast<long>(j));
    }
    // Then a pass from the start: jump to the farthest vertex in sight.
    std::vector<Eigen::Vector2d> reduced = {path.front()};
    size_t i = 0;
    while (i + 1 < path.size()) {
      size_t j = path.size() - 1;
      while (j > i + 1 && !SegmentFree(path[i], path[j], resolution)) --j;
      reduced.push_back(path[j]);
      i = j;
    }
    path = std::move(reduced);
  }
  if (options.smooth && path.size() > 2) {
    // Chaikin corner cutting, keeping only the cuts whose segments are free:
    // corners become curves a walker can follow at speed.
    for (int round = 0; round < 3; ++round) {
      std::vector<Eigen::Vector2d> cut = {path.front()};
      for (size_t k = 1; k + 1 < path.size(); ++k) {
        const Eigen::Vector2d before = 0.75 * path[k] + 0.25 * path[k - 1];
        const Eigen::Vector2d after = 0.75 * path[k] + 0.25 * path[k + 1];
        if (SegmentFree(cut.back(), before, resolution) && SegmentFree(before, after, resolution)) {
          cut.push_back(before);
          cut.push_back(after);
        } else {
          cut.push_back(path[k]);
        }
      }
      cut.push_back(path.back());
      // The last cut must join the goal freely; otherwise keep the previous round.
      if (!SegmentFree(cut[cut.size() - 2], cut.back(), resolution)) break;
      path = std::move(cut);
    }
  }
  std::string why;
  if (!VerifyWithBullet(path, resolution, &why)) return finish(PlanStatus::kVerificationFailed, why);
  result.path = std::move(path);
  result.length_m = PathLength(result.path);
  return finish(PlanStatus::kSolved, "");
}

}  // namespace futureloc::sim
