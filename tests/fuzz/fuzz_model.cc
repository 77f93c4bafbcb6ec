// Model files (.flm): the array container and the model's own checks.
#include <cstring>

#include "core/array_file.h"
#include "predictor/model.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // For odd sizes, a valid checksum: otherwise nearly every mutation would
  // stop at the checksum and the parser behind it would go unexercised.
  if (bytes.size() > 24 && (bytes.size() & 1)) {
    const uint64_t checksum = futureloc::Checksum64(std::string_view(bytes).substr(0, bytes.size() - 8));
    std::memcpy(bytes.data() + bytes.size() - 8, &checksum, 8);
  }
  const auto path = futureloc::fuzz::InputFile(".flm", reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  futureloc::fuzz::Expect([&] { futureloc::predictor::Model::Load(path); });
  return 0;
}
