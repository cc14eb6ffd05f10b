# apps/: the executables. adea_cli holds what every command line shares (options, config files,
# JSON), so that adea and adea-robot parse and report alike.
adea_add_library(adea_cli
  cli/config_loader.cpp
  cli/genome_arg.cpp
  cli/json.cpp
  cli/options.cpp)
target_link_libraries(adea_cli PUBLIC adea_proto adea_sim)

adea_add_executable(adea
  adea/main.cpp
  adea/cmd_evaluate.cpp
  adea/cmd_evolve.cpp
  adea/cmd_swarm.cpp)
target_link_libraries(adea PRIVATE adea_cli adea_actors adea_sim)
