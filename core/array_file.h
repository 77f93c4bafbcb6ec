// A versioned binary container: a JSON header and named little-endian
// arrays, with a checksum. The model file (.flm) is one.
//
//   offset 0   8 bytes   magic (given by the format, e.g. "\x89FLMODL\n")
//   offset 8   uint32    format version
//   offset 12  uint32    header length H
//   offset 16  H bytes   JSON header: the format's own fields plus
//                        "arrays": [{"name", "dtype" ("f4", "f8", "u8"),
//                        "shape": [...], "offset", "bytes"}]
//   ...        arrays, each at a 64-byte-aligned offset
//   last 8     uint64    XXH3-64 (seed 0) of every byte before it
//
// The reader checks everything before it hands out a byte: magic, version,
// header length, JSON, each array's dtype, shape, bounds and alignment, and
// the checksum; a failure is an InputError naming the file and the problem.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace futureloc {

// XXH3-64 with seed 0, as `xxhash.xxh3_64_intdigest(data)` computes it.
uint64_t Checksum64(std::string_view bytes);

class ArrayFileWriter {
 public:
  ArrayFileWriter(std::string magic, uint32_t version) : magic_(std::move(magic)), version_(version) {}
  nlohmann::json& header() { return header_; }
  void AddF32(const std::string& name, const float* data, std::vector<uint64_t> shape);
  void AddF64(const std::string& name, const double* data, std::vector<uint64_t> shape);
  void AddU64(const std::string& name, const uint64_t* data, std::vector<uint64_t> shape);
  std::string Encode() const;
  void Write(const std::filesystem::path& path) const;  // atomic

 private:
  void Add(const std::string& name, const char* dtype, const void* data, size_t element_size, std::vector<uint64_t> shape);
  struct Entry {
    std::string name, dtype;
    std::vector<uint64_t> shape;
    std::string bytes;
  };
  std::string magic_;
  uint32_t version_;
  nlohmann::json header_ = nlohmann::json::object();
  std::vector<Entry> entries_;
};

class ArrayFileReader {
 public:
  // Maps and validates the whole file. `format_name` appears in messages.
  ArrayFileReader(const std::filesystem::path& path, std::string_view magic, uint32_t version,
                  std::string_view format_name, size_t max_bytes = size_t{32} << 30);
  static ArrayFileReader FromBytes(std::string bytes, std::string source, std::string_view magic, uint32_t version,
                                   std::string_view format_name);

  const nlohmann::json& header() const { return header_; }
  const std::string& source() const { return source_; }
  bool Has(const std::string& name) const { return arrays_.count(name) != 0; }
  // The array's values; throws InputError when it is missing or its dtype or
  // shape differs from the expected one.
  std::vector<float> F32(const std::string& name, const std::vector<uint64_t>& shape) const;
  std::vector<double> F64(const std::string& name, const std::vector<uint64_t>& shape) const;
  std::vector<uint64_t> U64(const std::string& name, const std::vector<uint64_t>& shape) const;
  // The same values in place, valid while the reader lives: loading a large
  // model copies each array once, into its final home, rather than twice.
  std::span<const float> F32View(const std::string& name, const std::vector<uint64_t>& shape) const;

 private:
  // nlohmann::json() is not noexcept; only FromBytes uses this constructor.
  ArrayFileReader() = default;  // NOLINT(bugprone-exception-escape)
  void Parse(std::string_view magic, uint32_t version, std::string_view format_name);
  struct Array {
    std::string dtype;
    std::vector<uint64_t> shape;
    size_t offset = 0, bytes = 0;
  };
  const Array& Find(const std::string& name, const char* dtype, const std::vector<uint64_t>& shape) const;
  // The file's bytes: a read-only private mapping of the file, or the string
  // FromBytes was given.
  struct Mapping;
  std::shared_ptr<const Mapping> mapping_;
  std::string owned_;
  std::string_view bytes_;
  std::string source_;
  nlohmann::json header_;
  std::map<std::string, Array> arrays_;
};

}  // namespace futureloc
