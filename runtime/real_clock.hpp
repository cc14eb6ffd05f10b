#pragma once
// Wall-clock time: timers on a Boost.Asio io_context served by one timer thread.
#include "runtime/clock.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <thread>

namespace adea::runtime {

class RealClock final : public Clock {
public:
  RealClock();
  ~RealClock() override;
  RealClock(const RealClock&) = delete;
  RealClock& operator=(const RealClock&) = delete;

  Time now() const override;
  TimerHandle schedule(Time at, std::function<void()> fire) override;
  void cancel(TimerHandle handle) override;
  std::size_t pending_timers() const override { return pending_.load(); }
  // Cancels every timer and joins the timer thread; later timers never fire. Idempotent.
  void shutdown() override;

private:
  const std::chrono::steady_clock::time_point start_;
  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  // Touched only on the timer thread: every timer operation is posted there.
  std::map<TimerHandle, std::unique_ptr<boost::asio::steady_timer>> timers_;
  std::atomic<TimerHandle> next_handle_{1};
  std::atomic<std::size_t> pending_{0};
  std::thread thread_;
  bool shut_down_ = false;
};

} // namespace adea::runtime
