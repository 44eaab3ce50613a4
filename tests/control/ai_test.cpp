// The AI commander: what it perceives, how it reacts, and AI-against-AI matches through the
// local session.

#include "kumite/control/ai.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/game/local_session.h"

using namespace kumite;

namespace {

// The screen of `w`, with fighter `f`'s hand `hand` moving at `speed` m/s towards the other
// fighter's head (a punch as the screen shows it).
Screen punchingScreen(const World& w, int f, int hand, double speed) {
  Screen s = Screen::of(w);
  SeenFighter& a = s.fighters[static_cast<std::size_t>(f)];
  const Eigen::Vector3d to = s.fighters[static_cast<std::size_t>(1 - f)].head - a.hand[static_cast<std::size_t>(hand)];
  a.hand_velocity[static_cast<std::size_t>(hand)] = speed * to.normalized();
  return s;
}

bool moves(const FighterTasks& t) { return t[0].kind == TaskKind::Move || t[1].kind == TaskKind::Move; }

}  // namespace

TEST_CASE("the AI commander steps in to striking range and punches", "[ai]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m, 1.2));
  AiCommander ai(m, 0, 3, 1);
  FighterTasks tasks{};
  double rail = 0;
  ai.decide(w, tasks, rail);
  CHECK(rail > 0);  // 1.2 m is too far: step in
  w.load(initialState(m, 0.75));
  bool punched = false;
  for (int f = 0; f < 40 && !punched; ++f) {
    ai.decide(w, tasks, rail);
    punched = tasks[0].kind == TaskKind::Punch || tasks[1].kind == TaskKind::Punch;
    w.step(Action::guard(m), Action::guard(m));
  }
  CHECK(punched);
}

TEST_CASE("the AI commander holds its home range between attacks and steps out after a punch", "[ai]") {
  Model m = test::builtinModel();
  m.ai[2].punch_interval = 1000;  // one attack in this test
  m.ai[2].counter_wait = 0;       // attacking when due, not waiting for a counter
  const AiLevel& lv = m.ai[2];
  World w(m);
  AiCommander ai(m, 0, 3, 1);
  double rail = 0;
  FighterTasks tasks{};
  // Its first punch: stepping in from the home range.
  w.load(initialState(m, lv.home_gap));
  ai.decide(w, tasks, rail);
  CHECK(rail > 0);
  // Close in: it punches; with the punch over, it steps back out to its home range.
  MatchState s = initialState(m, lv.strike_gap);
  s.frame = 5;  // a jump in frames: it forgets the screens before
  w.load(s);
  ai.decide(w, tasks, rail);
  REQUIRE((tasks[0].kind == TaskKind::Punch || tasks[1].kind == TaskKind::Punch));
  s.frame = 30;  // the punch has run out, the next one is not due yet
  w.load(s);
  tasks = {};
  ai.decide(w, tasks, rail);
  CHECK(rail < 0);
}

TEST_CASE("the AI commander blocks a fist it sees coming, after its reaction time", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai)
    level.cover_chance = 0.0, level.strike_cover = 0.0, level.block_chance = 1.0;  // a Move here is a block
  World w(m);
  w.load(initialState(m, 0.76));
  for (int level : {1, 2, 3}) {
    const int reaction = m.ai[static_cast<std::size_t>(level - 1)].reaction_frames;
    INFO("level " << level << ", reaction " << reaction << " frames");
    AiCommander ai(m, 1, level, 9);
    FighterTasks tasks{};
    double rail = 0;
    // Frame `flying` shows the opponent's right fist flying at its head; every other frame a
    // still fist.
    const int flying = reaction + 3;
    int first_block = -1;
    for (int f = 0; f <= flying + reaction + 2 && first_block < 0; ++f) {
      Screen s = f == flying ? punchingScreen(w, 0, 1, 5.0) : Screen::of(w);
      s.frame = static_cast<std::uint32_t>(f);
      ai.decide(s, tasks, rail);
      if (moves(tasks)) first_block = f;
    }
    CHECK(first_block == flying + reaction);
    CHECK(ai.punchesSeen() == 1);
  }
}

TEST_CASE("the AI commander waits at home for the opponent to throw, then counters on the side of the extended arm", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai) level.cover_chance = 0.0, level.block_chance = 0.0, level.counter_wait = 50;
  const AiLevel& lv = m.ai[2];
  World w(m);
  w.load(initialState(m, lv.home_gap));
  AiCommander ai(m, 1, 3, 9);
  FighterTasks tasks{};
  double rail = 0;
  // A still opponent: it holds its home range, waiting.
  for (int f = 0; f < 10; ++f) {
    Screen s = Screen::of(w);
    s.frame = static_cast<std::uint32_t>(f);
    ai.decide(s, tasks, rail);
    CHECK(std::abs(rail) < 0.2);
  }
  // The opponent's left fist (hand 0) flies at its head: seen reaction_frames later, it steps in.
  int stepped_in = -1;
  for (int f = 10; f < 10 + lv.reaction_frames + 2 && stepped_in < 0; ++f) {
    Screen s = f == 10 ? punchingScreen(w, 0, 0, 5.0) : Screen::of(w);
    s.frame = static_cast<std::uint32_t>(f);
    ai.decide(s, tasks, rail);
    if (rail > 0.5) stepped_in = f;
  }
  CHECK(stepped_in == 10 + lv.reaction_frames);
  // In reach, the counter: a punch at the head with its hand on that side (its right, hand 1).
  MatchState s = initialState(m, lv.strike_gap);
  s.frame = static_cast<std::uint32_t>(stepped_in + 5);  // a jump in frames: it sees this screen at once
  w.load(s);
  ai.decide(w, tasks, rail);
  CHECK(tasks[1].kind == TaskKind::Punch);
  CHECK(tasks[1].target == HitTarget::Head);
  CHECK(tasks[0].kind != TaskKind::Punch);
}

TEST_CASE("the AI commander strikes with one hand and covers with the other (strike_cover)", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai) level.cover_chance = 0.0, level.block_chance = 0.0, level.counter_wait = 0;
  for (double chance : {0.0, 1.0}) {
    INFO("strike_cover " << chance);
    m.ai[2].strike_cover = chance;
    World w(m);
    w.load(initialState(m, m.ai[2].strike_gap));  // in reach: it punches at once
    AiCommander ai(m, 1, 3, 9);
    FighterTasks tasks{};
    double rail = 0;
    ai.decide(w, tasks, rail);
    const int puncher = tasks[0].kind == TaskKind::Punch ? 0 : 1;
    REQUIRE(tasks[static_cast<std::size_t>(puncher)].kind == TaskKind::Punch);
    const Task& other = tasks[static_cast<std::size_t>(1 - puncher)];
    if (chance == 0.0) {
      CHECK(other.kind == TaskKind::Null);
      continue;
    }
    // The cover: 20 cm out from its head on the line to the opponent's shoulder facing that hand.
    REQUIRE(other.kind == TaskKind::Move);
    const Screen sc = Screen::of(w);
    const Eigen::Vector3d head = sc.fighters[1].head;
    const int their_hand = m.hand[static_cast<std::size_t>(puncher)];
    const auto shoulder =
        static_cast<std::size_t>(m.bones[static_cast<std::size_t>(m.bones[static_cast<std::size_t>(their_hand)].parent)].parent);
    const Eigen::Vector3d want = head + 0.2 * (sc.fighters[0].pivot[shoulder] - head).normalized();
    CHECK((other.position - want).norm() < 1e-9);
  }
}

TEST_CASE("the AI commander waits no longer than counter_wait for a counter", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai) level.cover_chance = 0.0, level.block_chance = 0.0, level.counter_wait = 12;
  World w(m);
  w.load(initialState(m, m.ai[2].home_gap));
  AiCommander ai(m, 1, 3, 9);
  FighterTasks tasks{};
  double rail = 0;
  int stepped_in = -1;
  for (int f = 0; f < 30 && stepped_in < 0; ++f) {
    Screen s = Screen::of(w);
    s.frame = static_cast<std::uint32_t>(f);
    ai.decide(s, tasks, rail);
    if (rail > 0.5) stepped_in = f;
  }
  CHECK(stepped_in == 12);  // due at frame 0, attacks at 12 without an opening
}

TEST_CASE("the AI commander ignores fists that are slow or fly elsewhere", "[ai]") {
  Model m = test::builtinModel();
  for (auto& level : m.ai)
    level.cover_chance = 0.0, level.strike_cover = 0.0, level.block_chance = 1.0;  // a Move here is a block
  World w(m);
  w.load(initialState(m, 0.76));
  AiCommander ai(m, 1, 3, 9);
  FighterTasks tasks{};
  double rail = 0;
  for (int f = 0; f < 6; ++f) {
    Screen s = f % 2 ? punchingScreen(w, 0, 0, 0.5)    // too slow for a punch
                     : punchingScreen(w, 0, 1, -5.0);  // pulling back
    s.frame = static_cast<std::uint32_t>(f);
    ai.decide(s, tasks, rail);
  }
  CHECK_FALSE(moves(tasks));
  CHECK(ai.punchesSeen() == 0);
}

TEST_CASE("an AI decides from the screen alone: the same screens without the opponent's tasks give the same decisions", "[ai]") {
  // A player (fighter 0) punches at the level-3 AI in a local match; a second AI, fed only
  // the screens of that match (no tasks exist for it), must decide exactly as the session's.
  Model m = test::builtinModel();
  m.ai[2].block_chance = 1.0;  // every punch it sees is a decision to make
  LocalSessionConfig cfg;
  cfg.ai_level = 3;
  cfg.seed = 4;
  cfg.wall_clock_cap = false;
  cfg.threads = 2;
  LocalSession session(m, cfg);
  const TaskLifecycle life(m);
  AiCommander shadow(m, 1, 3, aiSeed(cfg.seed, 1));
  World w(m);
  FighterTasks tasks{};
  double rail = 0;
  w.load(session.current());
  shadow.decide(w, tasks, rail);
  int differing = 0, blocks = 0;
  for (int f = 0; f < 45; ++f) {
    if (f % 12 == 2) session.setTask((f / 12) % 2, Task::punch(f % 24 < 12 ? HitTarget::Head : HitTarget::Chest));
    REQUIRE(session.stepBlocking());
    const MatchState& s = session.current();
    life.expire(tasks, s.fighters[1], s.frame);
    w.load(s);
    shadow.decide(w, tasks, rail);
    differing += !(tasks == session.tasks()[1]);
    blocks += moves(tasks);
  }
  CHECK(differing == 0);
  CHECK(shadow.punchesSeen() > 0);  // the punches were seen, from the motion alone
  CHECK(blocks > 0);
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
  ai.decide(w, tasks, rail);
  const Eigen::Vector3d head = w.boneCenter(1, m.head);
  int covers = 0;
  for (int h = 0; h < 2; ++h) {
    const Task& t = tasks[static_cast<std::size_t>(h)];
    if (t.kind != TaskKind::Move) continue;
    ++covers;
    // On the line from its head to the opponent's shoulder on that side, 20 cm out.
    const int shoulder =
        m.bones[static_cast<std::size_t>(m.bones[static_cast<std::size_t>(m.hand[static_cast<std::size_t>(1 - h)])].parent)]
            .parent;
    const Eigen::Vector3d line = (w.bonePose(0, shoulder).position - head).normalized();
    CHECK((t.position - (head + 0.2 * line)).norm() < 0.02);
  }
  CHECK(covers == 1);  // the punching hand keeps punching
  CHECK(tasks[0].kind == TaskKind::Punch);

  // With no chance of covering, the free hands stay free.
  for (auto& level : m.ai) level.cover_chance = 0.0, level.strike_cover = 0.0;
  AiCommander idle(m, 1, 3, 5);
  FighterTasks none{};
  idle.decide(w, none, rail);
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

TEST_CASE("the AI levels keep their characters in order: each higher level plans more, reacts sooner and punches more often",
          "[ai]") {
  const Model& m = test::builtinModel();
  for (std::size_t l = 1; l < m.ai.size(); ++l) {
    INFO("level " << l << " against level " << l + 1);
    CHECK(m.ai[l].generations > m.ai[l - 1].generations);
    CHECK(m.ai[l].reaction_frames < m.ai[l - 1].reaction_frames);
    CHECK(m.ai[l].punch_interval < m.ai[l - 1].punch_interval);
  }
}
