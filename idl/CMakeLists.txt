# Messages: IDL compiled by fastddsgen at build time into the library hqp_idl.
# Generated code lives in ${HQP_IDL_GEN_DIR} (never in the source tree, never committed).
# Type names follow ROS 2 (-typeros2): module a::msg, struct B -> wire type "a::msg::dds_::B_".
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(HQP_IDL_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)

# package -> IDL names (one fastddsgen run per package: its outputs share one folder)
set(HQP_IDL_PACKAGES builtin_interfaces std_msgs geometry_msgs sensor_msgs hqp_msgs)
set(HQP_IDL_builtin_interfaces Time)
set(HQP_IDL_std_msgs Header)
set(HQP_IDL_geometry_msgs Vector3 Point Quaternion Pose Twist)
set(HQP_IDL_sensor_msgs JointState)
set(HQP_IDL_hqp_msgs RobotState ConstraintBlock JointVelocityCommand SolverDiagnostics TaskTarget)

file(GLOB_RECURSE HQP_IDL_ALL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)

set(HQP_IDL_SOURCES)
foreach(pkg IN LISTS HQP_IDL_PACKAGES)
  set(out_dir ${HQP_IDL_GEN_DIR}/${pkg}/msg)
  set(idl_files)
  set(outputs)
  foreach(name IN LISTS HQP_IDL_${pkg})
    list(APPEND idl_files ${CMAKE_CURRENT_SOURCE_DIR}/${pkg}/msg/${name}.idl)
    list(APPEND outputs ${out_dir}/${name}.h ${out_dir}/${name}.cxx
                        ${out_dir}/${name}PubSubTypes.h ${out_dir}/${name}PubSubTypes.cxx)
    list(APPEND HQP_IDL_SOURCES ${out_dir}/${name}.cxx ${out_dir}/${name}PubSubTypes.cxx)
  endforeach()
  # No -typeobject: Cyclone DDS 0.10 rejects Fast DDS type information (shared/notes).
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -d ${out_dir}
            -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_files} > ${out_dir}/fastddsgen.log
    DEPENDS ${HQP_IDL_ALL}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "fastddsgen ${pkg}"
    VERBATIM)
endforeach()

add_library(hqp_idl STATIC ${HQP_IDL_SOURCES})
target_include_directories(hqp_idl PUBLIC $<BUILD_INTERFACE:${HQP_IDL_GEN_DIR}>)
target_link_libraries(hqp_idl PUBLIC fastrtps fastcdr)
set_target_properties(hqp_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code is not ours to fix.
target_compile_options(hqp_idl PRIVATE -Wno-unused-parameter -Wno-unused-variable)
