// Every malformed mesh is refused with one line naming the file and the
// problem, never a crash (docs/reliability.md).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "core/file_io.h"
#include "scenes/families.h"
#include "scenes/scene_io.h"
#include "tests/test_utility/malformed_inputs.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc::scenes {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), ::tolower);
  return s;
}

TEST(BadInput, EveryMalformedMeshGetsOneClearLine) {
  const auto dir = testing::ScratchDir();
  SaveScene(MakeScene("office", 1), dir / "valid.glb");
  const std::string valid = ReadFileBytes(dir / "valid.glb", size_t{1} << 30);
  const auto inputs = testing::WriteMalformedMeshes(dir, valid);
  ASSERT_GE(inputs.size(), 20u);
  for (const auto& input : inputs) {
    try {
      LoadScene(input.path);
      ADD_FAILURE() << input.path << " was accepted";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(input.path.string() + ": ", 0), 0u) << "message does not start with the file: " << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_NE(Lower(what).find(input.problem), std::string::npos)
          << "expected '" << input.problem << "' in: " << what;
    }
  }
}

TEST(BadInput, BadLoadOptionsAreRefused) {
  const auto dir = testing::ScratchDir();
  SaveScene(MakeScene("office", 1), dir / "valid.glb");
  for (double scale : {0.0, -1.0, std::nan(""), 1e9}) {
    LoadOptions options;
    options.unit_scale = scale;
    EXPECT_THROW(LoadScene(dir / "valid.glb", options), InputError) << scale;
  }
  LoadOptions options;
  options.ground_pattern = "([unclosed";
  EXPECT_THROW(LoadScene(dir / "valid.glb", options), InputError);
}

TEST(BadInput, InvalidScenesAreNotSaved) {
  const auto dir = testing::ScratchDir();
  Scene empty;
  EXPECT_THROW(SaveScene(empty, dir / "empty.glb"), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.glb"));
  EXPECT_THROW(SaveScene(MakeScene("office", 1), dir / "scene.fbx"), InputError);
}

}  // namespace
}  // namespace futureloc::scenes
