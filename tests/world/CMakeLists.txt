# world/: the TCP world server against bad peers (a raw socket client), in process.
adea_add_test(test_world LABELS world unit LIBS adea_world SOURCES world_server_test.cpp)
# Whole in-process swarms: genes travel, injections, the same database at any thread count.
adea_add_test(test_swarm LABELS world scenario LIBS adea_world adea_results SOURCES swarm_test.cpp)
# The world record (poses, contact episodes, each body's truth) over hand-built worlds.
adea_add_test(test_world_record LABELS world unit LIBS adea_world SOURCES world_record_test.cpp)
# The reality side alone under fixed controllers (adea bench's world128): robot-ticks, the record,
# the same poses at any thread count.
adea_add_test(test_world_run LABELS world unit LIBS adea_world SOURCES world_run_test.cpp)
