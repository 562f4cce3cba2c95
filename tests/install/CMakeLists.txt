# Tests of the package as others see it (docs/API.md): the installed libraries build a program
# of their own, and the libraries a user links first (core, factors, backends) stay free of
# OpenCV, Torch and Embree (docs/ARCHITECTURE.md section 2). Run them with `ctest -L install`.

# cmake --install into a scratch prefix, then examples/custom_factor configured, built and run
# against it from a fresh build directory. The script builds the installed libraries first
# (only those: `cmake --install` copies files and builds nothing).
find_program(NCSLAM_CCACHE ccache)
add_test(NAME install.ExampleBuildsAgainstInstalledPackage
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DEXAMPLE_DIR=${PROJECT_SOURCE_DIR}/examples/custom_factor
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/example
                 -DCONFIG=$<CONFIG>
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DCCACHE=${NCSLAM_CCACHE}
                 "-DLIBRARIES=ncslam_core;ncslam_factors;ncslam_backends;ncslam_io;ncslam_eval"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_example.cmake)
set_tests_properties(install.ExampleBuildsAgainstInstalledPackage
                     PROPERTIES LABELS install TIMEOUT 1200 RUN_SERIAL TRUE)

# The link closure of a target: every library it links, directly or through the libraries and
# imported targets it links, with the chain that brings each in ("a -> b -> opencv_core").
# Generator expressions are unwrapped conservatively ($<LINK_ONLY:x> and $<BUILD_INTERFACE:x>
# are x; a condition's payload counts whatever the condition), $<INSTALL_INTERFACE:...> is
# dropped (it does not exist in the build tree).
function(ncslam_link_closure target out_var)
  set(closure "")
  set(seen ${target})
  set(queue ${target})
  # Chains are kept in variables named after the item, made a C identifier (items may be paths
  # or contain "::").
  string(MAKE_C_IDENTIFIER "${target}" id)
  set(chain_${id} ${target})
  while(queue)
    list(POP_FRONT queue current)
    string(MAKE_C_IDENTIFIER "${current}" current_id)
    set(items "")
    if(TARGET ${current})
      get_target_property(type ${current} TYPE)
      get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
      if(interface)
        list(APPEND items ${interface})
      endif()
      get_target_property(imported ${current} IMPORTED)
      if(NOT type STREQUAL "INTERFACE_LIBRARY" AND NOT imported)
        get_target_property(direct ${current} LINK_LIBRARIES)
        if(direct)
          list(APPEND items ${direct})
        endif()
      endif()
    endif()
    foreach(item IN LISTS items)
      if(item MATCHES "^::@" OR item MATCHES "^\\$<INSTALL_INTERFACE:")
        continue()
      endif()
      string(REGEX REPLACE "^\\$<(LINK_ONLY|BUILD_INTERFACE):(.*)>$" "\\2" item "${item}")
      if(item MATCHES "^\\$<.*:([^:>]+)>+$")
        set(item "${CMAKE_MATCH_1}")
      endif()
      # $<TARGET_PROPERTY:t,INTERFACE_LINK_LIBRARIES> (Torch's config) leaves "t,INTERFACE_...".
      string(REGEX REPLACE ",INTERFACE_LINK_LIBRARIES$" "" item "${item}")
      if(item STREQUAL "" OR item IN_LIST seen)
        continue()
      endif()
      list(APPEND seen ${item})
      string(MAKE_C_IDENTIFIER "${item}" id)
      set(chain_${id} "${chain_${current_id}} -> ${item}")
      list(APPEND closure "${chain_${id}}")
      if(TARGET ${item})
        list(APPEND queue ${item})
      endif()
    endforeach()
  endwhile()
  set(${out_var} "${closure}" PARENT_SCOPE)
endfunction()

# One file per library, one chain per line, read by check_forbidden_links.cmake.
function(ncslam_add_link_check test_name target)
  ncslam_link_closure(${target} closure)
  list(JOIN closure "\n" content)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/link_closure_${target}.txt)
  file(WRITE ${file} "${content}\n")
  add_test(NAME ${test_name}
           COMMAND ${CMAKE_COMMAND} -DTARGET=${target} -DCLOSURE=${file}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_forbidden_links.cmake)
  set_tests_properties(${test_name} PROPERTIES LABELS install ${ARGN})
endfunction()

foreach(library core factors backends)
  ncslam_add_link_check(install.${library}LinksNoOpenCvTorchOrEmbree ncslam_${library})
endforeach()
# The check itself finds what it looks for: the frontends do link OpenCV and Torch, and the
# check must fail on them, saying so.
if(TARGET ncslam_frontends)
  ncslam_add_link_check(install.LinkCheckFindsOpenCvInFrontends ncslam_frontends
                        PASS_REGULAR_EXPRESSION
                        "ncslam_frontends links OpenCV, Torch or Embree:.*opencv_core.*torch")
endif()
