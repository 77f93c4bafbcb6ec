// PNG writing (atomic) and reading, with the size checks that decoders do not
// do for us (docs/reliability.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/image.h"

namespace futureloc {

// Encodes to PNG in memory and writes it with AtomicWriteFile. Channels: 1
// (gray), 3 (RGB, stored as RGB) or 4 (RGBA). compression: zlib level 0-9.
void WritePng(const std::filesystem::path& path, const Image<uint8_t>& image, int compression = 3);
void WritePng(const std::filesystem::path& path, const Image<uint16_t>& image, int compression = 3);

// Encodes PNG bytes in memory (for tests and for checksumming before writing).
std::string EncodePng(const Image<uint8_t>& image, int compression = 3);
std::string EncodePng(const Image<uint16_t>& image, int compression = 3);

// Largest image futureloc reads, in pixels; a header claiming more is refused
// before any pixel buffer is allocated.
inline constexpr int64_t kMaxImagePixels = int64_t{1} << 27;  // 134 M pixels

// Reads a PNG header and returns width, height, bit depth and channels
// without decoding. Throws InputError on anything that is not a valid PNG
// header or claims a size over kMaxImagePixels.
struct PngHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int channels = 0;
};
PngHeader ReadPngHeader(const std::string& bytes, const std::string& source);

// Decoding, with the header checked first. Gray, palette and RGBA inputs are
// converted to what is asked for; 16-bit samples are reduced for 8-bit
// results. Throws InputError("<source>: ...") for anything malformed.
Image<uint8_t> DecodePngRgb8(const std::string& bytes, const std::string& source);
Image<uint8_t> DecodePngGray8(const std::string& bytes, const std::string& source);
Image<uint16_t> DecodePngGray16(const std::string& bytes, const std::string& source);
Image<uint8_t> ReadPngRgb8(const std::filesystem::path& path);

}  // namespace futureloc
