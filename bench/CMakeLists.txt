# Google Benchmark programs: built with the project, run by `make bench`, never by `make test`.
add_executable(ncslam_bench_backend backend_bench.cc)
target_include_directories(ncslam_bench_backend PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_bench_backend PRIVATE ncslam_backends benchmark::benchmark)

add_executable(ncslam_bench_render render_bench.cc)
target_include_directories(ncslam_bench_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_bench_render PRIVATE ncslam_generator benchmark::benchmark)

add_executable(ncslam_bench_trfe trfe_bench.cc)
target_include_directories(ncslam_bench_trfe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_bench_trfe PRIVATE ncslam_trfe_train benchmark::benchmark)

add_executable(ncslam_bench_tracker tracker_bench.cc)
target_include_directories(ncslam_bench_tracker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(ncslam_bench_tracker PRIVATE ncslam_frontends ncslam_generator
                      benchmark::benchmark)
