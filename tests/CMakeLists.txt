# Tests mirror the module folders; each file is one CTest test named
# "<module>/<file>" (see futureloc_add_test in cmake/Helpers.cmake).
add_library(futureloc_test_utility STATIC test_utility/test_utility.cc test_utility/malformed_inputs.cc
            test_utility/test_main.cc)
target_include_directories(futureloc_test_utility PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(futureloc_test_utility PUBLIC futureloc::core GTest::gtest nlohmann_json::nlohmann_json)


# Ray-cast box worlds with known answers (for predictor tests and benchmarks;
# core only, since predictor/ must not depend on scenes/ or render/).
add_library(futureloc_test_boxes STATIC test_utility/box_world.cc)
target_include_directories(futureloc_test_boxes PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(futureloc_test_boxes PUBLIC futureloc::core)

# Synthetic training frames and sets on box worlds (predictor tests, app tests, benchmarks).
add_library(futureloc_test_training STATIC test_utility/training_sets.cc)
target_link_libraries(futureloc_test_training PUBLIC futureloc_test_boxes futureloc::predictor)

add_subdirectory(core)
add_subdirectory(predictor)
if(NOT FUTURELOC_PREDICTOR_ONLY)
  # Constructed scenes with known answers (for scenes, render, sim and eval tests).
  add_library(futureloc_test_scenes STATIC test_utility/synthetic_scenes.cc test_utility/two_storey_house.cc)
  target_link_libraries(futureloc_test_scenes PUBLIC futureloc::scenes nlohmann_json::nlohmann_json)

  add_subdirectory(scenes)
  add_subdirectory(render)
  add_subdirectory(sim)
  add_subdirectory(corpus)
  add_subdirectory(eval)
  add_subdirectory(regression)
  if(FUTURELOC_FUZZ)
    add_subdirectory(fuzz)
  endif()
  add_subdirectory(app)
  add_subdirectory(python)  # pytest, when the Python package is built
endif()
add_subdirectory(install)

# The module order as a test: no module includes one it may not use
# (docs/architecture.md's table), no library includes app/.
find_program(LAYERING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LAYERING_PYTHON3)
  add_test(NAME architecture/layering
           COMMAND ${LAYERING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(architecture/layering PROPERTIES LABELS "architecture" TIMEOUT 60)
  # A clone is complete: no file points outside the repository.
  add_test(NAME architecture/self_contained
           COMMAND ${LAYERING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_self_contained.py
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(architecture/self_contained PROPERTIES LABELS "architecture" TIMEOUT 60)
endif()
