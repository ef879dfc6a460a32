# QP solver plugins. Each subfolder builds one plugin with mrqp_add_plugin().
foreach(dir dense_active_set sparse)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
