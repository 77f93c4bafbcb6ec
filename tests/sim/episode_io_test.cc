#include <gtest/gtest.h>

#include "core/error.h"
#include "scenes/families.h"
#include "sim/episode.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::sim {
namespace {

Episode MakeEpisode() {
  const scenes::Scene scene = scenes::MakeScene("park", 1);
  const CollisionWorld world(scene);
  const WalkableMap map(scene, world);
  EpisodeOptions o;
  o.seed = 2;
  o.duration_s = 30;
  o.crowd = 3;
  o.eye_from_camera.translation() = Eigen::Vector3d(0.0, -0.05, 0.04);
  return SimulateEpisode(scene, world, map, o);
}

TEST(EpisodeIo, RoundTripKeepsEverythingToItsPrecision) {
  const Episode e = MakeEpisode();
  const auto path = testing::ScratchDir() / "ep.json";
  WriteEpisode(path, e);
  const Episode back = ReadEpisode(path);
  ASSERT_EQ(back.frame_count(), e.frame_count());
  EXPECT_EQ(back.scene, e.scene);
  EXPECT_EQ(back.seed, e.seed);
  EXPECT_EQ(back.legs.size(), e.legs.size());
  EXPECT_EQ(back.crowd.size(), e.crowd.size());
  for (size_t i = 0; i < e.frame_count(); i += 7) {
    EXPECT_LT((back.feet[i] - e.feet[i]).norm(), 1e-4);
    EXPECT_LT((back.world_from_camera[i].matrix() - e.world_from_camera[i].matrix()).cwiseAbs().maxCoeff(), 2e-4);
    EXPECT_EQ(back.pitch_bin[i], e.pitch_bin[i]);
  }
  // The camera sits at the rig offset from the eyes.
  const Eigen::Vector3d offset = e.world_from_eye[0].inverse() * e.world_from_camera[0].translation();
  EXPECT_LT((offset - Eigen::Vector3d(0.0, -0.05, 0.04)).norm(), 1e-9);
  // Writing what was read gives the same bytes.
  EXPECT_TRUE(EpisodeToJson(back) == EpisodeToJson(e));
}

TEST(EpisodeIo, ResamplingKeepsThePath) {
  const Episode e = MakeEpisode();
  const Episode slow = Resample(e, 10.0);
  EXPECT_EQ(slow.frame_count(), static_cast<size_t>(std::floor(e.times.back() * 10.0 + 1e-9)) + 1);
  for (size_t i = 0; i < slow.frame_count(); ++i) {
    EXPECT_NEAR(slow.times[i], e.times[3 * i], 1e-9);
    EXPECT_LT((slow.feet[i] - e.feet[3 * i]).norm(), 1e-9);
  }
  const Episode fast = Resample(e, 60.0);
  EXPECT_LT((fast.feet[1] - 0.5 * (e.feet[0] + e.feet[1])).norm(), 1e-9);
  EXPECT_THROW(Resample(e, 0.0), InputError);
}

TEST(EpisodeIo, MalformedFilesAreRefused) {
  const std::string good = EpisodeToJson(MakeEpisode());
  const auto refused = [](const std::string& text, const std::string& fragment) {
    try {
      EpisodeFromJson(text, "ep.json");
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("ep.json: ", 0), 0u);
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  refused(good.substr(0, good.size() / 2), "not valid JSON");
  refused("{\"format\": \"something else\"}", "not a futureloc episode");
  std::string wrong_version = good;
  wrong_version.replace(wrong_version.find("\"version\":1"), 11, "\"version\":9");
  refused(wrong_version, "version 9");
  std::string short_array = good;
  short_array.replace(short_array.find("\"frames\":"), 9, "\"frames\":1");  // frames now claims 1x more digits
  refused(short_array, "values, expected");
  std::string bad_rate = good;
  bad_rate.replace(bad_rate.find("\"rate_hz\":30"), 12, "\"rate_hz\":-1");
  refused(bad_rate, "rate_hz");
  // A leg's layer (written on maps of several): a layer number from 0 to 15.
  ASSERT_EQ(good.find("\"layer\""), std::string::npos) << "a single-layer episode writes no layer";
  const size_t kind = good.find("\"kind\":");
  ASSERT_NE(kind, std::string::npos);
  for (const char* layer : {"16", "-1", "1.5", "\"2\"", "18446744073709551617"}) {
    std::string bad_layer = good;
    bad_layer.insert(kind, std::string("\"layer\":") + layer + ",");
    refused(bad_layer, "legs[0].layer is not a layer number from 0 to 15");
  }
}

// On a map of several layers each leg keeps its destination's layer, and
// reads back with it; absent, it is layer 0.
TEST(EpisodeIo, LegsKeepTheirLayer) {
  Episode e = MakeEpisode();
  ASSERT_FALSE(e.legs.empty());
  e.legs.resize(2, e.legs.front());  // one with a layer, one without, whatever the walk's legs
  e.legs[0].layer = 3;
  e.legs[1].layer = 0;
  const std::string text = EpisodeToJson(e);
  EXPECT_NE(text.find("\"layer\":3"), std::string::npos);
  const Episode back = EpisodeFromJson(text, "ep.json");
  EXPECT_EQ(back.legs[0].layer, 3);
  EXPECT_EQ(back.legs[1].layer, 0);
  EXPECT_EQ(EpisodeToJson(back), text);
}

}  // namespace
}  // namespace futureloc::sim
