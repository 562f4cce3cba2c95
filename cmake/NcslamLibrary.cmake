# ncslam_add_library(NAME EXPORT_NAME SOURCES ... [INSTALL]): one library target of the project.
#   Public headers are included as "ncslam/<folder>/<file>.h" both in the build tree (through
#   ${NCSLAM_BUILD_INCLUDE_DIR}/ncslam, a link to the source root) and once installed
#   (<prefix>/include/ncslam/<folder>/), so code written against the build tree compiles
#   unchanged against an installed package. ncslam::<EXPORT_NAME> is an alias in the build
#   tree and the exported name once installed. INSTALL adds the target and its folder's headers
#   to the installed package (cmake/NcslamInstall.cmake).
function(ncslam_add_library name export_name)
  cmake_parse_arguments(ARG "INSTALL" "FOLDER" "SOURCES" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  add_library(ncslam::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${NCSLAM_BUILD_INCLUDE_DIR}>
                                            $<INSTALL_INTERFACE:include>)
  if(ARG_INSTALL)
    if(NOT ARG_FOLDER)
      file(RELATIVE_PATH ARG_FOLDER ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
    endif()
    install(TARGETS ${name} EXPORT ncslamTargets ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/ncslam/${ARG_FOLDER}
            FILES_MATCHING PATTERN "*.h")
  endif()
endfunction()
