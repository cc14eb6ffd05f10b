# tests/ mirrors the source folders: tests/sim tests sim/, tests/runtime tests runtime/, ...
# adea_add_test(NAME LABEL <label> LIBS <libs...> SOURCES <files...>): one GoogleTest executable,
# each test case a ctest test carrying the label (the TSan preset runs label "runtime").
function(adea_add_test name)
  cmake_parse_arguments(T "" "LABEL" "LIBS;SOURCES" ${ARGN})
  adea_add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ADEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ADEA_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir sim runtime hal actors apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
