# Each area owns its own test folder.
set(HQP_TEST_DATA_DIR ${CMAKE_SOURCE_DIR}/tests/data)
set(HQP_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared)
add_subdirectory(solver)
foreach(area geometry components)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
