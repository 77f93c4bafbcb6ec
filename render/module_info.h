// The render module: an off-screen stereo camera on OSMesa or EGL.
#pragma once

#include <string>

namespace futureloc::render {

std::string LibraryVersions();

}  // namespace futureloc::render
