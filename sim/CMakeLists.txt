# sim: the Bullet world, the walkable map, OMPL planning, walkers, gaze and
# crowds, episodes. Depends on core and scenes.
futureloc_add_library(sim
  SOURCES
    behaviour.cc
    collision_world.cc
    destination_choice.cc
    episode.cc
    episode_io.cc
    episode_map.cc
    gaze.cc
    map_destinations.cc
    map_layers.cc
    module_info.cc
    motion.cc
    planner.cc
    plausible_futures.cc
    walkable_map.cc
    walker_statistics.cc
  PUBLIC_DEPS futureloc::core futureloc::scenes nlohmann_json::nlohmann_json
  PRIVATE_DEPS futureloc::bullet futureloc::ompl futureloc::opencv)
