// Mesh import through the project's loader: precheck, assimp, validation.
// The first byte picks the format.
#include "scenes/scene_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".obj", ".glb", ".gltf", ".ply", ".stl", ".off"};
  const std::string extension = kExtensions[data[0] % 6];
  futureloc::fuzz::Expect([&] { futureloc::scenes::LoadScene(futureloc::fuzz::InputFile(extension, data + 1, size - 1)); });
  return 0;
}
