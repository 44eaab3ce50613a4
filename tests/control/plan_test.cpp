// Plan: the spline's meaning as plan.h writes it down.

#include "kumite/control/plan.h"

#include <catch2/catch.hpp>

#include "../support.h"

using namespace kumite;

namespace {

PlanTiming timing() {
  PlanTiming t;
  t.dt = 1.0 / 30;
  t.min_interval = 1.0 / 30;
  t.max_interval = 0.6;
  return t;
}

Plan::Targets filled(double v) {
  Plan::Targets t;
  t.fill(v);
  return t;
}

// A plan from start 0 through points 1, 2, 3 (every joint) at knots 0.1, 0.3, 0.6 s.
Plan rising() {
  Eigen::VectorXd p(3 * (kActuatedDof + 1));
  for (int k = 0; k < 3; ++k) {
    p.segment(Eigen::Index{k} * 17, kActuatedDof).setConstant(k + 1.0);
    p[k * 17 + kActuatedDof] = std::array{0.1, 0.2, 0.3}[static_cast<std::size_t>(k)];
  }
  return Plan::fromParams(filled(0.0), p, timing());
}

}  // namespace

TEST_CASE("a plan starts at its start value and passes through its control points at their knots", "[plan]") {
  const Plan p = rising();
  CHECK(p.at(0.0)[3] == 0.0);
  CHECK(p.at(-1.0)[3] == 0.0);
  CHECK(p.at(0.1)[3] == Approx(1.0));
  CHECK(p.at(0.3)[3] == Approx(2.0));
  CHECK(p.at(0.6)[3] == Approx(3.0));
  CHECK(p.at(5.0)[3] == 3.0);  // held after the last knot
  CHECK(p.knotTime(0) == Approx(0.1));
  CHECK(p.knotTime(2) == Approx(0.6));
}

TEST_CASE("a plan is continuous and, for rising points, rises monotonically", "[plan]") {
  const Plan p = rising();
  double last = p.at(0)[0];
  for (double t = 0.001; t < 0.7; t += 0.001) {
    const double v = p.at(t)[0];
    CHECK(std::abs(v - last) < 0.05);
    CHECK(v >= last - 1e-12);
    last = v;
  }
}

TEST_CASE("the action for frame i is the spline at (i+1) dt, quantized", "[plan]") {
  const Plan p = rising();
  for (int i = 0; i < 20; ++i) {
    const Action a = p.actionForFrame(i, 0.5);
    CHECK(a.targetRadians(0) == Approx(p.at((i + 1) / 30.0)[0]).margin(Action::kTargetQuantum));
    CHECK(a.railFraction() == 0.5);
  }
}

TEST_CASE("plan parameters round-trip and knot intervals are clamped positive and ordered", "[plan]") {
  const Plan p = rising();
  const Plan q = Plan::fromParams(p.start(), p.params(), p.timing());
  for (int k = 0; k < 3; ++k) {
    CHECK(q.knotTime(k) == Approx(p.knotTime(k)));
    CHECK(q.point(k) == p.point(k));
  }
  Eigen::VectorXd wild = p.params();
  wild[kActuatedDof] = -5;       // negative interval
  wild[17 + kActuatedDof] = 0;   // zero interval
  wild[34 + kActuatedDof] = 40;  // far too long
  const Plan c = Plan::fromParams(p.start(), wild, p.timing());
  CHECK(c.knotTime(0) == Approx(timing().min_interval));
  CHECK(c.knotTime(1) == Approx(2 * timing().min_interval));
  CHECK(c.knotTime(2) == Approx(2 * timing().min_interval + timing().max_interval));
}

TEST_CASE("shifting a plan by one frame moves its start and knots by dt", "[plan]") {
  const Plan p = rising();
  const Plan s = p.shifted();
  for (std::size_t j = 0; j < kActuatedDof; ++j) CHECK(s.start()[j] == Approx(p.at(1.0 / 30)[j]));
  for (int k = 0; k < 3; ++k) {
    CHECK(s.knotTime(k) == Approx(p.knotTime(k) - 1.0 / 30));
    CHECK(s.point(k) == p.point(k));
  }
}

TEST_CASE("shifting drops a point that comes too close and repeats the last one", "[plan]") {
  Plan p = rising();
  for (int i = 0; i < 3; ++i) p = p.shifted();  // first knot 0.1 s -> 0.0: dropped
  CHECK(p.pointCount() == 3);
  CHECK(p.point(0)[0] == Approx(2.0));
  CHECK(p.point(2)[0] == Approx(3.0));
  CHECK(p.knotTime(2) == Approx(p.knotTime(1) + timing().max_interval));
  for (int k = 0; k + 1 < 3; ++k) CHECK(p.knotTime(k) < p.knotTime(k + 1));
  CHECK(p.knotTime(0) > 0);
}

TEST_CASE("shiftParams shifts a parameter vector the way Plan::shifted shifts the plan", "[plan]") {
  Plan p = rising();
  Eigen::VectorXd params = p.params();
  for (int i = 0; i < 12; ++i) {
    const Plan next = p.shifted();
    const std::vector<int> source = shiftParams(params, timing(), 3);
    const Plan from_params = Plan::fromParams(next.start(), params, timing());
    INFO("shift " << i);
    for (int k = 0; k < 3; ++k) {
      CHECK(from_params.knotTime(k) == Approx(next.knotTime(k)));
      CHECK(from_params.point(k) == next.point(k));
    }
    CHECK(source.size() == 3);
    p = next;
  }
}

TEST_CASE("a constant plan holds its targets over the whole horizon", "[plan]") {
  const auto guard = test::builtinModel().guardTargets();
  const Plan p = Plan::constant(guard, 3, 0.6, timing());
  for (int i = 0; i < 30; ++i)
    for (std::size_t j = 0; j < kActuatedDof; ++j) CHECK(p.targetsForFrame(i)[j] == Approx(guard[j]).margin(1e-12));
  CHECK(p.paramCount() == 51);
}
