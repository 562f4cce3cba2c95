# One test executable per folder (fewer links); one test file per unit inside it.
function(ncslam_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# Real spacecraft meshes for the mesh I/O test (it is skipped when they are absent): NASA models
# kept beside the repository, not part of it.
set(_ncslam_mesh_dir "${PROJECT_SOURCE_DIR}/shared/data/meshes")
if(NOT EXISTS "${_ncslam_mesh_dir}")
  set(_ncslam_mesh_dir "${PROJECT_SOURCE_DIR}/../shared/data/meshes")
endif()
set(NCSLAM_TEST_MESH_DIR "${_ncslam_mesh_dir}"
    CACHE PATH "Directory of real mesh files (hubble.glb, cubesat.obj) for the io tests")


add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(backends)
add_subdirectory(io)
add_subdirectory(recon)
add_subdirectory(eval)
add_subdirectory(sim)
add_subdirectory(frontends)
add_subdirectory(pipeline)
add_subdirectory(apps)
add_subdirectory(trfe)
add_subdirectory(training)

# libFuzzer targets for every reader (tests/fuzz/, `make fuzz`); clang only.
option(NCSLAM_BUILD_FUZZERS "Build the libFuzzer targets of the file readers (clang)" OFF)
if(NCSLAM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Every document a source file cites is in the repository.
add_test(NAME repository.DocumentReferencesResolve
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-doc-references.sh ${PROJECT_SOURCE_DIR})

# The installed package and what the core libraries link (docs/API.md).
add_subdirectory(install)
