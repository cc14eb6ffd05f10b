#The workloads `adea bench` and the Google Benchmark executables measure : fixed lists of
#evaluations, so that every path's figure is of the same work.
adea_add_library(adea_throughput workloads.cpp)
    target_link_libraries(adea_throughput PUBLIC adea_robot adea_sim)
