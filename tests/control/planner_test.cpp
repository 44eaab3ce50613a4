// The planner on real Bullet rollouts: moves, punches, determinism across thread counts.

#include "kumite/control/planner.h"

#include <catch2/catch.hpp>

#include "../support.h"

using namespace kumite;

namespace {

// Runs fighter 0's planner for up to `frames` frames against a passive guard; returns the
// hits of fighter 0 and leaves the world in its final state.
// `body`: fighter 0's rail and crouch commands.
std::vector<Hit> runTask(World& w, Planner& p, const FighterTasks& tasks, int frames, double* best_error = nullptr,
                         BodyCommand body = {}) {
  const Model& m = w.model();
  std::vector<Hit> hits;
  for (int f = 0; f < frames; ++f) {
    const PlanResult r = p.plan(w.save(), tasks, body, {}, PlanBudget{m.paper.n_cmaes_updates, 0});
    REQUIRE(r.action.body() == body);  // the player's commands pass through the plan unchanged
    const FrameEvents ev = w.step(r.action, Action::guard(m));
    for (const Hit& h : ev.hits)
      if (h.fighter == 0) hits.push_back(h);
    if (best_error) {
      for (int h = 0; h < 2; ++h)
        if (tasks[static_cast<std::size_t>(h)].kind == TaskKind::Move)
          *best_error = std::min(*best_error, (w.handPosition(0, h) - tasks[static_cast<std::size_t>(h)].position).norm());
    }
    if (!hits.empty()) break;
  }
  return hits;
}

}  // namespace

TEST_CASE("a Move task brings the hand within a few sigma_Move of a reachable target in time", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  Planner p(m, 0, pool, 7);
  World w(m);
  w.load(initialState(m, 1.0));
  const Eigen::Vector3d target = w.handPosition(0, 1) + w.fighterFrame(0).linear() * Eigen::Vector3d(0.12, 0.06, -0.08);
  FighterTasks tasks{};
  tasks[1] = Task::move(target, 0);
  double best = 1e9;
  runTask(w, p, tasks, 15, &best);  // τ_MaxTask = 15 frames
  CHECK(best < 3 * m.paper.sigma_move);
}

TEST_CASE("a new Move on one hand does not shrink the step size of the other hand's punch", "[planner]") {
  const Model& m = test::builtinModel();
  REQUIRE(m.planner.cmaes_sigma_move < m.planner.cmaes_sigma_punch / 4);
  ThreadPool pool(1);
  for (const bool punching : {true, false}) {
    Planner p(m, 0, pool, 11);
    World w(m);
    w.load(initialState(m, 0.9));
    FighterTasks tasks{};
    tasks[0] = punching ? Task::punch(HitTarget::Head, 0) : Task::move(w.handPosition(0, 0), 0);
    const PlanBudget budget{m.paper.n_cmaes_updates, 0};
    w.step(p.plan(w.save(), tasks, {}, {}, budget).action, Action::guard(m));
    tasks[1] = Task::move(w.handPosition(0, 1) + w.fighterFrame(0).linear() * Eigen::Vector3d(0.05, 0, 0.05), 1);
    p.plan(w.save(), tasks, {}, {}, budget);
    INFO("other hand punching: " << punching << ", step size " << p.stepSize());
    // With a punch under way the step size carries on near the punch's; without one the
    // new Move's restarts it at cmaes_sigma_move (a few generations change it by far less
    // than the factor between the two).
    if (punching)
      CHECK(p.stepSize() > 2 * m.planner.cmaes_sigma_move);
    else
      CHECK(p.stepSize() < 2 * m.planner.cmaes_sigma_move);
  }
}

TEST_CASE("a punch lands on a passive opponent holding its guard", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  int landed = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    Planner p(m, 0, pool, seed);
    World w(m);
    w.load(initialState(m, 0.72));
    FighterTasks tasks{};
    tasks[seed % 2] = Task::punch(seed == 2 ? HitTarget::Head : HitTarget::Chest, 0);
    const auto hits = runTask(w, p, tasks, 15);
    landed += !hits.empty() && hits[0].points > 0;
  }
  CHECK(landed >= 2);
}

TEST_CASE("a punch from a ducked fighter lands while it holds the duck", "[planner][crouch]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  int landed = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    Planner p(m, 0, pool, seed);
    World w(m);
    MatchState s = initialState(m, 0.72);
    s.fighters[0].crouch_pos = m.crouch.lower;
    w.load(s);
    FighterTasks tasks{};
    tasks[seed % 2] = Task::punch(seed == 2 ? HitTarget::Head : HitTarget::Chest, 0);
    const auto hits = runTask(w, p, tasks, 15, nullptr, BodyCommand{0.0, -1.0});
    landed += !hits.empty() && hits[0].points > 0;
    CHECK(w.crouchPosition(0) == m.crouch.lower);
  }
  CHECK(landed >= 2);
}

TEST_CASE("the same seed gives the same actions on 1 or 2 threads", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool one(1), two(2);
  Planner a(m, 0, one, 42), b(m, 0, two, 42);
  World wa(m), wb(m);
  wa.load(initialState(m, 0.75));
  wb.load(initialState(m, 0.75));
  FighterTasks tasks{};
  tasks[1] = Task::punch(HitTarget::Head, 0);
  for (int f = 0; f < 6; ++f) {
    const PlanResult ra = a.plan(wa.save(), tasks, 0.0, {}, PlanBudget{2, 0});
    const PlanResult rb = b.plan(wb.save(), tasks, 0.0, {}, PlanBudget{2, 0});
    REQUIRE(ra.action == rb.action);
    CHECK(ra.cost == rb.cost);
    wa.step(ra.action, Action::guard(m));
    wb.step(rb.action, Action::guard(m));
  }
}

TEST_CASE("the planner runs its generation budget and a wall-clock cap cuts it short", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  Planner p(m, 1, pool, 3);
  const MatchState s = initialState(m);
  PlanResult r = p.plan(s, {}, 0.0, {}, PlanBudget{3, 0});
  CHECK(r.generations == 3);
  CHECK(r.rollouts == 3 * m.paper.n_population);
  CHECK(r.physics_ms > 0);
  r = p.plan(s, {}, 0.0, {}, PlanBudget{4, 1e-6});
  CHECK(r.generations == 1);
}

TEST_CASE("with no task the planner holds the guard", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  Planner p(m, 0, pool, 5);
  World w(m);
  const Eigen::Vector3d hand = w.handPosition(0, 0);
  for (int f = 0; f < 10; ++f) w.step(p.plan(w.save(), {}, 0.0, {}, PlanBudget{2, 0}).action, Action::guard(m));
  CHECK((w.handPosition(0, 0) - hand).norm() < 0.05);
}

TEST_CASE("candidates from an exploding state get the worst fitness", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(2);
  Planner p(m, 0, pool, 5);
  MatchState s = initialState(m);
  for (double& v : s.fighters[0].joint_vel) v = 5000;  // far past Bullet's speed clamp
  const PlanResult r = p.plan(s, {}, 0.0, {}, PlanBudget{1, 0});
  CHECK(r.exploded == r.rollouts);
  CHECK(r.cost >= 1e12);
}

TEST_CASE("the shared prediction covers tau_OpponentHorizon and follows the best plan", "[planner]") {
  const Model& m = test::builtinModel();
  ThreadPool pool(1);
  Planner p(m, 0, pool, 5);
  CHECK(p.opponentFrames() == 5);  // 0.15 s at 30 frames per second, rounded up
  p.plan(initialState(m), {}, 0.0, {}, PlanBudget{1, 0});
  const auto pred = p.prediction(p.opponentFrames(), 0.0);
  REQUIRE(pred.size() == 5);
  for (int i = 0; i < 4; ++i) CHECK(pred[static_cast<std::size_t>(i)] == p.best().actionForFrame(i + 1, 0.0));
  // The last entry is the plan exactly 0.15 s after the prediction begins (the start of the
  // next frame), not at the end of its frame (0.167 s).
  CHECK(pred[4] == Action::fromTargets(p.best().at(m.paper.dt + 0.15), 0.0));
}
