// Episode files (docs/sim.md) and resampling.
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/json_text.h"
#include "sim/episode.h"

namespace futureloc::sim {
namespace {

using json = nlohmann::ordered_json;
constexpr const char* kFormat = "futureloc-episode";
constexpr int kVersion = 1;

double Round(double v) { return std::round(v * 1e4) / 1e4; }
json Vec3(const Eigen::Vector3d& v) { return json::array({Round(v.x()), Round(v.y()), Round(v.z())}); }
json Pose(const Rigid3& t) {
  Eigen::Quaterniond q(t.linear());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one of q and -q, so that bytes repeat
  // Quaternions to 1e-7 so that a pose read back stays rigid to 1e-6.
  const auto r7 = [](double v) { return std::round(v * 1e7) / 1e7; };
  return json::array({Round(t.translation().x()), Round(t.translation().y()), Round(t.translation().z()), r7(q.w()),
                      r7(q.x()), r7(q.y()), r7(q.z())});
}
json Numbers(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(Round(v));
  return out;
}
json Flags(const std::vector<uint8_t>& values) {
  json out = json::array();
  for (uint8_t v : values) out.push_back(v);
  return out;
}
json Optional(double v) { return std::isfinite(v) ? json(Round(v)) : json(nullptr); }

// Strict reading helpers: every problem names the field.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void Fail(const std::string& what) const { throw InputError(source_, what); }
  const json& Field(const json& object, const char* key, const std::string& where) const {
    if (!object.is_object() || !object.contains(key)) Fail(fmt::format("{}: missing '{}'", where, key));
    return object[key];
  }
  double Number(const json& value, const std::string& where) const {
    if (!value.is_number()) Fail(fmt::format("{} is not a number", where));
    const double v = value.get<double>();
    if (!std::isfinite(v)) Fail(fmt::format("{} is not finite", where));
    return v;
  }
  std::vector<double> Numbers(const json& value, size_t expected, const std::string& where) const {
    if (!value.is_array()) Fail(fmt::format("{} is not an array", where));
    if (value.size() != expected) Fail(fmt::format("{} has {} values, expected {}", where, value.size(), expected));
    std::vector<double> out;
    out.reserve(expected);
    for (size_t i = 0; i < value.size(); ++i) out.push_back(Number(value[i], fmt::format("{}[{}]", where, i)));
    return out;
  }
  std::vector<Eigen::Vector3d> Points(const json& value, size_t expected, const std::string& where) const {
    if (!value.is_array() || value.size() != expected)
      Fail(fmt::format("{} must be an array of {} points", where, expected));
    std::vector<Eigen::Vector3d> out;
    out.reserve(expected);
    for (size_t i = 0; i < value.size(); ++i) {
      const auto v = Numbers(value[i], 3, fmt::format("{}[{}]", where, i));
      out.emplace_back(v[0], v[1], v[2]);
    }
    return out;
  }
  std::vector<Rigid3> Poses(const json& value, size_t expected, const std::string& where) const {
    if (!value.is_array() || value.size() != expected)
      Fail(fmt::format("{} must be an array of {} poses", where, expected));
    std::vector<Rigid3> out;
    out.reserve(expected);
    for (size_t i = 0; i < value.size(); ++i) {
      const auto v = Numbers(value[i], 7, fmt::format("{}[{}]", where, i));
      const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
      if (std::abs(q.norm() - 1.0) > 1e-6) Fail(fmt::format("{}[{}] has a quaternion of norm {}", where, i, q.norm()));
      // Not renormalised: the file's rounded quaternion is the pose, and
      // writing it again must give the same digits.
      out.push_back(MakeRigid(q.toRotationMatrix(), Eigen::Vector3d(v[0], v[1], v[2])));
    }
    return out;
  }
  std::vector<uint8_t> Flags(const json& value, size_t expected, int max, const std::string& where) const {
    const auto numbers = Numbers(value, expected, where);
    std::vector<uint8_t> out;
    for (size_t i = 0; i < numbers.size(); ++i) {
      if (numbers[i] != std::floor(numbers[i]) || numbers[i] < 0 || numbers[i] > max)
        Fail(fmt::format("{}[{}] must be an integer in [0, {}]", where, i, max));
      out.push_back(static_cast<uint8_t>(numbers[i]));
    }
    return out;
  }

 private:
  std::string source_;
};

template <typename T>
T Lerp(const T& a, const T& b, double t) {
  return a + t * (b - a);
}
double LerpAngle(double a, double b, double t) { return WrapAngle(a + t * WrapAngle(b - a)); }
Rigid3 LerpPose(const Rigid3& a, const Rigid3& b, double t) {
  const Eigen::Quaterniond qa(a.linear()), qb(b.linear());
  return MakeRigid(qa.slerp(t, qb).toRotationMatrix(), Lerp<Eigen::Vector3d>(a.translation(), b.translation(), t));
}

}  // namespace

std::string EpisodeToJson(const Episode& e) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["scene"] = {{"family", e.scene.family},
                {"seed", e.scene.seed},
                {"environment", std::string(scenes::EnvironmentName(e.scene.environment))},
                {"file", e.scene_file}};
  j["seed"] = e.seed;
  j["rate_hz"] = e.rate_hz;
  j["frames"] = e.frame_count();
  j["planning_failures"] = e.planning_failures;
  json w;
  w["preferred_speed_mps"] = Round(e.wearer.preferred_speed_mps);
  w["eye_height_m"] = Round(e.wearer.eye_height_m);
  w["height_m"] = Round(e.wearer.height_m);
  w["appearance"] = e.wearer.appearance;
  w["eye_from_camera"] = Pose(e.eye_from_camera);
  w["t"] = Numbers(e.times);
  json feet = json::array(), eye = json::array(), camera = json::array();
  for (size_t i = 0; i < e.frame_count(); ++i) {
    feet.push_back(Vec3(e.feet[i]));
    eye.push_back(Pose(e.world_from_eye[i]));
    camera.push_back(Pose(e.world_from_camera[i]));
  }
  w["feet"] = std::move(feet);
  w["body_yaw"] = Numbers(e.body_yaw);
  w["gaze_yaw"] = Numbers(e.gaze_yaw);
  w["gaze_pitch"] = Numbers(e.gaze_pitch);
  w["gaze_roll"] = Numbers(e.gaze_roll);
  w["speed"] = Numbers(e.speed);
  w["paused"] = Flags(e.paused);
  w["pitch_bin"] = Flags(e.pitch_bin);
  w["world_from_eye"] = std::move(eye);
  w["world_from_camera"] = std::move(camera);
  j["wearer"] = std::move(w);
  json legs = json::array();
  for (const Leg& leg : e.legs) {
    legs.push_back({{"depart_s", Round(leg.depart_s)},
                    {"arrive_s", Optional(leg.arrive_s)},
                    {"leave_s", Optional(leg.leave_s)},
                    {"destination", {Round(leg.destination.x()), Round(leg.destination.y())}},
                    {"kind", leg.kind},
                    {"length_m", Round(leg.length_m)}});
    // The destination's layer, on maps of several (absent: layer 0, as in
    // every single-layer episode; episodes written before 2026-12-24 have
    // none on layered maps either, and readers find it from the feet on
    // arrival: sim/plausible_futures.cc, WearerStateAt).
    if (leg.layer != 0) legs.back()["layer"] = leg.layer;
  }
  j["legs"] = std::move(legs);
  json crowd = json::array();
  for (const CrowdTrack& c : e.crowd) {
    json feet_c = json::array();
    for (const auto& p : c.feet) feet_c.push_back(Vec3(p));
    crowd.push_back({{"instance_id", c.instance_id},
                     {"height_m", Round(c.height_m)},
                     {"appearance", c.appearance},
                     {"feet", std::move(feet_c)},
                     {"heading", Numbers(c.heading)}});
  }
  j["crowd"] = std::move(crowd);
  return JsonText(j) + "\n";
}

void WriteEpisode(const std::filesystem::path& path, const Episode& episode) {
  AtomicWriteFile(path, EpisodeToJson(episode));
}

Episode EpisodeFromJson(const std::string& text, const std::string& source) {
  Reader r(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    r.Fail(std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    r.Fail("not a futureloc episode (no \"format\": \"futureloc-episode\")");
  const double version = r.Number(r.Field(j, "version", "episode"), "version");
  if (version != kVersion)
    r.Fail(fmt::format("episode format version {} is not supported (this build reads {})", version, kVersion));
  Episode e;
  const json& scene = r.Field(j, "scene", "episode");
  if (!r.Field(scene, "family", "scene").is_string()) r.Fail("scene.family is not a string");
  e.scene.family = scene["family"].get<std::string>();
  if (!r.Field(scene, "seed", "scene").is_number_unsigned()) r.Fail("scene.seed is not a non-negative integer");
  e.scene.seed = scene["seed"].get<uint64_t>();
  const std::string environment = scene.value("environment", "unknown");
  e.scene.environment = environment == "indoor"    ? scenes::Environment::kIndoor
                        : environment == "outdoor" ? scenes::Environment::kOutdoor
                                                   : scenes::Environment::kUnknown;
  e.scene_file = scene.value("file", "");
  if (!r.Field(j, "seed", "episode").is_number_unsigned()) r.Fail("seed is not a non-negative integer");
  e.seed = j["seed"].get<uint64_t>();
  e.rate_hz = r.Number(r.Field(j, "rate_hz", "episode"), "rate_hz");
  if (e.rate_hz <= 0.0 || e.rate_hz > 1000.0) r.Fail(fmt::format("rate_hz {} must lie in (0, 1000]", e.rate_hz));
  const double frames_value = r.Number(r.Field(j, "frames", "episode"), "frames");
  if (frames_value < 1 || frames_value > 1e8 || frames_value != std::floor(frames_value))
    r.Fail("frames must be a positive integer");
  const auto frames = static_cast<size_t>(frames_value);
  e.planning_failures = static_cast<int>(r.Number(r.Field(j, "planning_failures", "episode"), "planning_failures"));
  const json& w = r.Field(j, "wearer", "episode");
  e.wearer.preferred_speed_mps = r.Number(r.Field(w, "preferred_speed_mps", "wearer"), "wearer.preferred_speed_mps");
  e.wearer.eye_height_m = r.Number(r.Field(w, "eye_height_m", "wearer"), "wearer.eye_height_m");
  e.wearer.height_m = r.Number(r.Field(w, "height_m", "wearer"), "wearer.height_m");
  e.wearer.appearance = static_cast<uint32_t>(r.Number(r.Field(w, "appearance", "wearer"), "wearer.appearance"));
  e.eye_from_camera = r.Poses(json::array({r.Field(w, "eye_from_camera", "wearer")}), 1, "wearer.eye_from_camera")[0];
  e.times = r.Numbers(r.Field(w, "t", "wearer"), frames, "wearer.t");
  for (size_t i = 1; i < frames; ++i)
    if (!(e.times[i] > e.times[i - 1])) r.Fail(fmt::format("wearer.t is not increasing at frame {}", i));
  e.feet = r.Points(r.Field(w, "feet", "wearer"), frames, "wearer.feet");
  e.body_yaw = r.Numbers(r.Field(w, "body_yaw", "wearer"), frames, "wearer.body_yaw");
  e.gaze_yaw = r.Numbers(r.Field(w, "gaze_yaw", "wearer"), frames, "wearer.gaze_yaw");
  e.gaze_pitch = r.Numbers(r.Field(w, "gaze_pitch", "wearer"), frames, "wearer.gaze_pitch");
  e.gaze_roll = r.Numbers(r.Field(w, "gaze_roll", "wearer"), frames, "wearer.gaze_roll");
  e.speed = r.Numbers(r.Field(w, "speed", "wearer"), frames, "wearer.speed");
  e.paused = r.Flags(r.Field(w, "paused", "wearer"), frames, 1, "wearer.paused");
  e.pitch_bin = r.Flags(r.Field(w, "pitch_bin", "wearer"), frames, 2, "wearer.pitch_bin");
  e.world_from_eye = r.Poses(r.Field(w, "world_from_eye", "wearer"), frames, "wearer.world_from_eye");
  e.world_from_camera = r.Poses(r.Field(w, "world_from_camera", "wearer"), frames, "wearer.world_from_camera");
  const json& legs = r.Field(j, "legs", "episode");
  if (!legs.is_array()) r.Fail("legs is not an array");
  for (size_t i = 0; i < legs.size(); ++i) {
    const std::string where = fmt::format("legs[{}]", i);
    Leg leg;
    leg.depart_s = r.Number(r.Field(legs[i], "depart_s", where), where + ".depart_s");
    const auto optional = [&](const char* key) {
      const json& v = r.Field(legs[i], key, where);
      return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : r.Number(v, where + "." + key);
    };
    leg.arrive_s = optional("arrive_s");
    leg.leave_s = optional("leave_s");
    const auto d = r.Numbers(r.Field(legs[i], "destination", where), 2, where + ".destination");
    leg.destination = {d[0], d[1]};
    if (!r.Field(legs[i], "kind", where).is_string()) r.Fail(where + ".kind is not a string");
    leg.kind = legs[i]["kind"].get<std::string>();
    leg.length_m = r.Number(r.Field(legs[i], "length_m", where), where + ".length_m");
    if (legs[i].contains("layer")) {
      const json& layer = legs[i]["layer"];
      if (!layer.is_number_integer() || layer.get<int64_t>() < 0 || layer.get<int64_t>() > 15)
        r.Fail(where + ".layer is not a layer number from 0 to 15");
      leg.layer = static_cast<int>(layer.get<int64_t>());
    }
    e.legs.push_back(leg);
  }
  const json& crowd = r.Field(j, "crowd", "episode");
  if (!crowd.is_array() || crowd.size() > 10000) r.Fail("crowd is not an array of at most 10000 people");
  for (size_t i = 0; i < crowd.size(); ++i) {
    const std::string where = fmt::format("crowd[{}]", i);
    CrowdTrack c;
    const double id = r.Number(r.Field(crowd[i], "instance_id", where), where + ".instance_id");
    if (id < scenes::kAgentInstanceBase || id > scenes::kMaxInstanceId || id != std::floor(id))
      r.Fail(where + ".instance_id is outside the agent range");
    c.instance_id = static_cast<uint32_t>(id);
    c.height_m = r.Number(r.Field(crowd[i], "height_m", where), where + ".height_m");
    if (c.height_m < 0.3 || c.height_m > 2.5) r.Fail(where + ".height_m must lie in [0.3, 2.5]");
    c.appearance = static_cast<uint32_t>(r.Number(r.Field(crowd[i], "appearance", where), where + ".appearance"));
    c.feet = r.Points(r.Field(crowd[i], "feet", where), frames, where + ".feet");
    c.heading = r.Numbers(r.Field(crowd[i], "heading", where), frames, where + ".heading");
    e.crowd.push_back(std::move(c));
  }
  return e;
}

Episode ReadEpisode(const std::filesystem::path& path) {
  return EpisodeFromJson(ReadFileBytes(path, size_t{4} << 30), path.string());
}

Episode Resample(const Episode& in, double rate_hz) {
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0 || rate_hz > 1000.0)
    throw InputError("resample", fmt::format("rate {} Hz must lie in (0, 1000]", rate_hz));
  FL_CHECK(in.frame_count() >= 1);
  Episode out = in;
  out.rate_hz = rate_hz;
  const double end = in.times.back();
  const auto frames = static_cast<size_t>(std::floor((end - in.times.front()) * rate_hz + 1e-9)) + 1;
  out.times.clear();
  out.feet.clear();
  out.body_yaw.clear();
  out.gaze_yaw.clear();
  out.gaze_pitch.clear();
  out.gaze_roll.clear();
  out.speed.clear();
  out.paused.clear();
  out.pitch_bin.clear();
  out.world_from_eye.clear();
  out.world_from_camera.clear();
  for (CrowdTrack& c : out.crowd) {
    c.feet.clear();
    c.heading.clear();
  }
  size_t i = 0;
  for (size_t f = 0; f < frames; ++f) {
    const double t = in.times.front() + static_cast<double>(f) / rate_hz;
    while (i + 2 < in.frame_count() && in.times[i + 1] <= t) ++i;
    const size_t j = std::min(i + 1, in.frame_count() - 1);
    const double span = in.times[j] - in.times[i];
    const double u = span > 0 ? std::clamp((t - in.times[i]) / span, 0.0, 1.0) : 0.0;
    const size_t nearest = u < 0.5 ? i : j;
    out.times.push_back(t);
    out.feet.push_back(Lerp(in.feet[i], in.feet[j], u));
    out.body_yaw.push_back(LerpAngle(in.body_yaw[i], in.body_yaw[j], u));
    out.gaze_yaw.push_back(LerpAngle(in.gaze_yaw[i], in.gaze_yaw[j], u));
    out.gaze_pitch.push_back(Lerp(in.gaze_pitch[i], in.gaze_pitch[j], u));
    out.gaze_roll.push_back(Lerp(in.gaze_roll[i], in.gaze_roll[j], u));
    out.speed.push_back(Lerp(in.speed[i], in.speed[j], u));
    out.paused.push_back(in.paused[nearest]);
    out.pitch_bin.push_back(in.pitch_bin[nearest]);
    out.world_from_eye.push_back(LerpPose(in.world_from_eye[i], in.world_from_eye[j], u));
    out.world_from_camera.push_back(LerpPose(in.world_from_camera[i], in.world_from_camera[j], u));
    for (size_t k = 0; k < in.crowd.size(); ++k) {
      out.crowd[k].feet.push_back(Lerp(in.crowd[k].feet[i], in.crowd[k].feet[j], u));
      out.crowd[k].heading.push_back(LerpAngle(in.crowd[k].heading[i], in.crowd[k].heading[j], u));
    }
  }
  return out;
}

}  // namespace futureloc::sim
