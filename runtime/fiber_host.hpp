#pragma once
// Where actor fibers live. Virtual clock: all on the event-loop thread (LocalFiberHost), so that
// handling is one deterministic sequence. Real clock: spread over a pool of threads
// (FiberThreads), each running its fibers with Boost.Fiber's round-robin scheduler.
#include "runtime/fiber_mutex.hpp"
#include <boost/fiber/fiber.hpp>

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <thread>
#include <vector>

namespace adea::runtime {

class FiberHost {
public:
  virtual ~FiberHost() = default;
  virtual void launch(std::function<void()> body) = 0;
  // Waits for every launched fiber to end (their mailboxes must be closed first).
  virtual void join_all() = 0;
};

class LocalFiberHost final : public FiberHost {
public:
  LocalFiberHost() : owner_(std::this_thread::get_id()) {}
  void launch(std::function<void()> body) override;
  void join_all() override;
  bool on_owner_thread() const { return std::this_thread::get_id() == owner_; }

private:
  const std::thread::id owner_;
  std::vector<boost::fibers::fiber> fibers_;
};

class FiberThreads final : public FiberHost {
public:
  explicit FiberThreads(unsigned threads);
  ~FiberThreads() override;
  void launch(std::function<void()> body) override;
  void join_all() override;

private:
  struct Lane {
    FiberMutex mutex;
    FiberCondition ready;
    std::deque<std::function<void()>> queue;
    bool closing = false;
    // Set by join_all() once it no longer touches `mutex`: waking a fiber through a fiber mutex
    // reaches into the waiter's scheduler, so the lane's thread (and its scheduler) must outlive
    // the waker's unlock() (a TSan report of pthread_cond_destroy against the unlock's broadcast).
    std::atomic<bool> released{false};
    std::thread thread;
  };
  static void serve(Lane& lane);

  std::vector<std::unique_ptr<Lane>> lanes_;
  std::atomic<unsigned> next_lane_{0};
  bool joined_ = false;
};

} // namespace adea::runtime
