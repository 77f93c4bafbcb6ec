// The predictor module: the paper's method on any depth image. It depends on
// core only (never on scenes/, sim/ or render/), so it runs on real cameras.
#pragma once

#include <string>

namespace futureloc::predictor {

// Versions of the libraries this module is built on, for `futureloc version`.
std::string LibraryVersions();

}  // namespace futureloc::predictor
