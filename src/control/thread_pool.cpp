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
  if (workers_.empty()) {
    // One worker: the caller is it, in the order the worker would take the indices; callers
    // on several threads take turns (each index of worker 0 runs alone).
    std::lock_guard inline_lock(inline_mutex_);
    for (int i = 0; i < count; ++i) fn(0, i);
    return;
  }
  Loop loop{&fn, count, 0, count};
  std::unique_lock lock(mutex_);
  loops_.push_back(&loop);
  wake_.notify_all();
  done_.wait(lock, [&] { return loop.pending == 0; });
}

void ThreadPool::run(int worker) {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !loops_.empty(); });
    if (stop_) return;
    // The oldest loop first: a loop's indices go out in order, and a loop that has handed
    // out its last index leaves the queue (its caller waits for the ones still running).
    Loop& l = *loops_.front();
    const int i = l.next++;
    if (l.next == l.count) loops_.pop_front();
    lock.unlock();
    (*l.fn)(worker, i);
    lock.lock();
    if (--l.pending == 0) done_.notify_all();
  }
}

}  // namespace kumite
