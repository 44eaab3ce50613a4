// LocalSession: the match clock and the authoritative World live on the caller's thread;
// the planning thread works on frame f while the window shows frame f; the step to f + 1
// happens when both the clock and the planners are ready. With 2+ threads the two planners
// plan side by side (their inputs are the same frame's job, so neither waits for the other),
// their rollouts sharing one pool of all the threads (share_workers: the planner whose
// generation ends first helps the other) or each on its own half of them; otherwise one
// after the other, each spreading its rollouts over all of them. Either way the actions are
// the same: a planner's random numbers do not depend on its thread count or its workers.

#include "kumite/game/local_session.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>

#include "kumite/control/ai.h"
#include "kumite/control/planner.h"

namespace kumite {
namespace {

struct Job {
  MatchState state;
  std::array<FighterTasks, 2> tasks;
  std::array<BodyCommand, 2> body{};
  std::array<std::vector<Action>, 2> opponent;  // [f]: what fighter f's planner assumes of the other
  std::array<PlanBudget, 2> budget;
};

struct Result {
  std::array<Action, 2> action;
  std::array<PlanResult, 2> stats;
  std::array<std::vector<Action>, 2> prediction;  // [f]: fighter f's shared prediction
};

}  // namespace

struct LocalSession::Impl {
  const Model& model;
  LocalSessionConfig config;
  World world;
  MatchState cur, prev;
  std::array<std::unique_ptr<ThreadPool>, 2> pools;  // [f]: fighter f's rollout workers (null [1]: [0] serves both)
  std::unique_ptr<ThreadPool> side;                  // two workers that run the planners side by side (null: one after the other)
  std::array<std::unique_ptr<Planner>, 2> planners;
  std::array<std::unique_ptr<AiCommander>, 2> ai;
  std::unique_ptr<SparringCommander> sparring;  // practice: commands the opponent instead of ai[]
  std::array<FighterTasks, 2> tasks;
  std::array<BodyCommand, 2> body{};          // each fighter's rail and crouch commands
  std::array<std::vector<Action>, 2> shared;  // each fighter's last shared prediction
  std::vector<SessionEvent> events;
  SessionStatus status;
  FrameObserver* observer = nullptr;
  double accum = 0, speed;
  bool is_paused = false, waiting_counted = false;
  TaskLifecycle lifecycle;

  std::thread thread;
  std::mutex mutex;
  std::condition_variable cv;
  bool has_job = false, has_result = false, busy = false, stop = false;
  Job job;
  Result result;

  Impl(const Model& m, const LocalSessionConfig& c)
      : model(m), config(c), world(m), speed(std::clamp(c.game_speed, 0.12, 1.0)), lifecycle(m) {
    const int threads = c.threads > 0 ? c.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (c.side_by_side && threads >= 2) {
      side = std::make_unique<ThreadPool>(2);
      if (c.share_workers)
        pools[0] = std::make_unique<ThreadPool>(threads);
      else
        pools = {std::make_unique<ThreadPool>(threads / 2), std::make_unique<ThreadPool>(threads - threads / 2)};
    } else {
      pools[0] = std::make_unique<ThreadPool>(threads);
    }
    for (int f = 0; f < 2; ++f) {
      ThreadPool& pool = pools[static_cast<std::size_t>(f)] ? *pools[static_cast<std::size_t>(f)] : *pools[0];
      planners[static_cast<std::size_t>(f)] = std::make_unique<Planner>(m, f, pool, mix(c.seed, f));
      if (c.sparring && f != c.local_fighter) continue;  // start() makes the sparring partner
      if (f != c.local_fighter || c.player_is_ai)
        ai[static_cast<std::size_t>(f)] = std::make_unique<AiCommander>(
            m, f, f != c.local_fighter && c.ai_level_second > 0 ? c.ai_level_second : c.ai_level, aiSeed(c.seed, f));
    }
    thread = std::thread([this] { planLoop(); });
    start();
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }

  static std::uint64_t mix(std::uint64_t seed, int salt) {
    return seed * 0x100000001b3ull + static_cast<std::uint64_t>(salt) + 1;
  }

  void start() {
    cur = initialState(model, config.start_distance);
    prev = cur;
    world.load(cur);
    for (auto& p : planners) p->reset();
    tasks = {};
    body = {};
    shared = {};
    // A new partner for each match: its punch rate counts from the match's start.
    if (config.sparring)
      sparring = std::make_unique<SparringCommander>(model, 1 - config.local_fighter, *config.sparring, mix(config.seed, 20));
    accum = 0;
    if (observer) observer->started(cur, speed, is_paused);
    launch();
  }

  void planLoop() {
    for (;;) {
      Job j;
      {
        std::unique_lock lock(mutex);
        cv.wait(lock, [this] { return stop || has_job; });
        if (stop) return;
        j = std::move(job);
        has_job = false;
        busy = true;
      }
      Result r;
      auto planOne = [&](int, int f) {
        const auto fi = static_cast<std::size_t>(f);
        r.stats[fi] = planners[fi]->plan(j.state, j.tasks[fi], j.body[fi], j.opponent[fi], j.budget[fi]);
        r.action[fi] = r.stats[fi].action;
        r.prediction[fi] = planners[fi]->prediction(planners[fi]->opponentFrames(), j.body[fi]);
      };
      if (side)
        side->parallelFor(2, planOne);
      else
        for (int f = 0; f < 2; ++f) planOne(0, f);
      {
        std::lock_guard lock(mutex);
        result = std::move(r);
        has_result = true;
        busy = false;
      }
      cv.notify_all();
    }
  }

  PlanBudget budgetFor(int f) const {
    PlanBudget b;
    b.generations =
        ai[static_cast<std::size_t>(f)] ? ai[static_cast<std::size_t>(f)]->generations() : model.paper.n_cmaes_updates;
    if (sparring && f != config.local_fighter) b.generations = sparring->generations();
    // Live play: the planners share the frame's wall time (side by side each has nearly all
    // of it); headless runs count generations only.
    if (config.wall_clock_cap) b.wall_cap_ms = (side ? 0.9 : 0.45) * 1000.0 * model.paper.dt / speed;
    return b;
  }

  void launch() {
    if (cur.result != MatchResult::Running) return;
    for (int f = 0; f < 2; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (ai[fi]) {
        ai[fi]->decide(world, tasks[fi], body[fi].rail);  // from the screen alone, never the other's tasks
        body[fi].crouch = ai[fi]->crouch();
      }
      if (sparring && f != config.local_fighter) sparring->decide(world, tasks[fi], body[fi].rail);
    }
    Job j;
    j.state = cur;
    j.tasks = tasks;
    j.body = body;
    j.opponent = {shared[1], shared[0]};
    j.budget = {budgetFor(0), budgetFor(1)};
    {
      std::lock_guard lock(mutex);
      job = std::move(j);
      has_job = true;
    }
    cv.notify_all();
  }

  void expireTasks() {
    for (std::size_t f = 0; f < 2; ++f) lifecycle.expire(tasks[f], cur.fighters[f], cur.frame);
  }

  void applyResult(const Result& r) {
    const FrameEvents ev = world.step(r.action[0], r.action[1]);
    prev = cur;
    cur = world.save();
    shared = r.prediction;
    if (observer) observer->stepped(r.action, tasks, cur);
    status.planner.last_ms = r.stats[static_cast<std::size_t>(config.local_fighter)].ms;
    status.planner.generations = r.stats[static_cast<std::size_t>(config.local_fighter)].generations;
    status.planner.generations_budget = budgetFor(config.local_fighter).generations;
    status.planner.budget_ms = budgetFor(config.local_fighter).wall_cap_ms;
    for (const Hit& h : ev.hits) events.push_back(SessionEvent::ofHit(h));
    if (ev.match_over) {
      SessionEvent e;
      e.kind = SessionEvent::Kind::MatchOver;
      e.frame = cur.frame;
      events.push_back(e);
    }
    expireTasks();
    launch();
  }

  bool takeResult(Result& r, bool block) {
    std::unique_lock lock(mutex);
    if (block) cv.wait(lock, [this] { return has_result || cur.result != MatchResult::Running; });
    if (!has_result) return false;
    r = std::move(result);
    has_result = false;
    return true;
  }
};

LocalSession::LocalSession(const Model& model, const LocalSessionConfig& config) : impl_(std::make_unique<Impl>(model, config)) {}
LocalSession::~LocalSession() = default;

void LocalSession::update(double wall_seconds) {
  Impl& s = *impl_;
  if (s.is_paused || s.cur.result != MatchResult::Running) return;
  const double frame_time = s.model.paper.dt;
  s.accum += std::max(0.0, wall_seconds) * s.speed;
  if (s.accum < frame_time) {
    s.status.waiting = false;
    return;
  }
  Result r;
  if (!s.takeResult(r, false)) {
    // The planners are behind the clock: hold this frame (counted once) and wait.
    s.accum = frame_time;
    if (!s.waiting_counted) ++s.status.stalls;
    s.waiting_counted = true;
    s.status.waiting = true;
    return;
  }
  s.waiting_counted = false;
  s.status.waiting = false;
  s.accum -= frame_time;
  s.accum = std::min(s.accum, frame_time);  // never run more than one frame ahead
  s.applyResult(r);
}

bool LocalSession::stepBlocking() {
  Impl& s = *impl_;
  if (s.cur.result != MatchResult::Running) return false;
  Result r;
  if (!s.takeResult(r, true)) return false;
  s.applyResult(r);
  return s.cur.result == MatchResult::Running;
}

std::vector<SessionEvent> LocalSession::pollEvents() { return std::exchange(impl_->events, {}); }
const Model& LocalSession::model() const { return impl_->model; }
const MatchState& LocalSession::current() const { return impl_->cur; }
const MatchState& LocalSession::previous() const { return impl_->prev; }
double LocalSession::blend() const { return std::clamp(impl_->accum / impl_->model.paper.dt, 0.0, 1.0); }
int LocalSession::localFighter() const { return impl_->config.local_fighter; }
std::array<FighterTasks, 2> LocalSession::tasks() const { return impl_->tasks; }
SessionStatus LocalSession::status() const { return impl_->status; }

void LocalSession::setTask(int hand, const Task& task) {
  if (hand < 0 || hand > 1) return;
  // The session stamps the start: the frame under way is already being planned, so the task
  // first shapes the next one and its τ_MaxTask starts there.
  Impl& s = *impl_;
  s.tasks[static_cast<std::size_t>(s.config.local_fighter)][static_cast<std::size_t>(hand)] =
      TaskLifecycle::given(task, s.cur.frame + 1);
}

void LocalSession::setRail(double fraction) {
  if (std::isnan(fraction)) fraction = 0;
  impl_->body[static_cast<std::size_t>(impl_->config.local_fighter)].rail = std::clamp(fraction, -1.0, 1.0);
}

void LocalSession::setCrouch(double fraction) {
  if (std::isnan(fraction)) fraction = 0;
  impl_->body[static_cast<std::size_t>(impl_->config.local_fighter)].crouch = std::clamp(fraction, -1.0, 1.0);
}

void LocalSession::setPaused(bool p) {
  if (p != impl_->is_paused && impl_->observer) impl_->observer->control(impl_->cur.frame, impl_->speed, p);
  impl_->is_paused = p;
}
bool LocalSession::paused() const { return impl_->is_paused; }
void LocalSession::setGameSpeed(double speed) {
  if (std::isnan(speed)) return;
  speed = std::clamp(speed, 0.12, 1.0);
  if (speed != impl_->speed && impl_->observer) impl_->observer->control(impl_->cur.frame, speed, impl_->is_paused);
  impl_->speed = speed;
}

void LocalSession::setObserver(FrameObserver* observer) {
  impl_->observer = observer;
  if (observer) observer->started(impl_->cur, impl_->speed, impl_->is_paused);
}
double LocalSession::gameSpeed() const { return impl_->speed; }

void LocalSession::restart() {
  Impl& s = *impl_;
  {
    // Let the planning thread finish the frame under way, then drop its result.
    std::unique_lock lock(s.mutex);
    s.cv.wait(lock, [&] { return !s.has_job && !s.busy; });
    s.has_result = false;
  }
  s.events.clear();
  s.start();
}

}  // namespace kumite
