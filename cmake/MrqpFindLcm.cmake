# The LCM C/C++ library as the imported target mrqp::liblcm (headers and -llcm). Debian's
# LCM 1.3.1 ships no CMake package, so the mrqp build and the installed mrqp package
# (mrqpConfig.cmake, for mrqp::lcmtypes and mrqp::lcm) both find it with this file.
# Sets MRQP_LCM_FOUND; REQUIRED fails the configure naming the package to install.
function(mrqp_find_lcm)
  cmake_parse_arguments(ARG "REQUIRED" "" "" ${ARGN})
  set(MRQP_LCM_FOUND FALSE PARENT_SCOPE)
  find_library(MRQP_LCM_LIBRARY lcm)
  find_path(MRQP_LCM_INCLUDE_DIR lcm/lcm-cpp.hpp)
  if(NOT MRQP_LCM_LIBRARY OR NOT MRQP_LCM_INCLUDE_DIR)
    if(ARG_REQUIRED)
      message(FATAL_ERROR "mrqp: the LCM library is missing (liblcm.so and lcm/lcm-cpp.hpp; "
                          "Debian: apt-get install liblcm-dev)")
    endif()
    return()
  endif()
  if(NOT TARGET mrqp::liblcm)
    # GLOBAL: targets in every folder of the build link it through mrqp_lcmtypes.
    add_library(mrqp::liblcm UNKNOWN IMPORTED GLOBAL)
    set_target_properties(mrqp::liblcm PROPERTIES
      IMPORTED_LOCATION "${MRQP_LCM_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${MRQP_LCM_INCLUDE_DIR}")
  endif()
  set(MRQP_LCM_FOUND TRUE PARENT_SCOPE)
endfunction()
