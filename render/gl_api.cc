#include "render/gl_api.h"

namespace futureloc::render {

std::string GlApi::Load(Loader loader, void* user) {
#define FUTURELOC_GL_LOAD(type, name)                      \
  name = reinterpret_cast<type>(loader("gl" #name, user)); \
  if (!(name)) return "gl" #name;
  FUTURELOC_GL_FUNCTIONS(FUTURELOC_GL_LOAD)
#undef FUTURELOC_GL_LOAD
  return "";
}

}  // namespace futureloc::render
