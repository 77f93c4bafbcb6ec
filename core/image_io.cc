#include "core/image_io.h"

#include <libdeflate.h>
#include <png.h>

#include <csetjmp>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"
#include "core/file_io.h"

// PNG through libpng directly: OpenCV's imgcodecs would pull GDAL and over a
// hundred shared libraries into every process start (docs/performance.md).

namespace futureloc {
namespace {

struct ReadCursor {
  const std::string* bytes;
  size_t offset;
};

void ReadCallback(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (cursor->offset + length > cursor->bytes->size()) png_error(png, "truncated PNG data");
  std::memcpy(data, cursor->bytes->data() + cursor->offset, length);
  cursor->offset += length;
}

// libpng reports errors by longjmp; this handler keeps the message.
struct ErrorState {
  std::string message;
};

void ErrorCallback(png_structp png, png_const_charp message) {
  static_cast<ErrorState*>(png_get_error_ptr(png))->message = message;
  png_longjmp(png, 1);
}

void WarningCallback(png_structp, png_const_charp) {}

int ColorType(int channels) {
  switch (channels) {
    case 1:
      return PNG_COLOR_TYPE_GRAY;
    case 3:
      return PNG_COLOR_TYPE_RGB;
    case 4:
      return PNG_COLOR_TYPE_RGB_ALPHA;
    default:
      throw InternalError(fmt::format("PNG with {} channels", channels));
  }
}

void AppendBigEndian32(std::string& out, uint32_t value) {
  const char bytes[4] = {static_cast<char>(value >> 24), static_cast<char>(value >> 16), static_cast<char>(value >> 8),
                         static_cast<char>(value)};
  out.append(bytes, 4);
}

void AppendChunk(std::string& out, const char type[4], const std::string& data) {
  AppendBigEndian32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.append(type, 4);
  out.append(data);
  AppendBigEndian32(out, libdeflate_crc32(0, out.data() + start, out.size() - start));
}

// A libdeflate compressor per thread and level (allocating one costs more
// than compressing a small image).
libdeflate_compressor* Compressor(int level) {
  struct Cache {
    libdeflate_compressor* by_level[13] = {};
    ~Cache() {
      for (libdeflate_compressor* c : by_level)
        if (c) libdeflate_free_compressor(c);
    }
  };
  thread_local Cache cache;
  libdeflate_compressor*& c = cache.by_level[level];
  if (!c) c = libdeflate_alloc_compressor(level);
  if (!c) throw InternalError("cannot create a deflate compressor");
  return c;
}

// PNG written directly: filtered scan lines deflated in one call by
// libdeflate (several times faster than zlib through libpng at the fast
// levels, and smaller), in one IDAT chunk. Filter: Sub for 8-bit samples
// (rendered images), Up for 16-bit (depth, whose rows change slowly).
template <typename T>
std::string EncodePngImpl(const Image<T>& image, int compression) {
  FL_CHECK(!image.empty());
  FL_CHECK(compression >= 0 && compression <= 9);
  constexpr int bit_depth = sizeof(T) * 8;
  const int color_type = ColorType(image.channels());
  const size_t pixel_bytes = static_cast<size_t>(image.channels()) * sizeof(T);
  const size_t row_bytes = static_cast<size_t>(image.width()) * pixel_bytes;
  std::string raw((row_bytes + 1) * static_cast<size_t>(image.height()), '\0');
  std::vector<uint8_t> row(row_bytes), previous(row_bytes, 0);
  for (int y = 0; y < image.height(); ++y) {
    const T* samples = image.row(y);
    for (size_t i = 0; i < row_bytes / sizeof(T); ++i) {  // big-endian samples
      if constexpr (sizeof(T) == 2) {
        row[2 * i] = static_cast<uint8_t>(samples[i] >> 8);
        row[2 * i + 1] = static_cast<uint8_t>(samples[i] & 0xFF);
      } else {
        row[i] = static_cast<uint8_t>(samples[i]);
      }
    }
    char* out = raw.data() + static_cast<size_t>(y) * (row_bytes + 1);
    if constexpr (sizeof(T) == 1) {
      out[0] = 1;  // Sub
      for (size_t i = 0; i < row_bytes; ++i)
        out[1 + i] = static_cast<char>(row[i] - (i >= pixel_bytes ? row[i - pixel_bytes] : 0));
    } else {
      out[0] = 2;  // Up
      for (size_t i = 0; i < row_bytes; ++i) out[1 + i] = static_cast<char>(row[i] - previous[i]);
      std::swap(row, previous);
    }
  }
  libdeflate_compressor* compressor = Compressor(compression);
  std::string idat(libdeflate_zlib_compress_bound(compressor, raw.size()), '\0');
  idat.resize(libdeflate_zlib_compress(compressor, raw.data(), raw.size(), idat.data(), idat.size()));
  if (idat.empty()) throw InternalError("PNG encoding failed: deflate output did not fit its bound");
  std::string header;
  AppendBigEndian32(header, static_cast<uint32_t>(image.width()));
  AppendBigEndian32(header, static_cast<uint32_t>(image.height()));
  header += static_cast<char>(bit_depth);
  header += static_cast<char>(color_type);
  header.append(3, '\0');  // deflate, adaptive filtering, no interlace
  std::string png("\x89PNG\r\n\x1a\n", 8);
  png.reserve(png.size() + idat.size() + 64);
  AppendChunk(png, "IHDR", header);
  AppendChunk(png, "IDAT", idat);
  AppendChunk(png, "IEND", std::string());
  return png;
}

uint32_t ReadBigEndian32(const std::string& bytes, size_t offset) {
  return (uint32_t(uint8_t(bytes[offset])) << 24) | (uint32_t(uint8_t(bytes[offset + 1])) << 16) |
         (uint32_t(uint8_t(bytes[offset + 2])) << 8) | uint32_t(uint8_t(bytes[offset + 3]));
}

// Decodes with libpng's transforms: `want_channels` of `want_depth` bits.
template <typename T>
Image<T> DecodePng(const std::string& bytes, const std::string& source, int want_channels) {
  const PngHeader header = ReadPngHeader(bytes, source);
  ErrorState error;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &error, ErrorCallback, WarningCallback);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw InternalError("cannot create a PNG decoder");
  Image<T> image;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw InputError(source, "corrupt or truncated PNG: " + error.message);
  }
  // Belt and braces besides ReadPngHeader: libpng refuses larger images itself.
  png_set_user_limits(png, 1u << 20, 1u << 20);
  png_set_chunk_malloc_max(png, 64u << 20);
  ReadCursor cursor{&bytes, 0};
  png_set_read_fn(png, &cursor, ReadCallback);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if constexpr (sizeof(T) == 1) {
    if (bit_depth == 16) png_set_strip_16(png);
  } else {
    if (bit_depth < 16) png_set_expand_16(png);
    png_set_swap(png);
  }
  if (want_channels == 3 || want_channels == 4) {
    if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (want_channels == 3) png_set_strip_alpha(png);
  } else if (want_channels == 1) {
    if (color_type & PNG_COLOR_MASK_COLOR) png_set_rgb_to_gray_fixed(png, 1, -1, -1);
    png_set_strip_alpha(png);
  }
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  if (channels != want_channels) png_error(png, "unexpected channel count after conversion");
  image = Image<T>(header.width, header.height, channels);
  rows.resize(static_cast<size_t>(header.height));
  for (int y = 0; y < header.height; ++y) rows[static_cast<size_t>(y)] = reinterpret_cast<png_bytep>(image.row(y));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

}  // namespace

std::string EncodePng(const Image<uint8_t>& image, int compression) { return EncodePngImpl(image, compression); }
std::string EncodePng(const Image<uint16_t>& image, int compression) { return EncodePngImpl(image, compression); }

void WritePng(const std::filesystem::path& path, const Image<uint8_t>& image, int compression) {
  AtomicWriteFile(path, EncodePng(image, compression));
}
void WritePng(const std::filesystem::path& path, const Image<uint16_t>& image, int compression) {
  AtomicWriteFile(path, EncodePng(image, compression));
}

PngHeader ReadPngHeader(const std::string& bytes, const std::string& source) {
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 33 || std::memcmp(bytes.data(), kSignature, 8) != 0)
    throw InputError(source, "not a PNG file (bad signature or shorter than a PNG header)");
  if (bytes.compare(12, 4, "IHDR") != 0) throw InputError(source, "malformed PNG: first chunk is not IHDR");
  PngHeader header;
  const uint32_t width = ReadBigEndian32(bytes, 16);
  const uint32_t height = ReadBigEndian32(bytes, 20);
  if (width == 0 || height == 0) throw InputError(source, "PNG header claims a zero image size");
  // The side limits first: their product then cannot overflow (found by fuzz_image).
  if (width > 1u << 20 || height > 1u << 20 || static_cast<int64_t>(width) * height > kMaxImagePixels)
    throw InputError(source, fmt::format("PNG header claims {}x{} pixels, more than the limit of {}", width, height,
                                         kMaxImagePixels));
  header.width = static_cast<int>(width);
  header.height = static_cast<int>(height);
  header.bit_depth = static_cast<uint8_t>(bytes[24]);
  const int color_type = static_cast<uint8_t>(bytes[25]);
  switch (color_type) {
    case 0:
      header.channels = 1;
      break;
    case 2:  // RGB
    case 3:  // palette, expanded to RGB
      header.channels = 3;
      break;
    case 4:
      header.channels = 2;
      break;
    case 6:
      header.channels = 4;
      break;
    default:
      throw InputError(source, fmt::format("malformed PNG: colour type {}", color_type));
  }
  if (header.bit_depth != 1 && header.bit_depth != 2 && header.bit_depth != 4 && header.bit_depth != 8 &&
      header.bit_depth != 16)
    throw InputError(source, fmt::format("malformed PNG: bit depth {}", header.bit_depth));
  return header;
}

Image<uint8_t> DecodePngRgb8(const std::string& bytes, const std::string& source) {
  return DecodePng<uint8_t>(bytes, source, 3);
}
Image<uint8_t> DecodePngGray8(const std::string& bytes, const std::string& source) {
  return DecodePng<uint8_t>(bytes, source, 1);
}
Image<uint16_t> DecodePngGray16(const std::string& bytes, const std::string& source) {
  return DecodePng<uint16_t>(bytes, source, 1);
}

Image<uint8_t> ReadPngRgb8(const std::filesystem::path& path) {
  return DecodePngRgb8(ReadFileBytes(path, size_t{1} << 30), path.string());
}

}  // namespace futureloc
