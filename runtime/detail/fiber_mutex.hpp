#pragma once
// A Boost.Fiber mutex that TSan understands. Debian's libboost_fiber is not built with TSan, so
// the happens-before its lock/unlock give is invisible and every access it protects looks like a
// race. Under TSan we tell it what the mutex guarantees (acquire on lock, release on unlock),
// which hides nothing else: an access outside the lock is still reported.
#include <boost/fiber/condition_variable.hpp>
#include <boost/fiber/mutex.hpp>

#if defined(__SANITIZE_THREAD__)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#define ADEA_TSAN_ACQUIRE(p) __tsan_acquire(p)
#define ADEA_TSAN_RELEASE(p) __tsan_release(p)
#else
#define ADEA_TSAN_ACQUIRE(p) ((void)(p))
#define ADEA_TSAN_RELEASE(p) ((void)(p))
#endif

namespace adea::runtime::detail {

class FiberMutex {
public:
  void lock() {
    mutex_.lock();
    ADEA_TSAN_ACQUIRE(this);
  }
  bool try_lock() {
    if (!mutex_.try_lock()) {
      return false;
    }
    ADEA_TSAN_ACQUIRE(this);
    return true;
  }
  void unlock() {
    ADEA_TSAN_RELEASE(this);
    mutex_.unlock();
  }

private:
  boost::fibers::mutex mutex_;
};

// Waits with a FiberMutex (any lockable): parks the fiber, not the thread.
using FiberCondition = boost::fibers::condition_variable_any;

} // namespace adea::runtime::detail
