#include "scenes/scene_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <numeric>
#include <regex>
#include <sstream>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/file_io.h"
#include "core/isolated_call.h"
#include "core/log.h"
#include "scenes/mesh_precheck.h"
#include "scenes/scene_bytes.h"
#include "scenes/walkable_levels.h"

namespace futureloc::scenes {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

// ---- Names in futureloc's own files ----------------------------------------

std::string MeshNodeName(const Mesh& mesh) {
  return fmt::format("{}:{}:{}", LabelName(mesh.label), mesh.instance_id, mesh.name);
}

struct ParsedMeshName {
  PartLabel label;
  uint32_t instance;
  std::string name;
};

std::optional<ParsedMeshName> ParseMeshName(std::string_view text) {
  const size_t first = text.find(':');
  if (first == std::string_view::npos) return std::nullopt;
  const size_t second = text.find(':', first + 1);
  if (second == std::string_view::npos) return std::nullopt;
  const auto label = ParseLabel(text.substr(0, first));
  if (!label || *label == PartLabel::kUnknown) return std::nullopt;
  uint32_t instance = 0;
  const std::string_view id = text.substr(first + 1, second - first - 1);
  const auto result = std::from_chars(id.data(), id.data() + id.size(), instance);
  if (result.ec != std::errc() || result.ptr != id.data() + id.size() || instance == 0) return std::nullopt;
  return ParsedMeshName{*label, instance, std::string(text.substr(second + 1))};
}

std::string RootName(const SceneInfo& info) {
  return fmt::format("futureloc|family={}|seed={}|environment={}", info.family, info.seed,
                     EnvironmentName(info.environment));
}

std::optional<SceneInfo> ParseRootName(std::string_view text) {
  if (text.rfind("futureloc|", 0) != 0) return std::nullopt;
  SceneInfo info;
  std::string rest(text.substr(10));
  std::stringstream stream(rest);
  std::string item;
  bool have_family = false, have_seed = false;
  while (std::getline(stream, item, '|')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) return std::nullopt;
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key == "family") {
      info.family = value;
      have_family = true;
    } else if (key == "seed") {
      const auto r = std::from_chars(value.data(), value.data() + value.size(), info.seed);
      if (r.ec != std::errc() || r.ptr != value.data() + value.size()) return std::nullopt;
      have_seed = true;
    } else if (key == "environment") {
      info.environment = value == "indoor"    ? Environment::kIndoor
                         : value == "outdoor" ? Environment::kOutdoor
                                              : Environment::kUnknown;
    }
  }
  if (!have_family || !have_seed) return std::nullopt;
  return info;
}

// ---- Export ------------------------------------------------------------------

std::unique_ptr<aiScene> ToAssimp(const Scene& scene) {
  auto out = std::make_unique<aiScene>();
  out->mRootNode = new aiNode(RootName(scene.info));
  out->mNumMaterials = static_cast<unsigned>(scene.materials.size());
  out->mMaterials = new aiMaterial*[out->mNumMaterials];
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    auto* material = new aiMaterial();
    const aiString name(EncodeMaterialName(m));
    material->AddProperty(&name, AI_MATKEY_NAME);
    // Plain viewers see the pattern's first colour.
    const aiColor4D base(m.color_a.x(), m.color_a.y(), m.color_a.z(), 1.0f);
    const aiColor3D diffuse(m.color_a.x(), m.color_a.y(), m.color_a.z());
    material->AddProperty(&base, 1, AI_MATKEY_BASE_COLOR);
    material->AddProperty(&diffuse, 1, AI_MATKEY_COLOR_DIFFUSE);
    out->mMaterials[i] = material;
  }
  out->mNumMeshes = static_cast<unsigned>(scene.meshes.size());
  out->mMeshes = new aiMesh*[out->mNumMeshes];
  const unsigned pois = static_cast<unsigned>(scene.pois.size());
  out->mRootNode->mNumChildren = out->mNumMeshes + pois;
  out->mRootNode->mChildren = new aiNode*[out->mRootNode->mNumChildren];
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = scene.meshes[i];
    auto* m = new aiMesh();
    m->mName = aiString(MeshNodeName(mesh));
    m->mMaterialIndex = mesh.material;
    m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    m->mNumVertices = static_cast<unsigned>(mesh.positions.size());
    m->mVertices = new aiVector3D[m->mNumVertices];
    for (size_t v = 0; v < mesh.positions.size(); ++v)
      m->mVertices[v] = aiVector3D(mesh.positions[v].x(), mesh.positions[v].y(), mesh.positions[v].z());
    m->mNumFaces = static_cast<unsigned>(mesh.triangle_count());
    m->mFaces = new aiFace[m->mNumFaces];
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      m->mFaces[f].mNumIndices = 3;
      m->mFaces[f].mIndices = new unsigned[3];
      for (int k = 0; k < 3; ++k) m->mFaces[f].mIndices[k] = mesh.indices[3 * f + k];
    }
    out->mMeshes[i] = m;
    auto* node = new aiNode(MeshNodeName(mesh));
    node->mParent = out->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(i)};
    out->mRootNode->mChildren[i] = node;
  }
  for (unsigned p = 0; p < pois; ++p) {
    const PointOfInterest& poi = scene.pois[p];
    auto* node = new aiNode(fmt::format("poi:{}:{}", PoiKindName(poi.kind), p));
    node->mParent = out->mRootNode;
    node->mTransformation = aiMatrix4x4();
    node->mTransformation.a4 = poi.position.x();
    node->mTransformation.b4 = poi.position.y();
    node->mTransformation.c4 = poi.position.z();
    out->mRootNode->mChildren[out->mNumMeshes + p] = node;
  }
  return out;
}

void SaveGlb(const aiScene& scene, const fs::path& path) {
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(&scene, "glb2");
  if (!blob) throw IoError(path.string(), std::string("glTF export failed: ") + exporter.GetErrorString());
  AtomicWriteFile(path, std::string_view(static_cast<const char*>(blob->data), blob->size));
}

void SaveObj(const aiScene& scene, const fs::path& path) {
  // The OBJ exporter names its .mtl after the file it writes, so export into
  // a private directory beside the target and rename both files into place,
  // the .mtl first and the .obj last (a reader never sees an .obj without its .mtl).
  const fs::path directory = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path staging =
      directory / fmt::format(".{}.fltmp-dir-{}", path.filename().string(), static_cast<long>(::getpid()));
  std::error_code error;
  fs::remove_all(staging, error);
  fs::create_directory(staging, error);
  if (error) throw IoError(staging.string(), "cannot create a staging directory: " + error.message());
  const fs::path staged_obj = staging / path.filename();
  const fs::path staged_mtl = staging / (path.stem().string() + ".mtl");
  Assimp::Exporter exporter;
  if (exporter.Export(&scene, "obj", staged_obj.string()) != AI_SUCCESS) {
    fs::remove_all(staging, error);
    throw IoError(path.string(), std::string("OBJ export failed: ") + exporter.GetErrorString());
  }
  try {
    for (const fs::path& staged : {staged_mtl, staged_obj}) {
      // AtomicWriteFile adds the fsync that assimp's writer does not.
      AtomicWriteFile(directory / staged.filename(), ReadFileBytes(staged, size_t{1} << 34, true));
    }
  } catch (...) {
    fs::remove_all(staging, error);
    throw;
  }
  fs::remove_all(staging, error);
}

// ---- Import ------------------------------------------------------------------

struct ImportedMesh {
  Mesh mesh;
  bool own_name = false;  // the name said label:instance:name
  std::string node_name, material_name;
  // The node's name and its ancestors' up to four, the root left out (some
  // importers name it after the file): what the door pattern is matched
  // against, name by name (each at most assimp's 1024 characters, so that
  // std::regex's recursion stays shallow).
  std::vector<std::string> node_names;
};

Eigen::Vector3f ToWorld(const aiVector3D& v, const LoadOptions& options) {
  const float s = static_cast<float>(options.unit_scale);
  if (options.up == UpAxis::kZ) return {s * v.x, s * v.z, -s * v.y};  // rotate -90 deg about X
  return {s * v.x, s * v.y, s * v.z};
}

void SplitGround(std::vector<ImportedMesh>& meshes, const std::vector<std::vector<uint8_t>>& is_ground, Scene& scene,
                 uint32_t& next_instance);

void DetectGround(std::vector<ImportedMesh>& meshes, const LoadOptions& options, const std::string& source,
                  Scene& scene, uint32_t& next_instance) {
  // Triangle classification for the external meshes only.
  const float cos_slope = static_cast<float>(std::cos(options.ground_max_slope_deg * M_PI / 180.0));
  std::vector<std::vector<uint8_t>> is_ground(meshes.size());
  if (!options.ground_pattern.empty()) {
    const std::regex pattern(options.ground_pattern, std::regex::ECMAScript | std::regex::icase);
    for (size_t m = 0; m < meshes.size(); ++m) {
      const bool match = std::regex_search(meshes[m].node_name, pattern) ||
                         std::regex_search(meshes[m].mesh.name, pattern) ||
                         std::regex_search(meshes[m].material_name, pattern);
      is_ground[m].assign(meshes[m].mesh.triangle_count(), match ? 1 : 0);
    }
  } else {
    // Area of upward near-horizontal triangles by height (5 cm bins).
    std::map<long, double> area_by_level;
    double total_up_area = 0.0;
    const auto for_each_up = [&](auto visit) {
      for (size_t m = 0; m < meshes.size(); ++m) {
        const Mesh& mesh = meshes[m].mesh;
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
          const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
          const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
          const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
          const Eigen::Vector3f n = (b - a).cross(c - a);
          const float norm = n.norm();
          if (norm <= 0.0f || n.y() < cos_slope * norm) continue;
          visit(m, t, 0.5 * norm, (a.y() + b.y() + c.y()) / 3.0f);
        }
      }
    };
    for_each_up([&](size_t, size_t, double area, float y) {
      area_by_level[static_cast<long>(std::floor(y / 0.05f))] += area;
      total_up_area += area;
    });
    if (total_up_area <= 0.0)
      throw InputError(source,
                       "no detectable ground: the mesh has no upward-facing near-horizontal surface "
                       "(check --up, or name the ground with --ground-pattern)");
    // An indoor scene walks its building's floor: the lowest level with a
    // tenth of all covered floor area (something above it: a storey, a
    // roof), so that the terrain a house stands on is not taken for its
    // ground floor. Only that level's covered triangles become ground (a rug
    // within 5 cm of the floor is part of it; a platform higher than that
    // stays an obstacle, which the ground grid's step rule lets people walk
    // over), so the terrain at a door step's height is not the floor. Scenes
    // without covered floor (an interior without ceilings) and outdoor
    // scenes take the rule below.
    // A level named by the options (LoadOptions::walk_level) is walked whatever the environment.
    if (options.environment == Environment::kIndoor || options.walk_level >= 0) {
      std::vector<const Mesh*> all;
      for (const ImportedMesh& im : meshes) all.push_back(&im.mesh);
      WalkableLevelOptions level_options;
      level_options.max_slope_deg = options.ground_max_slope_deg;
      const WalkableLevels levels = FindWalkableLevels(all, level_options);
      // Each level's covered floor: by the area of covered triangles, not a
      // level's share, since a floor within a few centimetres of the terrain
      // around it is one level with it, mostly uncovered, and its covered
      // triangles are still the building's floor.
      std::vector<double> covered_area(levels.levels.size(), 0.0);
      for_each_up([&](size_t m, size_t t, double area, float) {
        const int on = levels.triangle_level[m][t];
        if (on >= 0 && levels.triangle_covered[m][t]) covered_area[static_cast<size_t>(on)] += area;
      });
      const double enough = std::max(level_options.min_level_area_m2,
                                     0.10 * std::accumulate(covered_area.begin(), covered_area.end(), 0.0));
      std::optional<size_t> chosen;
      if (options.walk_level >= 0) {
        if (static_cast<size_t>(options.walk_level) >= levels.levels.size()) {
          if (levels.levels.empty())
            throw InputError(
                source, fmt::format("level {} does not exist: the mesh has no walkable level", options.walk_level));
          std::vector<std::string> heights;
          for (const WalkableLevel& level : levels.levels) heights.push_back(fmt::format("{:.2f} m", level.height_m));
          throw InputError(source, fmt::format("level {} does not exist: the mesh has {} walkable levels at {}",
                                               options.walk_level, heights.size(), fmt::join(heights, ", ")));
        }
        chosen = static_cast<size_t>(options.walk_level);
      } else {
        for (size_t k = 0; k < levels.levels.size() && !chosen; ++k)
          if (covered_area[k] >= enough) chosen = k;
      }
      if (chosen) {
        // A named level is walked whole, alone. The automatic choice walks
        // the building's floors: the covered part of that level and of every
        // level stairs or ramps join to it with as much covered floor (the
        // storeys above; not the terrain, not a roof), and the covered
        // surfaces of no level that join two of them (the stairs' treads,
        // landings).
        const bool whole = options.walk_level >= 0;
        std::vector<uint8_t> walked(levels.levels.size(), 0);
        uint64_t walked_bits = 0;
        walked[*chosen] = 1;
        if (!whole)
          for (size_t k = 0; k < levels.levels.size(); ++k)
            if (levels.Joined(k, *chosen) && covered_area[k] >= enough) walked[k] = 1;
        for (size_t k = 0; k < levels.levels.size() && k < 64; ++k)
          if (walked[k]) walked_bits |= uint64_t{1} << k;
        for (size_t m = 0; m < meshes.size(); ++m) is_ground[m].assign(meshes[m].mesh.triangle_count(), 0);
        for_each_up([&](size_t m, size_t t, double, float) {
          const int on = levels.triangle_level[m][t];
          if (whole) {
            if (on == static_cast<int>(*chosen)) is_ground[m][t] = 1;
          } else if (levels.triangle_covered[m][t]) {
            // Of no level: ground when it joins two walked floors (a stair's
            // tread), so that a single storey keeps its plinths and low
            // stages as the obstacles they were.
            if ((on >= 0 && walked[static_cast<size_t>(on)]) ||
                (on < 0 && std::popcount(levels.triangle_reach[m][t] & walked_bits) >= 2))
              is_ground[m][t] = 1;
          }
        });
        SplitGround(meshes, is_ground, scene, next_instance);
        return;
      }
    }
    // The lowest level that holds at least 10% of all upward area.
    std::optional<float> ground_y;
    for (const auto& [bin, area] : area_by_level)
      if (area >= 0.10 * total_up_area) {
        ground_y = static_cast<float>((bin + 0.5) * 0.05);
        break;
      }
    if (!ground_y)
      throw InputError(source,
                       "no detectable ground: no single level holds a large share of the horizontal area "
                       "(name the ground with --ground-pattern)");
    for (size_t m = 0; m < meshes.size(); ++m) is_ground[m].assign(meshes[m].mesh.triangle_count(), 0);
    const float tolerance = static_cast<float>(options.ground_level_tolerance_m);
    for_each_up([&](size_t m, size_t t, double, float y) {
      if (std::abs(y - *ground_y) <= tolerance) is_ground[m][t] = 1;
    });
  }
  SplitGround(meshes, is_ground, scene, next_instance);
}

// Splits each external mesh into its ground part and the rest.
void SplitGround(std::vector<ImportedMesh>& meshes, const std::vector<std::vector<uint8_t>>& is_ground, Scene& scene,
                 uint32_t& next_instance) {
  for (size_t m = 0; m < meshes.size(); ++m) {
    ImportedMesh& im = meshes[m];
    if (im.own_name) continue;
    Mesh parts[2];
    for (int g = 0; g < 2; ++g) {
      parts[g].name = im.mesh.name;
      parts[g].material = im.mesh.material;
      parts[g].label = g ? PartLabel::kGround : PartLabel::kObstacle;
      parts[g].instance_id = next_instance++;
    }
    for (size_t t = 0; t < im.mesh.triangle_count(); ++t) {
      Mesh& target = parts[is_ground[m][t] ? 1 : 0];
      for (int k = 0; k < 3; ++k) {
        target.indices.push_back(static_cast<uint32_t>(target.positions.size()));
        target.positions.push_back(im.mesh.positions[im.mesh.indices[3 * t + k]]);
      }
    }
    for (Mesh& part : parts)
      if (part.triangle_count() > 0) scene.meshes.push_back(std::move(part));
  }
}

// Faces as the parser left them, before any post-processing step reads them.
// Indices out of range are ValidateDataStructure's to report; an empty face
// is not, and Triangulate asserts on it.
void CheckFaces(const aiScene& ai, const std::string& source) {
  for (unsigned m = 0; m < ai.mNumMeshes; ++m) {
    const aiMesh* mesh = ai.mMeshes[m];
    if (!mesh) throw InputError(source, fmt::format("mesh {} is missing", m));
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 0 || !mesh->mFaces[f].mIndices)
        throw InputError(source, mesh->mName.length > 0
                                     ? fmt::format("mesh '{}': face {} has no vertices", mesh->mName.C_Str(), f)
                                     : fmt::format("mesh {}: face {} has no vertices", m, f));
  }
}

// Materials: futureloc's own decode exactly and keep their file order (so a
// round trip is exact); others get a procedural pattern from their diffuse
// colour and are added when a mesh first uses them.
class MaterialTable {
 public:
  MaterialTable(const aiScene& ai, Scene& scene) : scene_(scene) {
    decoded_.resize(ai.mNumMaterials);
    names_.resize(ai.mNumMaterials);
    for (unsigned i = 0; i < ai.mNumMaterials; ++i) {
      aiString name;
      ai.mMaterials[i]->Get(AI_MATKEY_NAME, name);
      names_[i] = name.C_Str();
      decoded_[i] = DecodeMaterialName(names_[i]);
      if (decoded_[i]) {
        scene_.materials.push_back(*decoded_[i]);
        index_[i] = static_cast<uint32_t>(scene_.materials.size() - 1);
        continue;
      }
      Material m;
      m.name = names_[i].empty() ? fmt::format("material_{}", i) : names_[i];
      aiColor3D diffuse(0.6f, 0.6f, 0.6f);
      ai.mMaterials[i]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
      m.color_a = Eigen::Vector3f(diffuse.r, diffuse.g, diffuse.b).cwiseMax(0.05f).cwiseMin(0.95f);
      if (!m.color_a.allFinite()) m.color_a.setConstant(0.6f);
      m.color_b = 0.6f * m.color_a;
      m.pattern = TexturePattern::kConcrete;
      m.scale_m = 0.4f;
      m.seed = i;
      decoded_[i] = m;
    }
  }
  const std::string& name(unsigned ai_index) const { return names_[ai_index]; }
  // The scene's index of assimp's material `ai_index`, adding it on first use.
  uint32_t Use(unsigned ai_index) {
    auto it = index_.find(ai_index);
    if (it != index_.end()) return it->second;
    scene_.materials.push_back(*decoded_[ai_index]);
    return index_[ai_index] = static_cast<uint32_t>(scene_.materials.size() - 1);
  }

 private:
  Scene& scene_;
  std::vector<std::optional<Material>> decoded_;
  std::vector<std::string> names_;
  std::map<unsigned, uint32_t> index_;
};

// Every triangle mesh under the root, in world coordinates and file order;
// points of interest go straight into `scene`.
std::vector<ImportedMesh> WalkSceneGraph(const aiScene& ai_scene, const LoadOptions& options, const std::string& source,
                                         MaterialTable& materials, Scene& scene, uint32_t& max_own_instance) {
  const aiScene* ai = &ai_scene;
  std::vector<ImportedMesh> meshes;
  struct Pending {
    const aiNode* node = nullptr;
    aiMatrix4x4 world_from_node;
    std::vector<std::string> names;  // ImportedMesh::node_names
  };
  std::vector<Pending> stack(1);
  stack[0].node = ai->mRootNode;
  stack[0].world_from_node = ai->mRootNode->mTransformation;
  size_t visited = 0;
  while (!stack.empty()) {
    const Pending top = std::move(stack.back());
    stack.pop_back();
    if (++visited > 10'000'000) throw InputError(source, "the scene graph is too large or cyclic");
    const aiNode* node = top.node;
    const std::string node_name = node->mName.C_Str();
    if (node->mNumMeshes == 0 && node_name.rfind("poi:", 0) == 0) {
      const size_t colon = node_name.find(':', 4);
      const auto kind = ParsePoiKind(
          std::string_view(node_name).substr(4, colon == std::string::npos ? std::string::npos : colon - 4));
      const aiVector3D p(top.world_from_node.a4, top.world_from_node.b4, top.world_from_node.c4);
      const Eigen::Vector3f position = ToWorld(p, options);
      if (kind && position.allFinite()) scene.pois.push_back({*kind, position});
    }
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      const unsigned mesh_index = node->mMeshes[k];
      if (mesh_index >= ai->mNumMeshes) throw InputError(source, "a node refers to a mesh that does not exist");
      const aiMesh* am = ai->mMeshes[mesh_index];
      if (!(am->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
      if (am->mMaterialIndex >= ai->mNumMaterials)
        throw InputError(source, "a mesh refers to a material that does not exist");
      ImportedMesh im;
      im.node_name = node_name;
      im.node_names = top.names;
      im.material_name = materials.name(am->mMaterialIndex);
      const std::string mesh_name = am->mName.C_Str();
      // OBJ importers name a group's further per-material meshes after the
      // material; the node keeps the group's name.
      auto parsed = ParseMeshName(mesh_name);
      if (!parsed) parsed = ParseMeshName(node_name);
      if (parsed) {
        im.own_name = true;
        im.mesh.name = parsed->name;
        im.mesh.label = parsed->label;
        im.mesh.instance_id = parsed->instance;
        max_own_instance = std::max(max_own_instance, parsed->instance);
      } else {
        im.mesh.name = mesh_name.empty() ? node_name : mesh_name;
      }
      im.mesh.material = materials.Use(am->mMaterialIndex);
      if (!am->mVertices && am->mNumVertices > 0)
        throw InputError(source, fmt::format("mesh '{}' has no vertex data", mesh_name));
      im.mesh.positions.reserve(am->mNumVertices);
      for (unsigned v = 0; v < am->mNumVertices; ++v) {
        const aiVector3D p = top.world_from_node * am->mVertices[v];
        const Eigen::Vector3f w = ToWorld(p, options);
        if (!w.allFinite())
          throw InputError(source, fmt::format("mesh '{}': vertex {} is not finite (NaN or Inf)", mesh_name, v));
        if (w.cwiseAbs().maxCoeff() > kMaxSceneExtentM)
          throw InputError(source,
                           fmt::format("mesh '{}': vertex {} lies {:.3g} m from the origin, beyond the {:.0f} m "
                                       "limit (wrong --unit-scale?)",
                                       mesh_name, v, w.cwiseAbs().maxCoeff(), kMaxSceneExtentM));
        im.mesh.positions.push_back(w);
      }
      for (unsigned f = 0; f < am->mNumFaces; ++f) {
        const aiFace& face = am->mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines were sorted out; polygons triangulated
        for (unsigned i = 0; i < 3; ++i) {
          if (face.mIndices[i] >= am->mNumVertices)
            throw InputError(source, fmt::format("mesh '{}': face {} refers to vertex {} of {}", mesh_name, f,
                                                 face.mIndices[i], am->mNumVertices));
          im.mesh.indices.push_back(face.mIndices[i]);
        }
      }
      if (im.mesh.triangle_count() > 0) meshes.push_back(std::move(im));
    }
    // Push in reverse so that children are visited in file order.
    for (unsigned c = node->mNumChildren; c-- > 0;)
      if (node->mChildren[c]) {
        Pending child;
        child.node = node->mChildren[c];
        child.world_from_node = top.world_from_node * node->mChildren[c]->mTransformation;
        child.names.assign(top.names.size() < 5 ? top.names.begin() : top.names.begin() + 1, top.names.end());
        child.names.emplace_back(node->mChildren[c]->mName.C_Str());
        stack.push_back(std::move(child));
      }
  }
  return meshes;
}

// futureloc's own meshes keep their labels; the others become ground or
// obstacle parts (by the ground pattern, or detected).
// Door leaves of an external file (LoadOptions::door_pattern) leave the
// scene, as if open.
void OpenDoors(std::vector<ImportedMesh>& meshes, const LoadOptions& options, const std::string& source) {
  const std::string door_pattern = options.DoorPattern();
  if (door_pattern.empty()) return;
  const std::regex pattern(door_pattern, std::regex::ECMAScript | std::regex::icase);
  const auto is_door = [&](const ImportedMesh& im) {
    if (im.own_name) return false;
    const auto matches = [&](const std::string& name) { return std::regex_search(name, pattern); };
    return std::any_of(im.node_names.begin(), im.node_names.end(), matches) || matches(im.mesh.name) ||
           matches(im.material_name);
  };
  size_t opened = 0, triangles = 0;
  for (const ImportedMesh& im : meshes)
    if (is_door(im)) {
      ++opened;
      triangles += im.mesh.triangle_count();
    }
  if (opened == 0) return;
  if (opened == meshes.size())
    throw InputError(source,
                     fmt::format("every mesh matches the door pattern '{}' (set another, or none)", door_pattern));
  meshes.erase(std::remove_if(meshes.begin(), meshes.end(), is_door), meshes.end());
  LogInfo("{}: {} door meshes ({} triangles) left out as open doors (an empty door pattern keeps them)", source, opened,
          triangles);
}

void AdoptMeshes(std::vector<ImportedMesh>& meshes, const LoadOptions& options, const std::string& source,
                 uint32_t max_own_instance, Scene& scene) {
  OpenDoors(meshes, options, source);
  bool any_external = false;
  for (ImportedMesh& im : meshes) {
    if (im.own_name)
      scene.meshes.push_back(std::move(im.mesh));
    else
      any_external = true;
  }
  if (any_external) {
    uint32_t next_instance = max_own_instance + 1;
    const bool has_own_ground = std::any_of(scene.meshes.begin(), scene.meshes.end(),
                                            [](const Mesh& m) { return m.label == PartLabel::kGround; });
    if (has_own_ground && options.walk_level >= 0)
      throw InputError(source,
                       "the file carries futureloc's own ground labels: a level to walk applies to "
                       "external meshes only");
    if (has_own_ground && options.ground_pattern.empty()) {
      for (ImportedMesh& im : meshes)
        if (!im.own_name) {
          im.mesh.label = PartLabel::kObstacle;
          im.mesh.instance_id = next_instance++;
          scene.meshes.push_back(std::move(im.mesh));
        }
    } else {
      DetectGround(meshes, options, source, scene, next_instance);
    }
  }
}

// Triangles that assimp's FindDegenerates would drop for their area, made
// degenerate in the way it drops without computing areas (a repeated vertex).
// Its check computes the area (Heron's formula in float, each square root a
// double pow rounded to float) once per corner of every triangle, twelve pow
// calls where one area needs four square roots; the sum below is the same in
// every operation and rounding, so the same triangles go. A NaN area
// (rounding makes the product under the root negative) keeps the triangle,
// as there.
void MarkTinyTriangles(const aiScene& ai) {
  const auto length = [](const aiVector3D& from, const aiVector3D& to) {
    const float dx = to.x - from.x, dy = to.y - from.y, dz = to.z - from.z;
    return static_cast<float>(std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
  };
  for (unsigned m = 0; m < ai.mNumMeshes; ++m) {
    aiMesh& mesh = *ai.mMeshes[m];
    if (mesh.mPrimitiveTypes == aiPrimitiveType_POINT) continue;  // FindDegenerates skips point clouds
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      const aiVector3D &a = mesh.mVertices[face.mIndices[0]], &b = mesh.mVertices[face.mIndices[1]],
                       &c = mesh.mVertices[face.mIndices[2]];
      if (a == b || a == c || b == c) continue;  // dropped as it is
      const float ab = length(a, b), bc = length(b, c), ca = length(c, a);
      const float s = (ab + bc + ca) / 2;
      const float area = static_cast<float>(std::sqrt(static_cast<double>(s * (s - ab) * (s - bc) * (s - ca))));
      if (area < ai_epsilon) face.mIndices[1] = face.mIndices[0];
    }
  }
}

// Parses the file with assimp and converts it, in whichever process calls it.
Scene ImportWithAssimp(const fs::path& path, const LoadOptions& options, const std::string& source) {
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  importer.SetPropertyBool(AI_CONFIG_PP_FD_REMOVE, true);
  const auto import_failed = [&] {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "assimp could not read it";
    std::replace(why.begin(), why.end(), '\n', ' ');
    return InputError(source, "cannot import: " + why);
  };
  // Two passes: parse and validate, then our own face check, then the steps
  // that change the meshes. Debian's assimp keeps its internal assertions,
  // and Triangulate aborts the process on a face with no indices (a PLY face
  // list of length 0, found by fuzz_mesh), which ValidateDataStructure lets
  // through. assimp runs validation first either way, so the result is the
  // same as one ReadFile with all the flags.
  if (!importer.ReadFile(path.string(), aiProcess_ValidateDataStructure)) throw import_failed();
  CheckFaces(*importer.GetScene(), source);
  // FindDegenerates's own area check is ours (MarkTinyTriangles): the same
  // decisions at a sixth of its cost, about 15% of a whole import.
  importer.SetPropertyBool(AI_CONFIG_PP_FD_CHECKAREA, false);
  if (!importer.ApplyPostProcessing(aiProcess_Triangulate)) throw import_failed();
  MarkTinyTriangles(*importer.GetScene());
  const aiScene* ai = importer.ApplyPostProcessing(aiProcess_SortByPType | aiProcess_FindDegenerates);
  if (!ai) throw import_failed();
  if (ai->mFlags & AI_SCENE_FLAGS_INCOMPLETE) throw InputError(source, "the file describes an incomplete scene");
  if (!ai->mRootNode) throw InputError(source, "the file has no scene graph");
  if (ai->mFlags & AI_SCENE_FLAGS_VALIDATION_WARNING) LogWarning("{}: assimp reported validation warnings", source);

  Scene scene;
  if (const auto info = ParseRootName(ai->mRootNode->mName.C_Str())) scene.info = *info;
  if (options.environment != Environment::kUnknown) scene.info.environment = options.environment;
  MaterialTable materials(*ai, scene);
  uint32_t max_own_instance = 0;
  std::vector<ImportedMesh> meshes = WalkSceneGraph(*ai, options, source, materials, scene, max_own_instance);
  if (meshes.empty()) throw InputError(source, "the file holds zero triangles");
  AdoptMeshes(meshes, options, source, max_own_instance, scene);
  ValidateScene(scene, source);
  return scene;
}

}  // namespace

void LoadOptions::Check() const {
  if (!std::isfinite(unit_scale) || unit_scale <= 0.0 || unit_scale > 1e4)
    throw InputError("load options",
                     fmt::format("unit scale {} must be a positive finite number up to 1e4", unit_scale));
  if (!std::isfinite(ground_max_slope_deg) || ground_max_slope_deg < 0.0 || ground_max_slope_deg > 60.0)
    throw InputError("load options", fmt::format("ground slope {} must lie in [0, 60] degrees", ground_max_slope_deg));
  if (!std::isfinite(ground_level_tolerance_m) || ground_level_tolerance_m < 0.0 || ground_level_tolerance_m > 5.0)
    throw InputError("load options", "ground level tolerance must lie in [0, 5] m");
  import_limits.Check();
  if (walk_level < -1 || walk_level > 10000)
    throw InputError("load options", fmt::format("level {} must be -1 (automatic) or a level's index", walk_level));
  if (walk_level >= 0 && !ground_pattern.empty())
    throw InputError("load options", "a level to walk and a ground pattern exclude each other");
  if (!ground_pattern.empty()) {
    try {
      std::regex(ground_pattern, std::regex::ECMAScript | std::regex::icase);
    } catch (const std::regex_error& e) {
      throw InputError("load options",
                       fmt::format("ground pattern '{}' is not a valid regular expression", ground_pattern));
    }
  }
  if (door_pattern && !door_pattern->empty()) {
    if (door_pattern->size() > 1000)
      throw InputError("load options", "the door pattern is longer than 1000 characters");
    try {
      std::regex(*door_pattern, std::regex::ECMAScript | std::regex::icase);
    } catch (const std::regex_error& e) {
      throw InputError("load options",
                       fmt::format("door pattern '{}' is not a valid regular expression", *door_pattern));
    }
  }
}

std::string LoadOptions::DoorPattern() const {
  if (door_pattern) return *door_pattern;
  return environment == Environment::kIndoor ? kDefaultDoorPattern : "";
}

void SaveScene(const Scene& scene, const fs::path& path) {
  ValidateScene(scene, "scene to save as " + path.string());
  const std::string ext = Lower(path.extension().string());
  const std::unique_ptr<aiScene> ai = ToAssimp(scene);
  if (ext == ".glb")
    SaveGlb(*ai, path);
  else if (ext == ".obj")
    SaveObj(*ai, path);
  else
    throw InputError(path.string(), "unsupported output extension (use .glb or .obj)");
}

namespace {

// The isolation server's side of LoadScene: the request (LoadScene's own
// bytes, never a user's) names the file and the options, the reply is the
// encoded scene. Binary, not JSON: a path need not be UTF-8.
struct ImportRequestFields {
  std::string path, source, ground_pattern, door_pattern;
  double unit_scale = 1.0, ground_max_slope_deg = 0.0, ground_level_tolerance_m = 0.0;
  int32_t up = 0, environment = 0, walk_level = -1;
  uint64_t max_file_bytes = 0;
};

std::string EncodeImportRequest(const ImportRequestFields& f) {
  std::string out;
  const auto put = [&](const auto& value) { out.append(reinterpret_cast<const char*>(&value), sizeof value); };
  const auto put_text = [&](const std::string& text) {
    put(static_cast<uint64_t>(text.size()));
    out.append(text);
  };
  put_text(f.path);
  put_text(f.source);
  put_text(f.ground_pattern);
  put_text(f.door_pattern);
  put(f.unit_scale);
  put(f.ground_max_slope_deg);
  put(f.ground_level_tolerance_m);
  put(f.up);
  put(f.environment);
  put(f.walk_level);
  put(f.max_file_bytes);
  return out;
}

ImportRequestFields DecodeImportRequest(const std::string& bytes) {
  size_t offset = 0;
  const auto take = [&](size_t size) {
    FL_CHECK_MSG(size <= bytes.size() - offset, "import request: truncated");
    const char* p = bytes.data() + offset;
    offset += size;
    return p;
  };
  const auto get = [&](auto* value) { std::memcpy(value, take(sizeof *value), sizeof *value); };
  const auto get_text = [&](std::string* text) {
    uint64_t size = 0;
    get(&size);
    *text = std::string(take(size), size);
  };
  ImportRequestFields f;
  get_text(&f.path);
  get_text(&f.source);
  get_text(&f.ground_pattern);
  get_text(&f.door_pattern);
  get(&f.unit_scale);
  get(&f.ground_max_slope_deg);
  get(&f.ground_level_tolerance_m);
  get(&f.up);
  get(&f.environment);
  get(&f.walk_level);
  get(&f.max_file_bytes);
  FL_CHECK_MSG(offset == bytes.size(), "import request: trailing bytes");
  return f;
}

std::string ImportRequest(const std::string& request) {
  const ImportRequestFields f = DecodeImportRequest(request);
  LoadOptions options;
  options.unit_scale = f.unit_scale;
  options.up = static_cast<UpAxis>(f.up);
  options.ground_pattern = f.ground_pattern;
  options.door_pattern = f.door_pattern;  // resolved by the caller: the pattern in force
  options.ground_max_slope_deg = f.ground_max_slope_deg;
  options.ground_level_tolerance_m = f.ground_level_tolerance_m;
  options.environment = static_cast<Environment>(f.environment);
  options.walk_level = f.walk_level;
  options.max_file_bytes = f.max_file_bytes;
  return EncodeScene(ImportWithAssimp(fs::path(f.path), options, f.source));
}

}  // namespace

const std::vector<std::string>& ImportFormats() {
  static const std::vector<std::string> formats = {".glb", ".gltf", ".obj", ".ply", ".off",
                                                   ".stl", ".fbx",  ".dae", ".3ds", ".ifc"};
  return formats;
}

Scene LoadScene(const fs::path& path, const LoadOptions& options) {
  options.Check();
  const std::string source = path.string();
  const std::string ext = Lower(path.extension().string());
  const auto& formats = ImportFormats();
  if (std::find(formats.begin(), formats.end(), ext) == formats.end())
    throw InputError(source,
                     fmt::format("unsupported mesh format '{}' (futureloc reads {})", ext, fmt::join(formats, " ")));
  {
    // Our own checks first: assimp's validation runs after its parsers, so it
    // cannot stop a parser's own memory bugs, and some parsers allocate what a
    // header claims before reading it (docs/reliability.md).
    const std::string bytes = ReadFileBytes(path, options.max_file_bytes);
    PrecheckMeshFile(bytes, ext, source, path.parent_path());
  }
  if (!options.isolate_import) return ImportWithAssimp(path, options, source);
  // Defence in depth for what the prechecks cannot see: the parser runs in a
  // child process under a memory and a time limit (the process's isolation
  // server, so that the budget costs about nothing per call).
  ImportRequestFields request;
  request.path = fs::absolute(path).string();  // the server keeps the working directory it was forked in
  request.source = source;
  request.ground_pattern = options.ground_pattern;
  request.door_pattern = options.DoorPattern();
  request.unit_scale = options.unit_scale;
  request.ground_max_slope_deg = options.ground_max_slope_deg;
  request.ground_level_tolerance_m = options.ground_level_tolerance_m;
  request.up = static_cast<int32_t>(options.up);
  request.environment = static_cast<int32_t>(options.environment);
  request.walk_level = options.walk_level;
  request.max_file_bytes = options.max_file_bytes;
  return DecodeScene(
      RunIsolatedTask(&ImportRequest, EncodeImportRequest(request), options.import_limits, source, "import"));
}

}  // namespace futureloc::scenes
