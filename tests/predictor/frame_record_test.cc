// The frame record: one type with a JSON round trip, the refusals of the
// one reader, and the documentation's table kept in step with the fields.
#include "predictor/frame_record.h"

#include <regex>
#include <set>
#include <sstream>

#include <functional>

#include <gtest/gtest.h>

#include "core/camera_io.h"
#include "core/error.h"
#include "core/file_io.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::predictor {
namespace {
namespace fs = std::filesystem;

// A record as a corpus writes it, every field set.
FrameRecord CorpusLikeRecord() {
  FrameRecord r;
  r.frame = 3000007;
  r.unit = "0003-mall-s00-w00";
  r.number = 7;
  r.time_s = 3.5;
  r.scene = RecordScene{"mall", "indoor", "scenes/mall-s00.glb", 42};
  r.walker_seed = 99;
  r.crowd = 5;
  r.intrinsics = PinholeCamera{640, 480, 320.0, 320.0, 319.5, 239.5};
  r.baseline_m = 0.1;
  r.world_from_camera = MakeRigid(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                                  Eigen::Vector3d(1.0, 1.6, -2.0));
  r.wearer = RecordWearer{1.6, 17.2, 12.5, -0.5, 1, 1.1, false};
  GroundPlaneModel plane;
  plane.normal_camera = Eigen::Vector3d(0.0, -1.0, 0.0);
  plane.eye_height = 1.6;
  r.ground_plane_camera = plane;
  r.stereo_fit_attempted = true;
  r.ground_plane_stereo = plane;
  r.ground_plane_stereo_inlier_ratio = 0.41;
  r.future_rate_hz = 2.0;
  for (int i = 1; i <= 30; ++i) {
    r.future_world.emplace_back(1.0, 0.0, -2.0 + 0.5 * i);
    r.future_camera.emplace_back(0.0, 1.6, 0.5 * i);
    r.future_ego.emplace_back(0.0, 0.5 * i);
  }
  // Two plausible futures, to the millimetre as they are stored: the true
  // one and one veering left.
  PlausibleFutureSet set;
  set.true_index = 0;
  for (int k = 0; k < 2; ++k) {
    PlausibleFuture f;
    f.weight = k == 0 ? 0.625 : 0.375;
    f.route_class = k;
    f.destination = k == 0 ? "true" : "shelf";
    for (int i = 1; i <= 30; ++i) {
      f.world.emplace_back(1.0 + 0.125 * k * i, 0.0, -2.0 + 0.5 * i);
      f.camera.emplace_back(-0.125 * k * i, 1.6, 0.5 * i);
      f.ego.emplace_back(0.125 * k * i, 0.5 * i);
    }
    set.futures.push_back(f);
  }
  r.plausible_futures = set;
  // The crowd: five people, to the millimetre, one of them in view.
  r.people.emplace();
  for (int id = 1; id <= 5; ++id) {
    RecordPerson person;
    person.id = id;
    person.height_m = 1.5 + 0.125 * id;
    person.position_world = Eigen::Vector3d(0.5 * id, 0.0, 4.0);
    person.velocity_world = Eigen::Vector3d(0.0, 0.0, -1.25);
    person.position_camera = Eigen::Vector3d(0.25 * id, 1.6, 6.0);
    person.velocity_camera = Eigen::Vector3d(0.0, 0.0, -1.25);
    person.position_ego = Eigen::Vector2d(-0.25 * id, 6.0);
    person.velocity_ego = Eigen::Vector2d(0.0, -1.25);
    for (int i = 1; i <= 30; ++i) {
      person.future_world.emplace_back(0.5 * id, 0.0, 4.0 - 0.625 * i);
      person.future_camera.emplace_back(0.25 * id, 1.6, 6.0 - 0.625 * i);
      person.future_ego.emplace_back(-0.25 * id, 6.0 - 0.625 * i);
    }
    if (id == 2) {
      person.visible_pixels = 1234;
      person.bbox = Eigen::Vector4d(300.25, 100.5, 340.75, 260.0);
    }
    r.people->push_back(person);
  }
  r.depth = "episodes/u/000007_depth_stereo_mm.png";
  r.depth_scale = 0.001;
  r.left = "episodes/u/000007_left.png";
  r.right = "episodes/u/000007_right.png";
  r.depth_exact = "episodes/u/000007_depth_mm.png";
  r.egospace_exact = "episodes/u/000007_egospace_exact.npy";
  r.egospace_stereo = "episodes/u/000007_egospace_stereo.npy";
  r.depth_feature = "episodes/u/000007_depth_feature.npy";
  r.labels_egospace = "episodes/u/000007_labels_egospace.npy";
  r.labels_ground = "episodes/u/000007_labels_ground.npy";
  r.label_rays = 11024;
  r.files["left"] = TrackedFile{r.left, 123, "0123456789abcdef"};
  return r;
}

std::string ErrorOf(const nlohmann::json& json) {
  try {
    FrameRecord::FromJson(json, "m.jsonl:3", "/corpus");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameRecord, RoundTripsThroughJson) {
  const FrameRecord original = CorpusLikeRecord();
  const std::string line = original.ToJson().dump();
  const FrameRecord read = FrameRecord::Parse(line, "m.jsonl:1", "/corpus");
  EXPECT_EQ(read.ToJson().dump(), line);  // the bytes a corpus writes, read and written again
  EXPECT_EQ(read.source, "m.jsonl:1");
  EXPECT_EQ(read.Resolve(read.left), fs::path("/corpus") / original.left);
  EXPECT_EQ(read.frame, original.frame);
  EXPECT_EQ(read.unit, original.unit);
  EXPECT_EQ(read.scene, original.scene);
  EXPECT_EQ(read.wearer, original.wearer);
  EXPECT_EQ(read.files, original.files);
  EXPECT_TRUE(read.world_from_camera.isApprox(original.world_from_camera, 0.0));
  EXPECT_EQ(read.future_ego, original.future_ego);
  EXPECT_EQ(read.people, original.people);
  EXPECT_TRUE(read.IsIndoor());
}

TEST(FrameRecord, AMinimalTrainingRecordIsEnough) {
  // What another camera's dataset provides: docs/dataset.md's training set.
  const nlohmann::json j = {{"frame", 12},
                            {"depth", "depth/000012.png"},
                            {"intrinsics", IntrinsicsToJson(PinholeCamera{64, 48, 40, 40, 31.5, 23.5})},
                            {"world_from_camera", RigidToJson(Rigid3::Identity())},
                            {"future_rate_hz", 2.0},
                            {"future_world", {{0.0, 0.0, 1.0}, {0.0, 0.0, 2.0}}},
                            {"their_own_field", "ignored"}};
  const FrameRecord r = FrameRecord::FromJson(j, "m.jsonl:1", "/data");
  EXPECT_EQ(r.DepthScale(), 0.001);
  EXPECT_FALSE(r.scene);
  EXPECT_FALSE(r.stereo_fit_attempted);
  EXPECT_EQ(r.future_world.size(), 2u);
  const nlohmann::json written = r.ToJson();
  EXPECT_FALSE(written.contains("ground_plane_stereo"));
  EXPECT_FALSE(written.contains("their_own_field"));
}

TEST(FrameRecord, ANullStereoPlaneMeansNoPlaneWasFound) {
  nlohmann::json j = CorpusLikeRecord().ToJson();
  j["ground_plane_stereo"] = nullptr;
  j["egospace_stereo"] = nullptr;
  const FrameRecord r = FrameRecord::FromJson(j, "m.jsonl:1", "/corpus");
  EXPECT_TRUE(r.stereo_fit_attempted);
  EXPECT_FALSE(r.ground_plane_stereo);
  EXPECT_TRUE(r.egospace_stereo.empty());
  EXPECT_EQ(r.ToJson(), j);  // and it writes the nulls back
}

TEST(FrameRecord, RefusesPathsThatLeaveTheDirectory) {
  for (const char* key : {"depth", "left", "egospace_stereo", "labels_ground"})
    for (const char* path : {"../outside.png", "/etc/passwd", "a/../../b.npy", ""}) {
      nlohmann::json j = CorpusLikeRecord().ToJson();
      j[key] = path;
      const std::string error = ErrorOf(j);
      EXPECT_NE(error.find("m.jsonl:3"), std::string::npos) << key << " " << path;
      EXPECT_NE(error.find(key), std::string::npos) << error;
    }
  nlohmann::json j = CorpusLikeRecord().ToJson();
  j["files"]["left"]["path"] = "../../x";
  EXPECT_NE(ErrorOf(j).find("files.left"), std::string::npos) << ErrorOf(j);
  j = CorpusLikeRecord().ToJson();
  j["scene"]["file"] = "/abs/scene.glb";
  EXPECT_NE(ErrorOf(j).find("scene file"), std::string::npos) << ErrorOf(j);
}

TEST(FrameRecord, RefusesANonUnitNormalAndOtherBadNumbers) {
  const auto with = [](const char* key, const nlohmann::json& value) {
    nlohmann::json j = CorpusLikeRecord().ToJson();
    j[key] = value;
    return ErrorOf(j);
  };
  EXPECT_NE(with("ground_plane_camera", {{"normal", {0.0, -2.0, 0.0}}, {"eye_height", 1.6}}).find("unit normal"),
            std::string::npos);
  EXPECT_NE(with("ground_plane_stereo", {{"normal", {0.0, -1.0, 0.0}}, {"eye_height", -1.0}}).find("positive eye height"),
            std::string::npos);
  EXPECT_NE(with("ground_plane_camera", "flat").find("ground_plane_camera"), std::string::npos);
  EXPECT_NE(with("future_world", {{0.0, 0.0}}).find("[x, y, z]"), std::string::npos);
  EXPECT_NE(with("future_ego", {{0.0, 1.0, 2.0}}).find("[x, z]"), std::string::npos);
  EXPECT_NE(with("future_rate_hz", -2.0).find("future_rate_hz"), std::string::npos);
  EXPECT_NE(with("depth_scale", 0.0).find("depth_scale"), std::string::npos);
  EXPECT_NE(with("frame", "seven").find("wrong type"), std::string::npos);
  nlohmann::json j = CorpusLikeRecord().ToJson();
  j["world_from_camera"][0][0] = 3.0;
  EXPECT_NE(ErrorOf(j).find("rigid"), std::string::npos) << ErrorOf(j);
  j = CorpusLikeRecord().ToJson();
  j.erase("future_world");
  EXPECT_NE(ErrorOf(j).find("'future_world'"), std::string::npos) << ErrorOf(j);
  EXPECT_NE(ErrorOf(nlohmann::json::array()).find("not a JSON object"), std::string::npos);
  EXPECT_THROW(FrameRecord::Parse("{\"frame\": 1", "m.jsonl:1", "/"), InputError);
}

TEST(FrameRecord, RefusesPlausibleFuturesThatContradictThemselves) {
  const auto refused = [](const std::function<void(nlohmann::json&)>& spoil, const std::string& expected) {
    nlohmann::json j = CorpusLikeRecord().ToJson();
    spoil(j["plausible_futures"]);
    try {
      FrameRecord::FromJson(j, "m.jsonl:4", "/data");
      ADD_FAILURE() << "accepted: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.jsonl:4"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused([](nlohmann::json& p) { p["futures"][1]["weight"] = 0.5; }, "sum to");
  refused([](nlohmann::json& p) { p["futures"][1]["weight"] = -0.375; }, "outside [0, 1]");
  refused([](nlohmann::json& p) { p["true_index"] = 2; }, "true_index 2");
  refused([](nlohmann::json& p) { p["futures"][1]["ego"].erase(0); }, "30 points");
  refused([](nlohmann::json& p) { p["futures"][1]["class"] = 7; }, "class 7");
  refused([](nlohmann::json& p) { p["futures"][0]["world"][3][0] = nullptr; }, "wrong type");
  refused([](nlohmann::json& p) { p["futures"] = nlohmann::json::array(); }, "1 to 64");
  refused([](nlohmann::json& p) { p = 3; }, "true_index");
  refused([](nlohmann::json& p) { p["futures"][1]["class"] = 0.9; }, "not an integer");
  refused([](nlohmann::json& p) { p["futures"][1]["class"] = 4294967296.0; }, "not an integer");
  refused([](nlohmann::json& p) { p["true_index"] = 1; }, "true future's class must be 0");
  refused(
      [](nlohmann::json& p) {
        p["futures"].push_back(p["futures"][1]);
        p["futures"][2]["class"] = 2;
        p["futures"][1]["class"] = 0;
        p["futures"][2]["weight"] = 0.0;
      },
      "skip a number");
}

TEST(FrameRecord, RefusesACrowdThatContradictsItself) {
  const auto refused = [](const std::function<void(nlohmann::json&)>& spoil, const std::string& expected) {
    nlohmann::json j = CorpusLikeRecord().ToJson();
    spoil(j);
    try {
      FrameRecord::FromJson(j, "m.jsonl:5", "/data");
      ADD_FAILURE() << "accepted: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("m.jsonl:5"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refused([](nlohmann::json& j) { j["people"][3]["id"] = 2; }, "id 2 after id 3");
  refused([](nlohmann::json& j) { j["people"][0]["id"] = 0; }, "an integer from 1");
  refused([](nlohmann::json& j) { j["people"][0]["id"] = 1.5; }, "an integer from 1");
  refused([](nlohmann::json& j) { j["people"][4]["id"] = 40000; }, "to 32767");
  refused([](nlohmann::json& j) { j["people"][1]["visible_pixels"] = 1e300; }, "must be a count");
  refused([](nlohmann::json& j) { j["people"][1]["visible_pixels"] = -3; }, "must be a count");
  refused([](nlohmann::json& j) { j["people"][1]["visible_pixels"] = 0; }, "a bbox but no visible pixels");
  refused([](nlohmann::json& j) { j["people"][1]["future_ego"].erase(0); }, "30 points");
  refused([](nlohmann::json& j) { j["people"][1]["position_world"] = {1.0, 2.0}; }, "position_world");
  refused([](nlohmann::json& j) { j["people"][1]["velocity_camera"][0] = nullptr; }, "wrong type");
  refused([](nlohmann::json& j) { j["people"][1]["height_m"] = -1.7; }, "height");
  refused([](nlohmann::json& j) { j["people"][1]["bbox"] = {340.0, 100.0, 300.0, 260.0}; }, "u_min");
  refused([](nlohmann::json& j) { j["people"][1]["bbox"] = {300.0, 100.0, 700.0, 260.0}; }, "leaves the image");
  refused([](nlohmann::json& j) { j["people"][1]["visible_pixels"] = 640 * 480 + 1; }, "more visible pixels");
  refused([](nlohmann::json& j) { j["people"].erase(4); }, "crowd says 5");
  refused([](nlohmann::json& j) { j["people"] = nlohmann::json::array({1}); }, "person that is not an object");
  refused([](nlohmann::json& j) { j["people"] = 7; }, "array of people");
  refused(
      [](nlohmann::json& j) {
        const nlohmann::json person = j["people"][0];
        j["people"] = nlohmann::json::array();
        for (int i = 0; i < 300; ++i) j["people"].push_back(person);
      },
      "more than 256");
}

TEST(FrameRecord, TheReaderStreamsEveryManifestAndNamesTheBadLine) {
  const fs::path dir = testing::ScratchDir();
  const std::string good = CorpusLikeRecord().ToJson().dump() + "\n";
  fs::create_directories(dir / "episodes" / "a");
  fs::create_directories(dir / "episodes" / "b");
  testing::WriteTextFile(dir / "episodes" / "a" / "manifest.jsonl", good + good);
  testing::WriteTextFile(dir / "episodes" / "b" / "manifest.jsonl", good);
  EXPECT_EQ(ReadFrameRecords(dir).size(), 3u);  // not indexed yet: every unit's manifest
  testing::WriteTextFile(dir / "manifest.jsonl", good + "\n" + good + "not json\n");
  try {
    ReadFrameRecords(dir);
    ADD_FAILURE() << "a bad line was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.jsonl:4"), std::string::npos) << e.what();
  }
  testing::WriteTextFile(dir / "manifest.jsonl", "\n");
  EXPECT_THROW(ReadFrameRecords(dir), InputError);  // no record at all
  EXPECT_THROW(ReadFrameRecords(dir / "absent"), InputError);
}

// docs/dataset.md's record table names exactly the fields the type has.
TEST(FrameRecord, TheDocumentationListsEveryField) {
  const char* source_dir = std::getenv("FUTURELOC_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr);
  const std::string doc = testing::ReadTextFile(fs::path(source_dir) / "docs" / "dataset.md");
  const size_t start = doc.find("The **record**");
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("\n\n", doc.find("| --- |", start));
  std::set<std::string> documented;
  const std::regex key_cell(R"(^\| ([^|]+)\|)");
  const std::regex key("`([a-z_0-9]+)`");
  std::istringstream table(doc.substr(start, end - start));
  for (std::string row; std::getline(table, row);) {
    std::smatch cell;
    if (!std::regex_search(row, cell, key_cell)) continue;
    const std::string first = cell[1];
    for (auto it = std::sregex_iterator(first.begin(), first.end(), key); it != std::sregex_iterator(); ++it)
      documented.insert((*it)[1]);
  }
  std::set<std::string> fields;
  for (const RecordField& field : FrameRecordFields()) fields.insert(field.key);
  EXPECT_EQ(documented, fields);
  // And every field a corpus record holds is in the table.
  const nlohmann::json written = CorpusLikeRecord().ToJson();
  for (const auto& [name, value] : written.items()) EXPECT_TRUE(fields.count(name)) << name;
}

}  // namespace
}  // namespace futureloc::predictor
