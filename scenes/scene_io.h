// Reading and writing scenes through assimp.
//
// futureloc's own files (.glb, .obj) keep labels and instance ids in mesh
// names ("label:instance:name"), procedural material parameters in material
// names (see EncodeMaterialName), points of interest as empty nodes named
// "poi:<kind>:<index>" (glb only) and the family and seed in the root node's
// name (glb only). Any other mesh assimp can read is loaded as an external
// scene: its walkable ground is found automatically or by a name pattern.
#pragma once

#include <filesystem>
#include <string>

#include "scenes/scene.h"

namespace futureloc::scenes {

enum class UpAxis { kY, kZ };

struct LoadOptions {
  // Multiplies every coordinate (0.001 for a mesh in millimetres).
  double unit_scale = 1.0;
  // The file's up axis; Z-up files are rotated so that +Z becomes +Y.
  UpAxis up = UpAxis::kY;
  // ECMAScript regex matched (case-insensitively) against node, mesh and
  // material names: matching meshes are walkable ground. Empty: detect the
  // ground automatically (upward surfaces within ground_max_slope_deg of
  // horizontal at the lowest level holding a large share of such area).
  std::string ground_pattern;
  double ground_max_slope_deg = 15.0;
  double ground_level_tolerance_m = 0.25;
  // Indoor or outdoor, for external files that do not say.
  Environment environment = Environment::kUnknown;
  // Files larger than this are refused before parsing.
  size_t max_file_bytes = size_t{1} << 30;

  // Throws InputError naming the bad option.
  void Check() const;
};

// Loads any mesh assimp reads. Throws InputError("<path>: <problem>") for
// missing, empty, truncated or malformed files, non-finite or out-of-range
// data, zero triangles and scenes without detectable ground.
Scene LoadScene(const std::filesystem::path& path, const LoadOptions& options = {});

// Writes .glb (glTF 2 binary) or .obj (with its .mtl beside it), chosen by
// the extension. Files appear atomically under their final names. Throws
// InputError for an unsupported extension and IoError when writing fails.
void SaveScene(const Scene& scene, const std::filesystem::path& path);

// The extensions assimp can import in this build, lower case with the dot.
std::string SupportedImportExtensions();

}  // namespace futureloc::scenes
