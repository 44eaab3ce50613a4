// ThreadPool: every index once, on a worker in range; a pool of one on the calling thread.

#include "kumite/control/thread_pool.h"

#include <catch2/catch.hpp>
#include <mutex>
#include <thread>

using namespace kumite;

TEST_CASE("a pool runs every index once, each on a worker in range", "[thread_pool]") {
  for (int threads : {1, 2, 3}) {
    INFO(threads << " threads");
    ThreadPool pool(threads);
    CHECK(pool.size() == threads);
    std::vector<int> runs(50, 0);
    std::mutex m;
    bool in_range = true;
    pool.parallelFor(50, [&](int worker, int i) {
      std::lock_guard lock(m);
      ++runs[static_cast<std::size_t>(i)];
      in_range = in_range && worker >= 0 && worker < threads;
    });
    CHECK(in_range);
    CHECK(std::count(runs.begin(), runs.end(), 1) == 50);
  }
}

TEST_CASE("a pool of one runs its loop on the calling thread, in index order", "[thread_pool]") {
  ThreadPool pool(1);
  std::vector<int> order;
  bool caller = true;
  const std::thread::id me = std::this_thread::get_id();
  pool.parallelFor(5, [&](int worker, int i) {
    caller = caller && worker == 0 && std::this_thread::get_id() == me;
    order.push_back(i);
  });
  CHECK(caller);
  CHECK(order == std::vector<int>{0, 1, 2, 3, 4});
}
