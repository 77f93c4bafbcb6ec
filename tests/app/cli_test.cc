// The command line as a user runs it: subcommands, help, exit status,
// results on stdout or in files, errors as one line on stderr.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

TEST(Cli, VersionNamesTheLibraries) {
  const auto result = RunFutureloc({"version"});
  ASSERT_EQ(result.exit_code, 0);
  for (const char* library : {"assimp", "OpenCV", "OSMesa", "Bullet", "OMPL"})
    EXPECT_NE(result.out.find(library), std::string::npos) << library;
}

}  // namespace
}  // namespace futureloc
