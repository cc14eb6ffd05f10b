# End-to-end: the adea binary as a user runs it.
adea_add_test(test_cli LABEL apps LIBS adea_proto SOURCES cli_test.cpp)
add_dependencies(test_cli adea)
