#include "predictor/frame_record.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/camera_io.h"
#include "core/error.h"
#include "core/json_lines.h"

namespace futureloc::predictor {
namespace fs = std::filesystem;

namespace {

// One record is a few kilobytes (30 future points three times and a dozen
// file entries); a megabyte is a broken file, not a record.
constexpr size_t kMaxRecordBytes = size_t{1} << 20;
// A set of plausible futures at its largest is about 100 kB at this count.
constexpr size_t kMaxPlausibleFutures = 64;
// The corpus config allows 200 pedestrians; a person is about 2 kB.
constexpr size_t kMaxPeople = 256;

nlohmann::json PointsJson(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json array = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) array.push_back({p.x(), p.y(), p.z()});
  return array;
}

// Plausible futures are stored to the millimetre: eight of them in three
// frames would otherwise make up most of a features-mode record.
double Millimetres(double metres) { return std::round(metres * 1000.0) / 1000.0; }

nlohmann::json RoundedPointsJson(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json array = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) array.push_back({Millimetres(p.x()), Millimetres(p.y()), Millimetres(p.z())});
  return array;
}

nlohmann::json PlausibleFuturesJson(const PlausibleFutureSet& set) {
  nlohmann::json futures = nlohmann::json::array();
  for (const PlausibleFuture& f : set.futures) {
    nlohmann::json ego = nlohmann::json::array();
    for (const Eigen::Vector2d& p : f.ego) ego.push_back({Millimetres(p.x()), Millimetres(p.y())});
    futures.push_back({{"weight", std::round(f.weight * 1e6) / 1e6},
                       {"class", f.route_class},
                       {"destination", f.destination},
                       {"world", RoundedPointsJson(f.world)},
                       {"camera", RoundedPointsJson(f.camera)},
                       {"ego", ego}});
  }
  return {{"true_index", set.true_index}, {"futures", futures}};
}

nlohmann::json RoundedJson(const Eigen::Vector3d& p) {
  return {Millimetres(p.x()), Millimetres(p.y()), Millimetres(p.z())};
}
nlohmann::json RoundedJson(const Eigen::Vector2d& p) { return {Millimetres(p.x()), Millimetres(p.y())}; }

// The crowd, to the millimetre (and mm/s) like the plausible futures, pixels to the hundredth.
nlohmann::json PeopleJson(const std::vector<RecordPerson>& people) {
  nlohmann::json array = nlohmann::json::array();
  for (const RecordPerson& person : people) {
    nlohmann::json ego = nlohmann::json::array();
    for (const Eigen::Vector2d& p : person.future_ego) ego.push_back(RoundedJson(p));
    nlohmann::json entry = {{"id", person.id},
                            {"height_m", Millimetres(person.height_m)},
                            {"position_world", RoundedJson(person.position_world)},
                            {"velocity_world", RoundedJson(person.velocity_world)},
                            {"future_world", RoundedPointsJson(person.future_world)},
                            {"position_camera", RoundedJson(person.position_camera)},
                            {"velocity_camera", RoundedJson(person.velocity_camera)},
                            {"future_camera", RoundedPointsJson(person.future_camera)},
                            {"position_ego", RoundedJson(person.position_ego)},
                            {"velocity_ego", RoundedJson(person.velocity_ego)},
                            {"future_ego", ego},
                            {"visible_pixels", person.visible_pixels}};
    if (person.bbox) {
      nlohmann::json box = nlohmann::json::array();
      for (int i = 0; i < 4; ++i) box.push_back(std::round((*person.bbox)[i] * 100.0) / 100.0);
      entry["bbox"] = box;
    }
    array.push_back(std::move(entry));
  }
  return array;
}

nlohmann::json PlaneJson(const GroundPlaneModel& plane) {
  return {{"normal", {plane.normal_camera.x(), plane.normal_camera.y(), plane.normal_camera.z()}},
          {"eye_height", plane.eye_height}};
}

// The reading side: every accessor names the record and the key.
class RecordReader {
 public:
  RecordReader(const nlohmann::json& json, const std::string& source) : json_(json), source_(source) {}

  const nlohmann::json& Need(const char* key) const {
    const auto it = json_.find(key);
    if (it == json_.end()) throw InputError(source_, fmt::format("the record has no '{}'", key));
    return *it;
  }
  // nullptr when absent (or null, when `null_is_absent`).
  const nlohmann::json* Find(const char* key, bool null_is_absent = true) const {
    const auto it = json_.find(key);
    if (it == json_.end() || (null_is_absent && it->is_null())) return nullptr;
    return &*it;
  }
  bool Has(const char* key) const { return json_.contains(key); }

  // A path relative to the directory, refusing absolute paths and escapes.
  std::string Path(const nlohmann::json& value, const std::string& key) const {
    if (!value.is_string()) throw InputError(source_, fmt::format("'{}' must be a path string", key));
    std::string text = value.get<std::string>();
    if (text.empty() || fs::path(text).is_absolute() || text.find("..") != std::string::npos)
      throw InputError(source_, fmt::format("{} path '{}' must be relative to the directory, without '..'", key, text));
    return text;
  }
  std::string OptionalPath(const char* key) const {
    const nlohmann::json* value = Find(key);
    return value ? Path(*value, key) : std::string();
  }

  double Finite(const nlohmann::json& value, const char* key) const {
    const double v = value.get<double>();
    if (!std::isfinite(v)) throw InputError(source_, fmt::format("{} must be a finite number", key));
    return v;
  }

  std::vector<Eigen::Vector3d> Points3(const nlohmann::json& array, const char* key) const {
    if (!array.is_array()) throw InputError(source_, fmt::format("{} must be an array of [x, y, z] points", key));
    std::vector<Eigen::Vector3d> points;
    points.reserve(array.size());
    for (const nlohmann::json& p : array) {
      if (!p.is_array() || p.size() != 3) throw InputError(source_, fmt::format("{} holds a point that is not [x, y, z]", key));
      points.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
      if (!points.back().allFinite()) throw InputError(source_, fmt::format("{} holds NaN or infinity", key));
    }
    return points;
  }

  Trajectory2d Points2(const nlohmann::json& array, const char* key) const {
    if (!array.is_array()) throw InputError(source_, fmt::format("{} must be an array of [x, z] points", key));
    Trajectory2d points;
    points.reserve(array.size());
    for (const nlohmann::json& p : array) {
      if (!p.is_array() || p.size() != 2) throw InputError(source_, fmt::format("{} holds a point that is not [x, z]", key));
      points.emplace_back(p[0].get<double>(), p[1].get<double>());
      if (!points.back().allFinite()) throw InputError(source_, fmt::format("{} holds NaN or infinity", key));
    }
    return points;
  }

  // The set of plausible futures: at most kMaxPlausibleFutures, each with
  // `points` points in all three frames, weights in [0, 1] summing to 1,
  // classes numbered from 0 and the true future's index inside the set.
  PlausibleFutureSet PlausibleFutures(const nlohmann::json& value, size_t points) const {
    const char* key = "plausible_futures";
    if (points == 0) throw InputError(source_, fmt::format("{} needs a future_world to match", key));
    if (!value.is_object() || !value.contains("futures") || !value.contains("true_index") ||
        !value["futures"].is_array() || !value["true_index"].is_number_integer() ||
        value["true_index"].get<int64_t>() < 0)
      throw InputError(source_, fmt::format("{} must be {{\"true_index\": i, \"futures\": [...]}}", key));
    const nlohmann::json& array = value["futures"];
    if (array.empty() || array.size() > kMaxPlausibleFutures)
      throw InputError(source_, fmt::format("{} must hold 1 to {} futures, not {}", key, kMaxPlausibleFutures, array.size()));
    PlausibleFutureSet set;
    set.true_index = value["true_index"].get<size_t>();
    if (set.true_index >= array.size())
      throw InputError(source_, fmt::format("{}: true_index {} is outside its {} futures", key, set.true_index, array.size()));
    double total = 0.0;
    for (const nlohmann::json& entry : array) {
      if (!entry.is_object()) throw InputError(source_, fmt::format("{} holds a future that is not an object", key));
      PlausibleFuture f;
      f.weight = Finite(entry.at("weight"), "plausible_futures weight");
      if (f.weight < 0.0 || f.weight > 1.0) throw InputError(source_, fmt::format("{}: a weight outside [0, 1]", key));
      total += f.weight;
      const nlohmann::json& route_class = entry.at("class");
      if (!route_class.is_number_integer())
        throw InputError(source_, fmt::format("{}: a class that is not an integer", key));
      f.route_class = static_cast<int>(std::clamp<int64_t>(route_class.get<int64_t>(), -1, 1 << 20));
      if (f.route_class < 0 || static_cast<size_t>(f.route_class) >= array.size())
        throw InputError(source_, fmt::format("{}: class {} is not between 0 and the set's size", key, f.route_class));
      f.destination = entry.at("destination").get<std::string>();
      f.world = Points3(entry.at("world"), "plausible_futures world");
      f.camera = Points3(entry.at("camera"), "plausible_futures camera");
      f.ego = Points2(entry.at("ego"), "plausible_futures ego");
      if (f.world.size() != points || f.camera.size() != points || f.ego.size() != points)
        throw InputError(source_, fmt::format("{}: every future needs {} points in world, camera and ego, as future_world has",
                                              key, points));
      set.futures.push_back(std::move(f));
    }
    if (std::abs(total - 1.0) > 1e-3)
      throw InputError(source_, fmt::format("{}: the weights sum to {:.6f}, not 1", key, total));
    // Classes are numbered 0, 1, ... without gaps; the true future's is 0.
    std::vector<bool> used(set.futures.size(), false);
    for (const PlausibleFuture& f : set.futures) used[static_cast<size_t>(f.route_class)] = true;
    const auto first_unused = std::find(used.begin(), used.end(), false);
    if (std::any_of(first_unused, used.end(), [](bool u) { return u; }))
      throw InputError(source_, fmt::format("{}: the classes skip a number", key));
    if (set.futures[set.true_index].route_class != 0)
      throw InputError(source_, fmt::format("{}: the true future's class must be 0", key));
    return set;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const nlohmann::json& value, const char* key) const {
    if (!value.is_array() || value.size() != N)
      throw InputError(source_, fmt::format("{} must be an array of {} numbers", key, N));
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = value[static_cast<size_t>(i)].get<double>();
    if (!v.allFinite()) throw InputError(source_, fmt::format("{} holds NaN or infinity", key));
    return v;
  }

  // The crowd: at most kMaxPeople, distinct ids from 1, each future with
  // `points` points in all three frames, a box with its corners in order.
  std::vector<RecordPerson> People(const nlohmann::json& value, size_t points) const {
    const char* key = "people";
    if (points == 0) throw InputError(source_, fmt::format("{} needs a future_world to match", key));
    if (!value.is_array()) throw InputError(source_, fmt::format("{} must be an array of people", key));
    if (value.size() > kMaxPeople)
      throw InputError(source_, fmt::format("{} holds {} people, more than {}", key, value.size(), kMaxPeople));
    std::vector<RecordPerson> people;
    for (const nlohmann::json& entry : value) {
      if (!entry.is_object()) throw InputError(source_, fmt::format("{} holds a person that is not an object", key));
      RecordPerson person;
      const nlohmann::json& id = entry.at("id");
      // Ids name instances in 16-bit labels_instance (32768 + id).
      if (!id.is_number_integer() || id.get<int64_t>() < 1 || id.get<int64_t>() > 32767)
        throw InputError(source_, fmt::format("{}: an id that is not an integer from 1 to 32767", key));
      person.id = static_cast<int>(id.get<int64_t>());
      if (!people.empty() && person.id <= people.back().id)
        throw InputError(source_, fmt::format("{}: id {} after id {} (ids are distinct, in increasing order)", key,
                                              person.id, people.back().id));
      person.height_m = Finite(entry.at("height_m"), "people height_m");
      if (person.height_m <= 0.0 || person.height_m > 3.0)
        throw InputError(source_, fmt::format("{}: a height outside (0, 3] m", key));
      person.position_world = Vector<3>(entry.at("position_world"), "people position_world");
      person.velocity_world = Vector<3>(entry.at("velocity_world"), "people velocity_world");
      person.position_camera = Vector<3>(entry.at("position_camera"), "people position_camera");
      person.velocity_camera = Vector<3>(entry.at("velocity_camera"), "people velocity_camera");
      person.position_ego = Vector<2>(entry.at("position_ego"), "people position_ego");
      person.velocity_ego = Vector<2>(entry.at("velocity_ego"), "people velocity_ego");
      person.future_world = Points3(entry.at("future_world"), "people future_world");
      person.future_camera = Points3(entry.at("future_camera"), "people future_camera");
      person.future_ego = Points2(entry.at("future_ego"), "people future_ego");
      if (person.future_world.size() != points || person.future_camera.size() != points ||
          person.future_ego.size() != points)
        throw InputError(source_, fmt::format("{}: every future needs {} points in world, camera and ego, as "
                                              "future_world has",
                                              key, points));
      const nlohmann::json& pixels = entry.at("visible_pixels");
      if (!pixels.is_number_integer() || (!pixels.is_number_unsigned() && pixels.get<int64_t>() < 0))
        throw InputError(source_, fmt::format("{}: visible_pixels must be a count (an integer from 0)", key));
      person.visible_pixels = pixels.get<uint64_t>();
      if (const auto it = entry.find("bbox"); it != entry.end()) {
        if (person.visible_pixels == 0)
          throw InputError(source_, fmt::format("{}: person {} has a bbox but no visible pixels", key, person.id));
        const Eigen::Vector4d box = Vector<4>(*it, "people bbox");
        if (box[0] > box[2] || box[1] > box[3])
          throw InputError(source_, fmt::format("{}: a bbox must be [u_min, v_min, u_max, v_max]", key));
        person.bbox = box;
      }
      people.push_back(std::move(person));
    }
    return people;
  }

  std::optional<GroundPlaneModel> Plane(const char* key) const {
    const nlohmann::json* value = Find(key);
    if (value == nullptr) return std::nullopt;
    try {
      const auto& n = value->at("normal");
      GroundPlaneModel plane;
      plane.normal_camera = Eigen::Vector3d(n.at(0).get<double>(), n.at(1).get<double>(), n.at(2).get<double>());
      plane.eye_height = value->at("eye_height").get<double>();
      if (!plane.normal_camera.allFinite() || std::abs(plane.normal_camera.norm() - 1.0) > 1e-4 ||
          !std::isfinite(plane.eye_height) || plane.eye_height <= 0.0)
        throw InputError(source_, fmt::format("{} needs a unit normal and a positive eye height", key));
      plane.normal_camera.normalize();
      return plane;
    } catch (const nlohmann::json::exception&) {
      throw InputError(source_, fmt::format("{} must be {{\"normal\": [3 numbers], \"eye_height\": h}}", key));
    }
  }

 private:
  const nlohmann::json& json_;
  const std::string& source_;
};

}  // namespace

int PlausibleFutureSet::ClassCount() const {
  int classes = 0;
  for (const PlausibleFuture& f : futures) classes = std::max(classes, f.route_class + 1);
  return classes;
}

nlohmann::json FrameRecord::ToJson() const {
  nlohmann::json j;
  j["frame"] = frame;
  if (unit) j["unit"] = *unit;
  if (number) j["number"] = *number;
  if (time_s) j["time_s"] = *time_s;
  if (scene) j["scene"] = {{"family", scene->family}, {"environment", scene->environment}, {"seed", scene->seed},
                           {"file", scene->file}};
  if (walker_seed) j["walker_seed"] = *walker_seed;
  j["intrinsics"] = IntrinsicsToJson(intrinsics);
  if (baseline_m) j["baseline_m"] = *baseline_m;
  j["world_from_camera"] = RigidToJson(world_from_camera);
  if (wearer) {
    j["eye_height_m"] = wearer->eye_height_m;
    j["gaze_yaw_deg"] = wearer->gaze_yaw_deg;
    j["gaze_pitch_deg"] = wearer->gaze_pitch_deg;
    j["gaze_roll_deg"] = wearer->gaze_roll_deg;
    j["pitch_bin"] = wearer->pitch_bin;
    j["speed_mps"] = wearer->speed_mps;
    j["paused"] = wearer->paused;
  }
  if (crowd) j["crowd"] = *crowd;
  if (ground_plane_camera) j["ground_plane_camera"] = PlaneJson(*ground_plane_camera);
  if (stereo_fit_attempted) {
    j["ground_plane_stereo"] = ground_plane_stereo ? PlaneJson(*ground_plane_stereo) : nlohmann::json(nullptr);
    if (ground_plane_stereo_inlier_ratio) j["ground_plane_stereo_inlier_ratio"] = *ground_plane_stereo_inlier_ratio;
    if (ground_plane_stereo_status)
      j["ground_plane_stereo_status"] = std::string(GroundPlaneStatusName(*ground_plane_stereo_status));
  }
  j["future_rate_hz"] = future_rate_hz;
  j["future_world"] = PointsJson(future_world);
  if (!future_camera.empty()) j["future_camera"] = PointsJson(future_camera);
  if (!future_ego.empty()) {
    nlohmann::json ego = nlohmann::json::array();
    for (const Eigen::Vector2d& p : future_ego) ego.push_back({p.x(), p.y()});
    j["future_ego"] = ego;
  }
  if (plausible_futures) j["plausible_futures"] = PlausibleFuturesJson(*plausible_futures);
  if (people) j["people"] = PeopleJson(*people);
  if (!egospace_exact.empty()) j["egospace_exact"] = egospace_exact;
  // A corpus that fitted a stereo plane and found none stores no stereo map: null says so.
  if (!egospace_stereo.empty())
    j["egospace_stereo"] = egospace_stereo;
  else if (stereo_fit_attempted && !egospace_exact.empty())
    j["egospace_stereo"] = nullptr;
  if (!depth_feature.empty()) j["depth_feature"] = depth_feature;
  if (!labels_egospace.empty()) j["labels_egospace"] = labels_egospace;
  if (!labels_ground.empty()) j["labels_ground"] = labels_ground;
  if (!labels_semantic.empty()) j["labels_semantic"] = labels_semantic;
  if (!labels_instance.empty()) j["labels_instance"] = labels_instance;
  if (label_rays) j["label_rays"] = *label_rays;
  if (!files.empty()) {
    nlohmann::json listed = nlohmann::json::object();
    for (const auto& [key, file] : files) listed[key] = {{"path", file.path}, {"bytes", file.bytes}, {"xxh3", file.xxh3}};
    j["files"] = listed;
  }
  if (!left.empty()) j["left"] = left;
  if (!right.empty()) j["right"] = right;
  if (!depth.empty()) j["depth"] = depth;
  if (depth_scale) j["depth_scale"] = *depth_scale;
  if (!depth_exact.empty()) j["depth_exact"] = depth_exact;
  return j;
}

FrameRecord FrameRecord::FromJson(const nlohmann::json& j, const std::string& source, const fs::path& base_directory) {
  if (!j.is_object()) throw InputError(source, "not a JSON object");
  const RecordReader read(j, source);
  FrameRecord r;
  r.source = source;
  r.base_directory = base_directory;
  try {
    r.frame = read.Need("frame").get<uint64_t>();
    if (const auto* v = read.Find("unit")) r.unit = v->get<std::string>();
    if (const auto* v = read.Find("number")) r.number = v->get<uint64_t>();
    if (const auto* v = read.Find("time_s")) r.time_s = read.Finite(*v, "time_s");
    if (const auto* v = read.Find("scene")) {
      RecordScene scene;
      scene.family = v->at("family").get<std::string>();
      scene.environment = v->at("environment").get<std::string>();
      if (scene.environment != "indoor" && scene.environment != "outdoor")
        throw InputError(source, fmt::format("scene environment '{}' must be indoor or outdoor", scene.environment));
      scene.seed = v->at("seed").get<uint64_t>();
      scene.file = read.Path(v->at("file"), "scene file");
      r.scene = scene;
    }
    if (const auto* v = read.Find("walker_seed")) r.walker_seed = v->get<uint64_t>();
    if (const auto* v = read.Find("crowd")) r.crowd = v->get<uint64_t>();
    if (const auto* v = read.Find("baseline_m")) r.baseline_m = read.Finite(*v, "baseline_m");
    if (read.Has("gaze_pitch_deg")) {
      RecordWearer w;
      w.eye_height_m = read.Finite(read.Need("eye_height_m"), "eye_height_m");
      w.gaze_yaw_deg = read.Finite(read.Need("gaze_yaw_deg"), "gaze_yaw_deg");
      w.gaze_pitch_deg = read.Finite(read.Need("gaze_pitch_deg"), "gaze_pitch_deg");
      w.gaze_roll_deg = read.Finite(read.Need("gaze_roll_deg"), "gaze_roll_deg");
      w.pitch_bin = read.Need("pitch_bin").get<int>();
      w.speed_mps = read.Finite(read.Need("speed_mps"), "speed_mps");
      w.paused = read.Need("paused").get<bool>();
      r.wearer = w;
    }
    r.depth = read.OptionalPath("depth");
    if (const auto* v = read.Find("depth_scale")) r.depth_scale = v->get<double>();
    r.left = read.OptionalPath("left");
    r.right = read.OptionalPath("right");
    r.depth_exact = read.OptionalPath("depth_exact");
    r.egospace_exact = read.OptionalPath("egospace_exact");
    r.egospace_stereo = read.OptionalPath("egospace_stereo");
    r.depth_feature = read.OptionalPath("depth_feature");
    r.labels_egospace = read.OptionalPath("labels_egospace");
    r.labels_ground = read.OptionalPath("labels_ground");
    r.labels_semantic = read.OptionalPath("labels_semantic");
    r.labels_instance = read.OptionalPath("labels_instance");
    if (const auto* v = read.Find("label_rays")) r.label_rays = v->get<uint64_t>();
    if (const auto* v = read.Find("files")) {
      if (!v->is_object()) throw InputError(source, "'files' must be an object of {path, bytes, xxh3} entries");
      for (const auto& [key, entry] : v->items()) {
        TrackedFile file;
        file.path = read.Path(entry.at("path"), "files." + key);
        file.bytes = entry.at("bytes").get<uint64_t>();
        file.xxh3 = entry.at("xxh3").get<std::string>();
        r.files.emplace(key, std::move(file));
      }
    }
    r.future_rate_hz = read.Need("future_rate_hz").get<double>();
    r.future_world = read.Points3(read.Need("future_world"), "future_world");
    if (const auto* v = read.Find("future_camera")) r.future_camera = read.Points3(*v, "future_camera");
    if (const auto* v = read.Find("future_ego")) r.future_ego = read.Points2(*v, "future_ego");
    if (const auto* v = read.Find("plausible_futures"))
      r.plausible_futures = read.PlausibleFutures(*v, r.future_world.size());
    if (const auto* v = read.Find("people")) r.people = read.People(*v, r.future_world.size());
    if (const auto* v = read.Find("ground_plane_stereo_inlier_ratio")) r.ground_plane_stereo_inlier_ratio = v->get<double>();
    if (const auto* v = read.Find("ground_plane_stereo_status")) {
      r.ground_plane_stereo_status = ParseGroundPlaneStatus(v->get<std::string>());
      if (!r.ground_plane_stereo_status)
        throw InputError(source, fmt::format("ground_plane_stereo_status '{}' is none of found, doubtful, no_plane, "
                                             "no_valid_depth", v->get<std::string>()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, fmt::format("a field has the wrong type ({})", e.what()));
  }
  r.intrinsics = IntrinsicsFromJson(read.Need("intrinsics"), source);
  r.world_from_camera = RigidFromJson(read.Need("world_from_camera"), source);
  if (!IsRigid(r.world_from_camera, 1e-5)) throw InputError(source, "world_from_camera is not a rigid transform");
  if (r.people) {
    if (r.crowd && r.people->size() != *r.crowd)
      throw InputError(source, fmt::format("people lists {} people but crowd says {}", r.people->size(), *r.crowd));
    const double pixels = static_cast<double>(r.intrinsics.width) * r.intrinsics.height;
    for (const RecordPerson& person : *r.people) {
      if (static_cast<double>(person.visible_pixels) > pixels)
        throw InputError(source, fmt::format("people: person {} has more visible pixels than the image", person.id));
      if (person.bbox &&
          ((*person.bbox)[0] < -0.5 || (*person.bbox)[1] < -0.5 || (*person.bbox)[2] > r.intrinsics.width - 0.5 ||
           (*person.bbox)[3] > r.intrinsics.height - 0.5))
        throw InputError(source, fmt::format("people: person {}'s bbox leaves the image", person.id));
    }
  }
  if (r.depth_scale && (!std::isfinite(*r.depth_scale) || *r.depth_scale <= 0.0))
    throw InputError(source, "depth_scale must be positive");
  if (!std::isfinite(r.future_rate_hz) || r.future_rate_hz <= 0.0) throw InputError(source, "future_rate_hz must be positive");
  r.ground_plane_camera = read.Plane("ground_plane_camera");
  r.stereo_fit_attempted = read.Has("ground_plane_stereo");
  r.ground_plane_stereo = read.Plane("ground_plane_stereo");
  if (r.depth.empty() && r.egospace_exact.empty() && r.egospace_stereo.empty())
    throw InputError(source, "the record has neither 'depth' nor precomputed EgoSpace maps");
  return r;
}

FrameRecord FrameRecord::Parse(const std::string& line, const std::string& source, const fs::path& base_directory) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded()) throw InputError(source, "not a JSON object");
  return FromJson(j, source, base_directory);
}

const std::vector<RecordField>& FrameRecordFields() {
  static const std::vector<RecordField> fields = {
      {"frame",
       "dataset-wide id (a corpus: unit index x 1,000,000 + frame number; also the RANSAC seed of its stereo plane)"},
      {"unit", "the walk the frame belongs to"},
      {"number", "the frame's number within its unit"},
      {"time_s", "seconds since the walk began"},
      {"scene", "family, environment (indoor/outdoor), seed, file (the scene's mesh)"},
      {"walker_seed", "the walker's seed"},
      {"crowd", "the number of other pedestrians"},
      {"intrinsics", "the left camera: width, height, fx, fy, cx, cy (OpenCV conventions)"},
      {"baseline_m", "the stereo rig's baseline"},
      {"world_from_camera", "4 x 4 row-major, left camera to world"},
      {"eye_height_m", "the true eye height above the ground"},
      {"gaze_yaw_deg", "the true gaze yaw"},
      {"gaze_pitch_deg", "the true gaze pitch, > 0 looks down"},
      {"gaze_roll_deg", "the true gaze roll"},
      {"pitch_bin", "the model's pitch bin of the true pitch"},
      {"speed_mps", "the wearer's speed"},
      {"paused", "whether the wearer stands"},
      {"ground_plane_camera", "the true plane in camera coordinates: normal (up), eye_height"},
      {"ground_plane_stereo", "the plane RANSAC found on the stereo depth (null if none)"},
      {"ground_plane_stereo_inlier_ratio", "the share of sampled points on that plane"},
      {"ground_plane_stereo_status",
       "the fit's status: found, doubtful (confidence below the thresholds), no_plane, no_valid_depth"},
      {"future_rate_hz", "the rate of the future points"},
      {"future_world", "the next 15 s of feet positions, world frame"},
      {"future_camera", "the same, camera frame"},
      {"future_ego", "the same, ego frame (x, z)"},
      {"plausible_futures",
       "every future the wearer could have walked from here: true_index, and per future its weight, homotopy class, "
       "destination kind and points in world, camera and ego frames"},
      {"people",
       "the crowd at this frame, per person: id (labels_instance 32768 + id), height_m, position, velocity (m/s) and "
       "the next 15 s of feet positions in world, camera and ego frames (millimetres), visible_pixels in the left "
       "image, and bbox (u_min, v_min, u_max, v_max: the whole body, clipped to the image) when visible"},
      {"left", "the left image (full mode)"},
      {"right", "the right image (full mode)"},
      {"depth", "the depth image training uses (a corpus: the stereo depth)"},
      {"depth_scale", "metres per stored depth unit"},
      {"depth_exact", "the exact depth image (full mode)"},
      {"egospace_exact", "the EgoSpace map from exact depth in the true ego frame"},
      {"egospace_stereo", "the EgoSpace map from stereo depth in the stereo plane (null if none)"},
      {"depth_feature", "the stereo depth averaged over 32 x 32 blocks (the 2D baselines' retrieval)"},
      {"labels_egospace", "ground labels at the EgoSpace samples"},
      {"labels_ground", "ground labels on the Cartesian raster"},
      {"labels_semantic", "the left image's part label per pixel, 8-bit PNG (full mode)"},
      {"labels_instance", "the left image's instance id per pixel, 16-bit PNG (full mode)"},
      {"label_rays", "the Bullet rays cast for the labels"},
      {"files", "every file of the frame: path, bytes, xxh3"},
  };
  return fields;
}

std::vector<ManifestFile> ManifestsOf(const fs::path& directory) {
  std::error_code error;
  if (!fs::is_directory(directory, error))
    throw InputError(directory.string(), "is not a directory (a corpus or training directory is expected)");
  if (fs::is_regular_file(directory / "manifest.jsonl", error)) return {{directory / "manifest.jsonl", directory}};
  std::vector<ManifestFile> manifests;
  if (fs::is_directory(directory / "episodes", error))
    for (const fs::directory_entry& entry : fs::directory_iterator(directory / "episodes", error))
      if (entry.is_directory() && fs::is_regular_file(entry.path() / "manifest.jsonl", error))
        manifests.push_back({entry.path() / "manifest.jsonl", directory});
  std::sort(manifests.begin(), manifests.end(),
            [](const ManifestFile& a, const ManifestFile& b) { return a.path < b.path; });
  if (manifests.empty()) throw InputError(directory.string(), "holds no manifest.jsonl (nor episodes/*/manifest.jsonl)");
  return manifests;
}

void ForEachFrameRecord(const fs::path& directory, const std::function<void(FrameRecord&& record)>& callback) {
  size_t count = 0;
  JsonLinesPolicy policy;
  policy.max_line_bytes = kMaxRecordBytes;
  for (const ManifestFile& manifest : ManifestsOf(directory))
    ForEachJsonLine(manifest.path, policy, [&](const JsonLine& line) {
      callback(FrameRecord::FromJson(line.value, line.source, manifest.base));
      ++count;
    });
  if (count == 0) throw InputError(directory.string(), "the manifests hold no records");
}

std::vector<FrameRecord> ReadFrameRecords(const fs::path& directory) {
  std::vector<FrameRecord> records;
  ForEachFrameRecord(directory, [&](FrameRecord&& record) { records.push_back(std::move(record)); });
  return records;
}

}  // namespace futureloc::predictor
