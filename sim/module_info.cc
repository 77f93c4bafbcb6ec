#include "sim/module_info.h"

#include <LinearMath/btScalar.h>
#include <fmt/format.h>
#include <ompl/config.h>

namespace futureloc::sim {

std::string LibraryVersions() {
  return fmt::format("Bullet {}.{} ({}), OMPL {}", btGetVersion() / 100, btGetVersion() % 100,
                     btIsDoublePrecision() ? "double" : "float", OMPL_VERSION);
}

}  // namespace futureloc::sim
