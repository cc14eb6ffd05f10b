# End-to-end: the adea binary as a user runs it.
adea_add_test(test_cli LABEL apps LIBS adea_proto SOURCES cli_test.cpp)
add_dependencies(test_cli adea adea-robot)
# adea experiment / export: the plan library directly, the runner through the binary.
adea_add_test(test_experiment LABEL apps LIBS adea_experiment SQLite::SQLite3
              SOURCES experiment_test.cpp)
add_dependencies(test_experiment adea)

# The TCP world server against bad peers (a raw socket client), in process.
adea_add_test(test_world_server LABEL apps LIBS adea_actors SOURCES world_server_test.cpp)
# adea world + 4 adea-robot processes on loopback.
adea_add_test(test_robot_processes LABEL apps LIBS adea_proto SQLite::SQLite3
  SOURCES robot_processes_test.cpp)
add_dependencies(test_robot_processes adea adea-robot)
