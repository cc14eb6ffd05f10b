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
  running_jobs_.insert(Key{ticket.submitted + ticket.min_cost, ticket.seq});
  return ticket;
}

void VirtualClock::finish_job(const JobTicket& ticket, Duration cost, std::function<void()> fire) {
  {
    std::lock_guard lock(mutex_);
    running_jobs_.erase(Key{ticket.submitted + ticket.min_cost, ticket.seq});
    events_.emplace(Key{ticket.submitted + std::max(cost, ticket.min_cost), ticket.seq},
                    std::move(fire));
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

VirtualClock::Step VirtualClock::step(Time limit) {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (interrupted_) {
      interrupted_ = false;
      return Step::interrupted;
    }
    if (events_.empty() && running_jobs_.empty()) {
      return Step::quiescent;
    }
    const bool event_safe = !events_.empty() && (running_jobs_.empty() ||
                                                 events_.begin()->first < *running_jobs_.begin());
    if (event_safe) {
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
    // A running job may deliver first. If even that is past the limit, stop at the limit.
    const Time earliest = running_jobs_.begin()->at;
    if (earliest > limit && (events_.empty() || events_.begin()->first.at > limit)) {
      now_.store(std::max(limit, now()).count(), std::memory_order_release);
      return Step::reached_limit;
    }
    changed_.wait(lock);
  }
}

} // namespace adea::runtime
