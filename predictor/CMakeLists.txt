# predictor: the paper's method (stereo, ground plane, EgoSpace, bases,
# retrieval, optimisation, occluded space). Depends on core only.
futureloc_add_library(predictor
  SOURCES
    module_info.cc
  PUBLIC_DEPS futureloc::core
  PRIVATE_DEPS futureloc::opencv)
