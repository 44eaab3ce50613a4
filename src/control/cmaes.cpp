// CMA-ES as in Hansen's tutorial (arXiv 1604.00772, Appendix A, positive weights only), with
// injected and repaired candidates clipped as in arXiv 1110.4181. Equation names in comments
// follow the tutorial.

#include "kumite/control/cmaes.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace kumite {
namespace {

[[noreturn]] void fail(const std::string& problem) { throw std::invalid_argument("CMA-ES: " + problem); }

void checkRate(const std::optional<double>& rate, const char* name, bool allow_zero) {
  if (!rate) return;
  const double r = *rate;
  if (!std::isfinite(r) || r > 1 || r < 0 || (r == 0 && !allow_zero))
    fail(std::string(name) + " must lie in " + (allow_zero ? "[0, 1]" : "(0, 1]") + ", got " + std::to_string(r));
}

}  // namespace

int defaultPopulationSize(int n) {
  if (n < 1) fail("dimension must be at least 1, got " + std::to_string(n));
  return 4 + static_cast<int>(std::floor(3.0 * std::log(static_cast<double>(n))));
}

CmaesConstants cmaesConstants(int n, int lambda) {
  if (n < 1) fail("dimension must be at least 1, got " + std::to_string(n));
  if (lambda < 2) fail("population size must be at least 2, got " + std::to_string(lambda));
  CmaesConstants k;
  k.n = n;
  k.lambda = lambda;
  k.mu = lambda / 2;
  k.weights.resize(k.mu);
  for (int i = 0; i < k.mu; ++i) k.weights[i] = std::log((lambda + 1) / 2.0) - std::log(i + 1.0);
  k.weights /= k.weights.sum();
  k.mu_eff = 1.0 / k.weights.squaredNorm();  // (Σw)² = 1
  const double nd = n, mu_eff = k.mu_eff;
  k.c_sigma = (mu_eff + 2) / (nd + mu_eff + 5);
  k.d_sigma = 1 + 2 * std::max(0.0, std::sqrt((mu_eff - 1) / (nd + 1)) - 1) + k.c_sigma;
  k.c_c = (4 + mu_eff / nd) / (nd + 4 + 2 * mu_eff / nd);
  k.c_1 = 2 / ((nd + 1.3) * (nd + 1.3) + mu_eff);
  k.c_mu = std::min(1 - k.c_1, 2 * (mu_eff - 2 + 1 / mu_eff) / ((nd + 2) * (nd + 2) + mu_eff));
  k.chi_n = std::sqrt(nd) * (1 - 1 / (4 * nd) + 1 / (21 * nd * nd));
  k.injected_limit = std::sqrt(nd) + 2 * nd / (nd + 2);
  return k;
}

std::vector<int> rankByFitness(std::span<const double> fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  const auto key = [&](int i) {
    const double f = fitness[static_cast<std::size_t>(i)];
    return std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
  };
  // Stable, and finite-before-broken first: +inf fitness and NaN tie with each other, not
  // with finite values, and keep their index order.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const bool fa = std::isfinite(fitness[static_cast<std::size_t>(a)]), fb = std::isfinite(fitness[static_cast<std::size_t>(b)]);
    if (fa != fb) return fa;
    return key(a) < key(b);
  });
  return order;
}

Eigen::VectorXd standardNormal(Rng& rng, int n) {
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = rng.normal();
  return z;
}

Cmaes::Cmaes(const Eigen::VectorXd& mean, double sigma, const CmaesParams& params) : params_(params) {
  const int n = static_cast<int>(mean.size());
  if (n < 1) fail("the mean must have at least one coordinate");
  if (params_.lambda == 0) params_.lambda = defaultPopulationSize(n);
  constants_ = cmaesConstants(n, params_.lambda);

  checkRate(params_.c_1, "c_1", true);
  checkRate(params_.c_mu, "c_mu", true);
  checkRate(params_.c_c, "c_c", false);
  if (params_.diagonal) {
    // sep-CMA: a diagonal C has n free parameters instead of n(n+1)/2 and can learn faster.
    const double scale = (n + 2) / 3.0;
    constants_.c_1 = std::min(1.0, constants_.c_1 * scale);
    constants_.c_mu = std::min(1 - constants_.c_1, constants_.c_mu * scale);
  }
  if (!(params_.rate_scale > 0) || !std::isfinite(params_.rate_scale)) fail("rate_scale must be positive");
  constants_.c_1 = std::min(1.0, constants_.c_1 * params_.rate_scale);
  constants_.c_mu = std::min(1 - constants_.c_1, constants_.c_mu * params_.rate_scale);
  if (params_.c_1) constants_.c_1 = *params_.c_1;
  if (params_.c_mu)
    constants_.c_mu = *params_.c_mu;
  else
    constants_.c_mu = std::min(constants_.c_mu, 1 - constants_.c_1);
  if (params_.c_c) constants_.c_c = *params_.c_c;
  if (constants_.c_1 + constants_.c_mu > 1) fail("c_1 + c_mu must not exceed 1");

  const double inf = std::numeric_limits<double>::infinity();
  if (params_.lower.size() || params_.upper.size()) {
    if (params_.lower.size() == 0) params_.lower = Eigen::VectorXd::Constant(n, -inf);
    if (params_.upper.size() == 0) params_.upper = Eigen::VectorXd::Constant(n, inf);
    if (params_.lower.size() != n || params_.upper.size() != n) fail("bounds must have the mean's size " + std::to_string(n));
    for (int i = 0; i < n; ++i)
      if (std::isnan(params_.lower[i]) || std::isnan(params_.upper[i]) || params_.lower[i] > params_.upper[i])
        fail("bound " + std::to_string(i) + " is NaN or has lower > upper");
  }

  CmaesState s;
  s.mean = mean;
  s.sigma = sigma;
  s.covariance = Eigen::MatrixXd::Identity(n, n);
  s.p_sigma = Eigen::VectorXd::Zero(n);
  s.p_c = Eigen::VectorXd::Zero(n);
  setState(s);
}

void Cmaes::checkVector(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != dimension())
    fail(std::string(what) + " has " + std::to_string(v.size()) + " coordinates, expected " + std::to_string(dimension()));
  if (!v.allFinite()) fail(std::string(what) + " is not finite");
}

void Cmaes::decompose() {
  const int n = dimension();
  Eigen::MatrixXd& c = state_.covariance;
  if (params_.diagonal) {
    b_ = Eigen::MatrixXd::Identity(n, n);
    d_ = c.diagonal().cwiseSqrt();
    return;
  }
  c = (0.5 * (c + c.transpose())).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  // C stays positive definite in exact arithmetic (every update term is); if rounding ever
  // breaks that, lift the spectrum just above zero rather than sample from a broken matrix.
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() <= 0) {
    const double top = std::max(eig.eigenvalues().maxCoeff(), std::numeric_limits<double>::min());
    c.diagonal().array() += 1e-14 * top - std::min(0.0, eig.eigenvalues().minCoeff());
    eig.compute(c);
  }
  b_ = eig.eigenvectors();
  d_ = eig.eigenvalues().cwiseSqrt();
  sqrt_c_ = b_ * d_.asDiagonal() * b_.transpose();
  inv_sqrt_c_ = b_ * d_.cwiseInverse().asDiagonal() * b_.transpose();
}

Eigen::VectorXd Cmaes::sample(const Eigen::VectorXd& z) const {
  if (z.size() != dimension())
    fail("z has " + std::to_string(z.size()) + " coordinates, expected " + std::to_string(dimension()));
  if (params_.diagonal) return state_.mean + state_.sigma * d_.cwiseProduct(z);
  return state_.mean + state_.sigma * (sqrt_c_ * z);
}

Eigen::VectorXd Cmaes::candidate(Rng& rng) const { return repair(sample(standardNormal(rng, dimension()))); }

std::vector<Eigen::VectorXd> Cmaes::ask(int count, const std::function<Rng(int index)>& rng_for) const {
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    Rng rng = rng_for(i);
    out.push_back(candidate(rng));
  }
  return out;
}

Eigen::VectorXd Cmaes::repair(const Eigen::VectorXd& x) const {
  if (params_.lower.size() == 0) return x;
  return x.cwiseMax(params_.lower).cwiseMin(params_.upper);
}

double Cmaes::mahalanobisNorm(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd y = x - state_.mean;
  const Eigen::VectorXd w = params_.diagonal ? Eigen::VectorXd(y.cwiseQuotient(d_)) : Eigen::VectorXd(inv_sqrt_c_ * y);
  return w.norm() / state_.sigma;
}

std::vector<int> Cmaes::tell(const std::vector<Eigen::VectorXd>& candidates, const std::vector<double>& fitness,
                             const std::vector<bool>& injected) {
  const CmaesConstants& k = constants_;
  const auto lambda = static_cast<std::size_t>(k.lambda);
  if (candidates.size() != lambda || fitness.size() != lambda || (!injected.empty() && injected.size() != lambda))
    fail("tell() needs exactly lambda = " + std::to_string(k.lambda) + " candidates, fitness values and (if any) injected flags");
  for (const auto& x : candidates) checkVector(x, "a candidate");

  const bool bounded = params_.lower.size() > 0;
  const auto onBound = [&](const Eigen::VectorXd& x) {
    return bounded && ((x.array() == params_.lower.array()) || (x.array() == params_.upper.array())).any();
  };
  const auto whiten = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    if (params_.diagonal) return v.cwiseQuotient(d_);
    return inv_sqrt_c_ * v;
  };

  // Selection: the μ best steps y = (x − m)/σ, injected and repaired ones clipped.
  std::vector<int> order = rankByFitness(fitness);
  CmaesState& s = state_;
  const int n = k.n;
  Eigen::MatrixXd y(n, k.mu);
  for (int j = 0; j < k.mu; ++j) {
    const auto i = static_cast<std::size_t>(order[static_cast<std::size_t>(j)]);
    y.col(j) = (candidates[i] - s.mean) / s.sigma;
    if ((!injected.empty() && injected[i]) || onBound(candidates[i])) {
      const double norm = whiten(y.col(j)).norm();
      if (norm > k.injected_limit) y.col(j) *= k.injected_limit / norm;
    }
  }
  const Eigen::VectorXd yw = y * k.weights;

  // Recombination (c_m = 1), then cumulation for step-size control with the old C^{-1/2}.
  s.mean += s.sigma * yw;
  s.p_sigma = (1 - k.c_sigma) * s.p_sigma + std::sqrt(k.c_sigma * (2 - k.c_sigma) * k.mu_eff) * whiten(yw);
  const double ps_norm = s.p_sigma.norm();

  // h_σ stalls the update of p_c when ‖p_σ‖ is large (σ is growing fast, e.g. after a
  // small start), so that C does not elongate too quickly.
  const double ps_scale = std::sqrt(1 - std::pow(1 - k.c_sigma, 2.0 * (s.generation + 1)));
  const bool h_sigma = ps_norm / ps_scale < (1.4 + 2.0 / (n + 1)) * k.chi_n;
  s.p_c = (1 - k.c_c) * s.p_c;
  if (h_sigma) s.p_c += std::sqrt(k.c_c * (2 - k.c_c) * k.mu_eff) * yw;
  // The variance lost from p_c by stalling, given back to C: δ(h_σ) = (1 − h_σ)c_c(2 − c_c).
  const double delta = h_sigma ? 0.0 : k.c_c * (2 - k.c_c);

  // Rank-one and rank-μ update (Σw = 1).
  const double keep = 1 + k.c_1 * delta - k.c_1 - k.c_mu;
  if (params_.diagonal) {
    const Eigen::VectorXd rank_mu = y.array().square().matrix() * k.weights;
    s.covariance.diagonal() = keep * s.covariance.diagonal() + k.c_1 * s.p_c.cwiseAbs2() + k.c_mu * rank_mu;
  } else {
    s.covariance = keep * s.covariance + k.c_1 * s.p_c * s.p_c.transpose() + k.c_mu * y * k.weights.asDiagonal() * y.transpose();
  }

  s.sigma *= std::exp((k.c_sigma / k.d_sigma) * (ps_norm / k.chi_n - 1));
  ++s.generation;
  decompose();
  return order;
}

void Cmaes::setMean(const Eigen::VectorXd& mean) {
  checkVector(mean, "the mean");
  state_.mean = mean;
}

void Cmaes::setSigma(double sigma) {
  checkSigma(sigma);
  state_.sigma = sigma;
}

void Cmaes::setCovariance(const Eigen::MatrixXd& covariance) {
  state_.covariance = checkedCovariance(covariance);
  decompose();
}

void Cmaes::setState(const CmaesState& state) {
  // Everything is checked before anything changes, so a refused state leaves this one intact.
  checkVector(state.mean, "the mean");
  checkVector(state.p_sigma, "p_sigma");
  checkVector(state.p_c, "p_c");
  if (state.generation < 0) fail("the generation must not be negative");
  checkSigma(state.sigma);
  Eigen::MatrixXd c = checkedCovariance(state.covariance);
  state_ = state;
  state_.covariance = std::move(c);
  decompose();
}

void Cmaes::checkSigma(double sigma) {
  if (!std::isfinite(sigma) || sigma <= 0) fail("sigma must be finite and positive, got " + std::to_string(sigma));
}

Eigen::MatrixXd Cmaes::checkedCovariance(const Eigen::MatrixXd& covariance) const {
  const int n = dimension();
  if (covariance.rows() != n || covariance.cols() != n)
    fail("the covariance must be " + std::to_string(n) + "x" + std::to_string(n));
  if (!covariance.allFinite()) fail("the covariance is not finite");
  Eigen::MatrixXd c = 0.5 * (covariance + covariance.transpose());
  if (params_.diagonal) {
    if (!(c.array() == Eigen::MatrixXd(c.diagonal().asDiagonal()).array()).all())
      fail("in diagonal mode the covariance must be diagonal");
    if (!(c.diagonal().array() > 0).all()) fail("the covariance must be positive definite");
  } else if (Eigen::LLT<Eigen::MatrixXd>(c).info() != Eigen::Success) {
    fail("the covariance must be positive definite");
  }
  return c;
}

}  // namespace kumite
