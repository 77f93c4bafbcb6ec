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
#include <optional>
#include <string>
#include <vector>

#include "core/isolated_call.h"
#include "scenes/scene.h"

namespace futureloc::scenes {

enum class UpAxis { kY, kZ };

inline constexpr const char* kDefaultDoorPattern =
    "^(?!.*(frame|lining|casing|handle|knob|stop)).*(^|[^a-z]|ifc)doors?([^a-z]|$)";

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
  // ECMAScript regex matched (case-insensitively) against the names of each
  // mesh's node and its ancestors (up to four, not the root, which some
  // importers name after the file), its mesh and its material: matching
  // meshes of an external file are door leaves, left out of the scene as if
  // open, so that rooms behind closed doors are reachable and visible. ""
  // keeps doors as modelled. Unset: kDefaultDoorPattern for an indoor scene,
  // "" otherwise (a street's parked cars keep their doors). futureloc's own
  // meshes are never touched. The default takes "door" as a word or after
  // "Ifc" (assimp names IFC nodes IfcDoor_<name>_<id>), and spares frames,
  // linings, casings, handles and stops.
  std::optional<std::string> door_pattern;
  std::string DoorPattern() const;  // the pattern in force
  // The walkable level to walk (its index in FindWalkableLevels' list,
  // lowest first; `scene info` lists them), instead of the automatic choice:
  // one storey of a building at a time. -1: automatic. Excludes
  // ground_pattern.
  int walk_level = -1;
  double ground_max_slope_deg = 15.0;
  double ground_level_tolerance_m = 0.25;
  // Indoor or outdoor, for external files that do not say.
  Environment environment = Environment::kUnknown;
  // Files larger than this are refused before parsing.
  size_t max_file_bytes = size_t{1} << 30;
  // The parser runs in a child process under these limits (defaults 8 GiB of
  // address space and 600 s), so that a file whose parser runs away is
  // refused in one line instead of exhausting the machine or aborting the
  // caller. The defaults leave room for the largest file max_file_bytes
  // admits (docs/scenes.md gives measured peaks). Off: parse in this process
  // (the fuzzers do, so that they see the parser's crashes).
  bool isolate_import = true;
  IsolationLimits import_limits;

  // Throws InputError naming the bad option.
  void Check() const;
};

// The mesh formats LoadScene reads, lower case with the dot. Each has a real
// file and a size bomb in tests/scenes/import_formats.
const std::vector<std::string>& ImportFormats();

// Loads a mesh in one of ImportFormats(). Throws InputError("<path>: <problem>")
// for other formats, missing, empty, truncated or malformed files, headers
// claiming more than the file holds, a parser that exceeds its limits or
// dies, non-finite or out-of-range data, zero triangles and scenes without
// detectable ground.
Scene LoadScene(const std::filesystem::path& path, const LoadOptions& options = {});

// Writes .glb (glTF 2 binary) or .obj (with its .mtl beside it), chosen by
// the extension. Files appear atomically under their final names. Throws
// InputError for an unsupported extension and IoError when writing fails.
void SaveScene(const Scene& scene, const std::filesystem::path& path);

}  // namespace futureloc::scenes
