// Malformed input files of every kind futureloc reads, made by the tests
// themselves, for the bad-input sweeps (library and command line).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace futureloc::testing {

struct MalformedInput {
  std::filesystem::path path;
  std::string problem;  // a fragment the error message must contain (lower case)
};

// Mesh files: missing, empty, truncated, garbage, NaN/Inf vertices, indices
// out of range, zero triangles, no ground, absurd sizes, known parser traps.
// `valid_glb` is the bytes of a valid .glb (to truncate).
std::vector<MalformedInput> WriteMalformedMeshes(const std::filesystem::path& dir, const std::string& valid_glb);

// A minimal GLB with the given JSON chunk and binary chunk.
std::string MakeGlb(const std::string& json, const std::string& binary);

}  // namespace futureloc::testing
