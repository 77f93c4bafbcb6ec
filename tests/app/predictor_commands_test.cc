// futureloc stereo, egospace, train and predict as a user runs them, on
// synthetic depth and stereo with known answers, and on bad input.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>

#include "core/camera_io.h"
#include "core/file_io.h"
#include "core/geometry.h"
#include "core/image_io.h"
#include "core/jpeg.h"
#include "core/npy.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/training_sets.h"

namespace futureloc {
namespace {

namespace fs = std::filesystem;
using testing::RunFutureloc;

const PinholeCamera kCamera = PinholeCamera::FromHorizontalFov(640, 480, 90.0);

struct Files {
  fs::path dir, intrinsics, depth_png, left, right, truth;
  testing::SyntheticFrame frame;
};

Files MakeInputs() {
  Files f;
  f.dir = testing::ScratchDir();
  f.frame = testing::RandomFrame(777, kCamera, predictor::TrajectoryOptions());
  f.intrinsics = f.dir / "cam.json";
  testing::WriteTextFile(f.intrinsics, IntrinsicsToJson(kCamera).dump());
  const DepthImage depth = f.frame.world.RenderDepth(kCamera, f.frame.world_from_camera);
  Image<uint16_t> mm(depth.width(), depth.height(), 1, 0);
  for (size_t i = 0; i < depth.size(); ++i)
    mm.data()[i] = static_cast<uint16_t>(std::min(65535.0f, std::round(depth.data()[i] * 1000.0f)));
  f.depth_png = f.dir / "depth.png";
  WritePng(f.depth_png, mm);
  Rigid3 world_from_right = f.frame.world_from_camera;
  world_from_right.translation() += f.frame.world_from_camera.linear() * Eigen::Vector3d(0.1, 0, 0);
  f.left = f.dir / "left.png";
  f.right = f.dir / "right.png";
  WritePng(f.left, f.frame.world.RenderTexture(kCamera, f.frame.world_from_camera));
  WritePng(f.right, f.frame.world.RenderTexture(kCamera, world_from_right));
  nlohmann::json future = nlohmann::json::array();
  for (const Eigen::Vector3d& p : f.frame.future_world) {
    const Eigen::Vector3d c = f.frame.world_from_camera.inverse() * p;
    future.push_back({c.x(), c.y(), c.z()});
  }
  f.truth = f.dir / "truth.json";
  testing::WriteTextFile(f.truth, nlohmann::json({{"future_camera", future}}).dump());
  return f;
}

// One model for the file: a training directory of 300 synthetic frames.
const fs::path& TrainedModel() {
  static const fs::path model = [] {
    const fs::path dir = testing::ProgramScratchDir("trained_model");
    std::vector<testing::SyntheticFrame> frames;
    const PinholeCamera small = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
    for (uint64_t s = 0; s < 300; ++s) frames.push_back(testing::RandomFrame(s, small, predictor::TrajectoryOptions()));
    testing::WriteTrainingDirectory(dir / "train", frames, 2.0);
    const auto result =
        RunFutureloc({"train", "--corpus", (dir / "train").string(), "-o", (dir / "model.flm").string()});
    EXPECT_EQ(result.exit_code, 0) << result.err;
    const auto summary = nlohmann::json::parse(result.out);
    EXPECT_GE(summary["samples"].get<int>(), 290);  // a frame may have too little ground in view for a plane
    EXPECT_GE(summary["components"].get<int>(), 2);
    EXPECT_LE(summary["components"].get<int>(), 8);
    EXPECT_GE(summary["explained_variance"].get<double>(), 0.99);
    return dir / "model.flm";
  }();
  return model;
}

TEST(PredictorCommands, PredictWritesTrajectoriesPsiAndPictures) {
  const Files f = MakeInputs();
  const fs::path out = f.dir / "prediction";
  const auto result =
      RunFutureloc({"predict", "--model", TrainedModel().string(), "--depth", f.depth_png.string(), "--intrinsics",
                    f.intrinsics.string(), "--truth", f.truth.string(), "-k", "40", "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_EQ(summary["trajectories"], 40);
  const auto prediction = nlohmann::json::parse(testing::ReadTextFile(out / "prediction.json"));
  EXPECT_EQ(prediction["ground_plane"]["status"], "found");
  EXPECT_NEAR(prediction["ground_plane"]["eye_height_m"].get<double>(), f.frame.true_frame.eye_height, 0.02);
  ASSERT_EQ(prediction["trajectories"].size(), 40u);
  for (const auto& t : prediction["trajectories"]) {
    EXPECT_LE(t["cost"].get<double>(), t["initial_cost"].get<double>());
    EXPECT_EQ(t["ego_xz"].size(), 30u);
    EXPECT_EQ(t["camera_xyz"].size(), 30u);
  }
  const NpyArray psi = ReadNpy(out / "psi.npy");
  EXPECT_EQ(psi.dtype, "<f4");
  EXPECT_EQ(psi.shape, (std::vector<size_t>{100, 100}));
  for (const char* picture :
       {"egospace_trajectories.png", "trajectories_on_image.png", "psi_on_image.png", "egospace.png"}) {
    const ImageRgb8 image = ReadPngRgb8(out / picture);
    EXPECT_NE(std::adjacent_find(image.values().begin(), image.values().end(), std::not_equal_to<>()),
              image.values().end())
        << picture << " is uniform";
  }
  // From a stereo pair, with either matcher.
  for (const char* matcher : {"sgbm", "dp"}) {
    const auto stereo = RunFutureloc({"predict", "--model", TrainedModel().string(), "--left", f.left.string(),
                                      "--right", f.right.string(), "--baseline", "0.1", "--matcher", matcher,
                                      "--intrinsics", f.intrinsics.string(), "-o", (f.dir / matcher).string()});
    ASSERT_EQ(stereo.exit_code, 0) << matcher << ": " << stereo.err;
    const auto j = nlohmann::json::parse(stereo.out);
    EXPECT_NEAR(j["eye_height_m"].get<double>(), f.frame.true_frame.eye_height, 0.06) << matcher;
  }
}

TEST(PredictorCommands, EgoSpaceAndStereoStandAlone) {
  const Files f = MakeInputs();
  const auto ego = RunFutureloc({"egospace", "--depth", f.depth_png.string(), "--intrinsics", f.intrinsics.string(),
                                 "-o", (f.dir / "ego").string()});
  ASSERT_EQ(ego.exit_code, 0) << ego.err;
  const auto plane = nlohmann::json::parse(ego.out);
  EXPECT_NEAR(plane["eye_height_m"].get<double>(), f.frame.true_frame.eye_height, 0.02);
  EXPECT_NEAR(plane["camera_pitch_deg"].get<double>(), f.frame.true_frame.pitch * 180 / M_PI, 0.5);
  const NpyArray map = ReadNpy(f.dir / "ego" / "egospace.npy");
  EXPECT_EQ(map.shape, (std::vector<size_t>{32, 32}));

  const auto stereo = RunFutureloc({"stereo", "--left", f.left.string(), "--right", f.right.string(), "--baseline",
                                    "0.1", "--intrinsics", f.intrinsics.string(), "-o", (f.dir / "stereo").string()});
  ASSERT_EQ(stereo.exit_code, 0) << stereo.err;
  EXPECT_GT(nlohmann::json::parse(stereo.out)["valid_fraction"].get<double>(), 0.5);
  const Image<float> depth = NpyToFloatImage(ReadNpy(f.dir / "stereo" / "depth.npy"), "depth.npy");
  const DepthImage truth = f.frame.world.RenderDepth(kCamera, f.frame.world_from_camera);
  // Within half a pixel of disparity (fx B / z) of the truth.
  const double fb = kCamera.fx * 0.1;
  int close = 0, valid = 0;
  for (size_t i = 0; i < depth.size(); ++i)
    if (depth.data()[i] > 0 && truth.data()[i] > 0) {
      ++valid;
      close += std::abs(fb / depth.data()[i] - fb / truth.data()[i]) < 0.5;
    }
  EXPECT_GT(close, 0.95 * valid);
  // Disparity only, without the rig.
  const auto disparity = RunFutureloc({"stereo", "--left", f.left.string(), "--right", f.right.string(), "--matcher",
                                       "dp", "-o", (f.dir / "disparity").string()});
  ASSERT_EQ(disparity.exit_code, 0) << disparity.err;
  EXPECT_TRUE(fs::exists(f.dir / "disparity" / "disparity.npy"));
  EXPECT_FALSE(fs::exists(f.dir / "disparity" / "depth.npy"));
}

void ExpectCleanFailure(const std::vector<std::string>& args, int code, const std::string& needle,
                        const fs::path& must_not_exist) {
  const auto result = RunFutureloc(args);
  EXPECT_FALSE(result.signaled) << args[0] << " died with a signal";
  EXPECT_EQ(result.exit_code, code) << args[0] << ": " << result.err;
  const auto lines = testing::Lines(result.err);
  ASSERT_EQ(lines.size(), 1u) << result.err;
  EXPECT_NE(lines[0].find(needle), std::string::npos) << lines[0];
  EXPECT_TRUE(result.out.empty()) << result.out;
  if (!must_not_exist.empty()) {
    EXPECT_FALSE(fs::exists(must_not_exist)) << must_not_exist;
  }
}

TEST(PredictorCommands, BatchPredictionsEqualSinglePredictions) {
  const Files f = MakeInputs();
  // A list with a depth image, a stereo pair (relative to the list), a
  // comment, and an input that does not exist.
  const fs::path list = f.dir / "inputs.txt";
  testing::WriteTextFile(
      list, fmt::format("# depth, then stereo, then a missing file\n{}\n\n{} {}\nmissing.png\n", f.depth_png.string(),
                        f.left.filename().string(), f.right.filename().string()));
  const std::string model = TrainedModel().string();
  const fs::path batch_out = f.dir / "batch";
  const auto batch = RunFutureloc({"predict", "--model", model, "--batch", list.string(), "--intrinsics",
                                   f.intrinsics.string(), "--baseline", "0.1", "-k", "20", "-o", batch_out.string()});
  EXPECT_EQ(batch.exit_code, 1) << "one input failed: " << batch.err;
  const auto lines = testing::Lines(testing::ReadTextFile(batch_out / "summary.jsonl"));
  ASSERT_EQ(lines.size(), 3u);
  const auto missing = nlohmann::json::parse(lines[2]);
  EXPECT_FALSE(missing["ok"].get<bool>());
  EXPECT_NE(missing["error"].get<std::string>().find("missing.png"), std::string::npos) << missing;

  // Each good input's output is what `predict` writes for it alone, but for
  // the timings.
  const std::vector<std::vector<std::string>> singles = {{"--depth", f.depth_png.string()},
                                                         {"--left", f.left.string(), "--right", f.right.string()}};
  for (size_t i = 0; i < singles.size(); ++i) {
    EXPECT_TRUE(nlohmann::json::parse(lines[i])["ok"].get<bool>()) << lines[i];
    const fs::path single_out = f.dir / fmt::format("single{}", i);
    std::vector<std::string> args = {"predict", "--model", model, "--intrinsics", f.intrinsics.string(), "--baseline",
                                     "0.1",     "-k",      "20",  "-o",           single_out.string()};
    args.insert(args.end(), singles[i].begin(), singles[i].end());
    const auto single = RunFutureloc(args);
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const fs::path batch_dir = batch_out / fmt::format("{:06d}", i);
    auto batch_json = nlohmann::json::parse(testing::ReadTextFile(batch_dir / "prediction.json"));
    auto single_json = nlohmann::json::parse(testing::ReadTextFile(single_out / "prediction.json"));
    batch_json.erase("timings_ms");
    single_json.erase("timings_ms");
    EXPECT_EQ(batch_json, single_json) << "input " << i;
    EXPECT_EQ(ReadFileBytes(batch_dir / "psi.npy", size_t{1} << 26),
              ReadFileBytes(single_out / "psi.npy", size_t{1} << 26));
  }
}

TEST(PredictorCommands, JpegStereoPairGivesThePngDisparityWithinJpegError) {
  const Files f = MakeInputs();
  // The same pair as JPEG at a camera's usual quality.
  const fs::path left_jpg = f.dir / "left.jpg", right_jpg = f.dir / "right.jpg";
  AtomicWriteFile(left_jpg, EncodeJpeg(ReadPngRgb8(f.left), 92));
  AtomicWriteFile(right_jpg, EncodeJpeg(ReadPngRgb8(f.right), 92));
  const auto Disparity = [&](const fs::path& left, const fs::path& right, const std::string& name) {
    const auto run =
        RunFutureloc({"stereo", "--left", left.string(), "--right", right.string(), "-o", (f.dir / name).string()});
    EXPECT_EQ(run.exit_code, 0) << name << ": " << run.err;
    return NpyToFloatImage(ReadNpy(f.dir / name / "disparity.npy"), name);
  };
  const Image<float> png = Disparity(f.left, f.right, "png");
  const Image<float> jpg = Disparity(left_jpg, right_jpg, "jpg");
  ASSERT_EQ(png.width(), jpg.width());
  // JPEG's 8x8 blocks move the matching cost a little: most disparities
  // agree to within one pixel, and nearly as many pixels are matched.
  int both = 0, png_valid = 0, jpg_valid = 0, agree = 0;
  for (size_t i = 0; i < png.size(); ++i) {
    const bool p = png.data()[i] > 0, j = jpg.data()[i] > 0;
    png_valid += p;
    jpg_valid += j;
    if (p && j) {
      ++both;
      agree += std::abs(png.data()[i] - jpg.data()[i]) <= 1.0f;
    }
  }
  ASSERT_GT(png_valid, static_cast<int>(png.size() / 2));
  EXPECT_GT(jpg_valid, 0.9 * png_valid);
  EXPECT_GT(agree, 0.9 * both);
}

TEST(PredictorCommands, BadInputIsOneClearLine) {
  const Files f = MakeInputs();
  const fs::path out = f.dir / "out";
  const std::string model = TrainedModel().string(), cam = f.intrinsics.string();
  // A damaged model.
  std::string bytes = ReadFileBytes(model, size_t{1} << 30);
  bytes[bytes.size() / 2] ^= 1;
  AtomicWriteFile(f.dir / "damaged.flm", bytes);
  ExpectCleanFailure({"predict", "--model", (f.dir / "damaged.flm").string(), "--depth", f.depth_png.string(),
                      "--intrinsics", cam, "-o", out.string()},
                     1, "damaged.flm", out);
  // 8-bit depth without a scale.
  WritePng(f.dir / "depth8.png", Image<uint8_t>(640, 480, 1, 40));
  ExpectCleanFailure({"predict", "--model", model, "--depth", (f.dir / "depth8.png").string(), "--intrinsics", cam,
                      "-o", out.string()},
                     1, "picture of depth", out);
  // Depth and intrinsics that disagree.
  WritePng(f.dir / "small.png", Image<uint16_t>(320, 240, 1, 1500));
  ExpectCleanFailure({"egospace", "--depth", (f.dir / "small.png").string(), "--intrinsics", cam, "-o", out.string()},
                     1, "320x240", out);
  // All-zero depth.
  WritePng(f.dir / "zero.png", Image<uint16_t>(640, 480, 1, 0));
  ExpectCleanFailure({"egospace", "--depth", (f.dir / "zero.png").string(), "--intrinsics", cam, "-o", out.string()}, 1,
                     "valid depth", out);
  // A wall filling the view: no ground plane.
  WritePng(f.dir / "wall.png", Image<uint16_t>(640, 480, 1, 2000));
  ExpectCleanFailure(
      {"predict", "--model", model, "--depth", (f.dir / "wall.png").string(), "--intrinsics", cam, "-o", out.string()},
      1, "no ground plane", out);
  // Impossible intrinsics, missing intrinsics.
  testing::WriteTextFile(f.dir / "bad_cam.json",
                         R"({"width": 640, "height": 480, "fx": 0, "fy": 1, "cx": 1, "cy": 1})");
  ExpectCleanFailure({"egospace", "--depth", f.depth_png.string(), "--intrinsics", (f.dir / "bad_cam.json").string(),
                      "-o", out.string()},
                     1, "bad_cam.json", out);
  ExpectCleanFailure({"egospace", "--depth", f.depth_png.string(), "-o", out.string()}, 2, "--intrinsics", out);
  // A stereo pair of different sizes.
  WritePng(f.dir / "right_small.png", Image<uint8_t>(320, 240, 3, 9));
  ExpectCleanFailure(
      {"stereo", "--left", f.left.string(), "--right", (f.dir / "right_small.png").string(), "-o", out.string()}, 1,
      "differs in size", out);
  // A training directory without records, and one with a broken record.
  fs::create_directories(f.dir / "empty_corpus");
  ExpectCleanFailure({"train", "--corpus", (f.dir / "empty_corpus").string(), "-o", (f.dir / "m.flm").string()}, 1,
                     "manifest.jsonl", f.dir / "m.flm");
  fs::create_directories(f.dir / "broken_corpus");
  testing::WriteTextFile(f.dir / "broken_corpus" / "manifest.jsonl", "{\"frame\": 0, \"depth\": \"d.png\"}\n");
  ExpectCleanFailure({"train", "--corpus", (f.dir / "broken_corpus").string(), "-o", (f.dir / "m.flm").string()}, 1,
                     "manifest.jsonl:1", f.dir / "m.flm");
  // Bad usage.
  ExpectCleanFailure({"predict", "--model", model, "--depth", f.depth_png.string(), "--intrinsics", cam, "-k", "0",
                      "-o", out.string()},
                     2, "k", out);
  ExpectCleanFailure(
      {"stereo", "--left", f.left.string(), "--right", f.right.string(), "--matcher", "bm", "-o", out.string()}, 2,
      "--matcher", out);
}

// A depth image from a camera 0.9 m above the ground: the default eye-height
// prior (1.2-2.0 m) does not fit it.
fs::path LowCameraDepth(const fs::path& dir) {
  const testing::BoxWorld world = testing::RandomBoxWorld(5, 6);
  const Rigid3 pose = testing::CameraPose(Eigen::Vector3d(0.0, 0.9, 0.0), 0.0, DegToRad(15.0), 0.0);
  const DepthImage depth = world.RenderDepth(kCamera, pose);
  Image<uint16_t> mm(depth.width(), depth.height(), 1, 0);
  for (size_t i = 0; i < depth.size(); ++i)
    mm.data()[i] = static_cast<uint16_t>(std::min(65535.0f, std::round(depth.data()[i] * 1000.0f)));
  WritePng(dir / "low.png", mm);
  testing::WriteTextFile(dir / "cam.json", IntrinsicsToJson(kCamera).dump());
  return dir / "low.png";
}

TEST(PredictorCommands, ADoubtfulGroundPlaneIsSaidInOneLineAndRefusedOnRequest) {
  const fs::path dir = testing::ScratchDir();
  const fs::path depth = LowCameraDepth(dir);
  const std::string intrinsics = (dir / "cam.json").string();
  const auto defaults = RunFutureloc({"egospace", "--depth", depth.string(), "--intrinsics", intrinsics,
                                      "--pitch-prior", "15", "-o", (dir / "default").string()});
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const auto plane = nlohmann::json::parse(defaults.out);
  EXPECT_EQ(plane["status"], "doubtful") << defaults.out;
  EXPECT_TRUE(plane.contains("confidence"));
  const auto warnings = testing::Lines(defaults.err);
  ASSERT_EQ(std::count_if(warnings.begin(), warnings.end(),
                          [](const std::string& l) { return l.find("doubtful") != std::string::npos; }),
            1)
      << defaults.err;

  const auto right = RunFutureloc({"egospace", "--depth", depth.string(), "--intrinsics", intrinsics, "--pitch-prior",
                                   "15", "--eye-height-range", "0.6,1.2", "-o", (dir / "right").string()});
  ASSERT_EQ(right.exit_code, 0) << right.err;
  const auto fit = nlohmann::json::parse(right.out);
  EXPECT_EQ(fit["status"], "found") << right.out;
  EXPECT_NEAR(fit["eye_height_m"].get<double>(), 0.9, 0.05);
  EXPECT_NEAR(fit["camera_pitch_deg"].get<double>(), 15.0, 1.0);
  EXPECT_EQ(right.err.find("doubtful"), std::string::npos) << right.err;

  const fs::path refused_dir = dir / "refused";
  const auto refused =
      RunFutureloc({"predict", "--model", TrainedModel().string(), "--depth", depth.string(), "--intrinsics",
                    intrinsics, "--pitch-prior", "15", "--require-confident-plane", "-o", refused_dir.string()});
  EXPECT_EQ(refused.exit_code, 1) << refused.err;
  ASSERT_EQ(testing::Lines(refused.err).size(), 1u) << refused.err;
  EXPECT_NE(refused.err.find("--require-confident-plane"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(refused_dir / "prediction.json"));
}

}  // namespace
}  // namespace futureloc
