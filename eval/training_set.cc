#include "eval/training_set.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/camera_io.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/log.h"
#include "core/npy.h"
#include "predictor/depth_input.h"
#include "predictor/egospace.h"

namespace futureloc::eval {
namespace {

// One record is a few kilobytes (30 future points and a dozen file entries).
constexpr size_t kMaxRecordBytes = size_t{1} << 20;

// The manifests of a training directory and the directory their paths are
// relative to: DIR/manifest.jsonl (a corpus's index or any training set),
// else every DIR/episodes/*/manifest.jsonl of a corpus not yet indexed.
struct Manifest {
  std::filesystem::path path, base;
};

std::vector<Manifest> ManifestsOf(const std::filesystem::path& directory) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(directory, error))
    throw InputError(directory.string(), "is not a directory (a corpus or training directory is expected)");
  std::vector<Manifest> manifests;
  if (fs::is_regular_file(directory / "manifest.jsonl", error)) return {{directory / "manifest.jsonl", directory}};
  if (fs::is_directory(directory / "episodes", error))
    for (const fs::directory_entry& entry : fs::directory_iterator(directory / "episodes", error))
      if (entry.is_directory() && fs::is_regular_file(entry.path() / "manifest.jsonl", error))
        manifests.push_back({entry.path() / "manifest.jsonl", directory});
  std::sort(manifests.begin(), manifests.end(), [](const Manifest& a, const Manifest& b) { return a.path < b.path; });
  if (manifests.empty())
    throw InputError(directory.string(), "holds no manifest.jsonl (nor episodes/*/manifest.jsonl)");
  return manifests;
}

// A path field relative to the training directory, refusing escapes.
std::filesystem::path RelativePath(const nlohmann::json& value, const char* key, const std::string& source,
                                   const std::filesystem::path& base) {
  if (!value.is_string()) throw InputError(source, fmt::format("'{}' must be a path string", key));
  const std::string text = value.get<std::string>();
  if (text.empty() || std::filesystem::path(text).is_absolute() || text.find("..") != std::string::npos)
    throw InputError(source, fmt::format("{} path '{}' must be relative to the directory, without '..'", key, text));
  return base / text;
}

std::optional<predictor::GroundPlaneModel> PlaneOf(const nlohmann::json& j, const char* key, const std::string& source) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  try {
    const auto& n = it->at("normal");
    predictor::GroundPlaneModel plane;
    plane.normal_camera = Eigen::Vector3d(n.at(0).get<double>(), n.at(1).get<double>(), n.at(2).get<double>());
    plane.eye_height = it->at("eye_height").get<double>();
    if (!plane.normal_camera.allFinite() || std::abs(plane.normal_camera.norm() - 1.0) > 1e-4 ||
        !std::isfinite(plane.eye_height) || plane.eye_height <= 0.0)
      throw InputError(source, fmt::format("{} needs a unit normal and a positive eye height", key));
    plane.normal_camera.normalize();
    return plane;
  } catch (const nlohmann::json::exception&) {
    throw InputError(source, fmt::format("{} must be {{\"normal\": [3 numbers], \"eye_height\": h}}", key));
  }
}

}  // namespace

TrainingRecord ParseTrainingRecord(const std::string& line, const std::string& source,
                                   const std::filesystem::path& base_directory) {
  const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(source, "not a JSON object");
  const auto need = [&](const char* key) -> const nlohmann::json& {
    const auto it = j.find(key);
    if (it == j.end()) throw InputError(source, fmt::format("the record has no '{}'", key));
    return *it;
  };
  TrainingRecord record;
  record.source = source;
  try {
    record.frame = need("frame").get<uint64_t>();
    if (j.contains("depth")) record.depth = RelativePath(j["depth"], "depth", source, base_directory);
    if (j.contains("egospace_exact") && !j["egospace_exact"].is_null())
      record.egospace_exact = RelativePath(j["egospace_exact"], "egospace_exact", source, base_directory);
    if (j.contains("egospace_stereo") && !j["egospace_stereo"].is_null())
      record.egospace_stereo = RelativePath(j["egospace_stereo"], "egospace_stereo", source, base_directory);
    record.has_stereo_plane_field = j.contains("ground_plane_stereo");
    record.depth_scale = j.value("depth_scale", 0.001);
    record.future_rate_hz = need("future_rate_hz").get<double>();
    for (const nlohmann::json& p : need("future_world")) {
      if (!p.is_array() || p.size() != 3) throw InputError(source, "future_world holds a point that is not [x, y, z]");
      record.future_world.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, fmt::format("a field has the wrong type ({})", e.what()));
  }
  record.intrinsics = IntrinsicsFromJson(need("intrinsics"), source);
  record.world_from_camera = RigidFromJson(need("world_from_camera"), source);
  if (!IsRigid(record.world_from_camera, 1e-5)) throw InputError(source, "world_from_camera is not a rigid transform");
  if (!std::isfinite(record.depth_scale) || record.depth_scale <= 0.0)
    throw InputError(source, "depth_scale must be positive");
  if (!std::isfinite(record.future_rate_hz) || record.future_rate_hz <= 0.0)
    throw InputError(source, "future_rate_hz must be positive");
  for (const Eigen::Vector3d& p : record.future_world)
    if (!p.allFinite()) throw InputError(source, "future_world holds NaN or infinity");
  record.ground_plane = PlaneOf(j, "ground_plane_camera", source);
  record.ground_plane_stereo = PlaneOf(j, "ground_plane_stereo", source);
  if (record.depth.empty() && !record.egospace_exact && !record.egospace_stereo)
    throw InputError(source, "the record has neither 'depth' nor precomputed EgoSpace maps");
  return record;
}

std::vector<TrainingRecord> ReadTrainingManifest(const std::filesystem::path& directory) {
  std::vector<TrainingRecord> records;
  for (const Manifest& manifest : ManifestsOf(directory)) {
    // Streamed: a paper-size manifest is 350 MB, and only its records are kept.
    ForEachLine(manifest.path, kMaxRecordBytes, [&](std::string_view line, size_t line_number) {
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) return;
      records.push_back(ParseTrainingRecord(std::string(line),
                                            fmt::format("{}:{}", manifest.path.string(), line_number), manifest.base));
    });
  }
  if (records.empty()) throw InputError(directory.string(), "the manifests hold no records");
  return records;
}

Eigen::VectorXd FutureInEgoFrame(const std::vector<Eigen::Vector3d>& future_world, const Rigid3& world_from_camera,
                                 const predictor::EgoFrame& frame, int points) {
  FL_CHECK(static_cast<int>(future_world.size()) >= points);
  const Rigid3 ego_from_world = frame.ego_from_camera() * world_from_camera.inverse();
  Eigen::VectorXd future(2 * points);
  for (int i = 0; i < points; ++i) {
    const Eigen::Vector3d p = ego_from_world * future_world[static_cast<size_t>(i)];
    future(2 * i) = p.x();
    future(2 * i + 1) = p.z();
  }
  return future;
}

void ParallelFor(size_t count, int threads, const std::function<void(size_t)>& body) {
  std::atomic<size_t> next{0};
  std::mutex mutex;
  size_t failed_index = count;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (i < failed_index) {
          failed_index = i;
          failure = std::current_exception();
        }
      }
    }
  };
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(std::min<size_t>(count, 64))));
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

namespace {

// A stored EgoSpace map (.npy, float32, radial x angular, values in [0, phi_max]).
std::vector<float> LoadStoredMap(const std::filesystem::path& path, const predictor::EgoSpaceOptions& options) {
  const Image<float> map = NpyToFloatImage(ReadNpy(path, size_t{64} << 20), path.string());
  if (map.width() != options.angular_samples || map.height() != options.radial_samples)
    throw InputError(path.string(), fmt::format("an EgoSpace map of {} x {}; the model uses {} x {}", map.height(),
                                                map.width(), options.radial_samples, options.angular_samples));
  std::vector<float> values(map.data(), map.data() + map.size());
  for (float v : values)
    if (!(v >= 0.0f && v <= options.phi_max + 1e-6)) throw InputError(path.string(), "holds a value outside [0, phi_max]");
  return values;
}

}  // namespace

std::vector<predictor::TrainingSample> BuildTrainingSamples(const std::vector<TrainingRecord>& records,
                                                            const SampleBuildOptions& options,
                                                            SampleBuildReport* report) {
  options.egospace.Check();
  options.trajectory.Check();
  options.ground.Check();
  const int f = options.trajectory.Points();
  enum class Outcome { kUsed, kShort, kNoPlane };
  std::vector<Outcome> outcomes(records.size(), Outcome::kUsed);
  std::vector<predictor::TrainingSample> samples(records.size());
  ParallelFor(records.size(), options.threads, [&](size_t i) {
    const TrainingRecord& record = records[i];
    if (std::abs(record.future_rate_hz - options.trajectory.rate_hz) > 1e-9)
      throw InputError(record.source, fmt::format("future_rate_hz {} differs from the model's {} Hz",
                                                  record.future_rate_hz, options.trajectory.rate_hz));
    if (static_cast<int>(record.future_world.size()) < f) {
      outcomes[i] = Outcome::kShort;
      return;
    }
    predictor::TrainingSample& sample = samples[i];
    predictor::EgoFrame frame;
    // A corpus's precomputed map, with the plane it was computed in: the true
    // one for the exact map, the one RANSAC found on the stereo depth for the
    // stereo map (as at test time).
    const std::optional<std::filesystem::path>& stored =
        options.use_record_ground_plane ? record.egospace_exact : record.egospace_stereo;
    if (stored && !options.use_depth) {
      const std::optional<predictor::GroundPlaneModel>& plane =
          options.use_record_ground_plane ? record.ground_plane : record.ground_plane_stereo;
      if (!plane) {
        if (options.use_record_ground_plane) throw InputError(record.source, "the record has no ground_plane_camera");
        outcomes[i] = Outcome::kNoPlane;
        return;
      }
      frame = predictor::EgoFrame::FromGroundPlane(*plane);
      sample.egospace = LoadStoredMap(*stored, options.egospace);
    } else {
      // The corpus fitted the plane on this frame's stereo depth and found
      // none, so it stored no map: the frame has no ground plane, as a fit
      // here would find (a feature-only corpus has no depth to try again).
      if (!options.use_depth && !options.use_record_ground_plane && record.has_stereo_plane_field &&
          !record.ground_plane_stereo) {
        outcomes[i] = Outcome::kNoPlane;
        return;
      }
      if (record.depth.empty()) throw InputError(record.source, "the record has no 'depth' to compute its map from");
      if (!options.use_record_ground_plane && record.has_stereo_plane_field && !record.ground_plane_stereo && stored) {
        outcomes[i] = Outcome::kNoPlane;
        return;
      }
      predictor::DepthInputOptions depth_options;
      depth_options.scale = record.depth_scale;
      const DepthImage depth = predictor::LoadDepth(record.depth, record.intrinsics, depth_options);
      if (options.use_record_ground_plane) {
        if (!record.ground_plane) throw InputError(record.source, "the record has no ground_plane_camera");
        frame = predictor::EgoFrame::FromGroundPlane(*record.ground_plane);
      } else {
        predictor::GroundPlaneOptions ground = options.ground;
        ground.seed = record.frame;
        const predictor::GroundPlaneResult fit = predictor::FitGroundPlane(depth, record.intrinsics, ground);
        if (!fit.found()) {
          outcomes[i] = Outcome::kNoPlane;
          return;
        }
        frame = predictor::EgoFrame::FromGroundPlane(fit.plane);
      }
      sample.egospace = predictor::ComputeEgoSpace(depth, record.intrinsics, frame, options.egospace).values();
    }
    sample.trajectory = FutureInEgoFrame(record.future_world, record.world_from_camera, frame, f);
    sample.pitch = frame.pitch;
    sample.id = record.frame;
  });
  SampleBuildReport counts;
  std::vector<predictor::TrainingSample> used;
  for (size_t i = 0; i < records.size(); ++i) {
    if (outcomes[i] == Outcome::kUsed) {
      used.push_back(std::move(samples[i]));
      ++counts.used;
    } else if (outcomes[i] == Outcome::kShort) {
      ++counts.short_future;
    } else {
      ++counts.no_ground_plane;
    }
  }
  if (report) *report = counts;
  return used;
}

}  // namespace futureloc::eval
