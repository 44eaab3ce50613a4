// The state's field table and what is built on it: the text form, field-by-field
// differences, perturbations and the range checks of decoded states.

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>

#include "../support.h"
#include "kumite/sim/errors.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/state_diff.h"
#include "kumite/sim/state_fields.h"
#include "kumite/sim/state_text.h"
#include "kumite/sim/state_validation.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

MatchState midMatch(int frames = 90) {
  const Model& m = test::builtinModel();
  World w(m);
  w.load(initialState(m));
  for (int i = 0; i < frames; ++i)
    w.step(scenarioAction(m, Scenario::Random, 5, 0, w.frame()), scenarioAction(m, Scenario::Random, 5, 1, w.frame()));
  return w.save();
}

}  // namespace

TEST_CASE("the field table covers every byte of the state's bytes", "[state_fields]") {
  // A field added to MatchState but not to the table leaves bytes no field changes.
  const Model& m = test::builtinModel();
  const MatchState s = midMatch();
  const auto base = s.toBytes(m);
  std::set<std::size_t> touched;
  for (const StateField& f : stateFields(s, m)) {
    // Values that between them change every byte of the field's encoding.
    const std::vector<double> values = f.integer ? std::vector<double>{0, 1, 2, 255, 65535, 2147483647.0, 4294967295.0, -1}
                                                 : std::vector<double>{0.5, -1.2345e200, 3.3e-300, 7.0};
    bool changed = false;
    for (double v : values) {
      MatchState t = s;
      try {
        setStateField(t, m, f.key, v);
      } catch (const std::invalid_argument&) {
        continue;  // the field cannot hold this one
      }
      const auto bytes = t.toBytes(m);
      REQUIRE(bytes.size() == base.size());
      for (std::size_t i = 0; i < bytes.size(); ++i)
        if (bytes[i] != base[i]) {
          touched.insert(i);
          changed = true;
        }
    }
    INFO(f.key);
    CHECK(changed);
  }
  // Not fields: magic (4), version (2), model hash (8) and each fighter's two u16 counts.
  CHECK(touched.size() == base.size() - 14 - std::size_t{2} * 2 * 2);
}

TEST_CASE("field keys name fighter, bone and quantity", "[state_fields]") {
  const Model& m = test::builtinModel();
  const auto fields = stateFields(midMatch(), m);
  std::set<std::string> keys;
  for (const StateField& f : fields) CHECK(keys.insert(f.key).second);  // unique
  CHECK(keys.count("f1.upper_arm_r.vel.y"));
  CHECK(keys.count("f0.torso.q.w"));
  CHECK(keys.count("f0.forearm_l.angle"));
  CHECK(keys.count("f1.rail.pos"));
  CHECK(keys.count("f0.left_hand.touching"));
  const auto it = std::find_if(fields.begin(), fields.end(), [](const StateField& f) { return f.key == "f1.upper_arm_r.vel.y"; });
  REQUIRE(it != fields.end());
  CHECK(it->fighter == 1);
  CHECK(it->part == "upper_arm_r");
  CHECK(it->quantity == "angular velocity y");
  CHECK(it->unit == "rad/s");
  CHECK(it->path.rfind("fighters[1].joint_vel[", 0) == 0);
}

TEST_CASE("the text form gives back exactly the same state", "[state_text]") {
  const Model& m = test::builtinModel();
  const MatchState s = midMatch();
  const std::string text = stateText(s, m);
  CHECK(parseStateText(text, m) == s);
  CHECK(parseStateText(text, m).hash(m) == s.hash(m));
  CHECK_THAT(text, Catch::Contains("f0.rail.pos = "));
}

TEST_CASE("the text form refuses unknown, repeated and missing fields and bad numbers", "[state_text]") {
  const Model& m = test::builtinModel();
  const std::string text = stateText(midMatch(), m);
  CHECK_THROWS_WITH(parseStateText(text + "f9.nose = 1\n", m), Catch::Contains("f9.nose"));
  CHECK_THROWS_WITH(parseStateText(text + "frame = 3\n", m), Catch::Contains("given twice"));
  const auto at = text.find("f1.score = ");
  CHECK_THROWS_WITH(parseStateText(text.substr(0, at) + text.substr(text.find('\n', at) + 1), m),
                    Catch::Contains("'f1.score' is missing"));
  std::string bad = text;
  bad.replace(text.find("= ", text.find("f0.rail.vel")) + 2, 1, "x");
  CHECK_THROWS_WITH(parseStateText(bad, m), Catch::Contains("not a finite number"));
}

TEST_CASE("differences are listed field by field, whole numbers first, then largest first", "[state_diff]") {
  const Model& m = test::builtinModel();
  const MatchState a = midMatch();
  MatchState b = a;
  CHECK(stateDifferences(a, b, m).empty());
  b.fighters[1].joint_vel[2] += 1e-9;
  b.fighters[0].rail_pos += 1e-3;
  b.fighters[1].score += 2;
  const auto d = stateDifferences(a, b, m);
  REQUIRE(d.size() == 3);
  CHECK(d[0].field.key == "f1.score");
  CHECK(d[1].field.key == "f0.rail.pos");
  CHECK(d[2].field.fighter == 1);
  CHECK(d[2].size() == Approx(1e-9).margin(1e-12));
  const std::string line = describeDifference(d[1]);
  CHECK_THAT(line, Catch::Contains("f0.rail.pos (fighter 0, rail, position)"));
  CHECK_THAT(line, Catch::Contains(" vs "));
  CHECK_THAT(line, Catch::Contains(" m)"));
  const auto lines = describeDifferences(a, b, m, 2);
  REQUIRE(lines.size() == 3);
  CHECK_THAT(lines[2], Catch::Contains("1 more"));
}

TEST_CASE("a signed zero differs from zero, as in the hash", "[state_diff]") {
  const Model& m = test::builtinModel();
  MatchState a = initialState(m);
  MatchState b = a;
  a.fighters[0].rail_vel = 0.0;
  b.fighters[0].rail_vel = -0.0;
  CHECK(a.hash(m) != b.hash(m));
  CHECK(stateDifferences(a, b, m).size() == 1);
}

TEST_CASE("the drift between two states is measured on the bodies in mm", "[state_diff]") {
  const Model& m = test::builtinModel();
  const MatchState a = midMatch();
  MatchState b = a;
  b.fighters[1].rail_pos += 0.002;
  const DriftSize d = driftSize(a, b, m);
  CHECK(d.position_mm == Approx(2.0).margin(1e-6));
  CHECK_THAT(d.position_where, Catch::Contains("fighter 1"));
}

TEST_CASE("a perturbation names its field and keeps quaternions unit", "[state_fields]") {
  const Model& m = test::builtinModel();
  MatchState s = midMatch();
  const MatchState before = s;
  const StateField f = perturbStateField(s, m, "f1.upper_arm_r.vel.y", 1e-6);
  CHECK(f.key == "f1.upper_arm_r.vel.y");
  const auto d = stateDifferences(before, s, m);
  REQUIRE(d.size() == 1);
  CHECK(d[0].field.key == "f1.upper_arm_r.vel.y");
  CHECK(d[0].size() == Approx(1e-6).epsilon(1e-6));
  s = before;
  perturbStateField(s, m, "f0.torso.q.x", 1e-3);
  CHECK_NOTHROW(MatchState::fromBytes(s.toBytes(m), m));
  s = before;
  perturbStateField(s, m, "f0.score", 0.2);  // integers move by at least one
  CHECK(s.fighters[0].score == before.fighters[0].score + 1);
  CHECK_THROWS_AS(perturbStateField(s, m, "f0.nose", 1), std::invalid_argument);
}

TEST_CASE("perturbations parse from FIELD:EPS[:FRAME] with readable refusals", "[state_fields]") {
  const Model& m = test::builtinModel();
  const FieldPerturbation p = parseFieldPerturbation("f1.rail.vel:1e-6:120", m, true);
  CHECK(p.key == "f1.rail.vel");
  CHECK(p.eps == 1e-6);
  CHECK(p.frame == 120);
  CHECK(parseFieldPerturbation("f1.rail.vel:0.5", m, false).frame == -1);
  CHECK_THROWS_WITH(parseFieldPerturbation("f1.rail.vel:0.5", m, true), Catch::Contains("no frame"));
  CHECK_THROWS_WITH(parseFieldPerturbation("f1.nose:0.5:3", m, true), Catch::Contains("f1.nose"));
  CHECK_THROWS_WITH(parseFieldPerturbation("f1.rail.vel:abc:3", m, true), Catch::Contains("abc"));
  CHECK_THROWS_WITH(parseFieldPerturbation("f1.rail.vel:nan:3", m, true), Catch::Contains("finite"));
  CHECK_THROWS_WITH(parseFieldPerturbation("f1.rail.vel:1:-3", m, true), Catch::Contains("frame"));
}

TEST_CASE("decoded states refuse NaN, infinity and out-of-range values in every real field", "[state_validation]") {
  const Model& m = test::builtinModel();
  const MatchState s = midMatch();
  REQUIRE_NOTHROW(MatchState::fromBytes(s.toBytes(m), m));
  REQUIRE_NOTHROW(validateState(s, m, "test"));
  int refused = 0, fields = 0;
  for (const StateField& f : stateFields(s, m)) {
    if (f.integer) continue;
    ++fields;
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1e6, -1e6}) {
      MatchState t = s;
      setStateField(t, m, f.key, bad);
      INFO(f.key << " = " << bad);
      try {
        MatchState::fromBytes(t.toBytes(m), m);
        FAIL("accepted");
      } catch (const DecodeError& e) {
        ++refused;
        // Quaternion components may be refused as a whole quaternion; every other field by name.
        // (fromBytes' own older checks name a field by its quantity)
        if (f.quantity.rfind("quaternion", 0) != 0 && std::isfinite(bad))
          CHECK_THAT(e.what(), Catch::Contains(f.key) || Catch::Contains(f.quantity));
      }
    }
  }
  CHECK(refused == 4 * fields);
}

TEST_CASE("decoded states refuse out-of-range whole-number fields by name", "[state_validation]") {
  const Model& m = test::builtinModel();
  const MatchState s = midMatch();
  for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{{"f0.score", 1e6},
                                                                              {"f1.left_hand.last_hit_frame", s.frame + 5.0},
                                                                              {"f1.right_hand.last_hit_points", 200},
                                                                              {"f0.hits", 60000},
                                                                              {"f1.right_arm.weak_until", s.frame + 1000.0},
                                                                              {"f0.left_arm.weak_until", -1}}) {
    MatchState t = s;
    setStateField(t, m, key, value);
    INFO(key);
    CHECK_THROWS_WITH(MatchState::fromBytes(t.toBytes(m), m), Catch::Contains(key));
  }
}

TEST_CASE("decoded states take every joint target an action can hold, past the joint limits too", "[state_validation]") {
  const Model& m = test::builtinModel();
  for (const double value : {-32767.0, 32767.0}) {
    MatchState t = midMatch();
    setStateField(t, m, "f0.torso.target.y", value);
    setStateField(t, m, "f1.upper_arm_l.target.x", value);
    INFO(value);
    CHECK(MatchState::fromBytes(t.toBytes(m), m) == t);
  }
}

TEST_CASE("state files are read as bytes or as text", "[state_text]") {
  const Model& m = test::builtinModel();
  test::ScratchDir dir;
  const MatchState s = midMatch();
  const auto bytes = s.toBytes(m);
  std::ofstream(dir.path() / "s.kms", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  writeStateText(dir.path() / "s.txt", s, m);
  CHECK(readStateFile(dir.path() / "s.kms", m) == s);
  CHECK(readStateFile(dir.path() / "s.txt", m) == s);
  CHECK_THROWS_AS(readStateFile(dir.path() / "missing", m), std::runtime_error);
}
