// Shared by the libFuzzer harnesses (docs/reliability.md): every reader of
// outside data must either accept an input or throw futureloc::Error (an
// InputError naming the source); anything else (a crash, a sanitizer report,
// another exception type) is a bug.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/file_io.h"

namespace futureloc::fuzz {

// Readers that take a path get the input through a file in a private directory.
inline std::filesystem::path InputFile(const std::string& extension, const uint8_t* data, size_t size) {
  // Removed when the fuzzer exits normally (libFuzzer ends its runs with
  // exit()); kept after a crash, beside the crash's input.
  struct PrivateDirectory {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("futureloc-fuzz-" + std::to_string(::getpid()));
    PrivateDirectory() { std::filesystem::create_directories(path); }
    ~PrivateDirectory() {
      std::error_code error;
      std::filesystem::remove_all(path, error);
    }
    PrivateDirectory(const PrivateDirectory&) = delete;
    PrivateDirectory& operator=(const PrivateDirectory&) = delete;
  };
  static const PrivateDirectory dir;
  std::filesystem::path path = dir.path / ("input" + extension);
  AtomicWriteFile(path, std::string(reinterpret_cast<const char*>(data), size), Durability::kRenameOnly);
  return path;
}

// Runs `body`; only futureloc::Error may escape it.
template <typename Body>
void Expect(Body&& body) {
  try {
    body();
  } catch (const Error&) {
    // a clear refusal: the contract
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception type: %s\n", e.what());
    std::abort();
  }
}

}  // namespace futureloc::fuzz
