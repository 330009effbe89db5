cmake_minimum_required(VERSION 3.22)
project(hqp_dds VERSION 0.1.0 LANGUAGES CXX)

# One set of flags for the whole build (mixing -march=native objects with
# others crashed SOTH on Eigen alignment, see shared/notes/style-anchors.md).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
option(HQP_NATIVE "Compile with -march=native (whole build)" ON)
if(HQP_NATIVE)
  add_compile_options(-march=native)
endif()
# Eigen puts temporaries (GEMM packing buffers) on the stack below this size and
# on the heap above: 1 MiB keeps solves of 200 variables allocation-free. One
# value for the whole build (it changes inline Eigen code).
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=1048576)
add_compile_options(-Wall -Wextra -Wno-maybe-uninitialized)  # GCC 12 false positives inside Eigen AVX-512 code

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)

option(HQP_BUILD_TESTS "Build the test suite" ON)
if(HQP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
find_package(benchmark QUIET)

# Libraries without DDS.
add_subdirectory(solver)
if(EXISTS ${CMAKE_SOURCE_DIR}/geometry/CMakeLists.txt)
  add_subdirectory(geometry)
endif()

# DDS: messages and processes.
option(HQP_BUILD_DDS "Build the Fast DDS messages and components" ON)
if(HQP_BUILD_DDS AND EXISTS ${CMAKE_SOURCE_DIR}/idl/CMakeLists.txt)
  add_subdirectory(idl)
endif()
if(HQP_BUILD_DDS AND EXISTS ${CMAKE_SOURCE_DIR}/components/CMakeLists.txt)
  add_subdirectory(components)
endif()

if(HQP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
