// The sim module: a Bullet collision world, OMPL-planned walkers and crowds.
#pragma once

#include <string>

namespace futureloc::sim {

std::string LibraryVersions();

}  // namespace futureloc::sim
