# Every third-party dependency is found here, and only here. Each one is
# exposed as an imported target so that module CMakeLists link targets only.
# Package names (Debian 12) are listed in setup.sh.

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# Eigen 3.4
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# OpenCV 4.6: StereoSGBM, image processing, drawing. Not imgcodecs: it links
# GDAL and over a hundred shared libraries (120 ms at every process start);
# PNG goes through libpng instead.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
add_library(futureloc::opencv INTERFACE IMPORTED)
target_link_libraries(futureloc::opencv INTERFACE ${OpenCV_LIBS})
target_include_directories(futureloc::opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})

find_package(PNG REQUIRED)

# OpenEXR 3.1: float depth images from other people's cameras.
find_package(OpenEXR 3 REQUIRED CONFIG)
add_library(futureloc::openexr INTERFACE IMPORTED)
target_link_libraries(futureloc::openexr INTERFACE OpenEXR::OpenEXR)

# assimp 5.2: mesh import and export.
find_package(assimp REQUIRED)
if(TARGET assimp::assimp)
  add_library(futureloc::assimp ALIAS assimp::assimp)
else()
  add_library(futureloc::assimp INTERFACE IMPORTED)
  target_link_libraries(futureloc::assimp INTERFACE ${ASSIMP_LIBRARIES})
  target_include_directories(futureloc::assimp SYSTEM INTERFACE ${ASSIMP_INCLUDE_DIRS})
endif()

# Bullet 3.24, double precision: exact occlusion labels come from ray tests,
# and a float world loses millimetres at the edge of a 100 m scene. Bullet's
# config exports variables with paths relative to its root, not targets.
find_package(Bullet REQUIRED CONFIG NAMES Bullet-float64 BulletConfig-float64 Bullet
             PATHS /usr/lib/x86_64-linux-gnu/cmake/bullet)
if(NOT BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  # The default BulletConfig is the float build; load the float64 one.
  include(/usr/lib/x86_64-linux-gnu/cmake/bullet/BulletConfig-float64.cmake OPTIONAL)
endif()
if(NOT BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "futureloc needs Bullet's double-precision build (libbullet-dev's *-float64 libraries)")
endif()
set(_bullet_libs "")
foreach(_lib IN ITEMS LinearMath-float64 BulletCollision-float64)
  find_library(_bullet_${_lib} NAMES ${_lib} HINTS ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS} REQUIRED)
  list(APPEND _bullet_libs ${_bullet_${_lib}})
endforeach()
add_library(futureloc::bullet INTERFACE IMPORTED)
target_include_directories(futureloc::bullet SYSTEM INTERFACE ${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIRS})
target_compile_definitions(futureloc::bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(futureloc::bullet INTERFACE ${_bullet_libs})

# OMPL 1.5.2 exports variables only; its OMPL_LIBRARIES names Boost libraries
# and ODE, which need their own -dev packages (see setup.sh).
find_package(ompl REQUIRED)
add_library(futureloc::ompl INTERFACE IMPORTED)
target_include_directories(futureloc::ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(futureloc::ompl INTERFACE ${OMPL_LIBRARIES})

# xxHash: the checksum of futureloc's binary files (XXH3-64, several GB/s,
# where byte-wise FNV-1a took over half a second on a 425 MB model).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
add_library(futureloc::xxhash ALIAS PkgConfig::XXHASH)

# libdeflate: PNG writing (the corpus writes four images per frame; zlib
# through libpng made writing a third of generation time).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
add_library(futureloc::deflate ALIAS PkgConfig::LIBDEFLATE)

# Render backends: at least one of OSMesa and EGL. OSMesa has no CMake config;
# pkg-config it is. Mesa 25.1 removed OSMesa: there the build goes on with EGL
# alone and `--gl osmesa` says it is not built in.
set(FUTURELOC_HAVE_OSMESA OFF)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
if(OSMESA_FOUND)
  set(FUTURELOC_HAVE_OSMESA ON)
  add_library(futureloc::osmesa ALIAS PkgConfig::OSMESA)
else()
  message(WARNING "OSMesa not found: the OSMesa render backend is disabled")
endif()

# EGL (libglvnd) for the surfaceless backend. Optional: without it the EGL
# backend is compiled out and `--gl egl` says so.
set(FUTURELOC_HAVE_EGL OFF)
if(FUTURELOC_WITH_EGL)
  pkg_check_modules(EGL IMPORTED_TARGET egl)
  if(EGL_FOUND)
    set(FUTURELOC_HAVE_EGL ON)
    add_library(futureloc::egl ALIAS PkgConfig::EGL)
  else()
    message(WARNING "EGL not found: the EGL render backend is disabled")
  endif()
endif()
if(NOT FUTURELOC_HAVE_OSMESA AND NOT FUTURELOC_HAVE_EGL)
  message(FATAL_ERROR "futureloc needs OSMesa (libosmesa6-dev) or EGL (libegl-dev) to render")
endif()

# Small libraries.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt 9 REQUIRED)
find_package(yaml-cpp REQUIRED)
if(TARGET yaml-cpp::yaml-cpp)
  add_library(futureloc::yaml ALIAS yaml-cpp::yaml-cpp)
else()
  add_library(futureloc::yaml INTERFACE IMPORTED)
  target_link_libraries(futureloc::yaml INTERFACE yaml-cpp)
endif()

# OpenCV calibration XML is parsed with pugixml, not cv::FileStorage (whose
# XML parser read past the end of "<?xml n=", found by fuzz_text).
find_package(pugixml 1.11 REQUIRED CONFIG)
add_library(futureloc::pugixml ALIAS pugixml::pugixml)

find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
add_library(futureloc::nanoflann INTERFACE IMPORTED)
target_include_directories(futureloc::nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
add_library(futureloc::hnswlib INTERFACE IMPORTED)
target_include_directories(futureloc::hnswlib SYSTEM INTERFACE ${HNSWLIB_INCLUDE_DIR})

if(FUTURELOC_BUILD_TESTS)
  find_package(GTest 1.10 REQUIRED)
endif()
if(FUTURELOC_BUILD_BENCH)
  find_package(benchmark 1.5 REQUIRED)
endif()
