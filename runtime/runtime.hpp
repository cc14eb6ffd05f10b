#pragma once
// The runtime: owns the clock, the threads, and every actor.
//
// Virtual clock: all actor fibers run on the thread that calls run_*() (one deterministic
// sequence); jobs run on `threads - 1` worker threads and on that thread whenever it would wait
// for one, so `threads` is the number of threads at work. Real clock: actor fibers run on
// `threads` threads, timers on an Asio thread, jobs on `threads` worker threads.
#include "runtime/actor.hpp"
#include "runtime/clock.hpp"
#include "runtime/fiber_host.hpp"
#include "runtime/stats.hpp"
#include "runtime/virtual_clock.hpp"
#include "runtime/worker_pool.hpp"

#include <atomic>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace adea::runtime {

enum class ClockKind { virtual_time, real_time };

struct RuntimeOptions {
  ClockKind clock = ClockKind::virtual_time;
  unsigned threads = 0;     // 0: std::thread::hardware_concurrency()
  Tracer* tracer = nullptr; // not owned; must outlive the runtime
};

enum class RunResult {
  quiescent,    // nothing left to do: no message, timer or job pending
  time_reached, // the clock reached the requested instant
  stopped,      // request_stop() was called
};

class Runtime {
public:
  explicit Runtime(RuntimeOptions options = {});
  ~Runtime(); // shutdown(StopMode::drop)
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;

  // A top-level actor: its parent is the runtime, where Directive::escalate is fatal.
  ActorRef spawn(std::string name, Factory factory, SpawnOptions options = {});
  template <class A, class... Args>
  ActorRef spawn(std::string name, SpawnOptions options = {}, Args... args) {
    return spawn(
        std::move(name), [args...] { return std::make_unique<A>(args...); }, options);
  }

  // Sends from outside any actor (a test, main()). Virtual clock: only from the run thread.
  void send(const ActorRef& to, MessagePtr body);
  template <ProtoMessage M> void send(const ActorRef& to, M message) {
    send(to, box(std::move(message)));
  }

  Time now() const { return clock_->now(); }
  bool is_virtual() const { return vclock_ != nullptr; }
  unsigned threads() const { return threads_; }

  // Runs until nothing is pending, the clock reaches `until`, or request_stop(). Rethrows a
  // failure escalated to the runtime. Virtual clock: the calling thread runs the actors.
  RunResult run_until(Time until);
  RunResult run_until_quiescent() { return run_until(Time::max()); }
  RunResult run_for(Duration d) { return run_until(now() + d); }
  void request_stop(); // any thread, any actor

  // Stops an actor and its children ("a group").
  void stop(const ActorRef& actor, StopMode mode = StopMode::drop);
  // Stops every actor, joins every thread. Idempotent.
  void shutdown(StopMode mode = StopMode::drop);

  RuntimeStats stats() const;
  ActorStats stats(const ActorRef& actor) const;

private:
  friend class ActorCell;
  friend class Context;

  ActorRef spawn_cell(std::string name, Factory factory, SpawnOptions options, ActorCell* parent);
  // Queues an envelope for `to` with the accounting and tracing every delivery needs. Returns
  // false for a dead letter.
  // Queues `e` (sent by e.from, null from outside) in `to`'s mailbox. False if it is closed.
  bool post(ActorCell* to, Envelope&& e);
  TraceEvent trace_event(const ActorCell& to, const Envelope& e) const;
  void message_done(std::int64_t n = 1) {
    if (n != 0) {
      busy_.fetch_sub(n, std::memory_order_acq_rel);
    }
  }
  void note_progress() {
    if (vclock_) {
      ++progress_;
    }
  }
  void dropped(ActorCell& cell, std::deque<Envelope>&& envelopes, std::string_view reason);
  void submit_job(const CellPtr& cell, Job job);
  Directive root_decides(const ChildFailure& failure);
  void trace_receive(const ActorCell& to, const Envelope& e) const;

  RunResult run_virtual(Time until);
  RunResult run_real(Time until);
  void settle(); // virtual: let actor fibers run until all are idle
  void check_fatal();

  const RuntimeOptions options_;
  const unsigned threads_;
  VirtualClock* vclock_ = nullptr; // set when the clock is virtual
  std::unique_ptr<Clock> clock_;
  std::unique_ptr<FiberHost> host_;
  std::unique_ptr<WorkerPool> jobs_;

  // Envelopes queued or being handled; with timers and jobs, what "quiescent" waits for.
  std::atomic<std::int64_t> busy_{0};
  std::atomic<std::int64_t> jobs_running_{0};
  std::atomic<std::uint64_t> activity_{0}; // real only: posts, for the quiescence check
  std::uint64_t progress_ = 0;             // virtual only: pushes and pops, to detect a deadlock

  std::atomic<bool> stop_requested_{false};
  std::mutex fatal_mutex_;
  std::exception_ptr fatal_;
  bool fatal_thrown_ = false;

  mutable std::mutex cells_mutex_;
  std::map<ActorId, CellPtr> cells_; // by id: spawn order, never by address
  ActorId next_id_ = 1;
  bool shut_down_ = false;

  struct Counters {
    std::atomic<std::uint64_t> sent{0}, handled{0}, failures{0}, restarts{0}, dropped_overflow{0},
        dropped_on_stop{0}, dead_letters{0}, late_replies{0};
  };
  mutable Counters counters_;
};

} // namespace adea::runtime
