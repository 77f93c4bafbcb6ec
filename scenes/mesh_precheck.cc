#include "scenes/mesh_precheck.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/error.h"

namespace futureloc::scenes {
namespace {

using json = nlohmann::json;

uint32_t ReadLe32(const std::string& bytes, size_t offset) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);
  return v;
}

int PlyScalarSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

void PrecheckPly(const std::string& bytes, const std::string& source) {
  // end_header on a line of its own: "iend_header" once sent assimp into a
  // loop that never ended (found by fuzz_mesh).
  size_t end = bytes.find("\nend_header");
  while (end != std::string::npos && end + 11 < bytes.size() && bytes[end + 11] != '\n' && bytes[end + 11] != '\r')
    end = bytes.find("\nend_header", end + 1);
  if (end != std::string::npos) ++end;  // the line's start
  if (bytes.rfind("ply", 0) != 0 || end == std::string::npos || end > (1u << 20))
    throw InputError(source, "malformed PLY: no 'ply' magic or no end_header line within the first megabyte");
  size_t body = bytes.find('\n', end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  const uint64_t body_bytes = bytes.size() - body;
  std::istringstream header(bytes.substr(0, end));
  std::string line, format;
  struct Element {
    std::string name;
    uint64_t count = 0;
    uint64_t min_bytes = 0;  // per element
    int properties = 0;
  };
  std::vector<Element> elements;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (keyword.empty() || keyword == "ply" || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      words >> format;
    } else if (keyword == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      const bool identifier = !e.name.empty() && (std::isalpha(static_cast<unsigned char>(e.name[0])) || e.name[0] == '_') &&
                              std::all_of(e.name.begin(), e.name.end(), [](char c) {
                                return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                              });
      if (!identifier) throw InputError(source, fmt::format("malformed PLY: element name '{}'", e.name));
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 19)
        throw InputError(source, fmt::format("malformed PLY: element '{}' has count '{}'", e.name, count));
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(source, "malformed PLY: a property before any element");
      std::string type;
      words >> type;
      int size = 0;
      if (type == "list") {
        std::string count_type;
        words >> count_type;
        size = PlyScalarSize(count_type);  // an empty list still stores its count
      } else {
        size = PlyScalarSize(type);
      }
      if (size == 0) throw InputError(source, fmt::format("malformed PLY: unknown property type in '{}'", line));
      elements.back().min_bytes += static_cast<uint64_t>(size);
      elements.back().properties++;
    } else {
      throw InputError(source, fmt::format("malformed PLY: unknown header line '{}'", line.substr(0, 60)));
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw InputError(source, fmt::format("malformed PLY: unknown format '{}'", format));
  uint64_t needed = 0;
  for (const Element& e : elements) {
    // ASCII stores at least two characters ("0 ") per property.
    const uint64_t per = format == "ascii" ? 2ull * std::max(1, e.properties) : std::max<uint64_t>(1, e.min_bytes);
    if (e.count > body_bytes / per + 1)
      throw InputError(source, fmt::format("PLY header claims {} {} elements, but the file holds at most {} "
                                           "(truncated or corrupt)",
                                           e.count, e.name, body_bytes / per));
    needed += e.count * per;
  }
  if (needed > body_bytes + 1) throw InputError(source, "PLY file is shorter than its header says (truncated)");
}

void PrecheckStl(const std::string& bytes, const std::string& source) {
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xEF &&
      static_cast<unsigned char>(bytes[1]) == 0xBB && static_cast<unsigned char>(bytes[2]) == 0xBF)
    throw InputError(source, "STL file begins with a UTF-8 byte-order mark; remove it and load again");
  const bool ascii = bytes.rfind("solid", 0) == 0 && bytes.find("facet") != std::string::npos;
  if (!ascii) {
    if (bytes.size() < 84) throw InputError(source, "binary STL is shorter than its 84-byte header (truncated)");
    const uint64_t triangles = ReadLe32(bytes, 80);
    if (84 + 50 * triangles > bytes.size())
      throw InputError(source, fmt::format("binary STL header claims {} triangles, but the file holds {} "
                                           "(truncated or corrupt)",
                                           triangles, (bytes.size() - 84) / 50));
  }
}

// Validates the parts of a glTF document that assimp 5.2.5 trusts:
// buffer views inside their buffers, accessors inside their views, index
// counts, node matrices and references between objects.
void PrecheckGltfJson(const json& doc, const std::string& source, uint64_t glb_binary_bytes) {
  const auto fail = [&](const std::string& what) { throw InputError(source, "malformed glTF: " + what); };
  if (!doc.is_object()) fail("the document is not a JSON object");
  const auto array = [&](const char* key) -> const json& {
    static const json empty = json::array();
    if (!doc.contains(key)) return empty;
    if (!doc[key].is_array()) fail(fmt::format("'{}' is not an array", key));
    return doc[key];
  };
  const auto unsigned_field = [&](const json& object, const char* key, uint64_t fallback, const std::string& where) {
    if (!object.contains(key)) return fallback;
    const json& v = object[key];
    if (!v.is_number_unsigned() || v.get<uint64_t>() > (uint64_t{1} << 48))
      fail(fmt::format("{}.{} is not a sensible non-negative integer", where, key));
    return v.get<uint64_t>();
  };
  const json& buffers = array("buffers");
  std::vector<uint64_t> buffer_sizes;
  for (size_t i = 0; i < buffers.size(); ++i) {
    const std::string where = fmt::format("buffers[{}]", i);
    if (!buffers[i].is_object()) fail(where + " is not an object");
    uint64_t length = unsigned_field(buffers[i], "byteLength", UINT64_MAX, where);
    if (length == UINT64_MAX) fail(where + " has no byteLength");
    if (!buffers[i].contains("uri") && glb_binary_bytes < length)
      fail(fmt::format("{} claims {} bytes but the binary chunk holds {}", where, length, glb_binary_bytes));
    buffer_sizes.push_back(length);
  }
  const json& views = array("bufferViews");
  std::vector<uint64_t> view_sizes;
  for (size_t i = 0; i < views.size(); ++i) {
    const std::string where = fmt::format("bufferViews[{}]", i);
    if (!views[i].is_object()) fail(where + " is not an object");
    const uint64_t buffer = unsigned_field(views[i], "buffer", UINT64_MAX, where);
    if (buffer >= buffer_sizes.size()) fail(where + " refers to a buffer that does not exist");
    const uint64_t offset = unsigned_field(views[i], "byteOffset", 0, where);
    const uint64_t length = unsigned_field(views[i], "byteLength", UINT64_MAX, where);
    if (length == UINT64_MAX) fail(where + " has no byteLength");
    if (offset > buffer_sizes[buffer] || length > buffer_sizes[buffer] - offset)
      fail(fmt::format("{} (offset {}, length {}) reaches past its buffer of {} bytes", where, offset, length,
                       buffer_sizes[buffer]));
    view_sizes.push_back(length);
  }
  const json& accessors = array("accessors");
  for (size_t i = 0; i < accessors.size(); ++i) {
    const std::string where = fmt::format("accessors[{}]", i);
    const json& a = accessors[i];
    if (!a.is_object()) fail(where + " is not an object");
    const uint64_t count = unsigned_field(a, "count", UINT64_MAX, where);
    if (count == UINT64_MAX || count == 0) fail(where + " has no positive count");
    const uint64_t component = unsigned_field(a, "componentType", 0, where);
    int component_size = 0;
    switch (component) {
      case 5120:
      case 5121:
        component_size = 1;
        break;
      case 5122:
      case 5123:
        component_size = 2;
        break;
      case 5125:
      case 5126:
        component_size = 4;
        break;
      default:
        fail(fmt::format("{} has an invalid componentType {}", where, component));
    }
    if (!a.contains("type") || !a["type"].is_string()) fail(where + " has no type");
    const std::string type = a["type"];
    const int components = type == "SCALAR" ? 1
                           : type == "VEC2" ? 2
                           : type == "VEC3" ? 3
                           : type == "VEC4" ? 4
                           : type == "MAT2" ? 4
                           : type == "MAT3" ? 9
                           : type == "MAT4" ? 16
                                            : 0;
    if (components == 0) fail(fmt::format("{} has an invalid type '{}'", where, type));
    if (!a.contains("bufferView")) continue;  // sparse or zero-filled accessors
    const uint64_t view = unsigned_field(a, "bufferView", UINT64_MAX, where);
    if (view >= view_sizes.size()) fail(where + " refers to a bufferView that does not exist");
    const uint64_t offset = unsigned_field(a, "byteOffset", 0, where);
    uint64_t stride = static_cast<uint64_t>(component_size) * components;
    if (views[view].contains("byteStride"))
      stride = std::max(stride, unsigned_field(views[view], "byteStride", 0, "bufferView"));
    const uint64_t element = static_cast<uint64_t>(component_size) * components;
    if (offset > view_sizes[view] || (count - 1) > (view_sizes[view] - offset) / std::max<uint64_t>(1, stride) ||
        (count - 1) * stride + element > view_sizes[view] - offset)
      fail(fmt::format("{} ({} elements at offset {}) reaches past its bufferView of {} bytes", where, count, offset,
                       view_sizes[view]));
  }
  const json& meshes = array("meshes");
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (!meshes[i].is_object() || !meshes[i].contains("primitives") || !meshes[i]["primitives"].is_array())
      fail(fmt::format("meshes[{}] has no primitives", i));
    for (const json& p : meshes[i]["primitives"]) {
      if (!p.is_object() || !p.contains("attributes") || !p["attributes"].is_object())
        fail(fmt::format("meshes[{}] has a primitive without attributes", i));
      for (const auto& [name, index] : p["attributes"].items())
        if (!index.is_number_unsigned() || index.get<uint64_t>() >= accessors.size())
          fail(fmt::format("meshes[{}] attribute {} refers to an accessor that does not exist", i, name));
      if (p.contains("indices") &&
          (!p["indices"].is_number_unsigned() || p["indices"].get<uint64_t>() >= accessors.size()))
        fail(fmt::format("meshes[{}] indices refer to an accessor that does not exist", i));
    }
  }
  const json& nodes = array("nodes");
  for (size_t i = 0; i < nodes.size(); ++i) {
    const json& n = nodes[i];
    if (!n.is_object()) fail(fmt::format("nodes[{}] is not an object", i));
    if (n.contains("matrix") && (!n["matrix"].is_array() || n["matrix"].size() != 16))
      fail(fmt::format("nodes[{}].matrix does not have 16 values", i));
    for (const char* key : {"translation", "scale"})
      if (n.contains(key) && (!n[key].is_array() || n[key].size() != 3))
        fail(fmt::format("nodes[{}].{} does not have 3 values", i, key));
    if (n.contains("rotation") && (!n["rotation"].is_array() || n["rotation"].size() != 4))
      fail(fmt::format("nodes[{}].rotation does not have 4 values", i));
    if (n.contains("mesh") && (!n["mesh"].is_number_unsigned() || n["mesh"].get<uint64_t>() >= meshes.size()))
      fail(fmt::format("nodes[{}] refers to a mesh that does not exist", i));
    if (n.contains("children")) {
      if (!n["children"].is_array()) fail(fmt::format("nodes[{}].children is not an array", i));
      for (const json& c : n["children"])
        if (!c.is_number_unsigned() || c.get<uint64_t>() >= nodes.size() || c.get<uint64_t>() == i)
          fail(fmt::format("nodes[{}] has an invalid child", i));
    }
  }
}

void PrecheckGlb(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0)
    throw InputError(source, "not a GLB file (no 'glTF' magic or shorter than its header)");
  const uint32_t version = ReadLe32(bytes, 4);
  const uint32_t length = ReadLe32(bytes, 8);
  if (version != 2) throw InputError(source, fmt::format("GLB version {} is not supported (only 2)", version));
  if (length != bytes.size())
    throw InputError(source, fmt::format("GLB header says {} bytes but the file has {} (truncated or corrupt)", length,
                                         bytes.size()));
  const uint32_t json_length = ReadLe32(bytes, 12);
  if (bytes.compare(16, 4, "JSON") != 0 || json_length > bytes.size() - 20)
    throw InputError(source, "malformed GLB: the first chunk is not a JSON chunk that fits in the file");
  uint64_t binary = 0;
  const size_t next = 20 + static_cast<size_t>(json_length);
  if (next + 8 <= bytes.size()) {
    const uint32_t bin_length = ReadLe32(bytes, next);
    if (bin_length > bytes.size() - next - 8)
      throw InputError(source, "malformed GLB: the binary chunk overruns the file");
    binary = bin_length;
  }
  json doc;
  try {
    doc = json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_length);
  } catch (const json::exception& e) {
    throw InputError(source, std::string("malformed GLB: its JSON does not parse: ") + e.what());
  }
  PrecheckGltfJson(doc, source, binary);
}

void PrecheckGltf(const std::string& bytes, const std::string& source) {
  json doc;
  try {
    doc = json::parse(bytes);
  } catch (const json::exception& e) {
    throw InputError(source, std::string("malformed glTF: its JSON does not parse: ") + e.what());
  }
  PrecheckGltfJson(doc, source, 0);
}

}  // namespace

void PrecheckMeshFile(const std::string& bytes, const std::string& extension, const std::string& source) {
  if (extension == ".ply")
    PrecheckPly(bytes, source);
  else if (extension == ".stl")
    PrecheckStl(bytes, source);
  else if (extension == ".glb")
    PrecheckGlb(bytes, source);
  else if (extension == ".gltf")
    PrecheckGltf(bytes, source);
}

}  // namespace futureloc::scenes
