// The eval module: corpora, baselines, metrics and reports. It joins every
// other module.
#pragma once

#include <string>

namespace futureloc::eval {

// One line per module with the libraries it is built on.
std::string BuildReport();

}  // namespace futureloc::eval
