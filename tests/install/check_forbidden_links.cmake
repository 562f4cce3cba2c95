# Fails when the link closure of TARGET (file CLOSURE, one chain "a -> b -> lib" per line,
# written by tests/install/CMakeLists.txt) reaches OpenCV, Torch (torch, c10, caffe2) or Embree,
# naming the library and the chain that brings it in.
cmake_minimum_required(VERSION 3.18)
file(STRINGS ${CLOSURE} chains)
set(offending "")
foreach(chain IN LISTS chains)
  string(REGEX REPLACE ".* -> " "" library "${chain}")
  get_filename_component(name "${library}" NAME)
  string(TOLOWER "${name}" name)
  if(name MATCHES "opencv|torch|c10|caffe2|embree")
    string(APPEND offending "\n  ${library}    (${chain})")
  endif()
endforeach()
list(LENGTH chains count)
if(offending)
  message(FATAL_ERROR "${TARGET} links OpenCV, Torch or Embree:${offending}")
endif()
message(STATUS "${TARGET}: ${count} libraries in its link closure, none of OpenCV, Torch, Embree")
