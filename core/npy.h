// NumPy .npy files (format version 1.0), so that float arrays are readable
// with numpy.load() without this project's code. Reading validates the
// header before allocating anything (docs/reliability.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"

namespace futureloc {

// Largest side of an array read as an image.
inline constexpr int kMaxImageSideForNpy = 16384;

struct NpyArray {
  std::string dtype;  // numpy descr: "<f4", "<f8", "<u2", "<u4", "|u1", "<i4"
  std::vector<size_t> shape;
  std::string data;  // raw little-endian C-order bytes

  size_t element_count() const;
  size_t element_size() const;
};

// Encodes an array; data.size() must equal the product of shape times the element size.
std::string EncodeNpy(const NpyArray& array);
// Writes atomically (core/file_io.h).
void WriteNpy(const std::filesystem::path& path, const NpyArray& array);

// Images as (height, width) or (height, width, channels) arrays.
template <typename T>
NpyArray ToNpy(const Image<T>& image);
void WriteNpy(const std::filesystem::path& path, const Image<float>& image);
void WriteNpy(const std::filesystem::path& path, const Image<uint32_t>& image);
void WriteNpy(const std::filesystem::path& path, const Image<uint16_t>& image);
// A float32 array of any shape.
void WriteNpy(const std::filesystem::path& path, const std::vector<float>& values, const std::vector<size_t>& shape);

// Parses and validates: magic, version 1/2/3, a header that fits in the
// file, a known dtype, C order, a shape whose size matches the data exactly.
// Throws InputError("<source>: ...").
NpyArray DecodeNpy(const std::string& bytes, const std::string& source);
NpyArray ReadNpy(const std::filesystem::path& path, size_t max_bytes = size_t{4} << 30);

// A 2-D float32 (or float64, converted) array as an image. Throws InputError
// when the array has another rank or type.
Image<float> NpyToFloatImage(const NpyArray& array, const std::string& source);

}  // namespace futureloc
