#include "eval/module_info.h"

#include <assimp/version.h>
#include <fmt/format.h>

#include "predictor/module_info.h"
#include "render/module_info.h"
#include "sim/module_info.h"

namespace futureloc::eval {

std::string BuildReport() {
  return fmt::format("scenes: assimp {}.{}.{}\npredictor: {}\nrender: {}\nsim: {}\n", aiGetVersionMajor(),
                     aiGetVersionMinor(), aiGetVersionPatch(), predictor::LibraryVersions(), render::LibraryVersions(),
                     sim::LibraryVersions());
}

}  // namespace futureloc::eval
