#include "kumite/control/thread_pool.h"

#include <algorithm>

namespace kumite {

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  size_ = threads;
  if (threads == 1) return;
  for (int w = 0; w < threads; ++w) workers_.emplace_back([this, w] { run(w); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

void ThreadPool::parallelFor(int count, const std::function<void(int, int)>& fn) {
  if (count <= 0) return;
  std::lock_guard loop(loop_mutex_);
  if (workers_.empty()) {
    // One worker: the caller is it, in the order the worker would take the indices.
    for (int i = 0; i < count; ++i) fn(0, i);
    return;
  }
  std::unique_lock lock(mutex_);
  fn_ = &fn;
  count_ = count;
  next_ = 0;
  active_ = size();
  ++generation_;
  wake_.notify_all();
  done_.wait(lock, [this] { return active_ == 0; });
  fn_ = nullptr;
}

void ThreadPool::run(int worker) {
  unsigned long long seen = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    while (next_ < count_) {
      const int i = next_++;
      lock.unlock();
      (*fn_)(worker, i);
      lock.lock();
    }
    if (--active_ == 0) done_.notify_all();
  }
}

}  // namespace kumite
