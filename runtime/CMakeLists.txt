# The actor runtime: actors on Boost.Fiber, virtual and real clocks, virtual-cost jobs,
# supervision, bounded mailboxes, tracing. Knows nothing of robots (no adea protos).
adea_add_library(adea_runtime
  actor.cpp
  actor_cell.cpp
  fiber_host.cpp
  mailbox.cpp
  real_clock.cpp
  runtime.cpp
  virtual_clock.cpp
  worker_pool.cpp)
target_link_libraries(adea_runtime PUBLIC Boost::fiber Boost::context protobuf::libprotobuf
                                          Threads::Threads)
if(ADEA_SANITIZE STREQUAL "thread")
  # Boost.Asio's own headers (its fenced_block) use std::atomic_thread_fence, which GCC warns
  # TSan does not model. Third-party code on the timer thread only; our code keeps -Werror=tsan.
  set_source_files_properties(real_clock.cpp PROPERTIES COMPILE_OPTIONS -Wno-tsan)
endif()
