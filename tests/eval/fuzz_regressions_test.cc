// The inputs fuzzing found (tests/fuzz/regressions/<harness>/), replayed
// through the harnesses themselves in the ordinary build: each must be
// refused with a clear error, not crash, hang or allocate without bound.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_utility/test_utility.h"

// The harness entry points, renamed at compile time (tests/eval/CMakeLists.txt).
extern "C" int FuzzMesh(const uint8_t* data, size_t size);
extern "C" int FuzzImage(const uint8_t* data, size_t size);
extern "C" int FuzzText(const uint8_t* data, size_t size);
extern "C" int FuzzModel(const uint8_t* data, size_t size);

namespace futureloc {
namespace {

void Replay(const std::string& harness, int (*entry)(const uint8_t*, size_t)) {
  const char* source = std::getenv("FUTURELOC_SOURCE_DIR");
  ASSERT_NE(source, nullptr) << "run through ctest";
  const std::filesystem::path dir = std::filesystem::path(source) / "tests" / "fuzz" / "regressions" / harness;
  if (!std::filesystem::is_directory(dir)) return;
  for (const auto& entry_file : std::filesystem::directory_iterator(dir)) {
    const std::string bytes = testing::ReadTextFile(entry_file.path());
    SCOPED_TRACE(entry_file.path().string());
    EXPECT_EQ(entry(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
  }
}

TEST(FuzzRegressions, MeshInputs) { Replay("fuzz_mesh", FuzzMesh); }
TEST(FuzzRegressions, ImageInputs) { Replay("fuzz_image", FuzzImage); }
TEST(FuzzRegressions, TextInputs) { Replay("fuzz_text", FuzzText); }
TEST(FuzzRegressions, ModelInputs) { Replay("fuzz_model", FuzzModel); }

}  // namespace
}  // namespace futureloc
