# ncslam_pipeline (ncslam::pipeline): a whole sequence through the tracker and the run directory
# it writes (poses, trajectory, run.yaml, report, plots, overlays), and process-level tuning for
# the programs that run it. Links eval for the report of a run with ground truth.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)

ncslam_add_library(ncslam_pipeline pipeline SOURCES
  axes_overlay.cc
  bench_report.cc
  bench_runner.cc
  bench_suite.cc
  heap_tuning.cc
  loss_summary.cc
  mesh_trf_prediction.cc
  model_render.cc
  png_file.cc
  pose_plot.cc
  recon_input.cc
  recon_report.cc
  sequence_depth_views.cc
  track_sequence.cc
)
target_link_libraries(ncslam_pipeline
  PUBLIC ncslam_frontends ncslam_recon ncslam_eval ncslam_io
  PRIVATE ncslam_sim opencv_core opencv_imgproc opencv_imgcodecs fmt::fmt yaml-cpp
)

# Measures the frontend on a sequence directory with ground truth: per-stage timings and, per
# detector, the inlier ratio and the rotation error of the RANSAC pose between frames k and k+gap.
add_executable(ncslam_frontend_eval frontend_eval.cc)
target_link_libraries(ncslam_frontend_eval PRIVATE ncslam_pipeline CLI11::CLI11 fmt::fmt)
