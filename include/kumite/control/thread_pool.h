#pragma once
// A fixed pool of worker threads running index loops; the planner's rollouts run on it,
// one private World per worker.

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kumite {

/// Worker threads for parallel loops. parallelFor may be called from several threads at
/// once: their loops share the workers, oldest loop first (a local match's two planners plan
/// side by side on one pool, and the one whose generation ends first helps the other). A pool
/// of one runs its loops on the calling thread, one caller at a time.
class ThreadPool {
 public:
  /// Starts `threads` workers (at least 1; 0 means the hardware concurrency).
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Number of workers.
  int size() const { return size_; }
  /// Runs fn(worker, i) for i in [0, count) on the workers and waits for all of them.
  /// `worker` is in [0, size()), and one worker runs one call at a time, so callers can keep
  /// per-worker data (also when several loops run at once: each caller its own).
  void parallelFor(int count, const std::function<void(int worker, int i)>& fn);

 private:
  struct Loop {
    const std::function<void(int, int)>* fn;
    int count, next, pending;  // indices; the next to hand out; handed out or not yet, still unfinished
  };
  void run(int worker);
  int size_ = 1;
  std::vector<std::thread> workers_;  // empty for a pool of one
  std::mutex inline_mutex_;           // a pool of one: one caller's loop at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<Loop*> loops_;  // loops with indices not yet handed out, oldest first
  bool stop_ = false;
};

}  // namespace kumite
