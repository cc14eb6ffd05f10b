# sim/: pure computation. No actors, no I/O, no clocks: a function of its inputs and its seed.
adea_add_library(adea_sim
  batch_evaluation.cpp
  body_grid.cpp
  controller.cpp
  effective_config.cpp
  evaluation.cpp
  kinematics.cpp
  model.cpp
  sensor_geometry.cpp
  genetic_algorithm.cpp
  ir_medium.cpp
  sensor_table.cpp
  workloads.cpp
  world_physics.cpp
  world_sensing.cpp)
target_link_libraries(adea_sim PUBLIC adea_proto)
# The batched evaluator and the world's sensing are written in GCC vector types
# (sim/simd_lanes.hpp). Where a batch's width has no square-root instruction its square roots are
# lane loops, which vectorise only without errno (nothing reads it; the square roots are the
# same). Their vector types never leave the file, so GCC's note that passing them changes the ABI on a host without AVX (-Wpsabi) does not apply.
set_source_files_properties(batch_evaluation.cpp world_sensing.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-Wno-psabi")
# GCC 12's straight-line (SLP) vectoriser turns the complex-multiply shape of a 2-D rotation
# (sim/vec2.hpp's rotate, used throughout) into vfmaddsub in spite of -ffp-contract=off, so the
# model's rounding would depend on the instruction set (found first in sense_distances). Without
# SLP no multiply-add is fused and a run is the same bytes on any x86-64; the ctest
# sim.NoFusedMultiplyAdd checks the library. The whole library, not the files where it was seen:
# any file that rotates is exposed.
target_compile_options(adea_sim PRIVATE -fno-tree-slp-vectorize)
# The loop vectoriser does the same to a loop of rotations (the world's sensing places a body's
# eight sensors in one), so the world's physics, whose loops are short, is built without it
# (Clang's name for the same switch is -fno-vectorize).
set_source_files_properties(world_physics.cpp PROPERTIES COMPILE_OPTIONS
                            "$<IF:$<CXX_COMPILER_ID:GNU>,-fno-tree-loop-vectorize,-fno-vectorize>")
