// The paper's method on the command line: futureloc stereo, egospace, train
// and predict. These need no scene, renderer or simulation: they run on any
// camera's depth or stereo pair.
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "core/camera_io.h"
#include "core/color_map.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/geometry.h"
#include "core/image_io.h"
#include "core/log.h"
#include "core/npy.h"
#include "eval/training_set.h"
#include "predictor/depth_input.h"
#include "predictor/discovery.h"
#include "predictor/figures.h"
#include "predictor/predictor.h"
#include "predictor/stereo.h"

namespace futureloc::app {
namespace {

// glibc keeps freed small blocks in its heap; malloc_trim hands the whole
// pages among them back to the system, so that the next large allocation
// (the encoded model file) does not add to the peak.
void ReleaseFreedMemory() { malloc_trim(0); }

namespace fs = std::filesystem;
using predictor::EgoFrame;

// ---- Shared option groups ---------------------------------------------------

struct PriorFlags {
  std::string gravity;  // gx,gy,gz in camera coordinates
  double pitch_prior_deg = 0.0, roll_prior_deg = 0.0;
  double max_normal_angle_deg = 45.0;
  std::string eye_height_range = "1.2,2.0";
  uint64_t seed = 0;

  predictor::GroundPlaneOptions ToOptions() const {
    predictor::GroundPlaneOptions o;
    if (!gravity.empty()) {
      const std::vector<double> g = ParseNumberList(gravity, 3, "--gravity");
      o.gravity_camera = Eigen::Vector3d(g[0], g[1], g[2]);
    }
    o.prior_pitch_deg = pitch_prior_deg;
    o.prior_roll_deg = roll_prior_deg;
    o.max_normal_angle_deg = max_normal_angle_deg;
    const std::vector<double> range = ParseNumberList(eye_height_range, 2, "--eye-height-range");
    o.min_eye_height = range[0];
    o.max_eye_height = range[1];
    o.seed = seed;
    try {
      o.Check();
    } catch (const InputError& e) {
      throw UsageError(e.what());
    }
    return o;
  }
};

void AddPriorFlags(CLI::App* cmd, PriorFlags& f) {
  cmd->add_option("--gravity", f.gravity, "gravity gx,gy,gz in camera coordinates (an IMU); overrides the pitch/roll prior");
  cmd->add_option("--pitch-prior", f.pitch_prior_deg, "expected camera pitch, degrees (positive looks down)")
      ->capture_default_str();
  cmd->add_option("--roll-prior", f.roll_prior_deg, "expected camera roll, degrees")->capture_default_str();
  cmd->add_option("--max-normal-angle", f.max_normal_angle_deg,
                  "largest angle between the ground normal and the expected up, degrees")
      ->capture_default_str();
  cmd->add_option("--eye-height-range", f.eye_height_range, "camera height above the ground, MIN,MAX metres")
      ->capture_default_str();
  cmd->add_option("--ransac-seed", f.seed, "seed of the plane fit's sampling")->check(kSeed)->capture_default_str();
}

struct DepthFlags {
  std::string depth, intrinsics;
  double depth_scale = 0.0;  // 0: the format's default
  bool disparity = false;
  double baseline = 0.0;
  std::string left, right, matcher = "sgbm";
};

struct DepthInput {
  DepthImage depth;
  PinholeCamera camera;
  ImageRgb8 image;  // the left image when stereo, else empty
};

predictor::StereoOptions StereoOptionsFor(const std::string& matcher) {
  predictor::StereoOptions options;
  const auto parsed = predictor::ParseStereoMatcher(matcher);
  if (!parsed) throw UsageError(fmt::format("--matcher must be sgbm or dp, not '{}'", matcher));
  options.matcher = *parsed;
  return options;
}

void CheckPairSize(const ImageRgb8& left, const ImageRgb8& right, const std::string& left_path,
                   const std::string& right_path) {
  if (left.width() != right.width() || left.height() != right.height())
    throw InputError(right_path, fmt::format("the stereo pair differs in size: {} is {}x{}, {} is {}x{}", left_path,
                                             left.width(), left.height(), right_path, right.width(), right.height()));
}

// Depth from --depth (a depth or disparity image) or from --left/--right.
DepthInput LoadDepthInput(const DepthFlags& f) {
  DepthInput input;
  const bool from_depth = !f.depth.empty(), from_stereo = !f.left.empty() || !f.right.empty();
  if (from_depth == from_stereo) throw UsageError("give either --depth or --left and --right");
  if (f.intrinsics.empty()) throw UsageError("--intrinsics is required");
  input.camera = predictor::LoadIntrinsics(f.intrinsics);
  if (from_depth) {
    predictor::DepthInputOptions options;
    if (f.depth_scale != 0.0) options.scale = f.depth_scale;
    options.disparity = f.disparity;
    if (f.baseline != 0.0) options.baseline = f.baseline;
    input.depth = predictor::LoadDepth(f.depth, input.camera, options);
    return input;
  }
  if (f.left.empty() || f.right.empty()) throw UsageError("stereo input needs both --left and --right");
  if (!(f.baseline > 0.0)) throw UsageError("stereo input needs --baseline (metres, e.g. 0.1)");
  const predictor::StereoOptions options = StereoOptionsFor(f.matcher);
  input.image = ReadPngRgb8(f.left);
  const ImageRgb8 right = ReadPngRgb8(f.right);
  CheckPairSize(input.image, right, f.left, f.right);
  if (input.image.width() != input.camera.width || input.image.height() != input.camera.height)
    throw InputError(f.left, fmt::format("the image is {}x{} but the intrinsics {} are for {}x{}", input.image.width(),
                                         input.image.height(), f.intrinsics, input.camera.width, input.camera.height));
  const Image<float> disparity = predictor::ComputeDisparity(input.image, right, options);
  input.depth = predictor::DisparityToDepth(disparity, input.camera.fx, f.baseline);
  predictor::RequireValidDepth(input.depth, f.left + " + " + f.right + " (stereo)");
  return input;
}

void AddDepthFlags(CLI::App* cmd, DepthFlags& f, bool allow_stereo) {
  cmd->add_option("--depth", f.depth, "depth image: 16-bit PNG (mm), 8-bit PNG with --depth-scale, .npy or .exr (m)");
  cmd->add_option("--intrinsics", f.intrinsics, "camera intrinsics: JSON or OpenCV calibration YAML/XML");
  cmd->add_option("--depth-scale", f.depth_scale, "metres per stored unit (default 0.001 for integer images, 1 for float)");
  cmd->add_flag("--disparity", f.disparity, "the --depth file holds disparity in pixels (needs --baseline)");
  cmd->add_option("--baseline", f.baseline, "stereo baseline, metres");
  if (allow_stereo) {
    cmd->add_option("--left", f.left, "left image of a rectified stereo pair (PNG)");
    cmd->add_option("--right", f.right, "right image (PNG)");
    cmd->add_option("--matcher", f.matcher, "stereo matcher: sgbm or dp")->capture_default_str();
  }
}

nlohmann::ordered_json GroundPlaneJson(const predictor::GroundPlaneResult& ground) {
  nlohmann::ordered_json j;
  j["status"] = std::string(predictor::GroundPlaneStatusName(ground.status));
  if (!ground.found()) {
    j["message"] = ground.message;
    return j;
  }
  const EgoFrame frame = EgoFrame::FromGroundPlane(ground.plane);
  const Eigen::Vector3d& n = ground.plane.normal_camera;
  j["normal_camera"] = {n.x(), n.y(), n.z()};
  j["eye_height_m"] = ground.plane.eye_height;
  j["camera_pitch_deg"] = RadToDeg(frame.pitch);
  j["camera_roll_deg"] = RadToDeg(frame.roll);
  j["inlier_ratio"] = ground.inlier_ratio;
  j["inliers"] = ground.inliers;
  j["sampled_points"] = ground.sampled_points;
  j["camera_from_ego"] = RigidToJson(frame.camera_from_ego);
  j["convention"] = "camera: OpenCV (x right, y down, z forward); ego: origin at the feet, Y up along the normal, "
                    "Z the gaze projected on the ground, X = Y x Z (the wearer's left); normal . p + eye_height = 0";
  return j;
}

void WriteEgoSpace(const fs::path& out, const predictor::EgoSpaceMap& map) {
  const predictor::EgoSpaceOptions& o = map.options();
  WriteNpy(out / "egospace.npy", map.values(),
           {static_cast<size_t>(o.radial_samples), static_cast<size_t>(o.angular_samples)});
  const predictor::GroundRaster raster{0.1, 12.0, 0.0, o.r_max};
  WritePng(out / "egospace.png", predictor::DrawEgoSpaceFigure(map, raster, 3, {}, nullptr));
  WritePng(out / "egospace_polar.png", predictor::DrawEgoSpacePolar(map, 12));
}

nlohmann::ordered_json EgoSpaceJson(const predictor::EgoSpaceOptions& o) {
  return {{"file", "egospace.npy"},
          {"shape", {o.radial_samples, o.angular_samples}},
          {"r_min_m", o.r_min},
          {"r_max_m", o.r_max},
          {"theta_min_rad", o.theta_min},
          {"theta_max_rad", o.theta_max},
          {"phi_max_m", o.phi_max},
          {"layout", "row i: r_i with 1/r_i uniform from 1/r_min (i = 0) to 1/r_max; column j: theta_j uniform from "
                     "theta_min (j = 0, the wearer's right) to theta_max; x = r cos(theta), z = r sin(theta)"}};
}

// ---- futureloc stereo --------------------------------------------------------

struct StereoFlags {
  std::string left, right, matcher = "sgbm", intrinsics, output;
  double baseline = 0.0;
  int num_disparities = 96;
};

void RunStereo(const StereoFlags& f) {
  predictor::StereoOptions options = StereoOptionsFor(f.matcher);
  options.sgbm.num_disparities = f.num_disparities;
  options.dp.num_disparities = f.num_disparities;
  if ((f.baseline > 0.0) != !f.intrinsics.empty())
    throw UsageError("metric depth needs both --baseline and --intrinsics (or neither, for disparity only)");
  const ImageRgb8 left = ReadPngRgb8(f.left), right = ReadPngRgb8(f.right);
  CheckPairSize(left, right, f.left, f.right);
  PinholeCamera camera;
  if (!f.intrinsics.empty()) {
    camera = predictor::LoadIntrinsics(f.intrinsics);
    if (camera.width != left.width() || camera.height != left.height())
      throw InputError(f.intrinsics, fmt::format("the intrinsics are for {}x{} but the images are {}x{}", camera.width,
                                                 camera.height, left.width(), left.height()));
  }
  const auto start = std::chrono::steady_clock::now();
  const Image<float> disparity = predictor::ComputeDisparity(left, right, options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const fs::path out(f.output);
  EnsureDirectory(out);
  WriteNpy(out / "disparity.npy", disparity);
  size_t valid = 0;
  for (float d : disparity.values()) valid += d > 0.0f;
  WritePng(out / "disparity.png", ColorizeScalar(disparity, 0.0f, static_cast<float>(f.num_disparities), 0.0f));
  nlohmann::ordered_json summary;
  summary["matcher"] = std::string(predictor::StereoMatcherName(options.matcher));
  summary["num_disparities"] = f.num_disparities;
  summary["width"] = left.width();
  summary["height"] = left.height();
  summary["valid_fraction"] = static_cast<double>(valid) / static_cast<double>(disparity.size());
  summary["milliseconds"] = ms;
  summary["disparity_npy"] = "float32 pixels of the left image, subpixel; 0 = invalid";
  if (f.baseline > 0.0) {
    const DepthImage depth = predictor::DisparityToDepth(disparity, camera.fx, f.baseline);
    WriteNpy(out / "depth.npy", depth);
    WritePng(out / "depth_mm.png", DepthToMillimetres(depth));
    WritePng(out / "depth.png", ColorizeDepth(depth));
    summary["baseline_m"] = f.baseline;
    summary["depth_npy"] = "float32 metres along the optical axis = fx * baseline / disparity; 0 = invalid";
  }
  AtomicWriteFile(out / "stereo.json", summary.dump(2) + "\n");
  std::printf("%s\n", summary.dump().c_str());
  LogInfo("wrote {}: {} disparity, {:.1f}% valid, {:.0f} ms", out.string(), summary["matcher"].get<std::string>(),
          100.0 * summary["valid_fraction"].get<double>(), ms);
}

// ---- futureloc egospace ------------------------------------------------------

struct EgoSpaceFlags {
  DepthFlags depth;
  PriorFlags priors;
  std::string output;
};

void RunEgoSpace(const EgoSpaceFlags& f) {
  const predictor::GroundPlaneOptions ground_options = f.priors.ToOptions();
  const DepthInput input = LoadDepthInput(f.depth);
  const predictor::GroundPlaneResult ground = predictor::FitGroundPlane(input.depth, input.camera, ground_options);
  nlohmann::ordered_json result;
  result["ground_plane"] = GroundPlaneJson(ground);
  if (!ground.found()) {
    throw InputError(f.depth.depth.empty() ? f.depth.left : f.depth.depth,
                     fmt::format("no ground plane found: {} (see --pitch-prior, --max-normal-angle, --eye-height-range)",
                                 ground.message));
  }
  const EgoFrame frame = EgoFrame::FromGroundPlane(ground.plane);
  const predictor::EgoSpaceMap map = predictor::ComputeEgoSpace(input.depth, input.camera, frame);
  const fs::path out(f.output);
  EnsureDirectory(out);
  WriteEgoSpace(out, map);
  result["egospace"] = EgoSpaceJson(map.options());
  AtomicWriteFile(out / "ground_plane.json", result.dump(2) + "\n");
  std::printf("%s\n", result["ground_plane"].dump().c_str());
  LogInfo("ground plane: eye height {:.3f} m, pitch {:.2f} deg, roll {:.2f} deg, {:.0f}% inliers; wrote {}",
          ground.plane.eye_height, RadToDeg(frame.pitch), RadToDeg(frame.roll), 100.0 * ground.inlier_ratio,
          out.string());
}

// ---- futureloc train ---------------------------------------------------------

struct TrainFlags {
  std::string corpus, output, basis = "pca", ground_plane = "estimate", pitch_bins = "9,21";
  int components = 0, threads = 2, projection_dims = predictor::ModelOptions().projection_dims;
  bool from_depth = false;
  double variance = 0.99;
  PriorFlags priors;
};

void RunTrain(const TrainFlags& f) {
  RequireExtension(f.output, ".flm", "the model file");
  predictor::ModelOptions options;
  if (f.basis != "pca" && f.basis != "dct") throw UsageError(fmt::format("--basis must be pca or dct, not '{}'", f.basis));
  options.basis = f.basis == "pca" ? predictor::BasisKind::kPca : predictor::BasisKind::kDct;
  options.components = f.components;
  options.variance_target = f.variance;
  options.projection_dims = f.projection_dims;
  options.pitch_bins.edges_deg = ParseNumberList(f.pitch_bins, static_cast<size_t>(std::count(f.pitch_bins.begin(),
                                                                                            f.pitch_bins.end(), ',') + 1),
                                                 "--pitch-bins");
  if (f.ground_plane != "estimate" && f.ground_plane != "record")
    throw UsageError(fmt::format("--ground-plane must be estimate or record, not '{}'", f.ground_plane));
  if (f.threads < 1 || f.threads > 256) throw UsageError("--threads must lie in [1, 256]");
  try {
    options.Check();
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  eval::SampleBuildOptions build;
  build.egospace = options.egospace;
  build.trajectory = options.trajectory;
  build.ground = f.priors.ToOptions();
  build.use_record_ground_plane = f.ground_plane == "record";
  build.use_depth = f.from_depth;
  build.threads = f.threads;
  PrepareOutputFile(f.output);
  // Memory (docs/reliability.md): the records are freed once the samples are
  // built, and the samples once the model is, before it is encoded.
  eval::SampleBuildReport report;
  std::vector<predictor::TrainingSample> samples;
  {
    const std::vector<eval::TrainingRecord> records = eval::ReadTrainingManifest(f.corpus);
    LogInfo("{}: {} records; computing EgoSpace maps on {} threads", f.corpus, records.size(), f.threads);
    samples = eval::BuildTrainingSamples(records, build, &report);
  }
  if (report.short_future) LogInfo("skipped {} records whose future is shorter than {} s", report.short_future,
                                   options.trajectory.horizon_s);
  if (report.no_ground_plane) LogWarning("skipped {} records without a ground plane", report.no_ground_plane);
  const predictor::Model model = predictor::Model::Train(samples, options);
  std::vector<predictor::TrainingSample>().swap(samples);
  ReleaseFreedMemory();
  model.Save(f.output);
  nlohmann::ordered_json summary;
  summary["model"] = f.output;
  summary["samples"] = model.size();
  summary["skipped_short_future"] = report.short_future;
  summary["skipped_no_ground_plane"] = report.no_ground_plane;
  nlohmann::json bins = nlohmann::json::array();
  for (const predictor::ModelBin& bin : model.bins()) bins.push_back(bin.size());
  summary["samples_per_pitch_bin"] = bins;
  summary["basis"] = std::string(predictor::BasisKindName(model.basis().kind()));
  summary["components"] = model.basis().components();
  summary["explained_variance"] = model.basis().cumulative_explained()(model.basis().components() - 1);
  summary["median_speed_m_s"] = model.median_speed();
  std::printf("%s\n", summary.dump().c_str());
  LogInfo("wrote {}: {} samples, {} {} bases", f.output, model.size(), model.basis().components(), f.basis);
}

// ---- futureloc predict -------------------------------------------------------

struct PredictFlags {
  std::string model, image, truth, output;
  DepthFlags depth;
  PriorFlags priors;
  int k = 100;
  bool no_optimize = false;
  double sigma = 0.5;
};

std::vector<Eigen::Vector2d> ReadTruth(const std::string& path, const EgoFrame& frame) {
  const std::string text = ReadFileBytes(path, size_t{64} << 20);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("future_camera") || !j["future_camera"].is_array())
    throw InputError(path, "expected a JSON object with \"future_camera\": [[x, y, z], ...] (camera frame, metres)");
  std::vector<Eigen::Vector2d> truth;
  const Rigid3 ego_from_camera = frame.ego_from_camera();
  for (const nlohmann::json& p : j["future_camera"]) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputError(path, "future_camera holds a point that is not [x, y, z]");
    const Eigen::Vector3d c(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!c.allFinite()) throw InputError(path, "future_camera holds NaN or infinity");
    const Eigen::Vector3d e = ego_from_camera * c;
    truth.emplace_back(e.x(), e.z());
  }
  return truth;
}

void RunPredict(const PredictFlags& f) {
  predictor::PredictOptions options;
  options.k = f.k;
  options.optimize = !f.no_optimize;
  options.ground = f.priors.ToOptions();
  options.discovery.sigma = f.sigma;
  try {
    options.Check();
  } catch (const InputError& e) {
    throw UsageError(e.what());
  }
  const predictor::Model model = predictor::Model::Load(f.model);
  DepthInput input = LoadDepthInput(f.depth);
  if (!f.image.empty()) {
    input.image = ReadPngRgb8(f.image);
    if (input.image.width() != input.camera.width || input.image.height() != input.camera.height)
      throw InputError(f.image, fmt::format("the image is {}x{} but the intrinsics are for {}x{}", input.image.width(),
                                            input.image.height(), input.camera.width, input.camera.height));
  }
  const predictor::Prediction prediction = predictor::PredictFromDepth(model, input.depth, input.camera, options);
  nlohmann::ordered_json result;
  result["format"] = "futureloc-prediction";
  result["version"] = 1;
  result["model"] = f.model;
  result["ground_plane"] = GroundPlaneJson(prediction.ground);
  if (!prediction.ok()) {
    throw InputError(f.depth.depth.empty() ? f.depth.left : f.depth.depth,
                     fmt::format("no ground plane found: {} (see --pitch-prior, --max-normal-angle, --eye-height-range)",
                                 prediction.ground.message));
  }
  const EgoFrame& frame = prediction.frame;
  std::vector<Eigen::Vector2d> truth;
  if (!f.truth.empty()) truth = ReadTruth(f.truth, frame);
  const fs::path out(f.output);
  EnsureDirectory(out);
  result["pitch_bin"] = prediction.pitch_bin;
  result["searched_pitch_bin"] = prediction.searched_bin;
  result["optimized"] = options.optimize;
  result["trajectory_rate_hz"] = model.options().trajectory.rate_hz;
  result["trajectory_horizon_s"] = model.options().trajectory.horizon_s;
  nlohmann::json trajectories = nlohmann::json::array();
  std::vector<predictor::Trajectory2d> paths;
  for (size_t rank = 0; rank < prediction.trajectories.size(); ++rank) {
    const predictor::PredictedTrajectory& t = prediction.trajectories[rank];
    nlohmann::json ego = nlohmann::json::array(), camera = nlohmann::json::array();
    for (const Eigen::Vector2d& p : t.points) {
      ego.push_back({p.x(), p.y()});
      const Eigen::Vector3d c = frame.CameraFromGround(p.x(), p.y());
      camera.push_back({c.x(), c.y(), c.z()});
    }
    trajectories.push_back({{"rank", rank},
                            {"training_sample", t.sample_id},
                            {"map_distance", t.map_distance},
                            {"initial_cost", t.initial_cost},
                            {"cost", t.cost},
                            {"iterations", t.iterations},
                            {"ego_xz", ego},
                            {"camera_xyz", camera}});
    paths.push_back(t.points);
  }
  result["trajectories"] = trajectories;
  const predictor::OccludedSpace& space = prediction.occluded;
  WriteNpy(out / "psi.npy", space.psi);
  WriteNpy(out / "psi_support.npy", space.support);
  result["psi"] = {{"file", "psi.npy"},
                   {"support_file", "psi_support.npy"},
                   {"sigma_m", options.discovery.sigma},
                   {"cell_m", space.raster.cell},
                   {"x_extent_m", space.raster.x_extent},
                   {"z_min_m", space.raster.z_min},
                   {"z_max_m", space.raster.z_max},
                   {"layout", "row 0 is the far end (z = z_max), column 0 the far left (x = +x_extent); cell (c, r) "
                              "has its centre at x = x_extent - (c + 0.5) cell, z = z_max - (r + 0.5) cell"}};
  result["egospace"] = EgoSpaceJson(prediction.egospace.options());
  result["timings_ms"] = {{"ground_plane", prediction.times.ground_plane_ms},
                          {"egospace", prediction.times.egospace_ms},
                          {"retrieval", prediction.times.retrieval_ms},
                          {"optimisation", prediction.times.optimisation_ms},
                          {"discovery", prediction.times.discovery_ms},
                          {"total", prediction.times.total_ms()}};
  WriteEgoSpace(out, prediction.egospace);
  const predictor::GroundRaster raster{0.1, 12.0, 0.0, 20.0};
  WritePng(out / "egospace_trajectories.png",
           predictor::DrawEgoSpaceFigure(prediction.egospace, raster, 3, paths, truth.empty() ? nullptr : &truth));
  const ImageRgb8 background =
      input.image.empty() ? ColorizeDepth(input.depth) : predictor::Desaturate(input.image);
  WritePng(out / "trajectories_on_image.png",
           predictor::DrawTrajectoriesOnImage(background, input.camera, frame, paths, truth.empty() ? nullptr : &truth));
  const Image<float> psi_image = predictor::ReprojectToImage(space, input.camera, frame);
  WritePng(out / "psi_on_image.png", predictor::DrawPsiOverImage(background, psi_image,
                                                                 static_cast<float>(model.options().egospace.phi_max)));
  AtomicWriteFile(out / "prediction.json", result.dump(2) + "\n");
  std::printf("%s\n", nlohmann::json({{"output", out.string()},
                                      {"trajectories", prediction.trajectories.size()},
                                      {"pitch_bin", prediction.pitch_bin},
                                      {"eye_height_m", frame.eye_height},
                                      {"camera_pitch_deg", RadToDeg(frame.pitch)},
                                      {"total_ms", prediction.times.total_ms()}})
                          .dump()
                          .c_str());
  LogInfo("predicted {} trajectories in {:.1f} ms (pitch bin {}); wrote {}", prediction.trajectories.size(),
          prediction.times.total_ms(), prediction.pitch_bin, out.string());
}

}  // namespace

void RegisterPredictorCommands(CLI::App& app, Action& action) {
  {
    auto f = std::make_shared<StereoFlags>();
    CLI::App* cmd = app.add_subcommand("stereo", "disparity (and metric depth, given the rig) from a rectified stereo pair");
    cmd->add_option("--left", f->left, "left image (PNG)")->required();
    cmd->add_option("--right", f->right, "right image (PNG)")->required();
    cmd->add_option("--matcher", f->matcher, "sgbm (OpenCV's semi-global matching) or dp (the paper's scan-line DP)")
        ->capture_default_str();
    cmd->add_option("--num-disparities", f->num_disparities, "disparity search range in pixels (a multiple of 16)")
        ->capture_default_str();
    cmd->add_option("--baseline", f->baseline, "stereo baseline, metres (with --intrinsics: write depth)");
    cmd->add_option("--intrinsics", f->intrinsics, "left camera intrinsics (JSON or OpenCV YAML)");
    cmd->add_option("-o,--output", f->output, "output directory")->required();
    cmd->callback([f, &action] { action = [f] { RunStereo(*f); }; });
  }
  {
    auto f = std::make_shared<EgoSpaceFlags>();
    CLI::App* cmd = app.add_subcommand("egospace", "ground plane and EgoSpace map of a depth image (no model needed)");
    AddDepthFlags(cmd, f->depth, /*allow_stereo=*/true);
    AddPriorFlags(cmd, f->priors);
    cmd->add_option("-o,--output", f->output, "output directory")->required();
    cmd->callback([f, &action] { action = [f] { RunEgoSpace(*f); }; });
  }
  {
    auto f = std::make_shared<TrainFlags>();
    CLI::App* cmd = app.add_subcommand("train", "learn trajectory bases and the EgoSpace index from a corpus");
    cmd->add_option("--corpus", f->corpus, "corpus or training directory (manifest.jsonl, docs/dataset.md)")->required();
    cmd->add_option("-o,--output", f->output, "model file (.flm)")->required();
    cmd->add_option("--basis", f->basis, "trajectory bases: pca or dct")->capture_default_str();
    cmd->add_option("--components", f->components, "number of bases K (PCA default: from --variance)");
    cmd->add_option("--variance", f->variance, "PCA: smallest K explaining this fraction of the variance")
        ->capture_default_str();
    cmd->add_option("--pitch-bins", f->pitch_bins, "gaze pitch bin edges, degrees, comma-separated")
        ->capture_default_str();
    cmd->add_option("--ground-plane", f->ground_plane,
                    "estimate (RANSAC on each depth image, as at test time) or record (the record's true plane)")
        ->capture_default_str();
    cmd->add_option("--projection-dims", f->projection_dims, "dimensions of the retrieval index's pruning projection")
        ->capture_default_str();
    cmd->add_flag("--from-depth", f->from_depth,
                  "recompute EgoSpace maps from the depth images even where a corpus stores them");
    cmd->add_option("--threads", f->threads, "worker threads")->capture_default_str();
    AddPriorFlags(cmd, f->priors);
    cmd->callback([f, &action] { action = [f] { RunTrain(*f); }; });
  }
  {
    auto f = std::make_shared<PredictFlags>();
    CLI::App* cmd = app.add_subcommand("predict", "predict future trajectories and occluded space from one depth image");
    cmd->add_option("--model", f->model, "model file from futureloc train")->required();
    AddDepthFlags(cmd, f->depth, /*allow_stereo=*/true);
    AddPriorFlags(cmd, f->priors);
    cmd->add_option("--image", f->image, "the colour image, for the pictures (default: the left image or the depth)");
    cmd->add_option("--truth", f->truth, "JSON with the true future, {\"future_camera\": [[x, y, z], ...]}");
    cmd->add_option("-k", f->k, "number of trajectories")->capture_default_str();
    cmd->add_flag("--no-optimize", f->no_optimize, "skip the trajectory optimisation (the paper's baseline 4)");
    cmd->add_option("--sigma", f->sigma, "psi kernel bandwidth, metres")->capture_default_str();
    cmd->add_option("-o,--output", f->output, "output directory")->required();
    cmd->callback([f, &action] { action = [f] { RunPredict(*f); }; });
  }
}

}  // namespace futureloc::app
