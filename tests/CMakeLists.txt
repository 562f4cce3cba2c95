# One test executable per folder (fewer links); one test file per unit inside it.
function(ncslam_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(factors)
add_subdirectory(backends)
add_subdirectory(eval)
add_subdirectory(generator)
add_subdirectory(frontends)
add_subdirectory(apps)
add_subdirectory(trfe)
