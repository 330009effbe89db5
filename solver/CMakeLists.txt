# solver/: the HLSP solvers (no DDS). Sources are globbed per folder so that
# each concern lives in its own files:
#   src/            problem, result, HCOD solver and its parts
#   src/baselines/  SVD recursion, COD recursion, cascade from scratch
#   src/io/         HLSP JSON files (shared/spec/hlsp-format.md)
file(GLOB HQP_SOLVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/hcod/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/baselines/*.cpp)
add_library(hqp_solver ${HQP_SOLVER_SOURCES})
target_include_directories(hqp_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hqp_solver PUBLIC Eigen3::Eigen)
set_target_properties(hqp_solver PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB HQP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp)
add_library(hqp_hlsp_io ${HQP_IO_SOURCES})
target_link_libraries(hqp_hlsp_io PUBLIC hqp_solver PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(hqp_hlsp_io PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/hqp_solve.cpp)
  add_executable(hqp-solve tools/hqp_solve.cpp)
  target_link_libraries(hqp-solve PRIVATE hqp_hlsp_io)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/hqp_bench.cpp)
  file(GLOB HQP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(hqp-bench ${HQP_BENCH_SOURCES})
  target_link_libraries(hqp-bench PRIVATE hqp_hlsp_io)
endif()
