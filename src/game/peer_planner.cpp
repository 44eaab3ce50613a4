#include "game/peer_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "game/hud_tasks.h"

namespace kumite::net {
namespace {

std::uint64_t mix(std::uint64_t seed, int salt) { return seed * 0x100000001b3ull + static_cast<std::uint64_t>(salt) + 1; }

}  // namespace

MatchState predictState(World& world, const MatchState& confirmed, std::uint32_t target, int fighter,
                        const std::vector<Action>& own, const ActionStream::View& opponent) {
  world.load(confirmed);
  for (std::uint32_t f = confirmed.frame; f < target; ++f) {
    const Action mine = f < own.size() ? own[f] : (own.empty() ? Action{} : own.back());
    const Action theirs = opponent.guess(f);
    if (!(fighter == 0 ? world.step(mine, theirs) : world.step(theirs, mine)).stepped) break;
  }
  return world.save();
}

PeerPlanner::PeerPlanner(const Model& model, int fighter, int ai_level, std::uint64_t seed, int threads,
                         const Prefill& own_prefill)
    : model_(model),
      fighter_(fighter),
      lifecycle_(model),
      pool_(threads),
      planner_(model, fighter, pool_, mix(seed, fighter)),
      world_(model),
      own_(own_prefill.frames, own_prefill.action) {
  if (ai_level > 0) ai_ = std::make_unique<AiCommander>(model, fighter, ai_level, aiSeed(seed, fighter));
  thread_ = std::thread([this] { loop(); });
}

PeerPlanner::~PeerPlanner() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void PeerPlanner::publish(PlanInputs inputs) {
  {
    std::lock_guard lock(mutex_);
    inputs_ = std::move(inputs);
    has_inputs_ = true;
  }
  wake_.notify_all();
}

std::vector<PlannedFrame> PeerPlanner::take() {
  std::lock_guard lock(mutex_);
  return std::exchange(results_, {});
}

void PeerPlanner::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || (has_inputs_ && own_.size() <= inputs_.cap); });
    if (stop_) return;
    const PlanInputs in = inputs_;
    lock.unlock();
    PlannedFrame r = planOne(in);
    lock.lock();
    results_.push_back(std::move(r));
  }
}

PlannedFrame PeerPlanner::planOne(const PlanInputs& in) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto frame = static_cast<std::uint32_t>(own_.size());
  const MatchState state = predictState(world_, in.confirmed, frame, fighter_, own_, in.opponent);
  FighterTasks tasks = in.tasks;
  BodyCommand body = in.body;
  if (ai_) {
    ai_->decide(world_, ai_tasks_, ai_body_.rail);
    ai_body_.crouch = ai_->crouch();
    lifecycle_.expire(ai_tasks_, state.fighters[static_cast<std::size_t>(fighter_)], frame);
    tasks = ai_tasks_;
    body = ai_body_;
  } else {
    lifecycle_.expire(tasks, state.fighters[static_cast<std::size_t>(fighter_)], frame);
  }
  std::vector<Action> opponent;
  const int horizon = static_cast<int>(std::lround(model_.paper.tau_horizon / model_.paper.dt));
  for (int i = 0; i < horizon; ++i) opponent.push_back(in.opponent.guess(frame + static_cast<std::uint32_t>(i)));

  PlannedFrame r;
  // Two or more frames due at once: this frame's deadline has passed.
  r.skipped = frame + 1 < in.cap;
  if (r.skipped) {
    r.frame.action = planner_.skip(state, body);
  } else {
    r.stats = planner_.plan(state, tasks, body, opponent, in.budget);
    r.frame.action = r.stats.action;
  }
  r.frame.frame = frame;
  r.frame.predicted = planner_.prediction(std::min<int>(planner_.opponentFrames(), static_cast<int>(kMaxPredicted)), body);
  r.frame.hud = encodeHudTasks(tasks);
  r.tasks = tasks;
  own_.push_back(r.frame.action);
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace kumite::net
