#include "core/npy.h"

#include <cctype>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"

namespace futureloc {
namespace {

size_t DtypeSize(const std::string& dtype) {
  if (dtype == "<f4" || dtype == "<u4" || dtype == "<i4") return 4;
  if (dtype == "<f8" || dtype == "<u8" || dtype == "<i8") return 8;
  if (dtype == "<u2" || dtype == "<i2" || dtype == "<f2") return 2;
  if (dtype == "|u1" || dtype == "|i1" || dtype == "|b1") return 1;
  return 0;
}

template <typename T>
constexpr const char* DtypeOf() {
  if constexpr (std::is_same_v<T, float>)
    return "<f4";
  else if constexpr (std::is_same_v<T, double>)
    return "<f8";
  else if constexpr (std::is_same_v<T, uint8_t>)
    return "|u1";
  else if constexpr (std::is_same_v<T, uint16_t>)
    return "<u2";
  else if constexpr (std::is_same_v<T, uint32_t>)
    return "<u4";
  else if constexpr (std::is_same_v<T, int32_t>)
    return "<i4";
  else
    static_assert(sizeof(T) == 0, "no numpy dtype for this type");
}

// Finds the value of `'key':` in a numpy header dict.
std::string HeaderValue(const std::string& header, const std::string& key, const std::string& source) {
  const std::string quoted = "'" + key + "'";
  const size_t at = header.find(quoted);
  if (at == std::string::npos) throw InputError(source, fmt::format("malformed .npy header: no '{}'", key));
  size_t colon = header.find(':', at + quoted.size());
  if (colon == std::string::npos) throw InputError(source, "malformed .npy header");
  size_t start = colon + 1;
  while (start < header.size() && header[start] == ' ') ++start;
  if (start >= header.size()) throw InputError(source, "malformed .npy header");
  size_t end = start;
  if (header[start] == '\'') {
    end = header.find('\'', start + 1);
    if (end == std::string::npos) throw InputError(source, "malformed .npy header: unterminated string");
    return header.substr(start + 1, end - start - 1);
  }
  if (header[start] == '(') {
    end = header.find(')', start);
    if (end == std::string::npos) throw InputError(source, "malformed .npy header: unterminated shape");
    return header.substr(start, end - start + 1);
  }
  while (end < header.size() && header[end] != ',' && header[end] != '}') ++end;
  return header.substr(start, end - start);
}

}  // namespace

size_t NpyArray::element_size() const { return DtypeSize(dtype); }

size_t NpyArray::element_count() const {
  size_t n = 1;
  for (size_t d : shape) n *= d;
  return n;
}

std::string EncodeNpy(const NpyArray& array) {
  FL_CHECK(DtypeSize(array.dtype) > 0);
  FL_CHECK(array.data.size() == array.element_count() * array.element_size());
  std::string shape = "(";
  for (size_t i = 0; i < array.shape.size(); ++i)
    shape += fmt::format("{}{}", array.shape[i], i + 1 < array.shape.size() || array.shape.size() == 1 ? ", " : "");
  if (array.shape.size() == 1) shape.pop_back();
  shape += ")";
  std::string header = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", array.dtype, shape);
  // Pad so that the data starts at a multiple of 64 bytes; the header ends in '\n'.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += static_cast<char>(1);
  out += static_cast<char>(0);
  const auto length = static_cast<uint16_t>(header.size());
  out += static_cast<char>(length & 0xFF);
  out += static_cast<char>(length >> 8);
  out += header;
  out += array.data;
  return out;
}

void WriteNpy(const std::filesystem::path& path, const NpyArray& array) { AtomicWriteFile(path, EncodeNpy(array)); }

template <typename T>
NpyArray ToNpy(const Image<T>& image) {
  NpyArray array;
  array.dtype = DtypeOf<T>();
  array.shape = {static_cast<size_t>(image.height()), static_cast<size_t>(image.width())};
  if (image.channels() > 1) array.shape.push_back(static_cast<size_t>(image.channels()));
  array.data.assign(reinterpret_cast<const char*>(image.data()), image.size() * sizeof(T));
  return array;
}
template NpyArray ToNpy(const Image<float>&);
template NpyArray ToNpy(const Image<uint8_t>&);
template NpyArray ToNpy(const Image<uint16_t>&);
template NpyArray ToNpy(const Image<uint32_t>&);

void WriteNpy(const std::filesystem::path& path, const Image<float>& image) { WriteNpy(path, ToNpy(image)); }
void WriteNpy(const std::filesystem::path& path, const Image<uint32_t>& image) { WriteNpy(path, ToNpy(image)); }
void WriteNpy(const std::filesystem::path& path, const Image<uint16_t>& image) { WriteNpy(path, ToNpy(image)); }

void WriteNpy(const std::filesystem::path& path, const std::vector<float>& values, const std::vector<size_t>& shape) {
  NpyArray array;
  array.dtype = "<f4";
  array.shape = shape;
  array.data.assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  WriteNpy(path, array);
}

NpyArray DecodeNpy(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0)
    throw InputError(source, "not a .npy file (bad magic)");
  const int major = static_cast<uint8_t>(bytes[6]);
  size_t header_length = 0, header_start = 0;
  if (major == 1) {
    header_length = static_cast<uint8_t>(bytes[8]) | (static_cast<size_t>(static_cast<uint8_t>(bytes[9])) << 8);
    header_start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(source, "truncated .npy header");
    uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 8, 4);
    header_length = length;
    header_start = 12;
  } else {
    throw InputError(source, fmt::format(".npy format version {} is not supported", major));
  }
  if (header_length > bytes.size() - header_start)
    throw InputError(source, "the .npy header is longer than the file (truncated or corrupt)");
  const std::string header = bytes.substr(header_start, header_length);
  NpyArray array;
  array.dtype = HeaderValue(header, "descr", source);
  if (DtypeSize(array.dtype) == 0)
    throw InputError(source, fmt::format("unsupported .npy dtype '{}' (use little-endian numbers)", array.dtype));
  if (HeaderValue(header, "fortran_order", source) != "False")
    throw InputError(source, ".npy array is in Fortran order; save it in C order");
  const std::string shape = HeaderValue(header, "shape", source);
  size_t count = 1;
  size_t i = 1;
  while (i + 1 < shape.size()) {
    while (i < shape.size() && (shape[i] == ' ' || shape[i] == ',')) ++i;
    if (i + 1 >= shape.size()) break;
    size_t j = i;
    while (j < shape.size() && std::isdigit(static_cast<unsigned char>(shape[j]))) ++j;
    if (j == i || j - i > 12) throw InputError(source, fmt::format("malformed .npy shape {}", shape));
    const size_t dim = std::stoull(shape.substr(i, j - i));
    if (dim != 0 && count > std::numeric_limits<size_t>::max() / dim / 8)
      throw InputError(source, fmt::format(".npy shape {} is absurdly large", shape));
    count *= dim;
    array.shape.push_back(dim);
    i = j;
  }
  const size_t data_start = header_start + header_length;
  const size_t expected = count * array.element_size();
  if (bytes.size() - data_start != expected)
    throw InputError(source, fmt::format(".npy shape {} needs {} bytes of data, the file holds {}", shape, expected,
                                         bytes.size() - data_start));
  array.data = bytes.substr(data_start);
  return array;
}

NpyArray ReadNpy(const std::filesystem::path& path, size_t max_bytes) {
  return DecodeNpy(ReadFileBytes(path, max_bytes), path.string());
}

Image<float> NpyToFloatImage(const NpyArray& array, const std::string& source) {
  if (array.shape.size() != 2 || array.shape[0] == 0 || array.shape[1] == 0)
    throw InputError(source,
                     fmt::format("expected a 2-D array (height, width), got {} dimensions", array.shape.size()));
  if (array.shape[0] > static_cast<size_t>(kMaxImageSideForNpy) ||
      array.shape[1] > static_cast<size_t>(kMaxImageSideForNpy))
    throw InputError(source,
                     fmt::format("array of {}x{} is larger than an image may be", array.shape[1], array.shape[0]));
  Image<float> image(static_cast<int>(array.shape[1]), static_cast<int>(array.shape[0]));
  if (array.dtype == "<f4") {
    std::memcpy(image.data(), array.data.data(), array.data.size());
  } else if (array.dtype == "<f8") {
    // Copied value by value: the bytes need not be aligned for double.
    for (size_t k = 0; k < image.size(); ++k) {
      double value = 0.0;
      std::memcpy(&value, array.data.data() + k * sizeof(double), sizeof(double));
      image.data()[k] = static_cast<float>(value);
    }
  } else {
    throw InputError(source, fmt::format("expected float32 or float64 values, got dtype '{}'", array.dtype));
  }
  return image;
}

}  // namespace futureloc
