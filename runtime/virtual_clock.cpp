#include "runtime/virtual_clock.hpp"

#include <algorithm>

namespace adea::runtime {

TimerHandle VirtualClock::schedule(Time at, std::function<void()> fire) {
  std::lock_guard lock(mutex_);
  const Key key{std::max(at, now()), next_seq_++};
  events_.emplace(key, std::move(fire));
  timers_.emplace(key.seq, key);
  return key.seq;
}

void VirtualClock::cancel(TimerHandle handle) {
  std::lock_guard lock(mutex_);
  auto it = timers_.find(handle);
  if (it != timers_.end()) {
    events_.erase(it->second);
    timers_.erase(it);
  }
}

std::size_t VirtualClock::pending_timers() const {
  std::lock_guard lock(mutex_);
  return timers_.size();
}

VirtualClock::JobTicket VirtualClock::begin_job(Duration min_cost) {
  std::lock_guard lock(mutex_);
  const JobTicket ticket{next_seq_++, now(), std::max(min_cost, Duration::zero())};
  const Time earliest = ticket.submitted + ticket.min_cost;
  running_jobs_.insert(Key{earliest, ticket.seq});
  job_earliest_.emplace(ticket.seq, earliest);
  return ticket;
}

void VirtualClock::promise_job(const JobTicket& ticket, Duration cost) {
  {
    std::lock_guard lock(mutex_);
    auto it = job_earliest_.find(ticket.seq);
    const Time earliest = ticket.submitted + cost;
    if (it == job_earliest_.end() || earliest <= it->second) {
      return;
    }
    const bool was_blocked = blocked(limit_);
    running_jobs_.erase(Key{it->second, ticket.seq});
    running_jobs_.insert(Key{earliest, ticket.seq});
    it->second = earliest;
    // Wake a waiting step() only if it can now go on. A job promises often; most promises change
    // nothing for anyone, and a wake-up costs the job a system call.
    if (!was_blocked || blocked(limit_)) {
      return;
    }
    ++changes_;
  }
  changed_.notify_all();
}

void VirtualClock::finish_job(const JobTicket& ticket, Duration cost, std::function<void()> fire) {
  {
    std::lock_guard lock(mutex_);
    const auto it = job_earliest_.find(ticket.seq);
    running_jobs_.erase(Key{it->second, ticket.seq});
    const Time at = std::max(ticket.submitted + cost, it->second);
    job_earliest_.erase(it);
    events_.emplace(Key{at, ticket.seq}, std::move(fire));
    ++changes_;
  }
  changed_.notify_all();
}

void VirtualClock::interrupt() {
  {
    std::lock_guard lock(mutex_);
    interrupted_ = true;
  }
  changed_.notify_all();
}

bool VirtualClock::event_safe() const {
  return !events_.empty() &&
         (running_jobs_.empty() || events_.begin()->first < *running_jobs_.begin());
}

bool VirtualClock::blocked(Time limit) const {
  if (running_jobs_.empty() || event_safe()) {
    return false;
  }
  // A running job may deliver first; unless even that is past the limit (and so is every event).
  return running_jobs_.begin()->at <= limit ||
         (!events_.empty() && events_.begin()->first.at <= limit);
}

VirtualClock::Step VirtualClock::step(Time limit, const std::function<bool()>& help) {
  std::unique_lock lock(mutex_);
  limit_ = limit;
  for (;;) {
    if (interrupted_) {
      interrupted_ = false;
      return Step::interrupted;
    }
    if (events_.empty() && running_jobs_.empty()) {
      return Step::quiescent;
    }
    if (event_safe()) {
      auto first = events_.begin();
      if (first->first.at > limit) {
        now_.store(std::max(limit, now()).count(), std::memory_order_release);
        return Step::reached_limit;
      }
      std::function<void()> fire = std::move(first->second);
      timers_.erase(first->first.seq);
      now_.store(first->first.at.count(), std::memory_order_release);
      events_.erase(first);
      lock.unlock();
      fire();
      return Step::fired;
    }
    // No event is safe: a running job may deliver first. If even that is past the limit, stop at
    // the limit.
    if (!blocked(limit)) {
      now_.store(std::max(limit, now()).count(), std::memory_order_release);
      return Step::reached_limit;
    }
    // Wait for a running job: run a queued one meanwhile if there is one, else sleep until a job
    // finishes or raises its bound (changes_ tells whether that happened while unlocked).
    const std::uint64_t seen = changes_;
    if (help) {
      lock.unlock();
      const bool ran = help();
      lock.lock();
      if (ran) {
        continue;
      }
    }
    changed_.wait(lock, [&] { return changes_ != seen || interrupted_; });
  }
}

} // namespace adea::runtime
