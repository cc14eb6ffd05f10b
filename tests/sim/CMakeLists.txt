adea_add_test(test_sim LABELS sim unit LIBS adea_sim SOURCES
  batch_evaluation_test.cpp
  controller_test.cpp
  evaluation_test.cpp
  fitness_test.cpp
  genetic_algorithm_test.cpp
  ir_medium_test.cpp
  kinematics_test.cpp
  model_test.cpp
  rng_test.cpp
  sensor_geometry_test.cpp
  sensor_table_test.cpp
  world_digest_test.cpp
  world_physics_test.cpp
  world_sense_reference_test.cpp)

# Results are the same bytes on any x86-64 or ARM only if the model's float operations are not
# fused into multiply-adds, which GCC does in places in spite of -ffp-contract=off (see
# sim/CMakeLists.txt). This fails if any fused multiply-add is found in the compiled model: x86's
# vfmadd/vfmsub/vfnmadd..., AArch64's fmadd/fmsub/fnmadd/fnmsub and vector fmla/fmls (armel's
# soft float has none). The objdump is the target's (a cross build's is its cross objdump); the
# test fails if it cannot read the library.
add_test(NAME sim.NoFusedMultiplyAdd
         COMMAND sh -c "d=$(\"$1\" -d \"$2\") && ! printf '%s\\n' \"$d\" | grep -E '[[:space:]](vfn?m(add|sub)|(fn?m(add|sub)|fml[as])[[:space:]])'" sh
                 ${CMAKE_OBJDUMP} $<TARGET_FILE:adea_sim>)
set_tests_properties(sim.NoFusedMultiplyAdd PROPERTIES LABELS "sim;unit")
