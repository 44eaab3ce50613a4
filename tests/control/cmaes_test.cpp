// CMA-ES and its random streams: the tutorial's constants and update equations, convergence
// against published figures, invariances, injected and repaired candidates, determinism.

#include "kumite/control/cmaes.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

#include "kumite/control/rng.h"
#include "kumite/control/test_functions.h"

using namespace kumite;

namespace {

using Objective = std::function<double(const Eigen::VectorXd&)>;

using test_functions::ellipsoid;
using test_functions::rosenbrock;
using test_functions::sphere;

std::vector<double> evaluate(const Objective& f, const std::vector<Eigen::VectorXd>& x) {
  std::vector<double> out;
  for (const auto& v : x) out.push_back(f(v));
  return out;
}

// The stream of candidate i in generation g of run `seed`, as the planner names them.
std::function<Rng(int)> streams(std::uint64_t seed, const Cmaes& es) {
  return [seed, &es](int i) { return Rng(seed, es.generation(), i); };
}

// Evaluations until the first f < 1e-10 (counted in candidate order), or -1 when the budget
// runs out or the run is stuck (all fitness values equal to 1e-12 relative: a local minimum).
long evaluationsToTarget(const Objective& f, Cmaes es, std::uint64_t seed, long budget) {
  long evals = 0;
  while (evals < budget) {
    const auto x = es.ask(es.populationSize(), streams(seed, es));
    const auto fx = evaluate(f, x);
    for (double v : fx) {
      ++evals;
      if (v < 1e-10) return evals;
    }
    const auto [lo, hi] = std::minmax_element(fx.begin(), fx.end());
    if (*hi - *lo <= 1e-12 * std::abs(*lo)) return -1;
    es.tell(x, fx);
  }
  return -1;
}

struct Runs {
  double median = 0;  // over the runs that reached the target
  long min = 0, max = 0;
  int failed = 0;
};

Runs runSeeds(const Objective& f, const Cmaes& start, int seeds, long budget) {
  std::vector<long> ok;
  Runs r;
  for (int s = 0; s < seeds; ++s) {
    const long e = evaluationsToTarget(f, start, static_cast<std::uint64_t>(s), budget);
    if (e < 0)
      ++r.failed;
    else
      ok.push_back(e);
  }
  std::sort(ok.begin(), ok.end());
  if (ok.empty()) return r;
  const std::size_t k = ok.size() / 2;
  r.median = ok.size() % 2 ? static_cast<double>(ok[k]) : 0.5 * static_cast<double>(ok[k - 1] + ok[k]);
  r.min = ok.front();
  r.max = ok.back();
  return r;
}

Eigen::MatrixXd randomRotation(int n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < a.size(); ++i) a.data()[i] = rng.normal();
  return Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
}

// True when `value` rounds to `literal` at the literal's `digits` significant digits.
bool roundsTo(double value, double literal, int digits = 4) {
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(literal))) - (digits - 1));
  return std::abs(value - literal) <= 0.5 * unit * (1 + 1e-9);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Random streams

TEST_CASE("Rng: a stream is a pure function of its words, and every word matters", "[cmaes][rng]") {
  Rng a(1, 2, 3, 4), b({1, 2, 3, 4});
  for (int i = 0; i < 100; ++i) REQUIRE(a.next() == b.next());
  std::set<std::uint64_t> firsts;
  for (Rng r : {Rng(1, 2, 3, 4), Rng(1, 2, 3, 5), Rng(2, 1, 3, 4), Rng(1, 2, 3), Rng(1, 2, 3, 4, 0), Rng(0), Rng()})
    firsts.insert(r.next());
  CHECK(firsts.size() == 7);
  // Pins the generator's bits: candidates, hence plans, hence actions depend on them. Change it
  // deliberately only, with the reason in the commit. (Checked against a Python transcription of
  // SplitMix64 and xoshiro256**, whose first output from the state {1, 2, 3, 4} is 11520.)
  CHECK(Rng(1, 2, 3, 4).next() == 0x7712e897a5e8ce08ull);
}

TEST_CASE("Rng: uniform lies in the half-open unit interval and normal has mean 0 and variance 1", "[cmaes][rng]") {
  Rng r(7);
  double lo = 1, hi = 0, sum = 0, sum2 = 0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double u = r.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    const double z = r.normal();
    sum += z;
    sum2 += z * z;
  }
  CHECK(lo >= 0);
  CHECK(hi < 1);
  CHECK(lo < 1e-3);
  CHECK(hi > 1 - 1e-3);
  CHECK(std::abs(sum / count) < 0.01);       // standard error 0.0022
  CHECK(std::abs(sum2 / count - 1) < 0.02);  // standard error 0.0032
}

// ---------------------------------------------------------------------------------------------
// Strategy constants and equations

TEST_CASE("cmaesConstants: the tutorial's defaults for three (n, lambda)", "[cmaes]") {
  // Literals to 4 significant digits (7.30e-4 to 3), computed by hand from the formulas in the
  // header (Table 1 of arXiv 1604.00772); each agrees with them.
  const CmaesConstants a = cmaesConstants(4, 8);
  CHECK(a.mu == 4);
  CHECK(roundsTo(a.mu_eff, 2.6002));
  CHECK(roundsTo(a.c_sigma, 0.3966));
  CHECK(roundsTo(a.d_sigma, 1.3966));
  CHECK(roundsTo(a.c_c, 0.5000));
  CHECK(roundsTo(a.c_1, 0.06517));
  CHECK(roundsTo(a.c_mu, 0.05102));
  CHECK(a.weights.sum() == Approx(1.0));
  for (int i = 1; i < a.mu; ++i) CHECK(a.weights[i] < a.weights[i - 1]);

  const CmaesConstants b = cmaesConstants(10, 10);
  CHECK(roundsTo(b.mu_eff, 3.1673));
  CHECK(roundsTo(b.c_sigma, 0.2844));
  CHECK(roundsTo(b.c_c, 0.2950));
  CHECK(roundsTo(b.c_1, 0.01528));
  CHECK(roundsTo(b.c_mu, 0.02015));
  CHECK(b.chi_n == Approx(std::sqrt(10.0) * (1 - 1 / 40.0 + 1 / 2100.0)));
  CHECK(b.injected_limit == Approx(std::sqrt(10.0) + 20.0 / 12.0));

  const CmaesConstants c = cmaesConstants(51, 16);
  CHECK(roundsTo(c.mu_eff, 4.8409));
  CHECK(roundsTo(c.c_1, 7.30e-4, 3));
  CHECK(roundsTo(c.c_mu, 2.166e-3));

  CHECK(defaultPopulationSize(10) == 10);
  CHECK(defaultPopulationSize(51) == 15);
  CHECK_THROWS_AS(cmaesConstants(0, 8), std::invalid_argument);
  CHECK_THROWS_AS(cmaesConstants(4, 1), std::invalid_argument);
}

TEST_CASE("Cmaes: params override the learning rates; diagonal mode scales them by (n+2)/3", "[cmaes]") {
  const Eigen::VectorXd m = Eigen::VectorXd::Zero(10);
  CmaesParams p;
  p.c_1 = 0.1;
  p.c_mu = 0.2;
  p.c_c = 0.5;
  const Cmaes fast(m, 1, p);
  CHECK(fast.constants().c_1 == 0.1);
  CHECK(fast.constants().c_mu == 0.2);
  CHECK(fast.constants().c_c == 0.5);

  CmaesParams d;
  d.diagonal = true;
  const CmaesConstants k = cmaesConstants(10, 10);
  CHECK(Cmaes(m, 1, d).constants().c_1 == Approx(k.c_1 * 4));
  CHECK(Cmaes(m, 1, d).constants().c_mu == Approx(k.c_mu * 4));

  CmaesParams bad;
  bad.c_1 = 0.7;
  bad.c_mu = 0.7;
  CHECK_THROWS_AS(Cmaes(m, 1, bad), std::invalid_argument);
  CHECK_THROWS_AS(Cmaes(m, 0, {}), std::invalid_argument);
  CHECK_THROWS_AS(Cmaes(m, std::nan(""), {}), std::invalid_argument);
  CmaesParams box;
  box.lower = Eigen::VectorXd::Constant(10, 1);
  box.upper = Eigen::VectorXd::Constant(10, 0);
  CHECK_THROWS_AS(Cmaes(m, 1, box), std::invalid_argument);
}

TEST_CASE("Cmaes: rate_scale multiplies the learning rates in use, at 1 and at 1.01, full and diagonal", "[cmaes]") {
  // The planner's problem: n = 51, lambda = 16.
  const Eigen::VectorXd m = Eigen::VectorXd::Zero(51);
  const CmaesConstants k = cmaesConstants(51, 16);
  for (const bool diagonal : {false, true}) {
    INFO((diagonal ? "diagonal" : "full"));
    CmaesParams p;
    p.lambda = 16;
    p.diagonal = diagonal;
    const double sep = diagonal ? (51 + 2) / 3.0 : 1.0;
    const CmaesConstants one = Cmaes(m, 1, p).constants();
    CHECK(one.c_1 == Approx(k.c_1 * sep));
    CHECK(one.c_mu == Approx(k.c_mu * sep));
    p.rate_scale = 1.01;
    const CmaesConstants more = Cmaes(m, 1, p).constants();
    CHECK(more.c_1 == Approx(1.01 * one.c_1));  // not the tutorial's rates x 1.01, 18x smaller in diagonal mode
    CHECK(more.c_mu == Approx(1.01 * one.c_mu));
  }
  CmaesParams bad;
  bad.rate_scale = 0;
  CHECK_THROWS_AS(Cmaes(m, 1, bad), std::invalid_argument);
}

namespace {

// One generation of the tutorial's Appendix A, written out independently of Cmaes (full C,
// positive weights, no injection): returns the state after it.
CmaesState tutorialGeneration(const CmaesState& s, const CmaesConstants& k, const std::vector<Eigen::VectorXd>& x,
                              const std::vector<double>& f) {
  const int n = k.n;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s.covariance);
  const Eigen::MatrixXd inv_sqrt =
      eig.eigenvectors() * eig.eigenvalues().cwiseSqrt().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  std::vector<int> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return f[static_cast<std::size_t>(a)] < f[static_cast<std::size_t>(b)]; });
  CmaesState t = s;
  Eigen::VectorXd xw = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < k.mu; ++i) xw += k.weights[i] * x[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])];
  t.mean = xw;
  const Eigen::VectorXd yw = (t.mean - s.mean) / s.sigma;
  t.p_sigma = (1 - k.c_sigma) * s.p_sigma + std::sqrt(k.c_sigma * (2 - k.c_sigma) * k.mu_eff) * inv_sqrt * yw;
  const double h =
      t.p_sigma.norm() / std::sqrt(1 - std::pow(1 - k.c_sigma, 2.0 * (s.generation + 1))) < (1.4 + 2.0 / (n + 1)) * k.chi_n ? 1.0
                                                                                                                            : 0.0;
  t.p_c = (1 - k.c_c) * s.p_c + h * std::sqrt(k.c_c * (2 - k.c_c) * k.mu_eff) * yw;
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < k.mu; ++i) {
    const Eigen::VectorXd y = (x[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] - s.mean) / s.sigma;
    rank_mu += k.weights[i] * y * y.transpose();
  }
  t.covariance = (1 + k.c_1 * (1 - h) * k.c_c * (2 - k.c_c) - k.c_1 - k.c_mu) * s.covariance + k.c_1 * t.p_c * t.p_c.transpose() +
                 k.c_mu * rank_mu;
  t.sigma = s.sigma * std::exp(k.c_sigma / k.d_sigma * (t.p_sigma.norm() / k.chi_n - 1));
  t.generation = s.generation + 1;
  return t;
}

void requireClose(const CmaesState& a, const CmaesState& b) {
  REQUIRE((a.mean - b.mean).norm() < 1e-12);
  REQUIRE(a.sigma == Approx(b.sigma).epsilon(1e-12));
  REQUIRE((a.p_sigma - b.p_sigma).norm() < 1e-12);
  REQUIRE((a.p_c - b.p_c).norm() < 1e-12);
  REQUIRE((a.covariance - b.covariance).norm() < 1e-12);
  REQUIRE(a.generation == b.generation);
}

}  // namespace

TEST_CASE("Cmaes::tell: one generation follows the tutorial's equations, with and without the h_sigma stall", "[cmaes]") {
  CmaesParams p;
  p.lambda = 6;
  Cmaes es(Eigen::Vector3d(0.5, -1, 2), 0.7, p);
  CmaesState s = es.state();
  Eigen::Matrix3d c;
  c << 2.0, 0.3, -0.2, 0.3, 1.0, 0.1, -0.2, 0.1, 0.5;
  s.covariance = c;
  s.p_c = Eigen::Vector3d(0.2, -0.1, 0.3);
  for (const bool stall : {false, true}) {
    // A long p_σ at generation 0 trips the h_σ test; a short one at generation 7 does not.
    s.p_sigma = stall ? Eigen::Vector3d(6, 1, -2) : Eigen::Vector3d(0.3, 0.1, -0.2);
    s.generation = stall ? 0 : 7;
    es.setState(s);
    const auto x = es.ask(es.populationSize(), [](int i) { return Rng(99, i); });
    std::vector<double> f;
    for (const auto& v : x) f.push_back((v - Eigen::Vector3d(1, 1, 1)).squaredNorm());
    const CmaesState expected = tutorialGeneration(es.state(), es.constants(), x, f);
    es.tell(x, f);
    requireClose(es.state(), expected);
    // B and D describe C.
    const Eigen::MatrixXd bd = es.eigenvectors() * es.axisLengths().cwiseAbs2().asDiagonal() * es.eigenvectors().transpose();
    REQUIRE((bd - es.covariance()).norm() < 1e-12);
  }
}

TEST_CASE("rankByFitness: NaN and infinite values rank worst, ties keep index order", "[cmaes]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<double> f{3, nan, 1, inf, -inf, 2, 1};
  CHECK(rankByFitness(f) == std::vector<int>{2, 6, 5, 0, 1, 3, 4});
}

TEST_CASE("Cmaes: a run whose evaluations sometimes fail (NaN, inf) still converges", "[cmaes]") {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Cmaes es(Eigen::VectorXd::Constant(10, 3), 1.0);
  long evals = 0;
  double best = std::numeric_limits<double>::infinity();
  for (int g = 0; g < 400 && best >= 1e-10; ++g) {
    const auto x = es.ask(es.populationSize(), streams(5, es));
    auto f = evaluate(sphere, x);
    for (auto& v : f) {
      if (++evals % 4 == 0) v = evals % 8 == 0 ? std::numeric_limits<double>::quiet_NaN() : -kInf;
      if (std::isfinite(v)) best = std::min(best, v);
    }
    es.tell(x, f);
    REQUIRE(es.mean().allFinite());
    REQUIRE(std::isfinite(es.sigma()));
  }
  CHECK(best < 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Convergence. 10-D, default λ = 10, σ0 = 1, C0 = I, seeds 0..10, candidate i of generation g
// from Rng(seed, g, i); m0 = (3, ..., 3) for sphere and ellipsoid, 0 for Rosenbrock (as
// `kumite-bench cmaes` runs them). Measured with kumite-bench over 200 seeds (median, range):
//   sphere      1784  (1618–2010)                     Hansen: ≈ 1.5–2e3
//   ellipsoid   6248  (5603–6902)                     Hansen: ≈ 6–7e3
//   rosenbrock  6369  (4303–8543), 6/200 runs end in the local minimum near x1 = −1 (f ≈ 3.99)
// Seeds 0..10 give medians 1775, 6161 and 6441 with no failure. The bands below hold the 200-seed
// median ± ~10%: a real regression of the update (a wrong constant, a wrong path) moves these
// by far more; sampling noise of an 11-run median is a few percent.

TEST_CASE("Cmaes converges on the 10-D sphere in about 1.8e3 evaluations", "[cmaes][convergence]") {
  const Runs r = runSeeds(sphere, Cmaes(Eigen::VectorXd::Constant(10, 3), 1.0), 11, 20000);
  INFO("median " << r.median << " range " << r.min << "-" << r.max << " failed " << r.failed);
  CHECK(r.failed == 0);
  CHECK(r.median > 1600);
  CHECK(r.median < 2000);
}

TEST_CASE("Cmaes converges on the 10-D ellipsoid (condition 1e6) in about 6.2e3 evaluations", "[cmaes][convergence]") {
  const Runs r = runSeeds(ellipsoid, Cmaes(Eigen::VectorXd::Constant(10, 3), 1.0), 11, 40000);
  INFO("median " << r.median << " range " << r.min << "-" << r.max << " failed " << r.failed);
  CHECK(r.failed == 0);
  CHECK(r.median > 5600);
  CHECK(r.median < 6900);
}

TEST_CASE("Cmaes converges on the 10-D Rosenbrock function in about 6.4e3 evaluations", "[cmaes][convergence]") {
  const Runs r = runSeeds(rosenbrock, Cmaes(Eigen::VectorXd::Zero(10), 1.0), 11, 40000);
  INFO("median " << r.median << " range " << r.min << "-" << r.max << " failed " << r.failed);
  CHECK(r.failed <= 2);  // ~3% of runs find the local minimum
  CHECK(r.median > 5700);
  CHECK(r.median < 7100);
}

TEST_CASE("Cmaes in diagonal mode converges on the separable ellipsoid, faster than full CMA", "[cmaes][convergence]") {
  CmaesParams d;
  d.diagonal = true;
  const Runs sep = runSeeds(ellipsoid, Cmaes(Eigen::VectorXd::Constant(10, 3), 1.0, d), 11, 40000);
  INFO("diagonal: median " << sep.median << " range " << sep.min << "-" << sep.max << " failed " << sep.failed);
  // Measured: median 2758 (2553–2989) for seeds 0..10, against 6161 for full CMA: sep-CMA's
  // larger learning rates fit n variances faster than n(n+1)/2 covariances.
  CHECK(sep.failed == 0);
  CHECK(sep.median > 2400);
  CHECK(sep.median < 3300);
}

// ---------------------------------------------------------------------------------------------
// Invariances

TEST_CASE("Cmaes is invariant under a strictly monotone transform of f: identical means bit for bit", "[cmaes][invariance]") {
  const Eigen::VectorXd m0 = Eigen::VectorXd::Constant(10, 3);
  Cmaes a(m0, 1.0), b(m0, 1.0);
  const auto cubed = [](const Eigen::VectorXd& x) {
    const double f = ellipsoid(x);
    return f * f * f;
  };
  for (int g = 0; g < 150; ++g) {
    const auto xa = a.ask(a.populationSize(), streams(3, a));
    const auto xb = b.ask(b.populationSize(), streams(3, b));
    a.tell(xa, evaluate(ellipsoid, xa));
    b.tell(xb, evaluate(cubed, xb));
    REQUIRE(a.mean() == b.mean());
    REQUIRE(a.sigma() == b.sigma());
  }
}

TEST_CASE("Cmaes is rotation invariant: f(Rx) with rotated draws ranks every generation alike", "[cmaes][invariance]") {
  const int n = 10;
  const Eigen::MatrixXd rot = randomRotation(n, 42);
  const Eigen::VectorXd m0 = Eigen::VectorXd::LinSpaced(n, -3, 3);
  Cmaes a(m0, 1.0), b(rot.transpose() * m0, 1.0);
  const auto rotated = [&](const Eigen::VectorXd& x) { return ellipsoid(rot * x); };
  int generations = 0;
  for (int g = 0; g < 150; ++g, ++generations) {
    std::vector<Eigen::VectorXd> xa, xb;
    for (int i = 0; i < a.populationSize(); ++i) {
      Rng rng(11, g, i);
      const Eigen::VectorXd z = standardNormal(rng, n);
      xa.push_back(a.sample(z));
      xb.push_back(b.sample(rot.transpose() * z));
    }
    const auto ra = a.tell(xa, evaluate(ellipsoid, xa));
    const auto rb = b.tell(xb, evaluate(rotated, xb));
    REQUIRE(ra == rb);
    REQUIRE((rot * b.mean() - a.mean()).norm() <= 1e-9 * (1 + a.mean().norm()));
    REQUIRE(b.sigma() == Approx(a.sigma()).epsilon(1e-9));
  }
  CHECK(ellipsoid(a.mean()) < 1e-3 * ellipsoid(m0));  // the runs got somewhere: not a trivial equality
}

TEST_CASE("Cmaes is translation invariant: f(x - t) from m0 + t ranks every generation alike", "[cmaes][invariance]") {
  const int n = 10;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 10, -7);
  const Eigen::VectorXd m0 = Eigen::VectorXd::Zero(n);
  Cmaes a(m0, 1.0), b(m0 + t, 1.0);
  const auto shifted = [&](const Eigen::VectorXd& x) { return rosenbrock(x - t); };
  for (int g = 0; g < 600; ++g) {
    const auto xa = a.ask(a.populationSize(), streams(4, a));
    const auto xb = b.ask(b.populationSize(), streams(4, b));
    REQUIRE(a.tell(xa, evaluate(rosenbrock, xa)) == b.tell(xb, evaluate(shifted, xb)));
    REQUIRE((b.mean() - t - a.mean()).norm() <= 1e-9 * (1 + a.mean().norm()));
  }
  CHECK(rosenbrock(a.mean()) < 1e-2 * rosenbrock(m0));
}

// ---------------------------------------------------------------------------------------------
// Injected and repaired candidates

TEST_CASE("Cmaes: injecting the optimum each generation speeds convergence of the mean on the sphere", "[cmaes][injection]") {
  const int n = 10;
  const auto generationsToTarget = [&](std::uint64_t seed, bool inject) {
    Cmaes es(Eigen::VectorXd::Constant(n, 3), 1.0);
    std::vector<bool> injected(static_cast<std::size_t>(es.populationSize()), false);
    injected.back() = inject;
    while (sphere(es.mean()) >= 1e-10 && es.generation() < 1000) {
      auto x = es.ask(es.populationSize(), streams(seed, es));
      if (inject) x.back() = Eigen::VectorXd::Zero(n);
      es.tell(x, evaluate(sphere, x), injected);
    }
    return es.generation();
  };
  std::vector<int> plain, helped;
  for (std::uint64_t s = 0; s < 11; ++s) {
    plain.push_back(generationsToTarget(s, false));
    helped.push_back(generationsToTarget(s, true));
  }
  std::sort(plain.begin(), plain.end());
  std::sort(helped.begin(), helped.end());
  INFO("median generations: plain " << plain[5] << " with the optimum injected " << helped[5]);
  // Measured: 174 generations plain, 83 with the optimum injected. Not faster than that: the
  // optimum starts ~3 sqrt(n) σ away and its step is clipped to sqrt(n) + 2n/(n+2) σ.
  CHECK(plain[5] < 1000);
  CHECK(helped[5] < 0.7 * plain[5]);
}

TEST_CASE("Cmaes: an injected far outlier is clipped to sqrt(n) + 2n/(n+2) and cannot blow up sigma", "[cmaes][injection]") {
  const int n = 10;
  Cmaes es(Eigen::VectorXd::Constant(n, 1000), 1.0);  // the optimum 0 lies ~3000 σ away
  const double limit = es.constants().injected_limit;
  std::vector<bool> injected(static_cast<std::size_t>(es.populationSize()), false);
  injected[0] = true;
  for (int g = 0; g < 30; ++g) {
    auto x = es.ask(es.populationSize(), streams(8, es));
    x[0] = Eigen::VectorXd::Zero(n);  // ranked best every generation
    const Cmaes before = es;
    es.tell(x, evaluate(sphere, x), injected);
    // The mean moves at most `limit` standard deviations (a convex combination of clipped
    // steps), and σ by at most the factor a step of that length gives.
    REQUIRE(before.mahalanobisNorm(es.mean()) <= limit * (1 + 1e-12));
    const CmaesConstants& k = es.constants();
    const double ps_max = (1 - k.c_sigma) * before.pathSigma().norm() + std::sqrt(k.c_sigma * (2 - k.c_sigma) * k.mu_eff) * limit;
    REQUIRE(es.sigma() <= before.sigma() * std::exp(k.c_sigma / k.d_sigma * (ps_max / k.chi_n - 1)) * (1 + 1e-12));
  }
  // Unclipped, the first step alone (‖y‖ ≈ 3000) would have multiplied σ by about e^200.
  CHECK(es.sigma() < 1e6);
  CHECK(es.mean().allFinite());
}

TEST_CASE("Cmaes: an injected point the distribution could have sampled updates like a sampled one", "[cmaes][injection]") {
  Cmaes a(Eigen::VectorXd::Constant(6, 2), 0.5), b = a;
  const auto x = a.ask(a.populationSize(), streams(2, a));
  for (const auto& v : x) REQUIRE(a.mahalanobisNorm(v) < a.constants().injected_limit);  // nothing to clip
  a.tell(x, evaluate(sphere, x));
  b.tell(x, evaluate(sphere, x), std::vector<bool>(x.size(), true));
  CHECK(a.mean() == b.mean());
  CHECK(a.covariance() == b.covariance());
  CHECK(a.sigma() == b.sigma());
}

TEST_CASE("Cmaes with box bounds evaluates only points inside the box and finds an optimum on a bound", "[cmaes][bounds]") {
  const int n = 10;
  // f = Σ (x_i − c_i)², c = (2, 0, 2, 0, ...), box [−5, 1]: the optimum is (1, 0, 1, 0, ...), f* = 5.
  Eigen::VectorXd c(n);
  for (int i = 0; i < n; ++i) c[i] = i % 2 ? 0.0 : 2.0;
  const auto f = [&](const Eigen::VectorXd& x) { return (x - c).squaredNorm(); };
  CmaesParams p;
  p.lower = Eigen::VectorXd::Constant(n, -5);
  p.upper = Eigen::VectorXd::Constant(n, 1);
  Cmaes es(Eigen::VectorXd::Constant(n, -2), 2.0, p);
  double best = std::numeric_limits<double>::infinity();
  // Slower than the free sphere (≈ 180 generations): the bounded coordinates converge only
  // through clamped candidates. Measured: 783 generations for seed 6.
  for (int g = 0; g < 2000 && best - 5 >= 1e-10; ++g) {
    const auto x = es.ask(es.populationSize(), streams(6, es));
    for (const auto& v : x) {
      REQUIRE((v.array() >= -5).all());
      REQUIRE((v.array() <= 1).all());
      best = std::min(best, f(v));
    }
    es.tell(x, evaluate(f, x));
  }
  CHECK(best - 5 < 1e-10);
  Eigen::VectorXd expected = c.cwiseMin(1.0);
  CHECK((es.mean() - expected).norm() < 1e-4);
  CHECK(es.repair(Eigen::VectorXd::Constant(n, 7)) == Eigen::VectorXd::Constant(n, 1));
}

// ---------------------------------------------------------------------------------------------
// Determinism and state

TEST_CASE("Cmaes: the same seeds give bit-identical runs", "[cmaes][determinism]") {
  const auto run = [] {
    Cmaes es(Eigen::VectorXd::Zero(12), 0.8);
    for (int g = 0; g < 80; ++g) {
      const auto x = es.ask(es.populationSize(), streams(17, es));
      es.tell(x, evaluate(rosenbrock, x));
    }
    return es.state();
  };
  const CmaesState a = run(), b = run();
  CHECK(a.mean == b.mean);
  CHECK(a.sigma == b.sigma);
  CHECK(a.covariance == b.covariance);
  CHECK(a.p_sigma == b.p_sigma);
  CHECK(a.p_c == b.p_c);
}

TEST_CASE("Cmaes: candidate i depends only on its own stream, not on the sampling order", "[cmaes][determinism]") {
  Cmaes es(Eigen::VectorXd::Zero(8), 1.0);
  for (int g = 0; g < 5; ++g) {  // a non-trivial C first
    const auto x = es.ask(es.populationSize(), streams(1, es));
    es.tell(x, evaluate(ellipsoid, x));
  }
  const auto in_order = es.ask(es.populationSize(), streams(9, es));
  for (int i = es.populationSize() - 1; i >= 0; --i) {
    Rng rng(9, es.generation(), i);
    REQUIRE(es.candidate(rng) == in_order[static_cast<std::size_t>(i)]);
  }
  const auto first_three = es.ask(3, streams(9, es));
  for (std::size_t i = 0; i < 3; ++i) CHECK(first_three[i] == in_order[i]);
}

TEST_CASE("Cmaes: the state carries over exactly; setters keep B and D consistent and refuse bad values", "[cmaes]") {
  const int n = 5;
  Cmaes a(Eigen::VectorXd::Constant(n, 1), 0.3);
  for (int g = 0; g < 20; ++g) {
    const auto x = a.ask(a.populationSize(), streams(2, a));
    a.tell(x, evaluate(ellipsoid, x));
  }
  Cmaes b(Eigen::VectorXd::Zero(n), 1.0);
  b.setState(a.state());
  CHECK(b.ask(b.populationSize(), streams(3, b)) == a.ask(a.populationSize(), streams(3, a)));

  // A time-shifted mean keeps everything else.
  const CmaesState before = b.state();
  b.setMean(before.mean + Eigen::VectorXd::Constant(n, 0.5));
  CHECK(b.sigma() == before.sigma);
  CHECK(b.covariance() == before.covariance);
  CHECK(b.pathSigma() == before.p_sigma);
  CHECK(b.pathC() == before.p_c);
  CHECK(b.generation() == before.generation);

  Eigen::MatrixXd c = Eigen::MatrixXd::Identity(n, n);
  c(0, 0) = 4;
  c(0, 1) = c(1, 0) = 1;
  b.setCovariance(c);
  CHECK((b.eigenvectors() * b.axisLengths().cwiseAbs2().asDiagonal() * b.eigenvectors().transpose() - c).norm() < 1e-12);
  CHECK(b.mahalanobisNorm(b.mean() + b.sigma() * 2 * Eigen::VectorXd::Unit(n, 4)) == Approx(2.0));

  Eigen::MatrixXd not_pd = Eigen::MatrixXd::Identity(n, n);
  not_pd(2, 2) = -1;
  const CmaesState kept = b.state();
  CHECK_THROWS_AS(b.setCovariance(not_pd), std::invalid_argument);
  CmaesState broken = kept;
  broken.sigma = -1;
  CHECK_THROWS_AS(b.setState(broken), std::invalid_argument);
  CHECK(b.sigma() == kept.sigma);  // a refused state changes nothing
  CHECK_THROWS_AS(b.setMean(Eigen::VectorXd::Zero(n + 1)), std::invalid_argument);

  CmaesParams d;
  d.diagonal = true;
  Cmaes diag(Eigen::VectorXd::Zero(n), 1.0, d);
  CHECK_THROWS_AS(diag.setCovariance(c), std::invalid_argument);  // off-diagonal entries
  diag.setCovariance(Eigen::VectorXd::LinSpaced(n, 1, 5).asDiagonal());
  CHECK(diag.axisLengths() == Eigen::VectorXd::LinSpaced(n, 1, 5).cwiseSqrt());
}

TEST_CASE("Cmaes::tell refuses a generation of the wrong size or with a non-finite candidate", "[cmaes]") {
  Cmaes es(Eigen::VectorXd::Zero(4), 1.0);
  auto x = es.ask(es.populationSize(), streams(1, es));
  const auto f = evaluate(sphere, x);
  CHECK_THROWS_AS(es.tell({x.begin(), x.end() - 1}, {f.begin(), f.end() - 1}), std::invalid_argument);
  x[0][0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(es.tell(x, f), std::invalid_argument);
  CHECK(es.generation() == 0);
}
