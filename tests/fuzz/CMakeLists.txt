# libFuzzer targets, one per reader of the project's files (docs/RELIABILITY.md, "Fuzzing"),
# built with -DNCSLAM_BUILD_FUZZERS=ON and clang; `make fuzz` builds them in build-fuzz/ and runs
# each (run-fuzzers.sh) on its seed corpus corpus/<name>/ (make_seed_corpus.cc writes it) with
# its dictionary dict/<name>.dict.
#
# The readers are compiled a second time here, instrumented (libFuzzer coverage, AddressSanitizer,
# UndefinedBehaviorSanitizer, assertions on), into libraries of their own: the project's libraries
# in the same build tree stay as they are. ncslam_io is copied whole (its source list is taken
# from the target). Of ncslam_frontends only the files the sequence reader and the config reader
# need are: the library itself links backends, factors and TRFE (Torch), which these readers do
# not use. ncslam_core is linked as it is (not instrumented: no reader is in it).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "NCSLAM_BUILD_FUZZERS needs clang with libFuzzer "
                      "(CC=clang CXX=clang++, see `make fuzz`)")
endif()

# Eigen keeps the allocator Debian's prebuilt Ceres uses (see SANITIZE_DEFINES in the Makefile).
set(_fuzz_common -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -gline-tables-only -UNDEBUG)
set(_fuzz_defines EIGEN_MALLOC_ALREADY_ALIGNED=1)

function(ncslam_fuzz_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${NCSLAM_BUILD_INCLUDE_DIR})
  target_compile_options(${name} PRIVATE ${_fuzz_common} -fsanitize=fuzzer-no-link)
  target_compile_definitions(${name} PUBLIC ${_fuzz_defines})
  target_link_libraries(${name} PUBLIC ${ARG_LIBS})
endfunction()

get_target_property(_io_dir ncslam_io SOURCE_DIR)
get_target_property(_io_sources ncslam_io SOURCES)
get_target_property(_io_libs ncslam_io LINK_LIBRARIES)
list(TRANSFORM _io_sources PREPEND "${_io_dir}/")
ncslam_fuzz_library(ncslam_fuzz_io SOURCES ${_io_sources} LIBS ${_io_libs})

set(_fe ${PROJECT_SOURCE_DIR}/frontends)
ncslam_fuzz_library(ncslam_fuzz_frontends
  SOURCES ${_fe}/sequence_reader.cc ${_fe}/rgbd_frame.cc ${_fe}/tracker_config.cc
          ${_fe}/parameter_ranges.cc ${_fe}/feature_extraction.cc
  LIBS ncslam_fuzz_io opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d fmt::fmt
       yaml-cpp)

# ncslam_fuzz_<name> from <name>_fuzzer.cc, and the inputs `make fuzz` (CI) runs it for: 15 to 40
# s of one core each (more inputs for the cheaper readers), 1.5 min for all on 2 cores.
set(NCSLAM_FUZZERS
  pose_file 200000
  camera_intrinsics 200000
  sequence_meta 100000
  ply 200000
  symmetries 150000
  tum_trajectory 150000
  run_states 200000
  run_trf 50000
  tracker_config 50000
  sequence_reader 80000)
set(_fuzz_list "")
set(_fuzz_targets "")
while(NCSLAM_FUZZERS)
  list(POP_FRONT NCSLAM_FUZZERS fuzzer runs)
  add_executable(ncslam_fuzz_${fuzzer} ${fuzzer}_fuzzer.cc)
  target_include_directories(ncslam_fuzz_${fuzzer} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(ncslam_fuzz_${fuzzer} PRIVATE ${_fuzz_common} -fsanitize=fuzzer)
  target_link_options(ncslam_fuzz_${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(ncslam_fuzz_${fuzzer} PRIVATE ncslam_fuzz_frontends)
  list(APPEND _fuzz_targets ncslam_fuzz_${fuzzer})
  string(APPEND _fuzz_list "${fuzzer} ${runs}\n")
endwhile()
# Every fuzz target (what `make fuzz` builds), and their list for it to run: "name runs" lines.
add_custom_target(ncslam_fuzzers)
add_dependencies(ncslam_fuzzers ${_fuzz_targets})
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzzers.txt "${_fuzz_list}")

# Writes the seed corpus (corpus/<name>/) with the project's own writers; run by hand after a
# change to the file formats: ncslam_fuzz_make_seed_corpus tests/fuzz/corpus
add_executable(ncslam_fuzz_make_seed_corpus make_seed_corpus.cc)
target_include_directories(ncslam_fuzz_make_seed_corpus PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(ncslam_fuzz_make_seed_corpus PRIVATE ${_fuzz_common})
target_link_options(ncslam_fuzz_make_seed_corpus PRIVATE -fsanitize=address,undefined)
target_link_libraries(ncslam_fuzz_make_seed_corpus PRIVATE ncslam_fuzz_frontends)
