# hqp_solver: the whole-body controller process.
#   core/  hqp_controller, DDS-free: stack file, task rows, problem assembly, block timing rules
#   src/   the thin Fast DDS process on top (executable build/bin/hqp_solver)
# The executable's target is hqp_solver_node because `hqp_solver` is the solver library's.
file(GLOB HQP_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/src/*.cpp)
add_library(hqp_controller STATIC ${HQP_CONTROLLER_SOURCES})
target_include_directories(hqp_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/core/src)
target_link_libraries(hqp_controller PUBLIC hqp_solver hqp_geometry hqp_cli PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(hqp_controller PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB HQP_SOLVER_NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HQP_SOLVER_NODE_SOURCES)
  add_executable(hqp_solver_node ${HQP_SOLVER_NODE_SOURCES})
  set_target_properties(hqp_solver_node PROPERTIES OUTPUT_NAME hqp_solver)
  target_link_libraries(hqp_solver_node PRIVATE hqp_controller hqp_dds_common)
  target_compile_definitions(hqp_solver_node PRIVATE
    HQP_DEFAULT_STACK_FILE="${CMAKE_CURRENT_SOURCE_DIR}/../config/talos_stack.json")
endif()
