# sim: walkers, crowds, planning and the collision world. Depends on core and scenes.
futureloc_add_library(sim
  SOURCES
    module_info.cc
  PUBLIC_DEPS futureloc::core futureloc::scenes
  PRIVATE_DEPS futureloc::bullet futureloc::ompl)
