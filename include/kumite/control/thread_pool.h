#pragma once
// A fixed pool of worker threads running index loops; the planner's rollouts run on it,
// one private World per worker.

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace kumite {

/// Worker threads for parallel loops. parallelFor calls from several threads are
/// serialized (one loop at a time). A pool of one runs its loops on the calling thread (no
/// hand-off to a worker and back: a local match's two planners each have one).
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
  /// `worker` is in [0, size()), so callers can keep per-worker data.
  void parallelFor(int count, const std::function<void(int worker, int i)>& fn);

 private:
  void run(int worker);
  int size_ = 1;
  std::vector<std::thread> workers_;  // empty for a pool of one
  std::mutex loop_mutex_;             // one loop at a time
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* fn_ = nullptr;
  int count_ = 0, next_ = 0, active_ = 0;
  unsigned long long generation_ = 0;
  bool stop_ = false;
};

}  // namespace kumite
