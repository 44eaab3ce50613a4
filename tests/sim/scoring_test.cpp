// Hits and score: closing-speed threshold, points rising with speed, one score per contact,
// separation before a new hit, match end.

#include "kumite/sim/scoring.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/world.h"
#include "strike.h"

using namespace kumite;

TEST_CASE("hitPoints is 0 below the threshold, rises with speed and is capped", "[score]") {
  const ScoreParams& r = test::builtinModel().score;
  CHECK(hitPoints(r, 0.0) == 0);
  CHECK(hitPoints(r, r.hit_speed_min - 1e-9) == 0);
  CHECK(hitPoints(r, r.hit_speed_min) == r.points_min);
  CHECK(hitPoints(r, r.hit_speed_full) == r.points_max);
  CHECK(hitPoints(r, 100.0) == r.points_max);
  int last = 0;
  for (double v = r.hit_speed_min; v < r.hit_speed_full + 1; v += 0.05) {
    const int p = hitPoints(r, v);
    CHECK(p >= last);
    last = p;
  }
}

TEST_CASE("a hand still recovering from its last hit scores in proportion to the time it had", "[score]") {
  ScoreParams r = test::builtinModel().score;
  r.recovery_frames = 60;
  r.recovery_power = 1;  // in proportion (the default, 2, is tested below)
  const double fast = r.hit_speed_full;
  CHECK(hitPoints(r, fast, -1) == r.points_max);  // its first hit
  CHECK(hitPoints(r, fast, 60) == r.points_max);  // recovered
  CHECK(hitPoints(r, fast, 600) == r.points_max);
  CHECK(hitPoints(r, fast, 30) == 5);  // half recovered: half the points
  CHECK(hitPoints(r, fast, 12) == 2);
  CHECK(hitPoints(r, fast, 1) == r.points_min);  // never below the minimum
  CHECK(hitPoints(r, 0.5, 30) == 0);             // too slow scores nothing, as before
  r.recovery_frames = 0;                         // off
  CHECK(hitPoints(r, fast, 1) == r.points_max);
}

TEST_CASE("with recovery_power 2 quick hits score less in total than one well-timed hit", "[score]") {
  ScoreParams r = test::builtinModel().score;
  r.recovery_frames = 60;
  r.recovery_power = 2;
  const double fast = r.hit_speed_full;
  CHECK(hitPoints(r, fast, 60) == r.points_max);  // recovered: full points, as with power 1
  CHECK(hitPoints(r, fast, -1) == r.points_max);
  CHECK(hitPoints(r, fast, 30) == 3);                          // half recovered: 10 * 0.5^2 = 2.5, rounded
  CHECK(hitPoints(r, fast, 12) == r.points_min);               // 10 * 0.2^2 = 0.4: the minimum
  CHECK(5 * hitPoints(r, fast, 12) < hitPoints(r, fast, 60));  // five hits in 60 frames against one
  r.recovery_power = 1;
  CHECK(5 * hitPoints(r, fast, 12) == hitPoints(r, fast, 60));  // power 1: volume costs nothing
}

TEST_CASE("recovery counts from the same hand's last hit, or with recovery_scope = fighter from either hand's", "[score]") {
  ScoreParams r = test::builtinModel().score;
  const std::array<std::int32_t, 2> last{40, 100};  // left hand hit at frame 40, right at 100
  r.recovery_per_fighter = false;
  CHECK(recoveryStart(r, last, 0) == 40);
  CHECK(recoveryStart(r, last, 1) == 100);
  CHECK(recoveryStart(r, {-1, -1}, 0) == -1);  // never hit
  r.recovery_per_fighter = true;               // alternating hands no longer dodges the rule
  CHECK(recoveryStart(r, last, 0) == 100);
  CHECK(recoveryStart(r, last, 1) == 100);
  CHECK(recoveryStart(r, {-1, 7}, 0) == 7);
  CHECK(recoveryStart(r, {-1, -1}, 1) == -1);
}

TEST_CASE("decideResult: first to the winning score wins, both on one frame compares, equal draws", "[score]") {
  const ScoreParams& r = test::builtinModel().score;
  const int win = r.points_to_win;
  CHECK(decideResult(r, win - 1, win - 1) == MatchResult::Running);
  CHECK(decideResult(r, win, 0) == MatchResult::FirstWins);
  CHECK(decideResult(r, 3, win + 2) == MatchResult::SecondWins);
  CHECK(decideResult(r, win + 5, win + 2) == MatchResult::FirstWins);
  CHECK(decideResult(r, win + 1, win + 4) == MatchResult::SecondWins);
  CHECK(decideResult(r, win + 3, win + 3) == MatchResult::Draw);
}

TEST_CASE("a fast hand on the head scores; a slow touch does not", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(test::strikeState(m, HitTarget::Head, 5.0));
  auto hits = test::holdAndStep(w, 6);
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].fighter == 0);
  CHECK(hits[0].hand == 1);
  CHECK(hits[0].target == HitTarget::Head);
  CHECK(hits[0].points == hitPoints(m.score, hits[0].speed));
  CHECK(w.score(0) == hits[0].points);
  const MatchState s = w.save();
  CHECK(s.fighters[0].hands[1].last_hit_points == hits[0].points);
  CHECK(s.fighters[0].hands[1].last_hit_target == HitTarget::Head);
  CHECK(s.fighters[0].hits == 1);

  w.load(test::strikeState(m, HitTarget::Head, 0.8));
  hits = test::holdAndStep(w, 6);
  CHECK(hits.empty());
  CHECK(w.score(0) == 0);
  CHECK(w.save().fighters[0].hands[1].touching);
}

TEST_CASE("a hand on the chest scores as a chest hit", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(test::strikeState(m, HitTarget::Chest, 5.0));
  const auto hits = test::holdAndStep(w, 6);
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].target == HitTarget::Chest);
}

TEST_CASE("points rise with the closing speed of the impact", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  int last_points = 0;
  double last_speed = 0;
  std::vector<int> points;
  for (double v : {2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0}) {
    w.load(test::strikeState(m, HitTarget::Head, v));
    const auto hits = test::holdAndStep(w, 6);
    INFO("rail speed " << v);
    REQUIRE(hits.size() == 1);
    CHECK(hits[0].speed > last_speed);
    CHECK(hits[0].speed == Approx(v).epsilon(0.3));
    CHECK(hits[0].points >= last_points);
    last_points = hits[0].points;
    last_speed = hits[0].speed;
    points.push_back(hits[0].points);
  }
  CHECK(points.front() < points.back());
}

TEST_CASE("one contact scores once: a hand pressing on keeps its single hit", "[score]") {
  // Full strength after the hit (recovery_torque off): the arm must stay on the head, not be
  // pushed off by the rail as a recovering arm is, to test one contact.
  Model m = test::builtinModel();
  m.score.recovery_torque = 1;
  World w(m);
  w.load(test::strikeState(m, HitTarget::Head, 5.0));
  const auto hits = test::holdAndStep(w, 30);  // the rail keeps pushing in
  CHECK(hits.size() == 1);
}

TEST_CASE("a new hit needs the hand to separate first", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  // Still touching (within the separation distance) from an earlier contact: no new score.
  MatchState s = test::strikeState(m, HitTarget::Head, 5.0, m.score.separation_distance / 2);
  s.fighters[0].hands[1].touching = true;
  w.load(s);
  CHECK(test::holdAndStep(w, 6).empty());
  // Marked touching but farther than the separation distance: it separates, then scores.
  s = test::strikeState(m, HitTarget::Head, 5.0, m.score.separation_distance + 0.08);  // > one substep of travel beyond it
  s.fighters[0].hands[1].touching = true;
  w.load(s);
  CHECK(test::holdAndStep(w, 6).size() == 1);
}

TEST_CASE("the match ends at the winning score and stepping stops", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  MatchState s = test::strikeState(m, HitTarget::Head, 6.0);
  s.fighters[0].score = m.score.points_to_win - 1;
  w.load(s);
  bool over = false;
  for (int i = 0; i < 6 && !over; ++i) over = w.step(s.fighters[0].action, s.fighters[1].action).match_over;
  REQUIRE(over);
  CHECK(w.result() == MatchResult::FirstWins);
  const auto before = w.save().toBytes(m);
  const FrameEvents ev = w.step(s.fighters[0].action, s.fighters[1].action);
  CHECK_FALSE(ev.stepped);
  CHECK(w.save().toBytes(m) == before);
}

TEST_CASE("both fighters at the winning score on one frame: equal scores draw", "[score]") {
  const Model& m = test::builtinModel();
  World w(m);
  MatchState s = initialState(m);
  s.fighters[0].score = m.score.points_to_win;
  s.fighters[1].score = m.score.points_to_win;
  w.load(s);
  CHECK(w.step(Action::guard(m), Action::guard(m)).match_over);
  CHECK(w.result() == MatchResult::Draw);
  s.fighters[1].score += 1;
  w.load(s);
  w.step(Action::guard(m), Action::guard(m));
  CHECK(w.result() == MatchResult::SecondWins);
}
