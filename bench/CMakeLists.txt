# Google Benchmark programs: built with the project, run by `make bench`, never by `make test`.
add_executable(ncslam_bench_backend backend_bench.cc)
target_include_directories(ncslam_bench_backend PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_bench_backend PRIVATE ncslam_backends benchmark::benchmark)

add_executable(ncslam_bench_render render_bench.cc)
target_include_directories(ncslam_bench_render PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_bench_render PRIVATE ncslam_sim ncslam_eval benchmark::benchmark)

add_executable(ncslam_bench_trfe trfe_bench.cc)
target_include_directories(ncslam_bench_trfe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_bench_trfe PRIVATE ncslam_training benchmark::benchmark)

add_executable(ncslam_bench_tracker tracker_bench.cc)
target_include_directories(ncslam_bench_tracker PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(ncslam_bench_tracker PRIVATE ncslam_pipeline ncslam_sim
                      benchmark::benchmark)
