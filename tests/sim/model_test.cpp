// Loading and validating the character model and parameters.

#include "kumite/sim/model.h"

#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/errors.h"

using namespace kumite;
using kumite::test::ScratchDir;

TEST_CASE("the built-in model has the paper's 9 bones and 16 actuated DOF", "[model]") {
  const Model& m = test::builtinModel();
  REQUIRE(m.bones.size() == 9);
  int dof = 0;
  for (const auto& b : m.bones) dof += actuatedDof(b.joint);
  REQUIRE(dof == kActuatedDof);
  CHECK(m.bones[0].joint == JointType::Rail);
  CHECK(m.bones[static_cast<std::size_t>(m.head)].name == "head");
  CHECK(m.bones[static_cast<std::size_t>(m.hand[0])].name == "hand_l");
  CHECK(m.bones[static_cast<std::size_t>(m.hand[1])].name == "hand_r");
  CHECK(m.jointCoordCount() == 4 * 4 + 4);
}

TEST_CASE("the parameters file holds the paper's Appendix table", "[model]") {
  const Model& m = test::builtinModel();
  CHECK(m.paper.dt == Approx(1.0 / 30));
  CHECK(m.paper.tau_max_task == 0.5);
  CHECK(m.paper.tau_horizon == 0.6);
  CHECK(m.paper.tau_opponent_horizon == 0.15);
  CHECK(m.paper.n_cmaes_updates == 4);
  CHECK(m.paper.n_population == 16);
  CHECK(m.paper.n_last_best == 3);
  CHECK(m.paper.n_default_pose == 3);
  CHECK(m.paper.n_spline_points == 3);
  CHECK(m.paper.sigma_pose == Approx(20.0 * 3.14159265358979 / 180));
  CHECK(m.paper.sigma_move == Approx(0.02));
  CHECK(m.paper.sigma_hand_velocity == 2.5);
  CHECK(m.paper.sigma_hand_relax == Approx(0.01));
}

TEST_CASE("the guard pose lies inside every joint limit", "[model]") {
  for (const auto& b : test::builtinModel().bones)
    for (int i = 0; i < actuatedDof(b.joint); ++i) {
      const auto k = static_cast<std::size_t>(i);
      CHECK(b.guard[k] >= b.lower[k]);
      CHECK(b.guard[k] <= b.upper[k]);
    }
}

TEST_CASE("a broken data file is refused naming the file, the field and the problem", "[model]") {
  struct Case {
    const char* file;
    const char* from;
    const char* to;
    const char* expect;  // fragments of the message
    const char* expect2;
  };
  const Case cases[] = {
      {"character.kv", "mass = 22", "mass = -22", "bone.torso.mass", "must be > 0"},
      {"character.kv", "mass = 22", "mass = heavy", "bone.torso.mass", "finite number"},
      {"character.kv", "radius = 0.10", "radius = 0.10 0.2", "bone.head.radius", "finite number"},
      {"character.kv", "parent = torso\njoint = ball\npivot = 0 0 0.48", "parent = neck\njoint = ball\npivot = 0 0 0.48",
       "bone.head.parent", "not a bone defined above"},
      {"character.kv", "joint = hinge", "joint = knee", "bone.forearm_l.joint", "rail, ball or hinge"},
      {"character.kv", "lower_deg = -25 -20 -50", "lower_deg = 30 -20 -50", "bone.torso.upper_deg", "must be above lower_deg"},
      {"character.kv", "guard_deg = 125", "guard_deg = 170", "bone.forearm_l.guard_deg", "outside the joint limits"},
      {"character.kv", "pivot = 0 0 0.48", "pivot = 0 0", "bone.head.pivot", "needs 3 numbers"},
      {"character.kv", "mass = 5", "mass = 5\nmas = 5", "bone.head.mas", "unknown key"},
      {"character.kv", "mass = 5", "mass = 5\nmass = 6", "bone.head.mass", "given twice"},
      {"character.kv", "capsule_to = 0 0 0.32", "capsule_to = 0 0.1 0.32", "bone.torso.capsule_to", "parallel to one"},
      {"character.kv", "joint = hinge\npivot = 0 0 -0.26", "joint = ball\npivot = 0 0 -0.26", "bone.hand_l.lower_deg",
       "needs 3 numbers"},
      {"character.kv", "[bone hand_r]", "[bone fist_r]", "hand_r", "required"},
      {"character.kv", "[rail]", "[rails]", "character.kv", "unknown section"},
      {"character.kv", "speed_max = 1.0", "speed_max 1.0", "character.kv:", "expected 'key = value'"},
      {"params.kv", "\nsubsteps = 3", "\nsubsteps = 0", "physics.substeps", "must be in [1, 64]"},
      {"params.kv", "\nsubsteps = 3", "\nsubsteps = 6.5", "physics.substeps", "must be an integer"},
      {"params.kv", "tau_opponent_horizon_s = 0.15", "tau_opponent_horizon_s = 0.9", "paper.tau_opponent_horizon_s",
       "shorter than"},
      {"params.kv", "n_default_pose = 3", "n_default_pose = 13", "paper.n_default_pose", "room for CMA-ES"},
      {"params.kv", "hit_speed_full = 7.0", "hit_speed_full = 1.0", "score.hit_speed_full", "above hit_speed_min"},
      {"params.kv", "sigma_move_cm = 2", "sigma_move_cm = nan", "paper.sigma_move_cm", "finite number"},
      {"params.kv", "[score]", "[scoring]", "params.kv", "unknown section"},
      {"params.kv", "[rollouts baseline]\nsubsteps = 2", "[rollouts baseline]\nsubsteps = 0", "rollouts.baseline.substeps",
       "must be in [1, 64]"},
      {"params.kv", "\nsolver_iterations = 4", "\nsolver_iterations = -1", "rollouts.baseline.solver_iterations",
       "must be in [1, 200]"},
      {"params.kv", "\nopponent = track", "\nopponent = ghost", "rollouts.baseline.opponent", "must be track or simulate"},
      {"params.kv", "\ncollisions = all", "\ncollisions = some", "rollouts.baseline.collisions", "must be all or needed"},
      {"params.kv", "\npopulation = 16", "\npopulation = 17", "rollouts.baseline.population", "must be in [8, 16]"},
      {"params.kv", "\nrollouts = fast", "\nrollouts = turbo", "planner.rollouts", "no [rollouts turbo] section"},
      {"params.kv", "cmaes_sigma_move = 0.03", "cmaes_sigma_move = 0", "rollouts.fast.cmaes_sigma_move", "must be > 0"},
      {"params.kv", "[rollouts baseline]", "[rollouts]", "params.kv", "needs a name"},
      {"params.kv", "cover_chance = 0.0", "cover_chance = 1.5", "ai.level1.cover_chance", "must be in [0, 1]"},
      {"params.kv", "recovery_power = 2", "recovery_power = 0", "score.recovery_power", "must be > 0"},
      {"params.kv", "recovery_torque = 0.5", "recovery_torque = 0", "score.recovery_torque", "must be in (0, 1]"},
      {"params.kv", "recovery_torque = 0.5", "recovery_torque = 1.5", "score.recovery_torque", "must be in (0, 1]"},
      {"params.kv", "strike_cover = 0", "strike_cover = 1.5", "ai.level1.strike_cover", "must be in [0, 1]"},
      {"params.kv", "torque_factor = 0.35", "torque_factor = 1.5", "arm_hit.torque_factor", "must be in [0, 1]"},
      {"params.kv", "weak_frames = 45", "weak_frames = -1", "arm_hit.weak_frames", "must be in [0, 3000]"},
      {"params.kv", "block_speed_min = 1.5", "block_speed_min = -1", "arm_hit.block_speed_min", "must be >= 0"},
  };
  for (const Case& c : cases) {
    const std::string msg = test::loadErrorWithEdit(c.file, c.from, c.to);
    INFO("edit '" << c.from << "' -> '" << c.to << "' gave: " << msg);
    CHECK(msg.find(c.file) != std::string::npos);
    CHECK(msg.find(c.expect) != std::string::npos);
    CHECK(msg.find(c.expect2) != std::string::npos);
  }
}

TEST_CASE("a rollouts configuration carries its Move step size into the planner", "[model]") {
  const Model& m = test::builtinModel();
  CHECK(m.planner.rollouts == "fast");
  CHECK(m.planner.cmaes_sigma_move == Approx(0.03));
  const Model b = m.withRollouts("baseline");
  CHECK(b.planner.cmaes_sigma_move == Approx(0.1));
  CHECK(b.planner.rollout_horizon == Approx(0.6));
  CHECK(b.withRollouts("fast").planner.cmaes_sigma_move == Approx(0.03));
}

TEST_CASE("a missing data folder or file is refused with its path", "[model]") {
  ScratchDir dir;
  CHECK_THROWS_WITH(loadModel(dir.path() / "nope"), Catch::Contains("nope") && Catch::Contains("no such directory"));
  CHECK_THROWS_WITH(loadModel(dir.path()), Catch::Contains("character.kv") && Catch::Contains("cannot be read"));
}

TEST_CASE("the model hash covers the parsed values", "[model]") {
  const std::uint64_t h = test::builtinModel().hash();
  ScratchDir dir;
  test::copyBuiltinData(dir.path());
  CHECK(loadModel(dir.path()).hash() == h);  // same values, other folder: same hash
  test::replaceInFile(dir.path() / "character.kv", "mass = 22", "mass = 22.0   # same value, other spelling");
  CHECK(loadModel(dir.path()).hash() == h);
  test::replaceInFile(dir.path() / "params.kv", "friction = 0.5", "friction = 0.6");
  CHECK(loadModel(dir.path()).hash() != h);
}

TEST_CASE("the simulation hash ignores planner and AI settings but not physics", "[model]") {
  const Model& base = test::builtinModel();
  ScratchDir dir;
  test::copyBuiltinData(dir.path());
  test::replaceInFile(dir.path() / "params.kv", "punch_speed = 7.0", "punch_speed = 6.0");
  test::replaceInFile(dir.path() / "params.kv", "block_chance = 0.3", "block_chance = 0.35");
  const Model tuned = loadModel(dir.path());
  CHECK(tuned.simulationHash() == base.simulationHash());
  CHECK(tuned.hash() != base.hash());
  test::replaceInFile(dir.path() / "character.kv", "mass = 5", "mass = 5.5");
  CHECK(loadModel(dir.path()).simulationHash() != base.simulationHash());
}
