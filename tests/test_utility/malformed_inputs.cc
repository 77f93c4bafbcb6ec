#include "tests/test_utility/malformed_inputs.h"

#include <cstdint>
#include <cstring>

#include "tests/test_utility/test_utility.h"

namespace futureloc::testing {
namespace fs = std::filesystem;
namespace {

void Append32(std::string& out, uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }

// A 10 x 10 m floor and a 1 m box, as OBJ text, with `extra` appended.
std::string FloorObj(const std::string& vertex_override = "") {
  std::string obj = "o Floor\nv -5 0 -5\nv 5 0 -5\nv 5 0 5\nv -5 0 5\n";
  if (!vertex_override.empty()) obj += vertex_override;
  obj += "f 1 4 3\nf 1 3 2\n";
  return obj;
}

std::string OneTriangleGltf(const std::string& accessor_extra, const std::string& node_extra, uint32_t count,
                            const std::string& offset = "0") {
  return std::string("{\"asset\":{\"version\":\"2.0\"},\"buffers\":[{\"byteLength\":36}],") +
         "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":" + offset + ",\"byteLength\":36}]," +
         "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" + std::to_string(count) +
         ",\"type\":\"VEC3\"" + accessor_extra + "}]," +
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}]}]," + "\"nodes\":[{\"mesh\":0" + node_extra +
         "}],\"scenes\":[{\"nodes\":[0]}],\"scene\":0}";
}

std::string TriangleBinary() {
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 0, 1};
  return std::string(reinterpret_cast<const char*>(v), sizeof(v));
}

}  // namespace

std::string MakeGlb(const std::string& json, const std::string& binary) {
  std::string padded_json = json;
  while (padded_json.size() % 4) padded_json += ' ';
  std::string padded_bin = binary;
  while (padded_bin.size() % 4) padded_bin += '\0';
  std::string out = "glTF";
  Append32(out, 2);
  Append32(out, static_cast<uint32_t>(12 + 8 + padded_json.size() + (padded_bin.empty() ? 0 : 8 + padded_bin.size())));
  Append32(out, static_cast<uint32_t>(padded_json.size()));
  out += "JSON";
  out += padded_json;
  if (!padded_bin.empty()) {
    Append32(out, static_cast<uint32_t>(padded_bin.size()));
    out.append("BIN\0", 4);
    out += padded_bin;
  }
  return out;
}

std::vector<MalformedInput> WriteMalformedMeshes(const fs::path& dir, const std::string& valid_glb) {
  std::vector<MalformedInput> inputs;
  const auto add = [&](const std::string& name, const std::string& bytes, const std::string& problem) {
    WriteTextFile(dir / name, bytes);
    inputs.push_back({dir / name, problem});
  };
  inputs.push_back({dir / "missing.glb", "no such file"});
  add("empty.obj", "", "empty");
  add("truncated.glb", valid_glb.substr(0, valid_glb.size() / 2), "truncated");
  std::string noise;
  uint32_t state = 12345;
  for (int i = 0; i < 4096; ++i) {
    state = state * 1664525u + 1013904223u;
    noise += static_cast<char>(state >> 24);
  }
  add("noise.glb", noise, "not a glb");
  add("noise.ply", noise, "malformed ply");
  add("noise.stl", noise, "stl");
  add("text.fbx", "this is not an FBX file at all\n", "cannot import");
  add("nan_vertex.obj", FloorObj("v nan 0 0\nf 1 2 5\n"), "not finite");
  add("inf_vertex.obj", FloorObj("v 1e999 0 0\nf 1 2 5\n"), "not finite");
  add("index_out_of_range.obj", FloorObj() + "f 1 2 99\n", "");
  add("zero_triangles.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
  add("only_degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "");
  add("no_ground.obj", "o Wall\nv 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nf 1 2 3\nf 1 3 4\n", "no detectable ground");
  add("absurd_extent.obj", "v -5e9 0 -5e9\nv 5e9 0 -5e9\nv 5e9 0 5e9\nf 1 3 2\n", "beyond");
  add("huge_count.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
          std::string(64, '\0'),
      "claims 4000000000");
  // A face list of length 0: assimp's Triangulate aborted the process on it.
  add("empty_face.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 0 1\n0\n",
      "face 0 has no vertices");
  add("bom.stl",
      "\xEF\xBB\xBFsolid a\nfacet normal 0 1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\n"
      "endloop\nendfacet\nendsolid a\n",
      "byte-order mark");
  std::string short_stl(84, '\0');
  const uint32_t claimed = 1000000;
  std::memcpy(short_stl.data() + 80, &claimed, 4);
  add("short_binary.stl", short_stl, "claims 1000000 triangles");
  add("accessor_overrun.glb", MakeGlb(OneTriangleGltf("", "", 30), TriangleBinary()), "reaches past");
  add("offset_overflow.glb", MakeGlb(OneTriangleGltf("", "", 3, "18446744073709551600"), TriangleBinary()),
      "bufferviews");
  add("bad_matrix.glb", MakeGlb(OneTriangleGltf("", ",\"matrix\":[1,0,0,0,0]", 3), TriangleBinary()), "16 values");
  add("bad_json.glb", MakeGlb("{\"asset\": [", TriangleBinary()), "does not parse");
  add(
      "bad_version.glb",
      [] {
        std::string g = MakeGlb(OneTriangleGltf("", "", 3), TriangleBinary());
        g[4] = 7;
        return g;
      }(),
      "version");
  fs::create_directories(dir / "a_directory.glb");
  inputs.push_back({dir / "a_directory.glb", "directory"});
  return inputs;
}

}  // namespace futureloc::testing
