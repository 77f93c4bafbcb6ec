#include "sim/plausible_futures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <utility>

#include <fmt/format.h>

#include "core/error.h"
#include "core/geometry.h"
#include "core/random.h"
#include "sim/motion.h"

namespace futureloc::sim {
namespace {

constexpr double kSampleStepM = 0.05;  // half a map cell: segment checks see every cell they cross
constexpr double kFollowStepS = 0.1;   // the speed profile's step when walking a route
constexpr size_t kMaxPortalLinks = 16;  // portal links of one search node (a map has at most 16 layers)
// The eight neighbours of a coarse cell, bit k of its edge mask.
constexpr int kNeighbour[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};

// The polyline start, points...; its cumulative lengths.
struct Polyline {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> cumulative;
  Polyline(const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& rest) {
    points.push_back(start);
    points.insert(points.end(), rest.begin(), rest.end());
    cumulative.push_back(0.0);
    for (size_t i = 1; i < points.size(); ++i)
      cumulative.push_back(cumulative.back() + (points[i] - points[i - 1]).norm());
  }
  double length() const { return cumulative.back(); }
  Eigen::Vector2d At(double s) const {
    if (s <= 0.0) return points.front();
    if (!(s < length())) return points.back();  // also a NaN length or s
    const size_t i =
        std::min(points.size() - 1,
                 static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), s) - cumulative.begin()));
    const double span = cumulative[i] - cumulative[i - 1];
    const double t = span > 0.0 ? (s - cumulative[i - 1]) / span : 0.0;
    return points[i - 1] + t * (points[i] - points[i - 1]);
  }
  // The index of the point that ends the segment holding arc length s (a
  // segment is walked on the layer of its end, as the walkers' paths are).
  size_t SegmentEnd(double s) const {
    if (!(s > 0.0)) return 0;
    return std::min(points.size() - 1, static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), s) -
                                                           cumulative.begin()));
  }
};

// The longest stretch of the segment a -> b on which nobody can stand.
double LongestUnwalkableRun(const WalkableMap& map, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / kSampleStepM)));
  const double step = length / steps;
  double run = 0.0, longest = 0.0;
  for (int i = 0; i <= steps; ++i) {
    if (map.IsWalkable(a + (b - a) * (static_cast<double>(i) / steps))) {
      run = 0.0;
    } else {
      run += step;
      longest = std::max(longest, run);
    }
  }
  return longest;
}

// Whether `apart(at, on_a, on_b)` holds somewhere along the two routes, at
// equal path length `at` from their start: every 0.5 m along the shorter.
// A route that is not a number cannot be told apart from any.
template <typename Apart>
bool ApartSomewhere(const Polyline& route_a, const Polyline& route_b, const Apart& apart) {
  if (!std::isfinite(route_a.length()) || !std::isfinite(route_b.length())) return false;
  const double common = std::min(route_a.length(), route_b.length());
  const auto samples = static_cast<int>(std::ceil(common / 0.5));
  for (int i = 1; i <= std::max(1, samples); ++i) {
    const double at = std::min(0.5 * i, common);
    if (apart(at, route_a.At(at), route_b.At(at))) return true;
  }
  return false;
}

// The choice probabilities of ChooseDestination (sim/episode.cc) for one
// pool of destinations with meaning and random points holding `mass`: the
// meaning's weights share `poi_probability` of it, the random points the
// rest, one kind taking everything when the other is empty. False when the
// pool is empty (the episode's walker then looks on the other side).
bool SharePool(double mass, double poi_probability, const std::vector<size_t>& with_meaning,
               const std::vector<size_t>& random, const std::vector<Destination>& candidates,
               std::vector<double>& weight) {
  if (with_meaning.empty() && random.empty()) return false;
  const double meaning_mass = random.empty() ? mass : with_meaning.empty() ? 0.0 : mass * poi_probability;
  double total = 0.0;
  for (const size_t i : with_meaning) total += candidates[i].meaning.weight;
  if (total > 0.0)
    for (const size_t i : with_meaning) weight[i] += meaning_mass * candidates[i].meaning.weight / total;
  for (const size_t i : random) weight[i] += (mass - meaning_mass) / static_cast<double>(random.size());
  return true;
}

}  // namespace

void PlausibleFutureOptions::Check() const {
  if (count < 0 || count > 64) throw InputError(fmt::format("futures: count must be 0 to 64, not {}", count));
  if (!std::isfinite(min_separation_m) || min_separation_m < 0.1 || min_separation_m > 20.0)
    throw InputError(fmt::format("futures: min_separation_m must be 0.1 to 20 m, not {}", min_separation_m));
  if (random_destinations < 0 || random_destinations > 32)
    throw InputError(fmt::format("futures: random_destinations must be 0 to 32, not {}", random_destinations));
}

double DepartureDelay(const Episode& episode, double time_s) {
  for (const Leg& leg : episode.legs)
    if (leg.arrive_s <= time_s && time_s < leg.leave_s) return leg.leave_s - time_s;
  return 0.0;
}

std::optional<Eigen::Vector2d> HeadingFor(const Episode& episode, double time_s) {
  for (const Leg& leg : episode.legs)
    if (std::isnan(leg.arrive_s) || leg.arrive_s > time_s) return leg.destination;
  return std::nullopt;
}

WearerState WearerStateAt(const Episode& episode, size_t step, const WalkableMap* map) {
  WearerState state;
  state.position = {episode.feet[step].x(), episode.feet[step].z()};
  state.look_yaw = episode.gaze_yaw[step];
  state.speed_mps = episode.speed[step];
  state.body_yaw = episode.body_yaw[step];
  state.depart_in_s = DepartureDelay(episode, episode.times[step]);
  state.preferred_speed_mps = episode.wearer.preferred_speed_mps;
  state.eye_height_m = episode.wearer.eye_height_m;
  state.heading_for = HeadingFor(episode, episode.times[step]);
  for (const Leg& leg : episode.legs)
    if (std::isnan(leg.arrive_s) || leg.arrive_s > episode.times[step]) {
      state.heading_for_layer = leg.layer;
      // An episode written before legs recorded their layer (none: 0): the
      // layer of the feet on arrival.
      if (leg.layer == 0 && map != nullptr && map->layer_count() > 1 && std::isfinite(leg.arrive_s)) {
        const auto arrival = static_cast<size_t>(
            std::upper_bound(episode.times.begin(), episode.times.end(), leg.arrive_s) - episode.times.begin());
        if (arrival > 0) state.heading_for_layer = map->LayerAt(episode.feet[arrival - 1]);
      }
      break;
    }
  if (map != nullptr) state.layer = map->LayerAt(episode.feet[step]);
  return state;
}

bool DifferentRoutes(const WalkableMap& map, const Eigen::Vector2d& start, const std::vector<Eigen::Vector2d>& a,
                     const std::vector<Eigen::Vector2d>& b) {
  return ApartSomewhere(Polyline(start, a), Polyline(start, b),
                        [&](double, const Eigen::Vector2d& on_a, const Eigen::Vector2d& on_b) {
                          return LongestUnwalkableRun(map, on_a, on_b) > kObstacleRunM;
                        });
}

PlausibleFuturePlanner::PlausibleFuturePlanner(const CollisionWorld& world, const WalkableMap& map,
                                               std::vector<Destination> destinations, const EpisodeOptions& behaviour)
    : world_(world), map_(map), destinations_(std::move(destinations)), behaviour_(behaviour) {
  const Eigen::Vector2d none = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int l = 0; l < map.layer_count(); ++l) {
    const WalkableMap& on = map.layer(l);
    const scenes::GroundGrid& grid = on.grid();
    LayerGraph g;
    g.cell = 2.0 * grid.cell;
    g.cols = (grid.cols + 1) / 2;
    g.rows = (grid.rows + 1) / 2;
    g.origin = Eigen::Vector2d(grid.x0, grid.z0);
    g.first = static_cast<int>(node_position_.size());
    node_position_.resize(node_position_.size() + static_cast<size_t>(g.cols) * static_cast<size_t>(g.rows), none);
    node_layer_.resize(node_position_.size(), l);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c)
        for (int k = 0; k < 4; ++k) {  // the first walkable of its four map cells, in a fixed order
          const int fc = 2 * c + (k & 1), fr = 2 * r + (k >> 1);
          if (fc >= grid.cols || fr >= grid.rows) continue;
          const Eigen::Vector2f centre = grid.CellCenter(fc, fr);
          const Eigen::Vector2d p(centre.x(), centre.y());
          if (on.IsWalkable(p)) {
            node_position_[static_cast<size_t>(g.first + r * g.cols + c)] = p;
            break;
          }
        }
    layers_.push_back(g);
  }
  // An edge where the straight step between the two nodes stays walkable;
  // each is checked once and set on both ends.
  edges_.assign(node_position_.size(), 0);
  for (int l = 0; l < map.layer_count(); ++l) {
    const LayerGraph& g = layers_[static_cast<size_t>(l)];
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        const auto i = static_cast<size_t>(g.first + r * g.cols + c);
        if (std::isnan(node_position_[i].x())) continue;
        for (int k = 0; k < 4; ++k) {
          const int nc = c + kNeighbour[k][0], nr = r + kNeighbour[k][1];
          if (nc < 0 || nr < 0 || nc >= g.cols || nr >= g.rows) continue;
          const auto j = static_cast<size_t>(g.first + nr * g.cols + nc);
          if (std::isnan(node_position_[j].x()) || !SegmentWalkable(l, node_position_[i], node_position_[j])) continue;
          edges_[i] |= static_cast<uint8_t>(1u << k);
          edges_[j] |= static_cast<uint8_t>(1u << (k + 4));
        }
      }
  }
  // The layers join at their portals, where both hold the ground (a node
  // keeps at most kMaxPortalLinks: more portals than that on one 0.2 m node
  // add no way through).
  for (const LayerPortal& portal : map.portals()) {
    const int a = NodeOf(portal.layer_a, portal.point), b = NodeOf(portal.layer_b, portal.point);
    if (a < 0 || b < 0) continue;
    for (const std::pair<int, int>& ends : {std::pair{a, b}, std::pair{b, a}}) {
      const int to = ends.second;
      auto& links = portal_links_[ends.first];
      const bool known = std::any_of(links.begin(), links.end(), [to](const auto& link) { return link.first == to; });
      if (links.size() < kMaxPortalLinks && !known) links.emplace_back(to, portal.point);
    }
  }
}

int PlausibleFuturePlanner::NodeOf(int layer, const Eigen::Vector2d& p) const {
  if (!p.allFinite() || layer < 0 || layer >= static_cast<int>(layers_.size())) return -1;
  const LayerGraph& g = layers_[static_cast<size_t>(layer)];
  const int c = static_cast<int>(std::floor((p.x() - g.origin.x()) / g.cell));
  const int r = static_cast<int>(std::floor((p.y() - g.origin.y()) / g.cell));
  // The node of p's cell, else the nearest node around it (p may sit on a
  // walkable map cell whose coarse cell's node is another).
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const int nc = c + dc, nr = r + dr;
      if (nc < 0 || nr < 0 || nc >= g.cols || nr >= g.rows) continue;
      const auto i = static_cast<size_t>(g.first + nr * g.cols + nc);
      if (std::isnan(node_position_[i].x())) continue;
      const double d = (node_position_[i] - p).norm();
      if (d < best_distance && (dc == 0 && dr == 0 ? true : SegmentWalkable(layer, p, node_position_[i]))) {
        best_distance = d;
        best = static_cast<int>(i);
      }
    }
  return best;
}

bool PlausibleFuturePlanner::SegmentWalkable(int layer, const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const WalkableMap& on = map_.layer(layer);
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / kSampleStepM)));
  for (int i = 0; i <= steps; ++i)
    if (!on.IsWalkable(a + (b - a) * (static_cast<double>(i) / steps))) return false;
  return true;
}

double PlausibleFuturePlanner::PointDistance(const Eigen::Vector2d& a, int layer_a, const Eigen::Vector2d& b,
                                             int layer_b) const {
  if (layer_a == layer_b) return (a - b).norm();
  const double ground_a = map_.layer(layer_a).GroundHeight(a), ground_b = map_.layer(layer_b).GroundHeight(b);
  const double rise = std::isfinite(ground_a) && std::isfinite(ground_b) ? ground_a - ground_b : 0.0;
  return std::sqrt((a - b).squaredNorm() + rise * rise);
}

// The largest distance between two futures at equal times: the paper's
// measure over the whole horizon.
double PlausibleFuturePlanner::MaxDistance(const PlannedFuture& a, const PlannedFuture& b) const {
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.points.size(), b.points.size()); ++i)
    worst = std::max(worst, PointDistance(a.points[i], a.layers[i], b.points[i], b.layers[i]));
  return worst;
}

bool PlausibleFuturePlanner::LayeredDifferentRoutes(const Eigen::Vector2d& start, int start_layer,
                                                    const PlannedFuture& a, const PlannedFuture& b) const {
  if (layers_.size() == 1) return DifferentRoutes(map_, start, a.points, b.points);
  const Polyline route_a(start, a.points), route_b(start, b.points);
  const auto layer_at = [&](const Polyline& route, const PlannedFuture& f, double at) {
    const size_t i = route.SegmentEnd(at);
    return i == 0 ? start_layer : f.layers[i - 1];
  };
  return ApartSomewhere(route_a, route_b, [&](double at, const Eigen::Vector2d& pa, const Eigen::Vector2d& pb) {
    const int la = layer_at(route_a, a, at), lb = layer_at(route_b, b, at);
    // On two floors: one has taken the stairs, the other not.
    if (la != lb && !(std::abs(map_.layer(la).GroundHeight(pa) - map_.layer(lb).GroundHeight(pb)) <= 1.0)) return true;
    // On one floor: an obstacle between them on its map (on both, where the
    // two layers meet, so that the order of the two does not matter).
    return LongestUnwalkableRun(map_.layer(la), pa, pb) > kObstacleRunM &&
           (la == lb || LongestUnwalkableRun(map_.layer(lb), pa, pb) > kObstacleRunM);
  });
}

// Greedy string pulling: from each kept corner, the farthest later point in
// straight walkable sight (found by doubling, then bisection) is the next;
// within each layer's stretch of the route.
std::vector<Eigen::Vector2d> PlausibleFuturePlanner::PullTaut(const std::vector<Eigen::Vector2d>& route,
                                                              const std::vector<int>& layers,
                                                              std::vector<int>* taut_layers) const {
  std::vector<Eigen::Vector2d> taut;
  taut_layers->clear();
  for (size_t begin = 0; begin < route.size();) {
    size_t end = begin + 1;  // one past the stretch's last point
    while (end < route.size() && layers[end] == layers[begin]) ++end;
    const int layer = layers[begin];
    size_t anchor = begin;
    taut.push_back(route[begin]);
    taut_layers->push_back(layer);
    const size_t last = end - 1;
    while (anchor < last) {
      size_t seen = anchor + 1, step = 1;
      while (seen + step <= last && SegmentWalkable(layer, route[anchor], route[seen + step])) {
        seen += step;
        step *= 2;
      }
      size_t blocked = std::min(last + 1, seen + step);  // first index known (or assumed) out of sight
      while (blocked - seen > 1) {
        const size_t middle = (seen + blocked) / 2;
        if (SegmentWalkable(layer, route[anchor], route[middle]))
          seen = middle;
        else
          blocked = middle;
      }
      taut.push_back(route[seen]);
      taut_layers->push_back(layer);
      anchor = seen;
    }
    begin = end;
  }
  return taut;
}

std::vector<PlannedFuture> PlausibleFuturePlanner::Futures(const WearerState& state,
                                                           const std::vector<Eigen::Vector2d>& true_future,
                                                           double rate_hz, uint64_t seed,
                                                           const PlausibleFutureOptions& options,
                                                           const std::vector<int>& true_layers) const {
  options.Check();
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0)
    throw InputError(fmt::format("plausible futures: the rate must be positive, not {}", rate_hz));
  const int layer_count = static_cast<int>(layers_.size());
  const bool layers_valid = state.layer >= 0 && state.layer < layer_count &&
                            (true_layers.empty() || (true_layers.size() == true_future.size() &&
                                                     std::all_of(true_layers.begin(), true_layers.end(),
                                                                 [&](int l) { return l >= 0 && l < layer_count; })));
  if (!layers_valid)
    throw InputError(
        fmt::format("plausible futures: layers outside the map's {} (the wearer's: {})", layer_count, state.layer));
  std::vector<PlannedFuture> kept = {
      {true_future, true_layers.empty() ? std::vector<int>(true_future.size(), state.layer) : true_layers, 0.0, 0,
       "true"}};
  double true_weight = 0.0;
  const bool finite_truth =
      std::all_of(true_future.begin(), true_future.end(), [](const Eigen::Vector2d& p) { return p.allFinite(); });
  // Nothing to plan from (off the walkable graph) or against: the true future alone.
  const int start_node = NodeOf(state.layer, state.position);
  if (options.count <= 1 || true_future.empty() || !finite_truth || start_node < 0) {
    kept.front().weight = 1.0;
    return kept;
  }
  const IntentOptions& intent = behaviour_.intent;
  const WalkableMap& here = map_.layer(state.layer);
  // Everything reachable: the region of the wearer's component, over every layer.
  const int region = map_.Region(state.layer, here.Component(node_position_[static_cast<size_t>(start_node)]));
  const auto in_region = [&](const Eigen::Vector2d& p, int layer) {
    return layer >= 0 && layer < layer_count && map_.Region(layer, map_.layer(layer).Component(p)) == region;
  };

  // The candidates: the destinations with meaning, and random walkable
  // points on each side, as the walker would draw them.
  std::vector<Destination> candidates;
  std::vector<bool> in_view;
  const double eye_height = here.GroundHeight(state.position) + state.eye_height_m;
  const double half_angle = DegToRad(intent.ahead_half_angle_deg);
  const auto seen_from_here = [&](const Eigen::Vector2d& p, int layer) {
    return DestinationInView(world_, map_.layer(layer), state.position, state.look_yaw, eye_height, half_angle, p);
  };
  // The true future's destination is a candidate too: one with meaning
  // when it is one of them (kept near arrival, where the walker would not
  // choose it afresh, so that it keeps its meaning's share), else a random
  // point like the samples below.
  std::optional<size_t> true_candidate;
  for (const Destination& d : destinations_) {
    if (!in_region(d.point, d.layer)) continue;
    const bool walked = !true_candidate && state.heading_for && d.layer == state.heading_for_layer &&
                        (d.point - *state.heading_for).norm() < 0.3;
    if (!walked && (d.point - state.position).norm() < behaviour_.min_leg_m) continue;
    if (walked) true_candidate = candidates.size();
    candidates.push_back(d);
    in_view.push_back(seen_from_here(d.point, d.layer));
  }
  const size_t with_meaning = candidates.size();
  if (state.heading_for && !true_candidate) {
    true_candidate = candidates.size();
    const int layer = std::clamp(state.heading_for_layer, 0, layer_count - 1);
    candidates.push_back({*state.heading_for, "random", PassingMeaning(), layer});
    in_view.push_back(seen_from_here(*state.heading_for, layer));
  }
  Rng rng(seed);
  int random_seen = 0, random_unseen = 0;
  const int wanted = options.random_destinations;
  for (int attempt = 0; attempt < 48 * 2 * wanted && (random_seen < wanted || random_unseen < wanted); ++attempt) {
    const auto sample = map_.SampleRegion(rng, region);
    if (!sample) break;
    const double distance = (sample->point - state.position).norm();
    if (distance < behaviour_.min_leg_m || distance > behaviour_.max_random_leg_m) continue;
    const bool seen = seen_from_here(sample->point, sample->layer);
    int& count = seen ? random_seen : random_unseen;
    if (count >= wanted) continue;
    ++count;
    candidates.push_back({sample->point, "random", PassingMeaning(), sample->layer});
    in_view.push_back(seen);
  }

  // Their probabilities: ahead (in view) with the intent's ahead
  // probability, else behind; within a side, meaning against random points.
  std::vector<double> weight(candidates.size(), 0.0);
  std::vector<size_t> side_meaning[2], side_random[2], all_meaning, all_random;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const int side = in_view[i] ? 0 : 1;
    (i < with_meaning ? side_meaning[side] : side_random[side]).push_back(i);
    (i < with_meaning ? all_meaning : all_random).push_back(i);
  }
  const double side_mass[2] = {intent.ahead_probability, 1.0 - intent.ahead_probability};
  for (int side = 0; side < 2; ++side)
    if (!SharePool(side_mass[side], intent.poi_probability, side_meaning[side], side_random[side], candidates, weight))
      SharePool(side_mass[side], intent.poi_probability, all_meaning, all_random, candidates, weight);

  // One search from the wearer reaches every candidate: a shortest-path tree.
  std::vector<float> distance(node_position_.size(), std::numeric_limits<float>::infinity());
  std::vector<int> parent(node_position_.size(), -1);
  std::vector<int> target(candidates.size(), -1);
  size_t unsettled = 0;
  std::vector<uint8_t> is_target(node_position_.size(), 0);
  for (size_t i = 0; i < candidates.size(); ++i) {
    target[i] = NodeOf(candidates[i].layer, candidates[i].point);
    if (i == true_candidate) continue;  // walked already
    if (target[i] >= 0 && weight[i] > 0.0 && !is_target[static_cast<size_t>(target[i])]) {
      is_target[static_cast<size_t>(target[i])] = 1;
      ++unsettled;
    }
  }
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  distance[static_cast<size_t>(start_node)] = 0.0f;
  open.emplace(0.0f, start_node);
  while (!open.empty() && unsettled > 0) {
    const auto [d, node] = open.top();
    open.pop();
    const auto n = static_cast<size_t>(node);
    if (d > distance[n]) continue;
    if (is_target[n] == 1) {
      is_target[n] = 2;
      --unsettled;
    }
    // Its neighbours on its layer's grid, and across its portals.
    std::array<int, 8 + kMaxPortalLinks> next_nodes;  // NOLINT(cppcoreguidelines-pro-type-member-init): filled below
    size_t neighbours = 0;
    const LayerGraph& g = layers_[static_cast<size_t>(node_layer_[n])];
    const int local = node - g.first, c = local % g.cols, r = local / g.cols;
    for (int k = 0; k < 8; ++k)
      if (edges_[n] & (1u << k))
        next_nodes[neighbours++] = g.first + (r + kNeighbour[k][1]) * g.cols + (c + kNeighbour[k][0]);
    if (!portal_links_.empty())
      if (const auto links = portal_links_.find(node); links != portal_links_.end())
        for (const auto& link : links->second) next_nodes[neighbours++] = link.first;
    for (size_t q = 0; q < neighbours; ++q) {
      const int next = next_nodes[q];
      const float through =
          d + static_cast<float>((node_position_[static_cast<size_t>(next)] - node_position_[n]).norm());
      if (through < distance[static_cast<size_t>(next)]) {
        distance[static_cast<size_t>(next)] = through;
        parent[static_cast<size_t>(next)] = node;
        open.emplace(through, next);
      }
    }
  }

  // Each candidate's route for the horizon. Routes cut at the same tree node
  // are the same route: their weights are added (the kind is the heaviest's).
  const double horizon_s = static_cast<double>(true_future.size()) / rate_hz;
  const double reach_m = 1.25 * horizon_s * std::max(state.preferred_speed_mps, state.speed_mps) + 3.0;
  struct Route {
    std::vector<Eigen::Vector2d> points;
    std::vector<int> layers;
    double weight = 0.0, heaviest = 0.0;
    std::string kind;
  };
  std::map<int64_t, Route> routes;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (i == true_candidate) {  // walked: the true future is this choice's route
      true_weight = weight[i];
      continue;
    }
    if (weight[i] <= 0.0 || target[i] < 0 || !std::isfinite(distance[static_cast<size_t>(target[i])])) continue;
    std::vector<int> chain;
    for (int node = target[i]; node >= 0; node = parent[static_cast<size_t>(node)]) chain.push_back(node);
    std::reverse(chain.begin(), chain.end());
    std::vector<Eigen::Vector2d> points = {state.position};
    std::vector<int> point_layers = {state.layer};
    double length = 0.0;
    int64_t key = -1 - static_cast<int64_t>(target[i]);  // not cut: ends at its destination's node
    for (size_t k = 0; k < chain.size(); ++k) {
      const int node = chain[k];
      const Eigen::Vector2d& p = node_position_[static_cast<size_t>(node)];
      // Onto another layer: through the portal's point, the last of the
      // stretch before (the two nodes may lie a cell or two apart).
      if (k > 0 && node_layer_[static_cast<size_t>(node)] != point_layers.back())
        for (const auto& [to, portal] : portal_links_.at(chain[k - 1]))
          if (to == node) {
            length += (portal - points.back()).norm();
            points.push_back(portal);
            point_layers.push_back(point_layers.back());
            break;
          }
      length += (p - points.back()).norm();
      points.push_back(p);
      point_layers.push_back(node_layer_[static_cast<size_t>(node)]);
      if (length > reach_m) {
        key = node;
        break;
      }
    }
    if (key < 0) {
      points.push_back(candidates[i].point);
      point_layers.push_back(candidates[i].layer);
    }
    Route& route = routes[key];
    if (route.points.empty()) {
      route.points = std::move(points);
      route.layers = std::move(point_layers);
    }
    route.weight += weight[i];
    if (weight[i] > route.heaviest) {
      route.heaviest = weight[i];
      route.kind = candidates[i].kind;
    }
  }

  // Walked with the wearer's speed profile, from its present speed.
  SpeedLimits limits = behaviour_.speed;
  limits.preferred_mps = state.preferred_speed_mps;
  limits.min_turn_speed_mps = std::min(limits.min_turn_speed_mps, limits.preferred_mps);
  const int steps_per_point = std::max(1, static_cast<int>(std::lround(1.0 / (rate_hz * kFollowStepS))));
  const double dt = 1.0 / (rate_hz * steps_per_point);
  std::vector<PlannedFuture> planned;
  for (const auto& [key, route] : routes) {
    PlannedFuture future;
    future.weight = route.weight;
    future.destination = route.kind;
    std::vector<int> taut_layers;
    const std::vector<Eigen::Vector2d> taut = PullTaut(route.points, route.layers, &taut_layers);
    if (PathLength(taut) < 1e-6) {
      future.points.assign(true_future.size(), state.position);
      future.layers.assign(true_future.size(), state.layer);
    } else {
      // Each point on the layer of the taut route's segment it lies on.
      const Polyline along_route(taut.front(), std::vector<Eigen::Vector2d>(taut.begin() + 1, taut.end()));
      // Walking on only what of the present velocity lies along the route
      // (a route behind starts from rest, as a turn-back brakes first);
      // standing at a destination, it leaves when the stay ends.
      const Eigen::Vector2d heading(std::sin(state.body_yaw), std::cos(state.body_yaw));
      const double along = heading.dot((taut[1] - taut[0]).normalized());
      const double start_speed =
          state.depart_in_s > 0.0 ? 0.0 : std::min(state.speed_mps, behaviour_.speed_max) * std::max(0.0, along);
      PathFollower follower(taut, limits, start_speed);
      double waiting = state.depart_in_s;
      for (size_t point = 0; point < true_future.size(); ++point) {
        for (int s = 0; s < steps_per_point; ++s) {
          if (waiting > 0.0)
            waiting -= dt;
          else
            follower.Step(dt, std::numeric_limits<double>::infinity());
        }
        future.points.push_back(follower.position());
        future.layers.push_back(taut_layers[along_route.SegmentEnd(follower.arc_length())]);
      }
    }
    planned.push_back(std::move(future));
  }
  std::stable_sort(planned.begin(), planned.end(),
                   [](const PlannedFuture& a, const PlannedFuture& b) { return a.weight > b.weight; });

  kept.front().weight = true_weight;
  // Merged into the true future and each other: a future within the
  // separation of a kept one (everywhere on the horizon) is that one; beyond
  // `count`, a future's weight goes to the kept future nearest it.
  double lightest = 1.0;
  for (const PlannedFuture& future : planned) {
    lightest = std::min(lightest, future.weight);
    size_t nearest = 0;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < kept.size(); ++j) {
      const double d = MaxDistance(future, kept[j]);
      if (d < nearest_distance) {
        nearest_distance = d;
        nearest = j;
      }
    }
    if (nearest_distance >= options.min_separation_m && kept.size() < static_cast<size_t>(options.count)) {
      kept.push_back(future);
    } else if (nearest_distance < options.min_separation_m) {
      kept[nearest].weight += future.weight;
    } else {
      // Beyond the count: to the nearest kept future that goes the same way
      // round the obstacles, so that each class keeps its probability; the
      // nearest of all when none does.
      std::vector<std::pair<double, size_t>> by_distance;
      for (size_t j = 0; j < kept.size(); ++j) by_distance.emplace_back(MaxDistance(future, kept[j]), j);
      std::sort(by_distance.begin(), by_distance.end());
      size_t to = nearest;
      for (const auto& [unused_distance, j] : by_distance)
        if (!LayeredDifferentRoutes(state.position, state.layer, kept[j], future)) {
          to = j;
          break;
        }
      kept[to].weight += future.weight;
    }
  }
  // A true future without a known destination, that nothing planned
  // resembles either, is still something the model does: it gets the
  // weight of the least likely choice.
  if (kept.front().weight <= 0.0) kept.front().weight = planned.empty() ? 1.0 : lightest;
  double total = 0.0;
  for (const PlannedFuture& future : kept) total += future.weight;
  for (PlannedFuture& future : kept) future.weight /= total;

  // Homotopy classes, greedily: each future joins the first class every
  // member of which shares its way round the obstacles (so that a future
  // too short to have a way, such as standing still, cannot join two
  // routes that part round an obstacle into one class).
  std::vector<std::vector<size_t>> classes;
  for (size_t i = 0; i < kept.size(); ++i) {
    kept[i].route_class = -1;
    for (size_t c = 0; c < classes.size() && kept[i].route_class < 0; ++c) {
      const bool shared = std::none_of(classes[c].begin(), classes[c].end(), [&](size_t member) {
        return LayeredDifferentRoutes(state.position, state.layer, kept[member], kept[i]);
      });
      if (shared) {
        kept[i].route_class = static_cast<int>(c);
        classes[c].push_back(i);
      }
    }
    if (kept[i].route_class < 0) {
      kept[i].route_class = static_cast<int>(classes.size());
      classes.push_back({i});
    }
  }
  return kept;
}

}  // namespace futureloc::sim
