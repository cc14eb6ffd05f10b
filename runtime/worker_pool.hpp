#pragma once
// The fixed pool of host threads that compute jobs. Plain threads: jobs are computations that
// do not block on actors, so they need no fibers.
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace adea::runtime {

class WorkerPool {
public:
  explicit WorkerPool(unsigned threads);
  ~WorkerPool(); // finishes queued work, then joins
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  void post(std::function<void()> work);

private:
  void serve();

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> queue_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
};

} // namespace adea::runtime
