// The whole method on synthetic frames: training, prediction, occluded space
// discovery, and the model file.
#include "predictor/predictor.h"

#include <fstream>

#include <cstring>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/array_file.h"
#include "core/error.h"
#include "core/file_io.h"
#include "tests/test_utility/test_utility.h"
#include "tests/test_utility/training_sets.h"

namespace futureloc::predictor {
namespace {

using testing::SyntheticFrame;

const PinholeCamera kSmall = PinholeCamera::FromHorizontalFov(160, 120, 90.0);
const PinholeCamera kFull = PinholeCamera::FromHorizontalFov(640, 480, 90.0);

Model TrainOn(const std::vector<SyntheticFrame>& frames) {
  const ModelOptions options;
  std::vector<TrainingSample> samples;
  for (size_t i = 0; i < frames.size(); ++i) samples.push_back(testing::SampleOf(frames[i], options.egospace, i));
  return Model::Train(samples, options);
}

const Model& RandomModel() {
  static const Model model = [] {
    std::vector<SyntheticFrame> frames;
    for (uint64_t s = 0; s < 600; ++s) frames.push_back(testing::RandomFrame(s, kSmall, TrajectoryOptions()));
    return TrainOn(frames);
  }();
  return model;
}

TEST(Prediction, PredictsKTrajectoriesFromADepthImage) {
  const Model& model = RandomModel();
  EXPECT_EQ(model.size(), 600u);
  EXPECT_EQ(model.bins().size(), 3u);
  for (const ModelBin& bin : model.bins()) EXPECT_GT(bin.size(), 50u);  // the pitch draw covers all three bins
  EXPECT_GE(model.basis().components(), 2);
  EXPECT_LE(model.basis().components(), 8);
  const SyntheticFrame test = testing::RandomFrame(9999, kFull, TrajectoryOptions());
  const DepthImage depth = test.world.RenderDepth(kFull, test.world_from_camera);
  PredictOptions options;
  options.k = 30;
  const Prediction prediction = PredictFromDepth(model, depth, kFull, options);
  ASSERT_TRUE(prediction.ok()) << prediction.ground.message;
  EXPECT_NEAR(prediction.frame.pitch, test.true_frame.pitch, DegToRad(0.5));
  EXPECT_NEAR(prediction.frame.eye_height, test.true_frame.eye_height, 0.02);
  EXPECT_EQ(prediction.pitch_bin, model.options().pitch_bins.BinOf(test.true_frame.pitch));
  ASSERT_EQ(prediction.trajectories.size(), 30u);
  for (size_t i = 0; i < prediction.trajectories.size(); ++i) {
    const PredictedTrajectory& t = prediction.trajectories[i];
    EXPECT_LE(t.cost, t.initial_cost);
    EXPECT_EQ(t.points.size(), 30u);
    if (i > 0) {
      EXPECT_GE(t.map_distance, prediction.trajectories[i - 1].map_distance);
    }
  }
  EXPECT_EQ(prediction.occluded.psi.width(), prediction.occluded.raster.columns());
  // The same input gives the same prediction, bit for bit.
  const Prediction again = PredictFromDepth(model, depth, kFull, options);
  for (size_t i = 0; i < again.trajectories.size(); ++i) EXPECT_EQ(again.trajectories[i].beta, prediction.trajectories[i].beta);
  EXPECT_EQ(again.occluded.psi, prediction.occluded.psi);
}

TEST(Prediction, WithoutAGroundPlaneItReportsAStatus) {
  PredictOptions options;
  const Prediction prediction = PredictFromDepth(RandomModel(), DepthImage(640, 480, 1, 2.0f), kFull, options);
  EXPECT_FALSE(prediction.ok());
  EXPECT_EQ(prediction.ground.status, GroundPlaneStatus::kNoPlane);
  EXPECT_TRUE(prediction.trajectories.empty());
  EXPECT_THROW(PredictFromDepth(RandomModel(), DepthImage(320, 240, 1, 2.0f), kFull, options), InputError);
}

// Trained on walks that pass behind an occluder, the predictor sends its
// trajectories behind the occluder of a new image, and psi is high there
// and low on the ground in plain view.
TEST(Prediction, PsiIsHighBehindAnOccluderThatTrajectoriesPassBehind) {
  std::vector<SyntheticFrame> frames;
  for (uint64_t s = 0; s < 300; ++s) frames.push_back(testing::OccluderFrame(s, kSmall, TrajectoryOptions()));
  const Model model = TrainOn(frames);
  int checked = 0;
  for (uint64_t s = 5000; s < 5005; ++s) {
    const SyntheticFrame test = testing::OccluderFrame(s, kFull, TrajectoryOptions());
    PredictOptions options;
    options.k = 30;
    const Prediction prediction =
        PredictWithFrame(model, test.world.RenderDepth(kFull, test.world_from_camera), kFull, test.true_frame, options);
    const testing::Box& box = test.world.boxes[0];
    const double centre = 0.5 * (box.min.x() + box.max.x());
    // Hidden ground behind the box (from 1 m behind it: the map's rings are
    // 1.3 to 2 m apart at this range, so phi~ rises over the first metre),
    // and ground in plain view before it (beyond 3 m: nearer ground is below
    // the image, phi_max, and psi reports it as unknown space as well).
    double behind = 0.0, visible = 0.0;
    int n_behind = 0, n_visible = 0;
    const OccludedSpace& space = prediction.occluded;
    for (int row = 0; row < space.raster.rows(); ++row)
      for (int column = 0; column < space.raster.columns(); ++column) {
        const Eigen::Vector2d p = space.raster.CellCentre(column, row);
        if (space.support.at(column, row) < 0.5) continue;  // only where trajectories pass
        if (p.y() > box.max.z() + 1.0 && p.y() < box.max.z() + 4.0 && std::abs(p.x() - centre) < 0.5) {
          behind += space.psi.at(column, row);
          ++n_behind;
        } else if (p.y() > 3.0 && p.y() < box.min.z() - 0.8) {
          visible += space.psi.at(column, row);
          ++n_visible;
        }
      }
    ASSERT_GT(n_behind, 0) << "no predicted trajectory passes behind the box, seed " << s;
    ASSERT_GT(n_visible, 0);
    behind /= n_behind;
    visible /= n_visible;
    EXPECT_GT(behind, 0.5) << "seed " << s;
    EXPECT_LT(visible, 0.1) << "seed " << s;
    ++checked;
    // Reprojected, psi shows on the box's face, not on the sky.
    const Image<float> image = ReprojectToImage(space, kFull, prediction.frame);
    EXPECT_EQ(image.at(320, 5), 0.0f);
  }
  EXPECT_EQ(checked, 5);
}

TEST(ModelFile, RoundTripsAndPredictsTheSame) {
  const std::filesystem::path dir = testing::ScratchDir();
  const Model& model = RandomModel();
  model.Save(dir / "model.flm");
  const Model loaded = Model::Load(dir / "model.flm");
  EXPECT_EQ(loaded.size(), model.size());
  EXPECT_EQ(loaded.basis().basis(), model.basis().basis());
  EXPECT_EQ(loaded.median_speed(), model.median_speed());
  const SyntheticFrame test = testing::RandomFrame(4242, kFull, TrajectoryOptions());
  const DepthImage depth = test.world.RenderDepth(kFull, test.world_from_camera);
  const Prediction a = PredictFromDepth(model, depth, kFull), b = PredictFromDepth(loaded, depth, kFull);
  ASSERT_EQ(a.trajectories.size(), b.trajectories.size());
  for (size_t i = 0; i < a.trajectories.size(); ++i) {
    EXPECT_EQ(a.trajectories[i].sample_id, b.trajectories[i].sample_id);
    EXPECT_EQ(a.trajectories[i].beta, b.trajectories[i].beta);
  }
  // Saving twice gives the same bytes.
  model.Save(dir / "again.flm");
  EXPECT_EQ(testing::ReadTextFile(dir / "model.flm"), testing::ReadTextFile(dir / "again.flm"));
}

void ExpectLoadFails(const std::filesystem::path& path, const std::string& needle) {
  try {
    Model::Load(path);
    ADD_FAILURE() << "loading " << path << " succeeded";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

TEST(ModelFile, DamagedOrForeignFilesFailClearly) {
  const std::filesystem::path dir = testing::ScratchDir();
  RandomModel().Save(dir / "model.flm");
  const std::string bytes = testing::ReadTextFile(dir / "model.flm");
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  AtomicWriteFile(dir / "flipped.flm", flipped);
  ExpectLoadFails(dir / "flipped.flm", "checksum");
  AtomicWriteFile(dir / "truncated.flm", bytes.substr(0, bytes.size() / 3));
  ExpectLoadFails(dir / "truncated.flm", "checksum");
  std::string newer = bytes;
  newer[8] = 2;  // format version 2
  AtomicWriteFile(dir / "newer.flm", newer);
  ExpectLoadFails(dir / "newer.flm", "version 2");
  AtomicWriteFile(dir / "text.flm", "hello, this is not a model\n");
  ExpectLoadFails(dir / "text.flm", "magic");
  AtomicWriteFile(dir / "empty.flm", "");
  ExpectLoadFails(dir / "empty.flm", "empty");
  ExpectLoadFails(dir / "missing.flm", "");
}

// A file altered by someone who also recomputed its checksum: the load still
// refuses saved search coordinates that disagree with the maps.
TEST(ModelFile, AlteredProjectedCoordinatesAreRefused) {
  const std::filesystem::path dir = testing::ScratchDir();
  RandomModel().Save(dir / "model.flm");
  std::string bytes = testing::ReadTextFile(dir / "model.flm");
  uint32_t header_length = 0;
  std::memcpy(&header_length, bytes.data() + 12, 4);
  const nlohmann::json header = nlohmann::json::parse(bytes.substr(16, header_length));
  size_t offset = 0;
  for (const auto& entry : header["arrays"])
    if (entry["name"] == "bin0.index_projected") offset = entry["offset"];
  ASSERT_GT(offset, 0u);
  float value = 0.0f;
  std::memcpy(&value, bytes.data() + offset, 4);
  value += 0.5f;
  std::memcpy(bytes.data() + offset, &value, 4);
  const uint64_t checksum = Checksum64(std::string_view(bytes).substr(0, bytes.size() - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &checksum, 8);
  AtomicWriteFile(dir / "altered.flm", bytes);
  ExpectLoadFails(dir / "altered.flm", "projected coordinates do not match");
}

TEST(ModelFile, TrainingRejectsBadSamples) {
  ModelOptions options;
  std::vector<TrainingSample> samples(2);
  EXPECT_THROW(Model::Train(samples, options), InputError);  // too few
  samples.resize(5);
  for (auto& s : samples) {
    s.egospace.assign(static_cast<size_t>(options.egospace.Cells()), 0.0f);
    s.trajectory = Eigen::VectorXd::Zero(60);
  }
  samples[2].egospace.resize(10);
  EXPECT_THROW(Model::Train(samples, options), InputError);
  samples[2].egospace.assign(static_cast<size_t>(options.egospace.Cells()), 0.0f);
  samples[3].trajectory(4) = NAN;
  EXPECT_THROW(Model::Train(samples, options), InputError);
}

}  // namespace
}  // namespace futureloc::predictor
