# Installs the build tree's package into a scratch prefix and builds examples/custom_factor
# against it, as a user would (tests/install/CMakeLists.txt passes the variables):
#   BUILD_DIR    the project's build tree       EXAMPLE_DIR  the example's sources
#   WORK_DIR     scratch, emptied first         CONFIG       build configuration (may be empty)
#   LIBRARIES    targets to build before installing
#   CXX_COMPILER the project's compiler         CCACHE       ccache, when found (may be empty)
cmake_minimum_required(VERSION 3.18)

function(run description)
  message(STATUS "${description}: ${ARGN}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${description} failed (${result}):\n${output}")
  endif()
  set(last_output "${output}" PARENT_SCOPE)
endfunction()

set(config_args "")
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()
set(prefix ${WORK_DIR}/prefix)
set(example_build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})

# 1. The libraries the package holds (up to date already after a full build).
run("build the installed libraries" ${CMAKE_COMMAND} --build ${BUILD_DIR} ${config_args}
    --target ${LIBRARIES})
# 2. The package into the prefix.
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_args})
# 3. The example in a fresh build directory, finding ncslam only in the prefix.
set(configure_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON
                   -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
if(CONFIG)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${CONFIG})
else()
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=Release)
endif()
if(CCACHE)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run("configure the example" ${CMAKE_COMMAND} -S ${EXAMPLE_DIR} -B ${example_build}
    ${configure_args})
file(STRINGS ${example_build}/CMakeCache.txt ncslam_dir REGEX "^ncslam_DIR:")
if(NOT ncslam_dir MATCHES "${prefix}")
  message(FATAL_ERROR "the example found ncslam outside the prefix: ${ncslam_dir}")
endif()
run("build the example" ${CMAKE_COMMAND} --build ${example_build} ${config_args})
# 4. Run it: exit code 0 and its verdict.
set(program ${example_build}/custom_factor)
if(CONFIG AND EXISTS ${example_build}/${CONFIG}/custom_factor)
  set(program ${example_build}/${CONFIG}/custom_factor)
endif()
run("run the example" ${program})
message(STATUS "example output:\n${last_output}")
if(NOT last_output MATCHES "custom_factor: OK")
  message(FATAL_ERROR "the example did not report OK:\n${last_output}")
endif()
