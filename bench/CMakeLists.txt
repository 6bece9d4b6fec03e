# One folder per module; each adds its own Google Benchmark executables (run them from a Release build).
find_package(benchmark REQUIRED)
# Shared benchmark helpers (support/latency.hpp) are included as "support/...".
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
foreach(module otg maps collision planner reflex)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
