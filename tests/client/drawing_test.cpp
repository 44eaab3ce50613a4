// The pure parts of drawing: capsule meshes, the HUD's highlight rule, effects, hit sounds,
// game-speed steps and the controls help.

#include <catch2/catch.hpp>
#include <cmath>

#include "../support.h"
#include "client/capsule_mesh.h"
#include "client/effects.h"
#include "client/game_speed.h"
#include "client/help_text.h"
#include "client/highlights.h"
#include "client/hit_sound.h"
#include "client/hud.h"

using namespace kumite;
using namespace kumite::client;
using Eigen::Vector3d;

TEST_CASE("capsule meshes lie on the capsule surface with outward unit normals", "[drawing]") {
  const Capsule c{{0.1, 0.2, 0.3}, {0.1, 0.5, 0.7}, 0.05};
  Mesh m;
  appendCapsule(m, c, 12, 3);
  const std::size_t n = m.positions.size() / 3;
  REQUIRE(n == std::size_t{2} * (3 + 1) * (12 + 1));
  CHECK(m.normals.size() == m.positions.size());
  CHECK(m.indices.size() == std::size_t{6} * 12 * (2 * (3 + 1) - 1));
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3d p(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]);
    const Vector3d nn(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
    CHECK(segmentDistance(p, p, c.a, c.b) == Approx(c.radius).margin(1e-6));
    CHECK(nn.norm() == Approx(1).margin(1e-6));
  }
  for (std::uint32_t i : m.indices) CHECK(i < n);
  // Counter-clockwise from outside: each proper triangle's face normal points away from the axis.
  int outward = 0, proper = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    Vector3d v[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t i = m.indices[t + std::size_t(k)];
      v[k] = Vector3d(m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]);
    }
    const Vector3d face = (v[1] - v[0]).cross(v[2] - v[0]);
    if (face.norm() < 1e-9) continue;  // the sliver at a pole
    ++proper;
    const Vector3d centre = (v[0] + v[1] + v[2]) / 3;
    const Vector3d axis = (c.b - c.a).normalized();
    const Vector3d foot = c.a + axis * std::clamp((centre - c.a).dot(axis), 0.0, (c.b - c.a).norm());
    outward += face.dot(centre - foot) > 0;
  }
  CHECK(outward == proper);
  // Appending a second capsule offsets its indices.
  appendCapsule(m, c, 12, 3);
  CHECK(m.indices.back() >= n);
}

TEST_CASE("highlights: punch hand and target green while under way, hit target red for a while", "[drawing]") {
  const Model& m = test::builtinModel();
  MatchState s = initialState(m);
  s.frame = 100;
  std::array<FighterTasks, 2> tasks{};
  tasks[0][1] = Task::punch(HitTarget::Head, 95);
  tasks[1][0] = Task::punch(HitTarget::Chest, 95);  // the opponent's task is not shown
  BoneGlows g = boneGlows(m, s, tasks, 0, 4);
  CHECK(g[0][std::size_t(m.hand[1])] == Glow::Punch);
  CHECK(g[1][std::size_t(m.head)] == Glow::Punch);
  CHECK(g[0][std::size_t(m.hand[0])] == Glow::None);
  CHECK(g[1][std::size_t(m.hand[0])] == Glow::None);
  CHECK(g[0][std::size_t(m.torso)] == Glow::None);
  // A hit by fighter 0 on the head three frames ago: red, over the green.
  s.fighters[0].hands[1].last_hit_frame = 97;
  s.fighters[0].hands[1].last_hit_target = HitTarget::Head;
  g = boneGlows(m, s, tasks, 0, 4);
  CHECK(g[1][std::size_t(m.head)] == Glow::Hit);
  // A hit on fighter 0's chest by fighter 1.
  s.fighters[1].hands[0].last_hit_frame = 99;
  s.fighters[1].hands[0].last_hit_target = HitTarget::Chest;
  g = boneGlows(m, s, tasks, 0, 4);
  CHECK(g[0][std::size_t(m.torso)] == Glow::Hit);
  // Long enough ago: no longer red.
  s.frame = 110;
  g = boneGlows(m, s, tasks, 0, 4);
  CHECK(g[1][std::size_t(m.head)] == Glow::Punch);
  CHECK(g[0][std::size_t(m.torso)] == Glow::None);
}

TEST_CASE("a hit glows for the same wall time at every game speed", "[drawing]") {
  const double dt = 1.0 / 30;
  CHECK(framesForWallTime(0.6, 1.0, dt) == 18);
  CHECK(framesForWallTime(0.6, 0.2, dt) == 4);
  CHECK(framesForWallTime(0.6, 0.12, dt) == 3);
  CHECK(framesForWallTime(0.01, 0.12, dt) == 1);
}

TEST_CASE("hit effects burst, rise and fade", "[drawing]") {
  Effects fx;
  fx.hit({0, 0, 1.5}, 8, {255, 0, 0}, {255, 255, 0}, 7);
  REQUIRE_FALSE(fx.particles().empty());
  REQUIRE(fx.popups().size() == 1);
  CHECK(fx.popups()[0].points == 8);
  CHECK(fx.flash() > 0);
  const std::size_t n = fx.particles().size();
  Effects again;
  again.hit({0, 0, 1.5}, 8, {255, 0, 0}, {255, 255, 0}, 7);
  CHECK(again.particles()[3].velocity == fx.particles()[3].velocity);  // seeded: repeatable
  fx.update(0.2);
  CHECK(fx.flash() < 0.2);
  CHECK(fx.particles().size() == n);
  CHECK(fx.popups()[0].rise() > 0.08);
  fx.update(2);
  CHECK(fx.particles().empty());
  CHECK(fx.popups().empty());
  CHECK(fx.flash() == 0);
}

TEST_CASE("a blocked fist shows \"blocked\" once, counted from the states the client sees", "[drawing][block]") {
  Effects fx;
  fx.blocked({0.3, 0, 1.4}, {200, 200, 255});
  REQUIRE(fx.popups().size() == 1);
  CHECK(fx.popups()[0].points == 0);  // the HUD draws "blocked" for it
  CHECK(fx.particles().empty());
  CHECK(fx.flash() == 0);
  fx.update(1.0);
  CHECK(fx.popups().empty());

  BlockWatch watch;
  MatchState s;
  s.frame = 10;
  s.fighters[0].hands[0].last_blocked_frame = 8;  // joined mid-match: an old block is not news
  CHECK(watch.update(s).empty());
  s.frame = 14;  // the client skipped frames: a block during any of them shows
  s.fighters[1].hands[0].last_blocked_frame = 12;
  CHECK(watch.update(s) == std::vector<std::pair<int, int>>{{1, 0}});
  s.frame = 15;
  CHECK(watch.update(s).empty());  // the same block is not shown twice
  s.fighters[0].hands[1].last_blocked_frame = 14;
  s.fighters[1].hands[0].last_blocked_frame = 14;
  CHECK(watch.update(s) == std::vector<std::pair<int, int>>{{0, 1}, {1, 0}});
  // A state from an earlier frame (a new match, an instant replay) starts afresh: blocks
  // already in it are not new.
  s.frame = 3;
  s.fighters[0].hands[1].last_blocked_frame = 2;
  CHECK(watch.update(s).empty());
  s.frame = 5;
  s.fighters[0].hands[1].last_blocked_frame = 4;
  CHECK(watch.update(s) == std::vector<std::pair<int, int>>{{0, 1}});
}

TEST_CASE("hit sounds are short, loud enough, decaying and heavier for harder hits", "[drawing]") {
  const auto rms = [](const std::vector<std::int16_t>& s, std::size_t from, std::size_t to) {
    double sum = 0;
    for (std::size_t i = from; i < to; ++i) sum += double(s[i]) * s[i];
    return std::sqrt(sum / double(to - from));
  };
  const auto light = synthHit(0.1, 44100, 1), heavy = synthHit(1.0, 44100, 1);
  REQUIRE(light.size() == heavy.size());
  CHECK(double(light.size()) / 44100 == Approx(0.32).margin(0.01));
  const std::size_t tenth = heavy.size() / 10;
  CHECK(rms(heavy, 0, tenth) > 3000);
  CHECK(rms(heavy, heavy.size() - tenth, heavy.size()) < rms(heavy, 0, tenth) / 20);
  CHECK(rms(heavy, 0, tenth) > rms(light, 0, tenth));
  CHECK(std::abs(heavy[0]) < 200);  // no click at the start
  CHECK(synthHit(1.0, 44100, 1) == heavy);
  HitSounds muted(false);
  CHECK_FALSE(muted.available());
  muted.play(5, true);  // a no-op, not a crash
}

TEST_CASE("game speed keys and steps", "[drawing]") {
  CHECK(speedForKey(1) == 0.12);
  CHECK(speedForKey(2) == 0.16);
  CHECK(speedForKey(3) == 0.2);
  CHECK(speedForKey(6) == 1.0);
  CHECK_FALSE(speedForKey(0));
  CHECK_FALSE(speedForKey(7));
  CHECK(stepSpeed(0.2, +1) == 0.35);
  CHECK(stepSpeed(0.2, -1) == 0.16);
  CHECK(stepSpeed(1.0, +1) == 1.0);
  CHECK(stepSpeed(0.12, -1) == 0.12);
  CHECK(stepSpeed(0.25, -1) == 0.2);  // between steps
}

TEST_CASE("the help names the hands as the buttons are set", "[drawing]") {
  const auto normal = controlsHelp(false), swapped = controlsHelp(true);
  CHECK(normal[0].first == "Left / Right click head or chest");
  CHECK(swapped[0].first == "Right / Left click head or chest");
  CHECK(normal[0].second == swapped[0].second);
  CHECK(taskLabel(Task::punch(HitTarget::Chest, 0)) == "punch chest");
  CHECK(taskLabel(Task{}) == "guard");
}
