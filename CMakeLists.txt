cmake_minimum_required(VERSION 3.22)
project(reflexplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REFLEXPLAN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(REFLEXPLAN_BUILD_BENCH "Build the Google Benchmark suites" ON)

add_compile_options(-Wall -Wextra -Wpedantic)

# The CLI lands at the top of the build tree: build/reflexplan.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(Threads REQUIRED)

add_subdirectory(otg)
foreach(module maps collision planner reflex)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(scenarios)

if(REFLEXPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(REFLEXPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
