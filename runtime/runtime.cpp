#include "runtime/runtime.hpp"

#include "runtime/actor_cell.hpp"
#include "runtime/real_clock.hpp"

#include <boost/fiber/operations.hpp>

#include <algorithm>
#include <stdexcept>

namespace adea::runtime {

namespace {

unsigned resolve_threads(unsigned requested) {
  if (requested != 0) {
    return requested;
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string_view kind_name(EnvelopeKind kind) {
  switch (kind) {
  case EnvelopeKind::timer:
    return "<timer>";
  case EnvelopeKind::job_failed:
    return "<job failed>";
  case EnvelopeKind::child_failed:
    return "<child failed>";
  case EnvelopeKind::stop:
    return "<stop>";
  default:
    return "<empty>";
  }
}

std::string_view type_of(const Envelope& e) {
  return e.body ? type_name(*e.body) : kind_name(e.kind);
}

// Queued envelopes that stand for a message someone sent or a result someone waits for.
bool counts_as_message(const Envelope& e) {
  return e.kind != EnvelopeKind::stop && e.kind != EnvelopeKind::timer;
}

} // namespace

std::string describe(const std::exception_ptr& error) {
  try {
    if (error) {
      std::rethrow_exception(error);
    }
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "non-standard exception";
  }
  return "no error";
}

Runtime::Runtime(RuntimeOptions options)
    : options_(options), threads_(resolve_threads(options.threads)) {
  if (options.clock == ClockKind::virtual_time) {
    auto clock = std::make_unique<VirtualClock>();
    vclock_ = clock.get();
    clock_ = std::move(clock);
    host_ = std::make_unique<LocalFiberHost>();
  } else {
    clock_ = std::make_unique<RealClock>();
    host_ = std::make_unique<FiberThreads>(threads_);
  }
  // Virtual clock: the event loop's thread is one of the `threads`. It runs a queued job whenever
  // it would otherwise wait for one, so with 1 thread everything runs on it.
  jobs_ = std::make_unique<WorkerPool>(vclock_ ? threads_ - 1 : threads_);
}

Runtime::~Runtime() {
  shutdown(StopMode::drop);
}

ActorRef Runtime::spawn(std::string name, Factory factory, SpawnOptions options) {
  return spawn_cell(std::move(name), std::move(factory), options, nullptr);
}

ActorRef Runtime::spawn_cell(std::string name, Factory factory, SpawnOptions options,
                             ActorCell* parent) {
  CellPtr cell;
  {
    std::lock_guard lock(cells_mutex_);
    if (shut_down_) {
      throw std::logic_error("spawn '" + name + "' after shutdown");
    }
    const ActorId id = next_id_++;
    cell = std::make_shared<ActorCell>(*this, id, std::move(name), parent, std::move(factory),
                                       options);
    cells_.emplace(id, cell);
  }
  if (parent != nullptr) {
    parent->add_child(cell);
  }
  // Until its started() has run, a new actor counts as busy: the virtual loop must let it start
  // before it advances the clock.
  busy_.fetch_add(1, std::memory_order_acq_rel);
  host_->launch([cell] { cell->run(); });
  return ActorRef(cell);
}

void Runtime::send(const ActorRef& to, MessagePtr body) {
  if (vclock_ && !static_cast<LocalFiberHost&>(*host_).on_owner_thread()) {
    throw std::logic_error("virtual clock: send from outside only on the thread that runs it");
  }
  post(to.cell().get(), Envelope{EnvelopeKind::user, 0, nullptr, std::move(body), {}, {}});
}

TraceEvent Runtime::trace_event(const ActorCell& to, const Envelope& e) const {
  return TraceEvent{now(),     e.from ? e.from->id() : 0,
                    to.id(),   e.from ? std::string_view(e.from->name()) : "outside",
                    to.name(), type_of(e)};
}

bool Runtime::post(ActorCell* to, Envelope&& e) {
  if (!to) {
    throw std::invalid_argument("send to an empty ActorRef");
  }
  const bool system = is_system(e.kind);
  if (!system) {
    if (e.from != nullptr) {
      e.from->count_sent();
    } else {
      counters_.sent.fetch_add(1, std::memory_order_relaxed);
    }
    if (options_.tracer != nullptr) {
      options_.tracer->on_send(trace_event(*to, e));
    }
  }
  busy_.fetch_add(1, std::memory_order_acq_rel);
  if (!vclock_) {
    activity_.fetch_add(1, std::memory_order_acq_rel);
  }
  Envelope evicted;
  const Mailbox::Push pushed = to->mailbox().push(std::move(e), &evicted);
  note_progress();
  if (pushed == Mailbox::Push::closed) {
    message_done();
    counters_.dead_letters.fetch_add(1, std::memory_order_relaxed);
    if (e.failure) {
      e.failure->decide(Directive::stop);
    }
    if (options_.tracer != nullptr) {
      options_.tracer->on_dropped(trace_event(*to, e), "dead letter");
    }
    return false;
  }
  if (pushed == Mailbox::Push::accepted_dropped_oldest) {
    message_done();
    counters_.dropped_overflow.fetch_add(1, std::memory_order_relaxed);
    to->count_dropped_overflow();
    if (options_.tracer != nullptr) {
      options_.tracer->on_dropped(trace_event(*to, evicted), "overflow: oldest dropped");
    }
  }
  return true;
}

void Runtime::dropped(ActorCell& cell, std::deque<Envelope>&& envelopes, std::string_view reason) {
  if (envelopes.empty()) {
    return;
  }
  std::uint64_t messages = 0;
  for (Envelope& e : envelopes) {
    if (e.failure) {
      e.failure->decide(Directive::stop); // the child must not wait forever
    }
    if (!counts_as_message(e)) {
      continue;
    }
    ++messages;
    if (options_.tracer != nullptr) {
      options_.tracer->on_dropped(trace_event(cell, e), reason);
    }
  }
  busy_.fetch_sub(static_cast<std::int64_t>(envelopes.size()), std::memory_order_acq_rel);
  counters_.dropped_on_stop.fetch_add(messages, std::memory_order_relaxed);
  cell.count_dropped_on_stop(messages);
}

void Runtime::trace_receive(const ActorCell& to, const Envelope& e) const {
  if (options_.tracer != nullptr) {
    options_.tracer->on_receive(trace_event(to, e));
  }
}

namespace {

// What a running job promises: the virtual clock hears of every raise; compute() checks the
// final cost against the largest.
class Promises final : public JobProgress {
public:
  Promises(VirtualClock* clock, const VirtualClock::JobTicket& ticket, Duration min_cost)
      : clock_(clock), ticket_(ticket), largest_(min_cost) {}
  void at_least(Duration cost) override {
    if (cost > largest_) {
      largest_ = cost;
      if (clock_ != nullptr) {
        clock_->promise_job(ticket_, cost);
      }
    }
  }
  Duration largest() const { return largest_; }

private:
  VirtualClock* clock_;
  VirtualClock::JobTicket ticket_;
  Duration largest_;
};

// Runs a job's work; the envelope to deliver, and the cost to charge.
std::pair<std::shared_ptr<Envelope>, Duration> compute(Job& job, Promises& promises) {
  auto e = std::make_shared<Envelope>();
  try {
    JobOutput out = job.work(promises);
    if (!out.result) {
      throw std::logic_error("job returned no result message");
    }
    if (out.cost < promises.largest()) {
      throw std::logic_error("job cost " + std::to_string(out.cost.count()) +
                             " ns is below what it promised (min_cost or a later promise), " +
                             std::to_string(promises.largest().count()) + " ns");
    }
    e->kind = EnvelopeKind::job_result;
    e->body = std::move(out.result);
    return {e, out.cost};
  } catch (...) {
    e->kind = EnvelopeKind::job_failed;
    e->error = std::current_exception();
  }
  return {e, promises.largest()};
}

} // namespace

void Runtime::submit_job(const CellPtr& cell, Job job) {
  if (!job.work) {
    throw std::invalid_argument("submit(): a job needs work");
  }
  jobs_running_.fetch_add(1);
  // The result goes to the submitting actor as if it had sent it to itself.
  const auto deliver = [this, weak = std::weak_ptr<ActorCell>(cell)](std::shared_ptr<Envelope> e) {
    if (auto target = weak.lock()) {
      e->from = target.get();
      post(target.get(), std::move(*e));
    }
  };
  if (vclock_) {
    const VirtualClock::JobTicket ticket = vclock_->begin_job(job.min_cost);
    jobs_->post([this, deliver, ticket, job = std::move(job)]() mutable -> WorkerPool::Finish {
      Promises promises(vclock_, ticket, ticket.min_cost);
      auto [e, cost] = compute(job, promises);
      // Delivered by the event loop at submit + cost, in (time, seq) order: which host thread
      // finished first does not matter. Announced once this thread is free again, so that the
      // loop, woken by it, leaves the next job to this thread instead of running it itself.
      return [this, deliver, ticket, e = std::move(e), cost = cost] {
        vclock_->finish_job(ticket, cost, [deliver, e] { deliver(e); });
        jobs_running_.fetch_sub(1);
      };
    });
  } else {
    jobs_->post([this, deliver, job = std::move(job)]() mutable -> WorkerPool::Finish {
      Promises promises(nullptr, {}, std::max(job.min_cost, Duration::zero()));
      deliver(compute(job, promises).first);
      jobs_running_.fetch_sub(1);
      return {};
    });
  }
}

Directive Runtime::root_decides(const ChildFailure& failure) {
  if (failure.policy != Directive::escalate) {
    return failure.policy;
  }
  {
    std::lock_guard lock(fatal_mutex_);
    if (!fatal_) {
      fatal_ = failure.error;
    }
  }
  request_stop();
  return Directive::stop;
}

void Runtime::request_stop() {
  stop_requested_ = true;
  if (vclock_) {
    vclock_->interrupt();
  }
}

void Runtime::check_fatal() {
  std::exception_ptr fatal;
  {
    std::lock_guard lock(fatal_mutex_);
    if (fatal_ && !fatal_thrown_) {
      fatal_thrown_ = true;
      fatal = fatal_;
    }
  }
  if (fatal) {
    stop_requested_ = false;
    std::rethrow_exception(fatal);
  }
}

RunResult Runtime::run_until(Time until) {
  return vclock_ ? run_virtual(until) : run_real(until);
}

void Runtime::settle() {
  std::uint64_t seen = progress_;
  int idle_rounds = 0;
  while (busy_.load(std::memory_order_acquire) > 0) {
    boost::this_fiber::yield();
    if (progress_ != seen) {
      seen = progress_;
      idle_rounds = 0;
    } else if (++idle_rounds > 3) {
      // No fiber could run although messages wait: senders blocked on each other's full mailbox.
      throw std::runtime_error("virtual clock: actors deadlocked (block_sender mailboxes full of "
                               "each other?)");
    }
  }
}

RunResult Runtime::run_virtual(Time until) {
  if (!static_cast<LocalFiberHost&>(*host_).on_owner_thread()) {
    throw std::logic_error("virtual clock: run on the thread that created the runtime");
  }
  // While the clock waits for a job, this thread runs a queued one.
  const std::function<bool()> help = [this] { return jobs_->run_one(); };
  for (;;) {
    settle();
    check_fatal();
    if (stop_requested_.exchange(false)) {
      return RunResult::stopped;
    }
    switch (vclock_->step(until, help)) {
    case VirtualClock::Step::fired:
    case VirtualClock::Step::interrupted:
      continue;
    case VirtualClock::Step::quiescent:
      return RunResult::quiescent;
    case VirtualClock::Step::reached_limit:
      return RunResult::time_reached;
    }
  }
}

RunResult Runtime::run_real(Time until) {
  for (;;) {
    check_fatal();
    if (stop_requested_.exchange(false)) {
      return RunResult::stopped;
    }
    const Time t = now();
    if (t >= until) {
      return RunResult::time_reached;
    }
    // Every hand-over (timer -> message, message -> timer, job -> message) increments the next
    // counter before it decrements the last, and posts bump activity_: an unchanged activity_
    // around all-zero counters means nothing was in flight.
    const auto before = activity_.load(std::memory_order_acquire);
    if (busy_.load() == 0 && jobs_running_.load() == 0 && clock_->pending_timers() == 0 &&
        activity_.load(std::memory_order_acquire) == before) {
      return RunResult::quiescent;
    }
    std::this_thread::sleep_for(std::min<Duration>(std::chrono::milliseconds(1), until - t));
  }
}

void Runtime::stop(const ActorRef& actor, StopMode mode) {
  if (actor) {
    actor.cell()->stop(mode);
  }
}

void Runtime::shutdown(StopMode mode) {
  std::vector<CellPtr> cells;
  {
    std::lock_guard lock(cells_mutex_);
    if (shut_down_) {
      return;
    }
    shut_down_ = true;
    for (auto& [id, cell] : cells_) {
      cells.push_back(cell);
    }
  }
  if (mode == StopMode::drain) {
    for (auto& cell : cells) {
      cell->stop(StopMode::drain);
    }
    if (vclock_) {
      try {
        settle();
      } catch (const std::runtime_error&) {
        // deadlocked actors: the drop below still ends them
      }
    } else {
      while (busy_.load() > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
  }
  for (auto& cell : cells) {
    cell->stop(StopMode::drop);
  }
  host_->join_all();
  jobs_.reset(); // waits for the jobs still computing; their results become dead letters
  clock_->shutdown();
  std::lock_guard lock(cells_mutex_);
  for (auto& [id, cell] : cells_) { // keep their counts past the cells
    counters_.sent += cell->sent();
    counters_.handled += cell->stats().handled;
  }
  cells_.clear();
}

RuntimeStats Runtime::stats() const {
  std::uint64_t sent = counters_.sent.load();
  std::uint64_t handled = counters_.handled.load();
  {
    std::lock_guard lock(cells_mutex_);
    for (auto& [id, cell] : cells_) {
      sent += cell->sent();
      handled += cell->stats().handled;
    }
  }
  return RuntimeStats{sent,
                      handled,
                      counters_.failures.load(),
                      counters_.restarts.load(),
                      counters_.dropped_overflow.load(),
                      counters_.dropped_on_stop.load(),
                      counters_.dead_letters.load(),
                      counters_.late_replies.load()};
}

ActorStats Runtime::stats(const ActorRef& actor) const {
  return actor.cell()->stats();
}

} // namespace adea::runtime
