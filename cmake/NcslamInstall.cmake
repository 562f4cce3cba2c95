# The installed package: `cmake --install build --prefix P` puts the libraries in P/lib, their
# headers in P/include/ncslam/<folder>/, and ncslamConfig.cmake in P/lib/cmake/ncslam, so another
# project says `find_package(ncslam)` and links ncslam::core, ncslam::factors, ncslam::backends,
# ncslam::io, ncslam::eval (docs/API.md). The libraries are static, so the package also finds
# the libraries they link privately (yaml-cpp, assimp, fmt, nanoflann).
include(CMakePackageConfigHelpers)
install(EXPORT ncslamTargets NAMESPACE ncslam:: DESTINATION lib/cmake/ncslam)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ncslamConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/ncslamConfig.cmake
                              INSTALL_DESTINATION lib/cmake/ncslam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ncslamConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ncslamConfig.cmake
              ${PROJECT_BINARY_DIR}/ncslamConfigVersion.cmake
        DESTINATION lib/cmake/ncslam)
