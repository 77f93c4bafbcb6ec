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
#include "predictor/depth_input.h"
#include "predictor/egospace.h"

namespace futureloc::eval {
namespace {

std::vector<std::filesystem::path> ManifestsOf(const std::filesystem::path& directory) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(directory, error))
    throw InputError(directory.string(), "is not a directory (a corpus or training directory is expected)");
  std::vector<fs::path> manifests;
  if (fs::is_regular_file(directory / "manifest.jsonl", error)) manifests.push_back(directory / "manifest.jsonl");
  for (const fs::directory_entry& entry : fs::directory_iterator(directory, error)) {
    if (!entry.is_directory() || entry.path().filename().string().rfind("shard-", 0) != 0) continue;
    if (fs::is_regular_file(entry.path() / "manifest.jsonl", error)) manifests.push_back(entry.path() / "manifest.jsonl");
  }
  std::sort(manifests.begin(), manifests.end());
  if (manifests.empty())
    throw InputError(directory.string(), "holds no manifest.jsonl (nor shard-*/manifest.jsonl)");
  return manifests;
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
    const std::string depth = need("depth").get<std::string>();
    if (depth.empty() || std::filesystem::path(depth).is_absolute() || depth.find("..") != std::string::npos)
      throw InputError(source, fmt::format("depth path '{}' must be relative to the directory, without '..'", depth));
    record.depth = base_directory / depth;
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
  if (const auto it = j.find("ground_plane_camera"); it != j.end()) {
    try {
      const auto& n = it->at("normal");
      predictor::GroundPlaneModel plane;
      plane.normal_camera = Eigen::Vector3d(n.at(0).get<double>(), n.at(1).get<double>(), n.at(2).get<double>());
      plane.eye_height = it->at("eye_height").get<double>();
      if (!plane.normal_camera.allFinite() || std::abs(plane.normal_camera.norm() - 1.0) > 1e-4 ||
          !std::isfinite(plane.eye_height) || plane.eye_height <= 0.0)
        throw InputError(source, "ground_plane_camera needs a unit normal and a positive eye height");
      plane.normal_camera.normalize();
      record.ground_plane = plane;
    } catch (const nlohmann::json::exception&) {
      throw InputError(source, "ground_plane_camera must be {\"normal\": [3 numbers], \"eye_height\": h}");
    }
  }
  return record;
}

std::vector<TrainingRecord> ReadTrainingManifest(const std::filesystem::path& directory) {
  std::vector<TrainingRecord> records;
  for (const std::filesystem::path& manifest : ManifestsOf(directory)) {
    const std::string text = ReadFileBytes(manifest, size_t{4} << 30, /*allow_empty=*/true);
    size_t start = 0, line_number = 0;
    while (start < text.size()) {
      size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      ++line_number;
      const std::string line = text.substr(start, end - start);
      start = end + 1;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      records.push_back(ParseTrainingRecord(line, fmt::format("{}:{}", manifest.string(), line_number),
                                            manifest.parent_path()));
    }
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
    predictor::DepthInputOptions depth_options;
    depth_options.scale = record.depth_scale;
    const DepthImage depth = predictor::LoadDepth(record.depth, record.intrinsics, depth_options);
    predictor::EgoFrame frame;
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
    predictor::TrainingSample& sample = samples[i];
    sample.egospace = predictor::ComputeEgoSpace(depth, record.intrinsics, frame, options.egospace).values();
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
