// ThreadPool: every index once, on a worker in range; a pool of one on the calling thread;
// loops from several threads sharing the workers (a local match's two planners side by side).

#include "kumite/control/thread_pool.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <mutex>
#include <thread>

#include "../support.h"
#include "kumite/game/local_session.h"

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

TEST_CASE("loops from several threads at once share the workers, each index once, one call per worker at a time",
          "[thread_pool]") {
  ThreadPool pool(2);
  std::array<std::atomic<int>, 2> busy{};
  std::atomic<bool> overlap{false};
  std::array<std::vector<std::atomic<int>>, 3> runs;
  for (auto& r : runs) r = std::vector<std::atomic<int>>(200);
  auto loop = [&](std::size_t k) {
    for (int rep = 0; rep < 5; ++rep)
      pool.parallelFor(40, [&](int worker, int i) {
        if (busy[static_cast<std::size_t>(worker)].fetch_add(1) != 0) overlap = true;
        ++runs[k][static_cast<std::size_t>(rep * 40 + i)];
        std::this_thread::yield();
        busy[static_cast<std::size_t>(worker)].fetch_sub(1);
      });
  };
  std::thread a(loop, 0), b(loop, 1);
  loop(2);
  a.join();
  b.join();
  CHECK_FALSE(overlap);
  for (const auto& r : runs) CHECK(std::all_of(r.begin(), r.end(), [](const std::atomic<int>& n) { return n == 1; }));
}

TEST_CASE("a local match plays the same frames whether its side-by-side planners share the workers or split them",
          "[thread_pool][local_session]") {
  const Model& m = test::builtinModel();
  auto play = [&](bool share) {
    LocalSessionConfig cfg;
    cfg.player_is_ai = true;
    cfg.ai_level = 3;
    cfg.seed = 9;
    cfg.wall_clock_cap = false;
    cfg.threads = 2;
    cfg.share_workers = share;
    LocalSession session(m, cfg);
    for (int f = 0; f < 30 && session.stepBlocking(); ++f) {
    }
    return session.current();
  };
  const MatchState shared = play(true), split = play(false);
  CHECK(shared.frame == 30);
  CHECK(shared.hash(m) == split.hash(m));
}
