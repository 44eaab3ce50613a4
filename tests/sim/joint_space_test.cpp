// The joint space behind the implicit drives: mass matrix and gravity against Bullet's own
// velocities, and the drives' stability at large substeps.

#include "joint_space.h"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "../support.h"
#include "kumite/sim/scenario.h"
#include "kumite/sim/world.h"

using namespace kumite;

namespace {

// A mid-fight state: the random scenario after `frames` frames, then velocities
// overwritten with seeded values so every coordinate moves.
MatchState movingState(const Model& m, int frames, std::uint64_t seed) {
  World w(m);
  w.load(initialState(m, 0.8));
  for (int i = 0; i < frames; ++i)
    w.step(scenarioAction(m, Scenario::Random, seed, 0, w.frame()), scenarioAction(m, Scenario::Random, seed, 1, w.frame()));
  MatchState s = w.save();
  std::uint64_t x = seed * 0x9E3779B97F4A7C15ull + 1;
  auto next = [&x] {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    return static_cast<double>(x % 20001) / 10000.0 - 1.0;  // [-1, 1]
  };
  for (auto& f : s.fighters) {
    f.rail_vel = 0.5 * next();
    for (double& v : f.joint_vel) v = 3.0 * next();
  }
  return s;
}

// Generalized velocity of fighter `f` in JointSpace coordinates.
detail::CoordVector coordVelocity(const Model& m, const FighterState& f, const detail::JointSpace& js) {
  detail::CoordVector q = detail::CoordVector::Zero();
  std::size_t v = 0;
  for (std::size_t i = 0; i < m.bones.size(); ++i) {
    const Bone& b = m.bones[i];
    if (b.joint == JointType::Rail) {
      q[js.offset(static_cast<int>(i))] = f.rail_vel;
      continue;
    }
    for (int d = 0; d < actuatedDof(b.joint); ++d) q[js.offset(static_cast<int>(i)) + d] = f.joint_vel[v++];
  }
  return q;
}

std::vector<detail::BoneFrame> framesOf(const Model& m, const World& w, int f) {
  std::vector<detail::BoneFrame> frames(m.bones.size());
  for (std::size_t i = 0; i < m.bones.size(); ++i) {
    const BonePose p = w.bonePose(f, static_cast<int>(i));
    frames[i].rotation = p.orientation.toRotationMatrix();
    frames[i].pivot = p.position;
    frames[i].com = w.boneCenter(f, static_cast<int>(i));
  }
  return frames;
}

}  // namespace

TEST_CASE("the joint-space mass matrix gives Bullet's kinetic energy", "[joint_space]") {
  const Model& m = test::builtinModel();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const MatchState s = movingState(m, 20 * static_cast<int>(seed), seed);
    World w(m);
    w.load(s);
    for (int f = 0; f < 2; ++f) {
      detail::JointSpace js(m);
      js.update(framesOf(m, w, f), Eigen::Vector3d(0, 0, m.physics.gravity));
      const detail::CoordVector qd = coordVelocity(m, s.fighters[static_cast<std::size_t>(f)], js);
      double kinetic = 0, power = 0;
      for (std::size_t i = 0; i < m.bones.size(); ++i) {
        const Bone& b = m.bones[i];
        const BoneVelocity v = w.boneVelocity(f, static_cast<int>(i));
        const Eigen::Matrix3d R = w.bonePose(f, static_cast<int>(i)).orientation.toRotationMatrix();
        kinetic +=
            0.5 * b.mass * v.linear.squaredNorm() + 0.5 * v.angular.dot(R * b.inertia().asDiagonal() * R.transpose() * v.angular);
        power += b.mass * m.physics.gravity * v.linear.z();
      }
      CAPTURE(seed, f, kinetic, power);
      CHECK(kinetic > 1.0);
      CHECK(0.5 * qd.dot(js.massMatrix() * qd) == Approx(kinetic).epsilon(1e-9));
      CHECK(js.gravityForce().dot(qd) == Approx(power).epsilon(1e-9).margin(1e-9));
      CHECK(js.massMatrix().isApprox(js.massMatrix().transpose(), 0));
    }
  }
}

TEST_CASE("implicit drives reach a stiff target at one substep per frame where explicit ones diverge", "[joint_space]") {
  // A wrist alone: kp far above what an explicit step of 1/30 s could hold.
  const Model& m = test::builtinModel();
  Bone wrist = m.bones[static_cast<std::size_t>(m.hand[0])];
  wrist.kp = {400, 0, 0};
  wrist.kd = {1, 0, 0};
  wrist.torque_max = {1e6, 0, 0};
  const double h = 1.0 / 30, inertia = 0.002;
  double q = 0, qd = 0;
  double worst_overshoot = 0;
  for (int i = 0; i < 60; ++i) {
    const detail::JointDrive d = detail::hingeDrive(wrist, m.physics, q, qd, 0.5, h);
    // Backward Euler for one coordinate: (I + H) qdd = tau.
    const double qdd = (d.muscle[0] + d.limit[0]) / (inertia + d.muscle_h[0] + d.limit_h(0, 0));
    qd += h * qdd;
    q += h * qd;
    worst_overshoot = std::max(worst_overshoot, q - 0.5);
  }
  CHECK(q == Approx(0.5).margin(1e-3));
  CHECK(worst_overshoot < 1e-3);  // 0.2% of the step

  // The same drive taken explicitly (H ignored) diverges.
  q = 0, qd = 0;
  for (int i = 0; i < 60 && std::abs(q) < 1e3; ++i) {
    const detail::JointDrive d = detail::hingeDrive(wrist, m.physics, q, qd, 0.5, h);
    qd += h * (d.muscle[0] + d.limit[0]) / inertia;
    q += h * qd;
  }
  CHECK(std::abs(q) >= 1e3);
}
