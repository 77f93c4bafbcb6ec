#include "render/module_info.h"

#include <GL/osmesa.h>
#include <fmt/format.h>

namespace futureloc::render {

std::string LibraryVersions() {
  return fmt::format("OSMesa {}.{}.{}", OSMESA_MAJOR_VERSION, OSMESA_MINOR_VERSION, OSMESA_PATCH_VERSION);
}

}  // namespace futureloc::render
