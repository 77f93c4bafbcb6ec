// Checks on raw mesh bytes before assimp parses them, for the parser bugs
// that Debian 12's assimp 5.2.5 is known to have (docs/reliability.md): PLY
// element counts larger than the file, STL files that start with a byte-order
// mark, glTF/GLB buffer views and accessors that reach past their buffers,
// offsets that overflow, and node matrices with the wrong number of values.
#pragma once

#include <string>

namespace futureloc::scenes {

// `extension` is lower case with the dot (".ply"). Throws InputError("<source>: ...").
void PrecheckMeshFile(const std::string& bytes, const std::string& extension, const std::string& source);

}  // namespace futureloc::scenes
