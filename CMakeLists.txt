cmake_minimum_required(VERSION 3.18)
# C is enabled as well as CXX: PCL's config pulls in VTK, which needs MPI's C bindings.
project(ncslam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(NCSLAM_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(NCSLAM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# TRFE-Net (frontends/trfe). Found here so that its imported targets are visible to apps/ and
# tests/ too.
find_package(Torch REQUIRED)
# OpenVDB (recon/field_mesher.cc) after Ceres: Debian ships its Find module in its own cmake
# folder, and finding it before Ceres makes the TBB targets clash.
list(APPEND CMAKE_MODULE_PATH /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Headers are included as "ncslam/<folder>/<file>.h" (cmake/NcslamLibrary.cmake): in the build
# tree through a link named ncslam to the source root, once installed from include/ncslam/.
set(NCSLAM_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${NCSLAM_BUILD_INCLUDE_DIR})
if(NOT EXISTS ${NCSLAM_BUILD_INCLUDE_DIR}/ncslam)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${NCSLAM_BUILD_INCLUDE_DIR}/ncslam SYMBOLIC)
endif()
include(cmake/NcslamLibrary.cmake)

# The libraries, in dependency order (docs/ARCHITECTURE.md):
#   core <- factors <- backends <- frontends <- pipeline <- apps
#   io (files), eval (metrics) <- io, sim (generator) <- io, training (TRFE) <- frontends/trfe, sim
add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(backends)
add_subdirectory(io)
add_subdirectory(recon)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(frontends)
add_subdirectory(frontends/trfe)
add_subdirectory(training)
add_subdirectory(pipeline)
add_subdirectory(apps)
include(cmake/NcslamInstall.cmake)

if(NCSLAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(NCSLAM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
