# One folder per module; each adds its own GoogleTest executables and CTest entries.
find_package(GTest REQUIRED)
include(GoogleTest)
# Shared test helpers (support/seed.hpp) are included as "support/...".
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
foreach(module otg maps collision planner reflex scenarios)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
