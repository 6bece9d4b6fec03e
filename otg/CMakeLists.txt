add_library(reflexplan_otg
  src/input.cpp
  src/profile.cpp
  src/trajectory.cpp
  src/dof_solver.cpp
  src/calculator.cpp
  src/generator.cpp
)
add_library(reflexplan::otg ALIAS reflexplan_otg)
target_include_directories(reflexplan_otg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(reflexplan_otg PUBLIC cxx_std_20)
