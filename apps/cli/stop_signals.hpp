#pragma once
// SIGINT and SIGTERM as an ordinary request: blocked in every thread (construct this before any
// thread exists, so that all inherit the mask) and taken by a watcher thread with sigtimedwait,
// which calls `on_stop` instead of doing work inside a signal handler.
#include <signal.h>

#include <atomic>
#include <ctime>
#include <functional>
#include <thread>

namespace adea::cli {

class StopSignals {
public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Starts the watcher: the first SIGINT or SIGTERM calls on_stop() on its thread, once.
  void watch(std::function<void()> on_stop) {
    thread_ = std::thread([this, on_stop = std::move(on_stop)] {
      const timespec poll{0, 100'000'000};
      while (!done_) {
        const int sig = sigtimedwait(&set_, nullptr, &poll);
        if (sig == SIGINT || sig == SIGTERM) {
          signalled_ = sig;
          on_stop();
          return;
        }
      }
    });
  }
  ~StopSignals() {
    done_ = true;
    if (thread_.joinable()) {
      thread_.join();
    }
  }
  // The signal that stopped the program, 0 if none.
  int signalled() const { return signalled_; }

private:
  sigset_t set_;
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<int> signalled_{0};
};

} // namespace adea::cli
