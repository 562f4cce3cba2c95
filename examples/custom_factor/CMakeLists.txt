# A program written against the installed ncslam package, as a user's project would be:
#
#   cmake --install build --prefix ~/ncslam
#   cmake -S examples/custom_factor -B build-example -DCMAKE_PREFIX_PATH=~/ncslam
#   cmake --build build-example && build-example/custom_factor
cmake_minimum_required(VERSION 3.18)
project(ncslam_custom_factor LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ncslam REQUIRED)

add_executable(custom_factor main.cc)
# ncslam::backends brings ncslam::factors and ncslam::core (and Eigen and Ceres) with it.
target_link_libraries(custom_factor PRIVATE ncslam::backends)
