# DDS components. hqp_dds_common and the tools need only idl/; the control processes need the
# solver and geometry libraries and are added once their folders exist.
set(HQP_DDS_PROFILES_FILE ${CMAKE_CURRENT_SOURCE_DIR}/config/dds_profiles.xml)

add_subdirectory(cli)
add_subdirectory(common)
add_subdirectory(tools)

foreach(component robot_state collision hqp_solver run_check paper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
