// MatchState bytes: round trip, hash sensitivity to every field, refusal of bad bytes.

#include "kumite/sim/match_state.h"

#include <catch2/catch.hpp>
#include <functional>

#include "../support.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

// A state from the middle of a match: every field holds something non-trivial.
MatchState busyState() {
  const Model& m = test::builtinModel();
  World w(m);
  for (int i = 0; i < 120; ++i)
    w.step(scenarioAction(m, Scenario::Random, 3, 0, w.frame()), scenarioAction(m, Scenario::Random, 3, 1, w.frame()));
  MatchState s = w.save();
  s.fighters[0].score = 17;
  s.fighters[1].hits = 2;
  s.fighters[1].hands[1].last_hit_frame = 42;
  s.fighters[1].hands[1].last_hit_points = 7;
  s.fighters[1].hands[1].last_hit_target = HitTarget::Head;
  s.fighters[0].hands[0].last_blocked_frame = 40;
  s.fighters[0].arm_weak_until[1] = static_cast<std::int32_t>(s.frame) + 3;
  s.fighters[0].crouch_pos = -0.05;  // one rising, one half-way down and still going
  s.fighters[0].crouch_vel = 0.3;
  s.fighters[1].crouch_pos = -0.125;
  s.fighters[1].crouch_vel = -0.75;
  s.fighters[1].action.crouch = -Action::kCrouchScale;
  return s;
}

}  // namespace

TEST_CASE("state bytes round-trip to the same state and the same bytes", "[state]") {
  const Model& m = test::builtinModel();
  const MatchState s = busyState();
  const auto bytes = s.toBytes(m);
  const MatchState back = MatchState::fromBytes(bytes, m);
  CHECK(back == s);
  CHECK(back.toBytes(m) == bytes);
  CHECK(back.hash(m) == s.hash(m));
}

TEST_CASE("changing any single field of a state changes its hash", "[state]") {
  const Model& m = test::builtinModel();
  const MatchState base = busyState();
  const std::uint64_t h = base.hash(m);
  std::vector<std::pair<std::string, std::function<void(MatchState&)>>> edits = {
      {"frame", [](MatchState& s) { s.frame += 1; }},
      {"start_distance", [](MatchState& s) { s.start_distance = std::nextafter(s.start_distance, 10.0); }},
      {"result", [](MatchState& s) { s.result = MatchResult::Draw; }},
  };
  for (std::size_t f = 0; f < 2; ++f) {
    const std::string p = "fighters[" + std::to_string(f) + "].";
    edits.push_back(
        {p + "rail_pos", [f](MatchState& s) { s.fighters[f].rail_pos = std::nextafter(s.fighters[f].rail_pos, 1.0); }});
    edits.push_back(
        {p + "rail_vel", [f](MatchState& s) { s.fighters[f].rail_vel = std::nextafter(s.fighters[f].rail_vel, 1.0); }});
    edits.push_back(
        {p + "crouch_pos", [f](MatchState& s) { s.fighters[f].crouch_pos = std::nextafter(s.fighters[f].crouch_pos, -1.0); }});
    edits.push_back(
        {p + "crouch_vel", [f](MatchState& s) { s.fighters[f].crouch_vel = std::nextafter(s.fighters[f].crouch_vel, 1.0); }});
    for (std::size_t i = 0; i < base.fighters[f].joint_pos.size(); ++i)
      edits.push_back({p + "joint_pos[" + std::to_string(i) + "]",
                       [f, i](MatchState& s) { s.fighters[f].joint_pos[i] = std::nextafter(s.fighters[f].joint_pos[i], 2.0); }});
    for (std::size_t i = 0; i < base.fighters[f].joint_vel.size(); ++i)
      edits.push_back({p + "joint_vel[" + std::to_string(i) + "]", [f, i](MatchState& s) {
                         s.fighters[f].joint_vel[i] = std::nextafter(s.fighters[f].joint_vel[i], 100.0);
                       }});
    for (std::size_t i = 0; i < kActuatedDof; ++i)
      edits.push_back(
          {p + "action.target[" + std::to_string(i) + "]", [f, i](MatchState& s) { s.fighters[f].action.target[i] ^= 1; }});
    edits.push_back({p + "action.rail", [f](MatchState& s) { s.fighters[f].action.rail ^= 1; }});
    edits.push_back({p + "action.crouch", [f](MatchState& s) { s.fighters[f].action.crouch ^= 1; }});
    for (std::size_t hnd = 0; hnd < 2; ++hnd) {
      const std::string q = p + "hands[" + std::to_string(hnd) + "].";
      edits.push_back({q + "touching", [f, hnd](MatchState& s) { s.fighters[f].hands[hnd].touching ^= true; }});
      edits.push_back({q + "last_hit_frame", [f, hnd](MatchState& s) { s.fighters[f].hands[hnd].last_hit_frame += 1; }});
      edits.push_back({q + "last_hit_points", [f, hnd](MatchState& s) { s.fighters[f].hands[hnd].last_hit_points ^= 1; }});
      edits.push_back({q + "last_hit_target", [f, hnd](MatchState& s) {
                         auto& t = s.fighters[f].hands[hnd].last_hit_target;
                         t = t == HitTarget::Chest ? HitTarget::Head : HitTarget::Chest;
                       }});
      edits.push_back(
          {q + "last_blocked_frame", [f, hnd](MatchState& s) { s.fighters[f].hands[hnd].last_blocked_frame += 1; }});
    }
    edits.push_back({p + "score", [f](MatchState& s) { s.fighters[f].score += 1; }});
    edits.push_back({p + "hits", [f](MatchState& s) { s.fighters[f].hits += 1; }});
    for (std::size_t a = 0; a < 2; ++a)
      edits.push_back(
          {p + "arm_weak_until[" + std::to_string(a) + "]", [f, a](MatchState& s) { s.fighters[f].arm_weak_until[a] += 1; }});
  }
  for (const auto& [name, edit] : edits) {
    MatchState s = base;
    edit(s);
    INFO("field " << name);
    REQUIRE_FALSE(s == base);
    CHECK(s.hash(m) != h);
  }
  CHECK(edits.size() > 100);  // every joint coordinate of both fighters was covered
}

TEST_CASE("truncated state bytes are refused with an error", "[state]") {
  const Model& m = test::builtinModel();
  const auto bytes = busyState().toBytes(m);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    INFO("length " << n);
    CHECK_THROWS_AS(MatchState::fromBytes(std::span(bytes.data(), n), m), DecodeError);
  }
  auto longer = bytes;
  longer.push_back(0);
  CHECK_THROWS_WITH(MatchState::fromBytes(longer, m), Catch::Contains("trailing"));
}

TEST_CASE("corrupted state bytes never crash and are refused or decode to a different state", "[state]") {
  const Model& m = test::builtinModel();
  const MatchState s = busyState();
  const auto bytes = s.toBytes(m);
  int refused = 0;
  for (std::size_t i = 0; i < bytes.size(); ++i)
    for (std::uint8_t flip : {std::uint8_t{0x01}, std::uint8_t{0x80}, std::uint8_t{0xff}}) {
      auto bad = bytes;
      bad[i] ^= flip;
      try {
        const MatchState d = MatchState::fromBytes(bad, m);
        CHECK_FALSE(d == s);
      } catch (const DecodeError&) {
        ++refused;
      }
    }
  CHECK(refused > 0);
}

TEST_CASE("wrong magic, version or model hash is refused with the reason", "[state]") {
  const Model& m = test::builtinModel();
  const auto bytes = busyState().toBytes(m);
  auto bad = bytes;
  bad[0] = 'X';
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m), Catch::Contains("bad magic"));
  bad = bytes;
  bad[4] = static_cast<std::uint8_t>(MatchState::kVersion + 1);
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m), Catch::Contains("version"));
  // A state of the layout before arm hits (version 1) names both versions.
  bad = bytes;
  bad[4] = 1;
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m),
                    Catch::Contains("state version 1, this build reads " + std::to_string(MatchState::kVersion)) &&
                        Catch::Contains("older build"));
  // Nor is one of the layout before the crouch (version 2).
  bad = bytes;
  bad[4] = 2;
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m),
                    Catch::Contains("state version 2, this build reads 4") && Catch::Contains("older build"));
  // Nor is one of the layout before blocked punches (version 3).
  bad = bytes;
  bad[4] = 3;
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m),
                    Catch::Contains("state version 3, this build reads 4") && Catch::Contains("older build"));
  bad = bytes;
  bad[6] ^= 0x10;
  CHECK_THROWS_WITH(MatchState::fromBytes(bad, m), Catch::Contains("model hash"));
}

TEST_CASE("a state with a non-unit quaternion or NaN is refused", "[state]") {
  const Model& m = test::builtinModel();
  MatchState s = busyState();
  s.fighters[0].joint_pos[0] += 0.1;
  CHECK_THROWS_WITH(MatchState::fromBytes(s.toBytes(m), m), Catch::Contains("non-unit quaternion"));
  s = busyState();
  s.fighters[1].joint_vel[3] = std::nan("");
  CHECK_THROWS_WITH(MatchState::fromBytes(s.toBytes(m), m), Catch::Contains("non-finite"));
}

TEST_CASE("describeDifferences names the fields that differ and by how much", "[state]") {
  MatchState a = busyState();
  MatchState b = a;
  CHECK(describeDifferences(a, b).empty());
  b.fighters[1].joint_vel[2] += 1e-9;
  b.fighters[0].score += 3;
  const auto d = describeDifferences(a, b);
  REQUIRE(d.size() == 2);
  CHECK_THAT(d[0], Catch::Contains("fighters[0].score"));
  CHECK_THAT(d[1], Catch::Contains("fighters[1].joint_vel: 1 value"));
}
