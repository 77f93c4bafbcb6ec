// Corpus generation end to end on a small config: contents, geometry of the
// trajectories, verification, sharding and merging, resuming.
#include "corpus/generator.h"

#include <cstdlib>
#include <map>
#include <set>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/camera_io.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/image_io.h"
#include "core/npy.h"
#include "corpus/generation_report.h"
#include "corpus/labels.h"
#include "corpus/layout.h"
#include "corpus/maintenance.h"
#include "corpus/track_export.h"
#include "predictor/ego_frame.h"
#include "predictor/frame_record.h"
#include "predictor/training_set.h"
#include "sim/episode.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::corpus {
namespace {
namespace fs = std::filesystem;
using predictor::BuildTrainingSamples;
using predictor::SampleBuildOptions;
using predictor::SampleBuildReport;

// Four units (two scenes, two walkers each) of four frames, at 320 x 240.
CorpusConfig SmallConfig() {
  setenv("LP_NUM_THREADS", "1", 1);
  CorpusConfig config = CorpusPreset("tiny");
  config.scenes = {{"office", 1}, {"street", 1}};
  config.walkers_per_scene = 2;
  config.duration_s = 16.5;
  config.width = 320;
  config.height = 240;
  config.num_disparities = 48;
  return config;
}

void Generate(const CorpusConfig& config, const fs::path& root, int shard = 0, int num_shards = 1) {
  PrepareCorpusDirectory(root, config);
  UnitGenerator generator(config, root);
  for (const CorpusUnit& unit : ShardUnits(CorpusUnits(config), shard, num_shards)) generator.Generate(unit);
}

// Every file under root except the shard summaries (timings), by relative path.
std::map<std::string, std::string> Files(const fs::path& root) { return testing::FilesUnder(root, "shards/"); }

const fs::path& SmallCorpus() {
  static const fs::path root = [] {
    fs::path dir = testing::ProgramScratchDir("small_corpus");
    fs::remove_all(dir);
    Generate(SmallConfig(), dir);
    IndexCorpus(dir);
    return dir;
  }();
  return root;
}

std::vector<nlohmann::json> Records(const fs::path& root) {
  std::vector<nlohmann::json> records;
  for (const std::string& line : testing::Lines(testing::ReadTextFile(root / "manifest.jsonl")))
    records.push_back(nlohmann::json::parse(line));
  return records;
}

Eigen::Vector3d Point(const nlohmann::json& p) { return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()}; }

TEST(Corpus, FramesHoldEverythingAndVerifyClean) {
  const fs::path& root = SmallCorpus();
  const VerifyReport report = VerifyCorpus(root);
  for (const std::string& problem : report.problems) ADD_FAILURE() << problem;
  EXPECT_EQ(report.units, 4u);
  EXPECT_EQ(report.complete_units, 4u);
  EXPECT_EQ(report.frames, 16u);
  const std::vector<nlohmann::json> records = Records(root);
  ASSERT_EQ(records.size(), 16u);
  std::map<int, int> label_counts;
  for (const nlohmann::json& r : records) {
    for (const char* key : {"left", "right", "depth", "depth_exact", "egospace_exact", "depth_feature",
                            "labels_egospace", "labels_ground"})
      EXPECT_TRUE(fs::is_regular_file(root / r[key].get<std::string>())) << key;
    EXPECT_EQ(r["future_world"].size(), 30u);
    EXPECT_EQ(r["future_ego"].size(), 30u);
    EXPECT_EQ(r["future_camera"].size(), 30u);
    EXPECT_GE(r["pitch_bin"].get<int>(), 0);
    EXPECT_LE(r["pitch_bin"].get<int>(), 2);
    EXPECT_TRUE(r["scene"]["environment"] == "indoor" || r["scene"]["environment"] == "outdoor");
    const NpyArray labels = ReadNpy(root / r["labels_ground"].get<std::string>());
    EXPECT_EQ(labels.dtype, "|u1");
    ASSERT_EQ(labels.shape, (std::vector<size_t>{100, 100}));
    for (unsigned char v : labels.data) {
      ASSERT_LT(v, kNumGroundLabels);
      ++label_counts[v];
    }
    const NpyArray map = ReadNpy(root / r["egospace_exact"].get<std::string>());
    EXPECT_EQ(map.shape, (std::vector<size_t>{32, 32}));
  }
  EXPECT_GT(label_counts[static_cast<int>(GroundLabel::kVisible)], 0);
  EXPECT_GT(label_counts[static_cast<int>(GroundLabel::kOutsideView)], 0);
  EXPECT_GT(
      label_counts[static_cast<int>(GroundLabel::kOccluded)] + label_counts[static_cast<int>(GroundLabel::kOccupied)],
      0);
}

// Every record says how its stereo plane fit went, and what a unit reports
// (a complete unit read back, here) counts the same statuses.
TEST(Corpus, RecordsKeepTheStereoPlaneStatusAndUnitsCountIt) {
  const fs::path& root = SmallCorpus();
  size_t doubtful = 0, none = 0;
  for (const nlohmann::json& r : Records(root)) {
    ASSERT_TRUE(r.contains("ground_plane_stereo_status"));
    const std::string status = r["ground_plane_stereo_status"].get<std::string>();
    ASSERT_TRUE(predictor::ParseGroundPlaneStatus(status).has_value()) << status;
    // A plane is stored exactly when the fit found one, confident or doubtful.
    EXPECT_EQ(r["ground_plane_stereo"].is_null(), status != "found" && status != "doubtful") << status;
    doubtful += status == "doubtful";
    none += status != "found" && status != "doubtful";
  }
  UnitGenerator generator(SmallConfig(), root);
  GenerationTotals totals;
  for (const CorpusUnit& unit : CorpusUnits(SmallConfig())) {
    const UnitReport report = generator.Generate(unit);
    EXPECT_TRUE(report.already_complete);
    totals.Add(report);
  }
  EXPECT_EQ(totals.doubtful_stereo_plane, doubtful);
  EXPECT_EQ(totals.no_stereo_plane, none);
}

// The counting itself, on records of every status (and one from before the
// status was kept, whose null plane still counts as none).
TEST(Corpus, StereoPlaneCountsReadEveryStatus) {
  std::string manifest;
  const std::vector<std::string> statuses = {"found", "doubtful", "doubtful", "no_plane", "no_valid_depth", "found"};
  for (const std::string& status : statuses) {
    const bool has_plane = status == "found" || status == "doubtful";
    nlohmann::json record = {{"frame", manifest.size()},
                             {"ground_plane_stereo", has_plane ? nlohmann::json::object() : nlohmann::json(nullptr)},
                             {"ground_plane_stereo_status", status}};
    manifest += record.dump() + "\n";
  }
  manifest += nlohmann::json({{"ground_plane_stereo", nullptr}}).dump() + "\n";
  manifest += nlohmann::json({{"frame", 1}}).dump() + "\n";  // no stereo fit reported at all
  UnitReport report;
  CountStereoPlanes(manifest, &report);
  EXPECT_EQ(report.doubtful_stereo_plane, 2u);
  EXPECT_EQ(report.no_stereo_plane, 3u);
  // The counts travel from a worker to its parent.
  const WorkerMessage decoded = DecodeWorkerMessage(EncodeWorkerMessage({false, 3, report}));
  ASSERT_TRUE(decoded.report.has_value());
  EXPECT_EQ(decoded.report->doubtful_stereo_plane, 2u);
  EXPECT_EQ(decoded.report->no_stereo_plane, 3u);
}

TEST(Corpus, EgocentricTrajectoriesTransformBackToTheWorldPath) {
  const fs::path& root = SmallCorpus();
  for (const nlohmann::json& r : Records(root)) {
    const Rigid3 world_from_camera = RigidFromJson(r["world_from_camera"], "record");
    predictor::GroundPlaneModel plane;
    plane.normal_camera = Point(r["ground_plane_camera"]["normal"]);
    plane.eye_height = r["ground_plane_camera"]["eye_height"].get<double>();
    const predictor::EgoFrame ego = predictor::EgoFrame::FromGroundPlane(plane);
    const Rigid3 world_from_ego = world_from_camera * ego.camera_from_ego;
    // The episode the frame comes from, at 30 Hz: the future is its feet 0.5 s apart.
    const sim::Episode episode = sim::ReadEpisode(root / "episodes" / r["unit"].get<std::string>() / "episode.json");
    const double t = r["time_s"].get<double>();
    for (size_t j = 0; j < 30; ++j) {
      const Eigen::Vector3d world = Point(r["future_world"][j]);
      const Eigen::Vector3d from_ego = world_from_ego * Eigen::Vector3d(r["future_ego"][j][0].get<double>(), 0.0,
                                                                        r["future_ego"][j][1].get<double>());
      // The ego frame's Y is the world's up: only the height differs.
      EXPECT_NEAR(from_ego.x(), world.x(), 1e-6);
      EXPECT_NEAR(from_ego.z(), world.z(), 1e-6);
      EXPECT_NEAR((world_from_camera * Point(r["future_camera"][j]) - world).norm(), 0.0, 1e-6);
      const auto step = static_cast<size_t>(std::lround((t + 0.5 * static_cast<double>(j + 1)) * 30.0));
      EXPECT_NEAR((episode.feet[step] - world).norm(), 0.0, 2e-3);  // the episode file rounds to 1e-4
    }
  }
}

// Every frame's plausible futures (issue 19): the true future is the set's
// first, in class 0, and is the record's future; each future's ego and
// camera points are its world points in the frame's frames; weights sum to
// 1; and a set of one keeps only the true future. (That planned futures
// stay on walkable ground is tests/sim/plausible_futures'.)
TEST(Corpus, PlausibleFuturesHoldTheTrueFutureAndAgreeAcrossFrames) {
  const fs::path& root = SmallCorpus();
  size_t frames = 0, multi_class = 0;
  for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(root)) {
    ASSERT_TRUE(r.plausible_futures.has_value()) << r.source;
    const predictor::PlausibleFutureSet& set = *r.plausible_futures;
    ASSERT_LE(set.futures.size(), 8u);
    EXPECT_EQ(set.true_index, 0u) << "futureloc writes the true future first";
    const predictor::PlausibleFuture& truth = set.futures.at(set.true_index);
    EXPECT_EQ(truth.destination, "true");
    EXPECT_EQ(truth.route_class, 0);
    ASSERT_EQ(truth.world.size(), r.future_world.size());
    for (size_t j = 0; j < r.future_world.size(); ++j) {
      EXPECT_LT((truth.world[j] - r.future_world[j]).norm(), 1e-3);  // stored to the millimetre
      EXPECT_LT((truth.ego[j] - r.future_ego[j]).norm(), 1e-3);
    }
    const predictor::EgoFrame ego = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_camera);
    const Rigid3 world_from_ego = r.world_from_camera * ego.camera_from_ego;
    double total = 0.0;
    for (const predictor::PlausibleFuture& f : set.futures) {
      total += f.weight;
      for (size_t j = 0; j < f.world.size(); ++j) {
        EXPECT_LT((r.world_from_camera * f.camera[j] - f.world[j]).norm(), 3e-3);
        const Eigen::Vector3d from_ego = world_from_ego * Eigen::Vector3d(f.ego[j].x(), 0.0, f.ego[j].y());
        EXPECT_LT(Eigen::Vector2d(from_ego.x() - f.world[j].x(), from_ego.z() - f.world[j].z()).norm(), 3e-3);
      }
    }
    EXPECT_NEAR(total, 1.0, 1e-4);
    ++frames;
    if (set.ClassCount() > 1) ++multi_class;
  }
  EXPECT_GT(frames, 0u);
  RecordProperty("frames_with_two_or_more_classes", static_cast<int>(multi_class));

  // futures_count 1: the true future alone, with all the weight; 0: no set.
  for (const int count : {1, 0}) {
    CorpusConfig config = SmallConfig();
    config.scenes = {{"office", 1}};
    config.walkers_per_scene = 1;
    config.mode = CorpusMode::kFeatures;
    config.futures_count = count;
    const fs::path dir = testing::ScratchDir() / fmt::format("futures_{}", count);
    fs::remove_all(dir);
    Generate(config, dir);
    IndexCorpus(dir);
    for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(dir)) {
      if (count == 0) {
        EXPECT_FALSE(r.plausible_futures.has_value());
        continue;
      }
      ASSERT_TRUE(r.plausible_futures.has_value());
      ASSERT_EQ(r.plausible_futures->futures.size(), 1u);
      EXPECT_EQ(r.plausible_futures->futures[0].weight, 1.0);
    }
    fs::remove_all(dir);
  }
}

// The ETH/UCY export: every person of every unit at 2.5 Hz, the episode's
// positions to the millimetre, sorted by frame; a corpus with a unit missing
// its episode is refused before anything is written.
TEST(Corpus, PedestrianTracksExportInTheEthUcyFormat) {
  const fs::path& root = SmallCorpus();
  const fs::path scratch = testing::ScratchDir();
  const fs::path out = scratch / "tracks";
  fs::remove_all(out);
  const TrackExportReport report = ExportPedestrianTracks(root, out);
  const CorpusConfig config = ReadCorpusDirectoryConfig(root);
  ASSERT_EQ(report.units, CorpusUnits(config).size());
  size_t rows = 0;
  for (const CorpusUnit& unit : CorpusUnits(config)) {
    const sim::Episode episode = sim::ReadEpisode(UnitDirectory(root, unit) / "episode.json");
    uint64_t last_frame = 0;
    std::set<int> ids;
    for (const std::string& line : testing::Lines(testing::ReadTextFile(out / (unit.name() + ".txt")))) {
      double frame = 0, id = 0, x = 0, y = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf\t%lf\t%lf\t%lf", &frame, &id, &x, &y), 4) << line;
      ASSERT_GE(static_cast<uint64_t>(frame), last_frame) << "sorted by frame";
      last_frame = static_cast<uint64_t>(frame);
      const auto step = static_cast<size_t>(frame) / 10 * 12;
      const Eigen::Vector3d feet =
          id == 1 ? episode.feet.at(step) : episode.crowd.at(static_cast<size_t>(id) - 2).feet.at(step);
      EXPECT_NEAR(x, feet.x(), 6e-4);
      EXPECT_NEAR(y, feet.z(), 6e-4);
      ids.insert(static_cast<int>(id));
      ++rows;
    }
    EXPECT_EQ(ids.size(), 1 + episode.crowd.size());
    EXPECT_EQ(last_frame, (episode.frame_count() - 1) / 12 * 10);
  }
  EXPECT_EQ(rows, report.rows);
  const nlohmann::json legend = nlohmann::json::parse(testing::ReadTextFile(out / "tracks.json"));
  EXPECT_EQ(legend["units"].size(), report.units);

  const fs::path broken = scratch / "broken";
  fs::remove_all(broken);
  fs::copy(root, broken, fs::copy_options::recursive);
  const fs::path missing = UnitDirectory(broken, CorpusUnits(config).back()) / "episode.json";
  fs::remove(missing);
  try {
    ExportPedestrianTracks(broken, broken / "tracks");
    ADD_FAILURE() << "a unit without its episode was exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(broken / "tracks"));
  fs::remove_all(broken);
  fs::remove_all(out);
}

// Per-pixel labels (full mode): the instance image agrees with the part
// labels, pixel for pixel: every person pixel has a person's instance, every
// other labelled pixel an object's, nothing is nothing; and the crowd
// instances seen are people of the frame's episode.
TEST(Corpus, InstanceMasksAgreeWithThePartLabels) {
  const fs::path& root = SmallCorpus();
  size_t person_pixels = 0;
  for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(root)) {
    ASSERT_FALSE(r.labels_semantic.empty()) << r.source;
    const Image<uint8_t> parts = DecodePngGray8(testing::ReadTextFile(r.Resolve(r.labels_semantic)), r.labels_semantic);
    const Image<uint16_t> instances =
        DecodePngGray16(testing::ReadTextFile(r.Resolve(r.labels_instance)), r.labels_instance);
    ASSERT_EQ(parts.width(), r.intrinsics.width);
    ASSERT_EQ(instances.width(), parts.width());
    ASSERT_EQ(instances.height(), parts.height());
    for (size_t i = 0; i < parts.size(); ++i) {
      const auto part = static_cast<scenes::PartLabel>(parts.data()[i]);
      const uint16_t instance = instances.data()[i];
      ASSERT_LT(parts.data()[i], scenes::kNumPartLabels);
      if (part == scenes::PartLabel::kAgent) {
        // Crowd members are numbered from 1 (the wearer, 0, is never in view).
        ASSERT_GT(instance, kPersonInstance16) << r.source << " pixel " << i;
        ASSERT_LE(instance - kPersonInstance16, static_cast<int>(*r.crowd)) << r.source << " pixel " << i;
        ++person_pixels;
      } else if (part == scenes::PartLabel::kUnknown) {
        ASSERT_EQ(instance, 0) << r.source << " pixel " << i;
      } else {
        ASSERT_LT(instance, kPersonInstance16) << r.source << " pixel " << i;
      }
    }
  }
  EXPECT_GT(person_pixels, 0u) << "no frame of the small corpus sees anyone";
}

// The crowd in every record (`people`) is the episode's crowd at the frame:
// positions and futures on its tracks, the same points in the camera and ego
// frames, velocities the tracks' central differences, visible pixels those of
// its instance in labels_instance, and a box holding all of them and the
// projected feet.
TEST(Corpus, CrowdAnnotationsAgreeWithTheEpisodeAndTheMasks) {
  const fs::path& root = SmallCorpus();
  const CorpusConfig config = ReadCorpusDirectoryConfig(root);
  std::map<std::string, sim::Episode> episodes;
  for (const CorpusUnit& unit : CorpusUnits(config))
    episodes.emplace(unit.name(), sim::ReadEpisode(UnitDirectory(root, unit) / "episode.json"));
  size_t people_seen = 0, boxes = 0, feet_in_boxes = 0;
  for (const predictor::FrameRecord& r : predictor::ReadFrameRecords(root)) {
    const sim::Episode& episode = episodes.at(*r.unit);
    ASSERT_TRUE(r.people) << r.source;
    ASSERT_EQ(r.people->size(), episode.crowd.size()) << r.source;
    const auto step = static_cast<size_t>(std::lround(*r.time_s * kSimulationRateHz));
    const Rigid3 camera_from_world = r.world_from_camera.inverse();
    const predictor::EgoFrame ego = predictor::EgoFrame::FromGroundPlane(*r.ground_plane_camera);
    const Image<uint16_t> instances =
        DecodePngGray16(testing::ReadTextFile(r.Resolve(r.labels_instance)), r.labels_instance);
    for (size_t i = 0; i < r.people->size(); ++i) {
      const predictor::RecordPerson& person = (*r.people)[i];
      ASSERT_EQ(person.id, static_cast<int>(i) + 1) << r.source;
      const sim::CrowdTrack& track = episode.crowd.at(i);
      ASSERT_EQ(track.instance_id - scenes::kAgentInstanceBase, static_cast<uint32_t>(person.id));
      EXPECT_NEAR((person.position_world - track.feet.at(step)).norm(), 0.0, 1e-3) << r.source;
      ASSERT_EQ(person.future_world.size(), r.future_world.size());
      for (size_t j = 0; j < person.future_world.size(); ++j) {
        const size_t at = std::min(step + (j + 1) * 15, track.feet.size() - 1);
        EXPECT_NEAR((person.future_world[j] - track.feet[at]).norm(), 0.0, 1e-3) << r.source << " point " << j;
        EXPECT_NEAR((person.future_camera[j] - camera_from_world * person.future_world[j]).norm(), 0.0, 2e-3);
      }
      const predictor::Trajectory2d in_ego = predictor::FutureInEgoFrame(person.future_world, r.world_from_camera, ego,
                                                                         static_cast<int>(person.future_world.size()));
      for (size_t j = 0; j < in_ego.size(); ++j) EXPECT_NEAR((person.future_ego[j] - in_ego[j]).norm(), 0.0, 3e-3);
      if (step >= 1 && step + 1 < track.feet.size()) {
        const Eigen::Vector3d difference = (track.feet[step + 1] - track.feet[step - 1]) * episode.rate_hz / 2.0;
        EXPECT_NEAR((person.velocity_world - difference).norm(), 0.0, 2e-3) << r.source;
      }
      EXPECT_NEAR(person.velocity_camera.norm(), person.velocity_world.norm(), 2e-3);
      EXPECT_NEAR((person.position_camera - camera_from_world * person.position_world).norm(), 0.0, 2e-3);

      uint64_t pixels = 0;
      Eigen::Vector2d low(1e9, 1e9), high(-1e9, -1e9);
      for (int v = 0; v < instances.height(); ++v)
        for (int u = 0; u < instances.width(); ++u)
          if (instances.at(u, v) == kPersonInstance16 + person.id) {
            ++pixels;
            low = low.cwiseMin(Eigen::Vector2d(u, v));
            high = high.cwiseMax(Eigen::Vector2d(u, v));
          }
      EXPECT_EQ(person.visible_pixels, pixels) << r.source << " person " << person.id;
      ASSERT_EQ(person.bbox.has_value(), pixels > 0) << r.source << " person " << person.id;
      if (pixels == 0) continue;
      ++people_seen;
      const Eigen::Vector4d& box = *person.bbox;
      // Every pixel of the person lies in its box (rasterised pixel centres
      // are inside the projected triangles, to half a pixel).
      EXPECT_LE(box[0], low.x() + 0.5) << r.source << " person " << person.id;
      EXPECT_LE(box[1], low.y() + 0.5) << r.source << " person " << person.id;
      EXPECT_GE(box[2], high.x() - 0.5) << r.source << " person " << person.id;
      EXPECT_GE(box[3], high.y() - 0.5) << r.source << " person " << person.id;
      ++boxes;
      if (person.position_camera.z() > 0.1) {
        const Eigen::Vector2d feet = r.intrinsics.Project(person.position_camera);
        if (r.intrinsics.InImage(feet)) {
          EXPECT_TRUE(feet.x() >= box[0] - 0.01 && feet.x() <= box[2] + 0.01 && feet.y() >= box[1] - 0.01 &&
                      feet.y() <= box[3] + 0.01)
              << r.source << " person " << person.id << ": feet at " << feet.transpose() << ", box " << box.transpose();
          ++feet_in_boxes;
        }
      }
    }
  }
  EXPECT_GT(people_seen, 0u) << "no frame of the small corpus sees anyone";
  EXPECT_GT(boxes, 0u);
  RecordProperty("visible_people", static_cast<int>(people_seen));
  RecordProperty("feet_in_view", static_cast<int>(feet_in_boxes));
}

TEST(Corpus, TrainingReadsTheCorpus) {
  const fs::path& root = SmallCorpus();
  const std::vector<predictor::FrameRecord> records = predictor::ReadFrameRecords(root);
  ASSERT_EQ(records.size(), 16u);
  SampleBuildOptions options;
  SampleBuildReport from_maps, from_depth;
  const auto stored = BuildTrainingSamples(records, options, &from_maps);
  options.use_depth = true;
  const auto computed = BuildTrainingSamples(records, options, &from_depth);
  EXPECT_GT(from_maps.used, 10u);
  EXPECT_EQ(from_maps.used, from_depth.used);
  // Training from the stored maps counts the planes the corpus found doubtful.
  std::vector<predictor::FrameRecord> marked = records;
  size_t doubtful = 0;
  for (size_t i = 0; i < marked.size(); ++i) {
    if (i % 3 == 0 && marked[i].ground_plane_stereo)
      marked[i].ground_plane_stereo_status = predictor::GroundPlaneStatus::kDoubtful;
    doubtful += marked[i].ground_plane_stereo &&
                marked[i].ground_plane_stereo_status == predictor::GroundPlaneStatus::kDoubtful &&
                marked[i].future_world.size() >= 30;
  }
  ASSERT_GT(doubtful, 0u);
  SampleBuildReport from_marked;
  BuildTrainingSamples(marked, SampleBuildOptions(), &from_marked);
  EXPECT_EQ(from_marked.doubtful_ground_plane, doubtful);
  EXPECT_EQ(from_marked.used, from_maps.used);  // used all the same
  // The stored stereo maps are those of the float depth; recomputing from the
  // millimetre PNG gives nearly the same maps and the same futures.
  for (size_t i = 0; i < std::min(stored.size(), computed.size()); ++i) {
    // The planes differ by the millimetre quantisation (RANSAC sees other
    // points): a tenth of a degree, centimetres at 15 s.
    EXPECT_LT((stored[i].trajectory - computed[i].trajectory).cwiseAbs().maxCoeff(), 0.25);
    double differing = 0;
    for (size_t k = 0; k < stored[i].egospace.size(); ++k)
      differing += std::abs(stored[i].egospace[k] - computed[i].egospace[k]) > 0.05;
    EXPECT_LT(differing / 1024.0, 0.05);
  }
}

TEST(Corpus, ThreeShardsMergedEqualOneRun) {
  const fs::path dir = testing::ScratchDir();
  std::vector<fs::path> shards;
  for (int shard = 0; shard < 3; ++shard) {
    shards.push_back(dir / fmt::format("shard{}", shard));
    Generate(SmallConfig(), shards.back(), shard, 3);
  }
  EXPECT_THROW(IndexCorpus(shards[0]), InputError);  // incomplete on its own
  EXPECT_EQ(MergeCorpora(shards, dir / "merged"), 4u);
  EXPECT_EQ(Files(dir / "merged"), Files(SmallCorpus()));
  EXPECT_TRUE(VerifyCorpus(dir / "merged").ok());
}

TEST(Corpus, VerifyNamesEveryBadFile) {
  const fs::path dir = testing::ScratchDir() / "copy";
  fs::copy(SmallCorpus(), dir, fs::copy_options::recursive);
  const std::vector<nlohmann::json> records = Records(dir);
  const fs::path flipped = dir / records[3]["left"].get<std::string>();
  std::string bytes = testing::ReadTextFile(flipped);
  bytes[bytes.size() / 2] ^= 0x01;
  testing::WriteTextFile(flipped, bytes);
  const fs::path removed = dir / records[7]["labels_ground"].get<std::string>();
  fs::remove(removed);
  const fs::path incomplete = dir / "episodes" / records[12]["unit"].get<std::string>() / "manifest.jsonl";
  fs::remove(incomplete);
  const VerifyReport report = VerifyCorpus(dir);
  EXPECT_FALSE(report.ok());
  const auto mentions = [&](const fs::path& path, const std::string& what) {
    for (const std::string& p : report.problems)
      if (p.find(path.string()) != std::string::npos && p.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(mentions(flipped, "checksum mismatch"));
  EXPECT_TRUE(mentions(removed, "missing"));
  EXPECT_TRUE(mentions(incomplete.parent_path(), "incomplete"));
  EXPECT_EQ(report.complete_units, 3u);
}

TEST(Corpus, ResumingAnInterruptedUnitGivesTheSameBytes) {
  const fs::path dir = testing::ScratchDir() / "resume";
  fs::copy(SmallCorpus(), dir, fs::copy_options::recursive);
  // What an interruption leaves: no manifest, the last frames missing, a
  // frame whose record exists but whose image is damaged, a stray temporary.
  const std::vector<nlohmann::json> records = Records(dir);
  const fs::path unit = dir / "episodes" / records[4]["unit"].get<std::string>();
  fs::remove(unit / "manifest.jsonl");
  for (const auto& entry : fs::directory_iterator(unit))
    if (entry.path().filename().string().rfind("000003", 0) == 0) fs::remove(entry.path());
  testing::WriteTextFile(dir / records[5]["right"].get<std::string>(), "not a png");
  testing::WriteTextFile(unit / ".000003.json.fltmp-1-0", "partial");
  fs::remove(dir / "manifest.jsonl");
  const CorpusConfig config = SmallConfig();
  PrepareCorpusDirectory(dir, config);
  UnitGenerator generator(config, dir);
  size_t reused = 0;
  for (const CorpusUnit& u : CorpusUnits(config)) reused += generator.Generate(u).reused_frames;
  EXPECT_EQ(reused, 2u);  // frames 0 and 2 of that unit; 1 was damaged, 3 missing
  IndexCorpus(dir);
  EXPECT_EQ(Files(dir), Files(SmallCorpus()));
}

TEST(Corpus, ADirectoryWithAnotherCorpusIsRefused) {
  const fs::path dir = testing::ScratchDir();
  PrepareCorpusDirectory(dir / "a", SmallConfig());
  CorpusConfig other = SmallConfig();
  other.seed = 99;
  EXPECT_THROW(PrepareCorpusDirectory(dir / "a", other), InputError);
  fs::create_directories(dir / "b");
  testing::WriteTextFile(dir / "b" / "notes.txt", "mine");
  EXPECT_THROW(PrepareCorpusDirectory(dir / "b", SmallConfig()), InputError);
  EXPECT_EQ(testing::ReadTextFile(dir / "b" / "notes.txt"), "mine");
}

TEST(Corpus, FeatureModeStoresNoImages) {
  const fs::path dir = testing::ScratchDir();
  CorpusConfig config = SmallConfig();
  config.mode = CorpusMode::kFeatures;
  config.scenes = {{"street", 1}};
  config.walkers_per_scene = 1;
  Generate(config, dir);
  IndexCorpus(dir);
  for (const auto& entry : fs::recursive_directory_iterator(dir / "episodes"))
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
  EXPECT_TRUE(VerifyCorpus(dir).ok());
  SampleBuildReport report;
  EXPECT_GT(BuildTrainingSamples(predictor::ReadFrameRecords(dir), SampleBuildOptions(), &report).size(), 0u);
}

}  // namespace
}  // namespace futureloc::corpus
