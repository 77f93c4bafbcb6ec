#include "core/file_io.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/test_utility/test_utility.h"

namespace futureloc {
namespace {
namespace fs = std::filesystem;

size_t CountFiles(const fs::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(FileIo, AtomicWriteLeavesOnlyTheFinalFile) {
  const fs::path dir = testing::ScratchDir();
  AtomicWriteFile(dir / "a.bin", "hello");
  EXPECT_EQ(testing::ReadTextFile(dir / "a.bin"), "hello");
  AtomicWriteFile(dir / "a.bin", "replaced");
  EXPECT_EQ(testing::ReadTextFile(dir / "a.bin"), "replaced");
  EXPECT_EQ(CountFiles(dir), 1u);
}

TEST(FileIo, ReadErrorsNameTheFileAndTheProblem) {
  const fs::path dir = testing::ScratchDir();
  const auto expect_error = [](const fs::path& path, const std::string& fragment, size_t limit = 1000) {
    try {
      ReadFileBytes(path, limit);
      ADD_FAILURE() << "no error for " << path;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path.string(), 0), 0u) << what;
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  };
  expect_error(dir / "missing.bin", "no such file");
  testing::WriteTextFile(dir / "empty.bin", "");
  expect_error(dir / "empty.bin", "empty");
  expect_error(dir, "directory");
  testing::WriteTextFile(dir / "big.bin", std::string(2000, 'x'));
  expect_error(dir / "big.bin", "limit", 1000);
  EXPECT_EQ(ReadFileBytes(dir / "big.bin", 2000).size(), 2000u);
}

TEST(FileIo, InjectedWriteFaultLeavesNothingUnderTheFinalName) {
  const fs::path dir = testing::ScratchDir();
  AtomicWriteFile(dir / "kept.bin", "old");
  // Fault 1 hits the write itself, fault 2 the rename into place.
  for (const char* at : {"1", "2"}) {
    ResetWriteFaultCounter();
    ::setenv("FUTURELOC_FAIL_WRITE_AT", at, 1);
    EXPECT_THROW(AtomicWriteFile(dir / "kept.bin", "newer"), IoError) << "fault " << at;
    ::unsetenv("FUTURELOC_FAIL_WRITE_AT");
    EXPECT_EQ(testing::ReadTextFile(dir / "kept.bin"), "old") << "fault " << at;
    ResetWriteFaultCounter();
    ::setenv("FUTURELOC_FAIL_WRITE_AT", at, 1);
    EXPECT_THROW(AtomicWriteFile(dir / "new.bin", "data"), IoError);
    ::unsetenv("FUTURELOC_FAIL_WRITE_AT");
    EXPECT_FALSE(fs::exists(dir / "new.bin")) << "fault " << at;
    for (const auto& e : fs::directory_iterator(dir)) EXPECT_FALSE(IsTemporaryName(e.path().filename().string()));
  }
  ResetWriteFaultCounter();
  AtomicWriteFile(dir / "new.bin", "data");  // and writing works again afterwards
  EXPECT_EQ(testing::ReadTextFile(dir / "new.bin"), "data");
}

TEST(FileIo, UnwritableDirectoryIsAnIoError) {
  EXPECT_THROW(AtomicWriteFile("/proc/futureloc-cannot-write-here", "x"), IoError);
  EXPECT_THROW(AtomicWriteFile("/nonexistent-dir-futureloc/x.bin", "x"), IoError);
}

TEST(FileIo, StaleTemporariesAreRemoved) {
  const fs::path dir = testing::ScratchDir();
  testing::WriteTextFile(dir / ".x.bin.fltmp-123-0", "partial");
  testing::WriteTextFile(dir / "x.bin", "done");
  RemoveStaleTemporaries(dir);
  EXPECT_EQ(CountFiles(dir), 1u);
  EXPECT_TRUE(fs::exists(dir / "x.bin"));
}

TEST(FileIo, EnsureDirectoryRefusesAFile) {
  const fs::path dir = testing::ScratchDir();
  EnsureDirectory(dir / "a" / "b");
  EXPECT_TRUE(fs::is_directory(dir / "a" / "b"));
  testing::WriteTextFile(dir / "file", "x");
  EXPECT_THROW(EnsureDirectory(dir / "file"), IoError);
}

}  // namespace
}  // namespace futureloc
