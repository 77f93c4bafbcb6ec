# Small helpers so module CMakeLists list their sources by hand and nothing else.

set(FUTURELOC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)

# futureloc_add_library(<module> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates target futureloc_<module> (alias futureloc::<module>). Headers are
# included as "<module>/<file>.h" from the source root.
function(futureloc_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target futureloc_${module})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(futureloc::${module} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(${target} PRIVATE ${FUTURELOC_WARNINGS})
endfunction()

# futureloc_add_test(<module> <name> [DEPS ...] [LABELS ...] [TIMEOUT s])
# Builds tests/<module>/<name>_test.cc into one executable, registered with
# CTest as "<module>/<name>" so that `ctest -R <module>/` selects a module.
function(futureloc_add_test module name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "DEPS;LABELS;SOURCES" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${name}_test.cc ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE futureloc_test_utility ${ARG_DEPS} GTest::gtest GTest::gmock)
  target_compile_options(${target} PRIVATE ${FUTURELOC_WARNINGS})
  add_test(NAME ${module}/${name} COMMAND ${target})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  set_tests_properties(${module}/${name} PROPERTIES
    LABELS "${module};${ARG_LABELS}"
    TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "FUTURELOC_BIN=$<TARGET_FILE:futureloc>;FUTURELOC_SOURCE_DIR=${PROJECT_SOURCE_DIR};LP_NUM_THREADS=1")
endfunction()

# futureloc_add_benchmark(<name> SOURCES ... DEPS ...)
function(futureloc_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(bench_${name} ${ARG_SOURCES})
  target_link_libraries(bench_${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
  target_compile_options(bench_${name} PRIVATE ${FUTURELOC_WARNINGS})
endfunction()
