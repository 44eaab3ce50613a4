// The AI commander and AI-against-AI matches through the local session.

#include <catch2/catch.hpp>

#include "kumite/control/ai.h"
#include "kumite/game/local_session.h"
#include "../support.h"

using namespace kumite;

TEST_CASE("the AI commander steps in to striking range and punches", "[ai]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 1.2));
  AiCommander ai(m, 0, 3, 1);
  FighterTasks tasks{};
  double rail = 0;
  ai.decide(w, {}, tasks, rail);
  CHECK(rail > 0);  // 1.2 m is too far: step in
  w.load(initialState(m, 0.75));
  bool punched = false;
  for (int f = 0; f < 40 && !punched; ++f) {
    ai.decide(w, {}, tasks, rail);
    punched = tasks[0].kind == TaskKind::Punch || tasks[1].kind == TaskKind::Punch;
    w.step(Action::guard(m), Action::guard(m));
  }
  CHECK(punched);
}

TEST_CASE("the AI commander blocks an incoming punch with a Move of its other hand", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai) level.cover_chance = 0.0;  // a Move here is a block, not a cover
  World w(m);
  w.load(initialState(m, 0.75));
  AiCommander ai(m, 1, 3, 9);  // level 3 blocks 85% of punches after 2 frames
  FighterTasks opponent{};
  int blocked = 0;
  for (int trial = 0; trial < 10; ++trial) {
    FighterTasks tasks{};
    double rail = 0;
    MatchState s = initialState(m, 0.75);
    s.frame = static_cast<std::uint32_t>(100 * trial + 50);
    w.load(s);
    opponent[1] = Task::punch(HitTarget::Head, s.frame - 3);
    ai.decide(w, opponent, tasks, rail);
    blocked += tasks[0].kind == TaskKind::Move || tasks[1].kind == TaskKind::Move;
  }
  CHECK(blocked >= 6);
}

TEST_CASE("the AI commander holds a cover on the opponent's punch lines between punches", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai) level.cover_chance = 1.0, level.punch_interval = 1 << 20;
  World w(m);
  w.load(initialState(m, 0.76));
  AiCommander ai(m, 1, 3, 5);
  FighterTasks tasks{};
  tasks[0] = Task::punch(HitTarget::Head, 0);  // its own first punch takes one hand
  double rail = 0;
  ai.decide(w, {}, tasks, rail);
  const Eigen::Vector3d head = w.boneCenter(1, m.head);
  int covers = 0;
  for (int h = 0; h < 2; ++h) {
    const Task& t = tasks[static_cast<std::size_t>(h)];
    if (t.kind != TaskKind::Move) continue;
    ++covers;
    // On the line from its head to the opponent's shoulder on that side, 20 cm out.
    const int shoulder = m.bones[static_cast<std::size_t>(m.bones[static_cast<std::size_t>(m.hand[static_cast<std::size_t>(1 - h)])].parent)].parent;
    const Eigen::Vector3d line = (w.bonePose(0, shoulder).position - head).normalized();
    CHECK((t.position - (head + 0.2 * line)).norm() < 0.02);
  }
  CHECK(covers == 1);                        // the punching hand keeps punching
  CHECK(tasks[0].kind == TaskKind::Punch);

  // With no chance of covering, the free hands stay free.
  for (auto& level : m.ai) level.cover_chance = 0.0;
  AiCommander idle(m, 1, 3, 5);
  FighterTasks none{};
  idle.decide(w, {}, none, rail);
  CHECK(none[0].kind != TaskKind::Move);
  CHECK(none[1].kind != TaskKind::Move);
}

TEST_CASE("an AI-against-AI headless match of 300 frames scores points for both sides", "[ai]") {
  const Model& m = test::builtinModel();
  LocalSessionConfig cfg;
  cfg.player_is_ai = true;
  cfg.ai_level = 2;
  cfg.seed = 3;
  cfg.wall_clock_cap = false;
  cfg.threads = 2;
  LocalSession session(m, cfg);
  for (int f = 0; f < 300 && session.stepBlocking(); ++f) {
  }
  const MatchState& s = session.current();
  INFO("score " << s.fighters[0].score << ":" << s.fighters[1].score << " at frame " << s.frame);
  CHECK(s.fighters[0].score > 0);
  CHECK(s.fighters[1].score > 0);
}

TEST_CASE("a local match plays the same frames with its planners side by side or one after the other", "[ai]") {
  const Model& m = test::builtinModel();
  auto play = [&](bool side_by_side) {
    LocalSessionConfig cfg;
    cfg.player_is_ai = true;
    cfg.ai_level = 3;
    cfg.seed = 5;
    cfg.wall_clock_cap = false;
    cfg.threads = 2;
    cfg.side_by_side = side_by_side;
    LocalSession session(m, cfg);
    for (int f = 0; f < 40 && session.stepBlocking(); ++f) {
    }
    return session.current();
  };
  const MatchState a = play(true), b = play(false);
  CHECK(a.frame == 40);
  CHECK(a.hash(m) == b.hash(m));
}
