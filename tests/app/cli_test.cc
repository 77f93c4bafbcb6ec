// The command line as a user runs it: subcommands, help, exit status,
// results on stdout or in files, errors as one line on stderr.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/image_io.h"
#include "core/npy.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {

using testing::Lines;
using testing::RunFutureloc;

TEST(Cli, HelpAndUsage) {
  const auto help = RunFutureloc({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const char* sub : {"demo", "scene", "version"}) EXPECT_NE(help.out.find(sub), std::string::npos) << sub;
  EXPECT_EQ(RunFutureloc({}).exit_code, 2);
  EXPECT_EQ(RunFutureloc({"fly"}).exit_code, 2);
  EXPECT_EQ(RunFutureloc({"scene"}).exit_code, 2);
  EXPECT_EQ(RunFutureloc({"scene", "make", "--help"}).exit_code, 0);
  EXPECT_EQ(RunFutureloc({"scene", "make", "--family", "mall"}).exit_code, 2) << "missing -o";
}

TEST(Cli, FamiliesOneLinePerFamily) {
  const auto result = RunFutureloc({"scene", "families"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto lines = Lines(result.out);
  ASSERT_EQ(lines.size(), 8u);
  int indoor = 0, outdoor = 0;
  for (const std::string& line : lines) {
    indoor += line.find(" indoor ") != std::string::npos;
    outdoor += line.find(" outdoor ") != std::string::npos;
  }
  EXPECT_EQ(indoor, 4);
  EXPECT_EQ(outdoor, 4);
  const auto verbose = RunFutureloc({"scene", "families", "--verbose"});
  EXPECT_NE(verbose.out.find("--set corridor_width="), std::string::npos);
  EXPECT_NE(verbose.out.find("--set density="), std::string::npos);
}

TEST(Cli, MakeInfoMap) {
  const auto dir = testing::ScratchDir();
  const std::string glb = (dir / "mall7.glb").string();
  auto make = RunFutureloc({"scene", "make", "--family", "mall", "--seed", "7", "-o", glb, "--set", "density=1.5"});
  ASSERT_EQ(make.exit_code, 0) << make.err;
  EXPECT_TRUE(make.out.empty()) << "results go in the file, logs to stderr";
  auto info = RunFutureloc({"scene", "info", glb});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  for (const char* field : {"bounds:", "triangles:", "walkable:", "mall (indoor), seed 7"})
    EXPECT_NE(info.out.find(field), std::string::npos) << field << "\n" << info.out;
  auto json = RunFutureloc({"scene", "info", glb, "--json"});
  ASSERT_EQ(json.exit_code, 0);
  const auto j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["family"], "mall");
  EXPECT_GT(j["walkable_area_m2"].get<double>(), 100.0);
  EXPECT_GT(j["triangles_by_label"]["wall"].get<int>(), 0);
  const std::string png = (dir / "maps" / "map.png").string();
  auto map = RunFutureloc({"scene", "map", glb, "-o", png});
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  auto obj = RunFutureloc({"scene", "make", "--family", "park", "--seed", "0", "-o", (dir / "park.obj").string()});
  EXPECT_EQ(obj.exit_code, 0) << obj.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "park.mtl"));
}

TEST(Cli, BadUsageIsExitTwoWithOneLine) {
  const auto dir = testing::ScratchDir();
  const std::string out = (dir / "x.glb").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"scene", "make", "--family", "castle", "-o", out},
           {"scene", "make", "--family", "mall", "-o", out, "--set", "colour=3"},
           {"scene", "make", "--family", "mall", "-o", out, "--set", "density"},
           {"scene", "make", "--family", "mall", "-o", out, "--set", "density=99"},
           {"scene", "make", "--family", "mall", "-o", (dir / "x.txt").string()},
           {"scene", "make", "--family", "mall", "--seed", "-3", "-o", out},
           {"scene", "info", out, "--up", "x"},
       }) {
    const auto result = RunFutureloc(args);
    EXPECT_EQ(result.exit_code, 2) << args[3] << ": " << result.err;
    EXPECT_EQ(Lines(result.err).size(), 1u) << result.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, DemoWritesEveryFamily) {
  const auto dir = testing::ScratchDir();
  const auto result = RunFutureloc({"-q", "demo", "-o", dir.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* family : {"mall", "grocery", "showroom", "office", "campus", "park", "street", "busstop"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "scenes" / (std::string(family) + ".glb"))) << family;
    EXPECT_TRUE(std::filesystem::exists(dir / "scenes" / (std::string(family) + "_map.png"))) << family;
  }
  EXPECT_NE(result.out.find(dir.string()), std::string::npos) << "the demo says where its output is";
}

TEST(Cli, RenderWritesAPairDepthAndLabels) {
  const auto dir = testing::ScratchDir();
  const std::string glb = (dir / "street.glb").string();
  ASSERT_EQ(RunFutureloc({"-q", "scene", "make", "--family", "street", "--seed", "2", "-o", glb}).exit_code, 0);
  const auto out = dir / "frame";
  const auto result = RunFutureloc({"render", "--scene", glb, "--at", "0,6", "--yaw", "90", "--pitch", "10",
                                    "--height", "1.7", "--size", "320x240", "--right-depth", "--person", "5,6,270",
                                    "-o", out.string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* file : {"left.png", "right.png", "depth_mm.png", "depth.npy", "depth_color.png", "labels.png",
                           "labels.npy", "right_depth.npy", "camera.json"})
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  const Image<uint16_t> mm = DecodePngGray16(ReadFileBytes(out / "depth_mm.png", 1 << 26), "depth_mm.png");
  const Image<float> depth = NpyToFloatImage(ReadNpy(out / "depth.npy"), "depth.npy");
  ASSERT_EQ(mm.width(), 320);
  ASSERT_EQ(depth.width(), 320);
  int compared = 0;
  for (size_t i = 0; i < depth.size(); i += 13) {
    if (depth.data()[i] <= 0.0f || depth.data()[i] > 65.0f) continue;
    EXPECT_NEAR(mm.data()[i], depth.data()[i] * 1000.0f, 0.51f);
    ++compared;
  }
  EXPECT_GT(compared, 1000);
  const auto camera = nlohmann::json::parse(testing::ReadTextFile(out / "camera.json"));
  EXPECT_EQ(camera["intrinsics"]["width"], 320);
  EXPECT_DOUBLE_EQ(camera["baseline_m"].get<double>(), 0.1);
  EXPECT_NEAR(camera["world_from_left_camera"][1][3].get<double>(), 1.7, 1e-9) << "eye height on flat ground";
}

TEST(Cli, SimulateWritesAnEpisodeAndItsMap) {
  const auto dir = testing::ScratchDir();
  const std::string glb = (dir / "office.glb").string();
  ASSERT_EQ(RunFutureloc({"-q", "scene", "make", "--family", "office", "--seed", "2", "-o", glb}).exit_code, 0);
  const std::string episode = (dir / "ep.json").string();
  const auto result = RunFutureloc({"simulate", "--scene", glb, "--seed", "3", "--duration", "20", "--crowd", "3",
                                    "--camera-offset", "0", "-0.05", "0.05", "-o", episode});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.out.empty());
  const auto j = nlohmann::json::parse(testing::ReadTextFile(episode));
  EXPECT_EQ(j["format"], "futureloc-episode");
  EXPECT_EQ(j["frames"], 601);
  EXPECT_EQ(j["crowd"].size(), 3u);
  EXPECT_GT(std::filesystem::file_size(dir / "ep.png"), 1000u);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"simulate", "--scene", glb, "--planner", "astar", "-o", episode},
           {"simulate", "--scene", glb, "--duration", "0", "-o", episode},
           {"simulate", "--scene", glb, "--crowd", "-2", "-o", episode},
           {"simulate", "--scene", glb, "--rate", "nan", "-o", episode},
           {"simulate", "--scene", glb, "-o", (dir / "ep.txt").string()}}) {
    const auto bad = RunFutureloc(args);
    EXPECT_EQ(bad.exit_code, 2) << args[3] << ": " << bad.err;
    EXPECT_EQ(Lines(bad.err).size(), 1u) << bad.err;
  }
}

TEST(Cli, VersionNamesTheLibraries) {
  const auto result = RunFutureloc({"version"});
  ASSERT_EQ(result.exit_code, 0);
  for (const char* library : {"assimp", "OpenCV", "osmesa", "Bullet", "OMPL"})
    EXPECT_NE(result.out.find(library), std::string::npos) << library;
}

}  // namespace
}  // namespace futureloc
