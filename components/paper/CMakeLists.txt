# paper: the ICRA 2010 humanoid experiment offline (docs/paper-reproduction.md).
#   hqp_paper  library: scenario file, closed loop (hqp_controller core + geometry dampers), recorder
#   hqp-paper  the runner (build/bin/hqp-paper)
# Needs only the solver, geometry and hqp_controller libraries (no DDS).
if(TARGET hqp_controller)
  add_library(hqp_paper STATIC paper_runner.cpp)
  target_include_directories(hqp_paper PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(hqp_paper PUBLIC hqp_controller hqp_solver hqp_geometry PRIVATE hqp_cli nlohmann_json::nlohmann_json)

  add_executable(hqp-paper main.cpp)
  target_link_libraries(hqp-paper PRIVATE hqp_paper hqp_cli hqp_hlsp_io)
endif()
