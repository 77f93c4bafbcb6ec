// The bad-input sweep over the command line: every entry point that reads a
// file, on every kind of malformed file. Exit status 1 or 2 (never a
// signal), one line on stderr naming the file, and no output left behind.
#include <gtest/gtest.h>

#include "core/file_io.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/malformed_inputs.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {

TEST(BadInputSweep, SceneCommandsOnMalformedMeshes) {
  const auto dir = testing::ScratchDir();
  scenes::SaveScene(scenes::MakeScene("office", 1), dir / "valid.glb");
  const auto inputs = testing::WriteMalformedMeshes(dir, ReadFileBytes(dir / "valid.glb", size_t{1} << 30));
  for (const auto& input : inputs) {
    const std::string png = (dir / "out" / (input.path.filename().string() + ".png")).string();
    const std::string frame = (dir / "out" / (input.path.filename().string() + "_frame")).string();
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"scene", "info", input.path.string()},
             {"scene", "map", input.path.string(), "-o", png},
             {"render", "--scene", input.path.string(), "--at", "0,0", "-o", frame},
             {"simulate", "--scene", input.path.string(), "--duration", "5", "-o", frame + ".json"}}) {
      const auto result = testing::RunFutureloc(args);
      EXPECT_FALSE(result.signaled) << args[1] << " " << input.path << " died with signal " << result.signal;
      EXPECT_EQ(result.exit_code, 1) << args[1] << " " << input.path << ": " << result.err;
      const auto lines = testing::Lines(result.err);
      ASSERT_EQ(lines.size(), 1u) << result.err;
      EXPECT_NE(lines[0].find(input.path.string()), std::string::npos) << lines[0];
      EXPECT_TRUE(result.out.empty());
    }
    EXPECT_FALSE(std::filesystem::exists(png)) << "an output was written for " << input.path;
    EXPECT_FALSE(std::filesystem::exists(frame)) << "an output was written for " << input.path;
    EXPECT_FALSE(std::filesystem::exists(frame + ".json")) << "an output was written for " << input.path;
  }
}

TEST(BadInputSweep, SimulateOnASceneWithoutWalkableGround) {
  // A floor entirely covered by one big block: a valid mesh where nobody can stand.
  const auto dir = testing::ScratchDir();
  testing::WriteTextFile(dir / "covered.obj",
                         "o Floor\nv -2 0 -2\nv -2 0 2\nv 2 0 2\nv 2 0 -2\nf 1 2 3\nf 1 3 4\n"
                         "o Block\nv -3 0 -3\nv 3 0 -3\nv 3 0 3\nv -3 0 3\nv -3 3 -3\nv 3 3 -3\nv 3 3 3\nv -3 3 3\n"
                         "f 5 6 7\nf 5 7 8\nf 9 11 10\nf 9 12 11\nf 5 9 10\nf 5 10 6\nf 6 10 11\nf 6 11 7\n"
                         "f 7 11 12\nf 7 12 8\nf 8 12 9\nf 8 9 5\n");
  const auto result = testing::RunFutureloc({"simulate", "--scene", (dir / "covered.obj").string(), "-o",
                                             (dir / "ep.json").string()});
  EXPECT_EQ(result.exit_code, 1) << result.err;
  ASSERT_EQ(testing::Lines(result.err).size(), 1u) << result.err;
  EXPECT_NE(result.err.find("no walkable ground"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("covered.obj"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "ep.json"));
}

}  // namespace
}  // namespace futureloc
