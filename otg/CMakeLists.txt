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
# The solver's sqrt calls need no errno: without it they compile to the instruction alone (no
# library call on the path of every family evaluation); and it reads no floating-point exception
# flags, so comparisons and selects may be scheduled freely. Neither permits reassociation or
# contraction: the results are the same bits.
target_compile_options(reflexplan_otg PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno -fno-trapping-math>)
# The solver is scalar arithmetic on short dependency chains; GCC's -O3 SLP vectorizer packs pairs
# of them into SSE registers and unpacks them again, which costs more than it saves: without it,
# calculate takes 1-3 % less time per call and 5-8 % less per problem at 1, 3 and 7 DOF (otg_bench,
# session 16; turning off the loop vectorizer as well made 1 DOF slower), with the same bits (it
# never reassociates).
target_compile_options(reflexplan_otg PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)
