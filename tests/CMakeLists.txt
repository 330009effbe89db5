# Each area owns its own test folder.
set(HQP_TEST_DATA_DIR ${CMAKE_SOURCE_DIR}/tests/data)
set(HQP_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared)
add_subdirectory(solver)
foreach(area geometry components)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
# The paper's humanoid experiment (components/paper; needs the components build).
if(TARGET hqp-paper)
  add_subdirectory(paper)
endif()
# Multi-process integration tests of the whole graph (tests/integration): need the solver process.
if(TARGET hqp_solver_node AND TARGET hqp_run_check)
  add_subdirectory(integration)
endif()
