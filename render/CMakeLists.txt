# render: off-screen stereo rendering. Depends on core and scenes.
futureloc_add_library(render
  SOURCES
    module_info.cc
  PUBLIC_DEPS futureloc::core futureloc::scenes
  PRIVATE_DEPS futureloc::osmesa)
