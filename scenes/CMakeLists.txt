# scenes: the scene model, procedural families, assimp import/export, ground
# grid and overhead maps. Depends on core only.
futureloc_add_library(scenes
  SOURCES
    builder.cc
    destinations.cc
    families.cc
    families/busstop.cc
    families/campus.cc
    families/grocery.cc
    families/mall.cc
    families/office.cc
    families/park.cc
    families/showroom.cc
    families/street.cc
    ground_grid.cc
    layout.cc
    mesh_precheck.cc
    module_info.cc
    overhead_map.cc
    person.cc
    props.cc
    scene.cc
    scene_bytes.cc
    scene_io.cc
    scene_summary.cc
    walkable_levels.cc
  PUBLIC_DEPS futureloc::core
  PRIVATE_DEPS futureloc::assimp futureloc::opencv nlohmann_json::nlohmann_json)
