#pragma once
// CMA-ES (minimization) with the defaults of Hansen's tutorial, arXiv 1604.00772 (Table 1 and
// Appendix A), positive recombination weights only. One generation is ask → evaluate → tell.
//
// The planner uses it in three ways the textbook loop does not:
//  * Candidate i's random numbers come from a stream the caller names, e.g.
//    Rng(seed, frame, generation, i), so a population does not depend on thread count or
//    sampling order (DESIGN.md, "Planning under input delay").
//  * Some population members are injected (sampled around other means, or given outright).
//    Hansen, arXiv 1110.4181: an injected x enters the update as y = (x − m)/σ with its
//    Mahalanobis norm ‖C^{-1/2} y‖ clipped to at most sqrt(n) + 2n/(n+2) (y is scaled down,
//    never up), so one far-away point cannot throw the mean, the paths, C or σ off. A sampled
//    y has a norm near sqrt(n) and is almost never affected by that limit.
//  * The whole state (mean, σ, C, paths, generation) is carried from frame to frame and the
//    mean shifted like a time-shifted plan: it can be read and set at any time.
//
// Box bounds: ask() repairs each candidate by clamping it into the box, and the repaired
// point is what gets evaluated and what tell() uses. A repaired point no longer follows the
// sampling distribution, so tell() treats it like an injected one (clipped as above); it
// recognizes it by a coordinate lying exactly on a bound, which a sampled point does with
// probability zero.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "kumite/control/rng.h"

namespace kumite {

/// The strategy constants of the tutorial's Table 1 for dimension n and population λ.
struct CmaesConstants {
  int n = 0;
  int lambda = 0;
  int mu = 0;                 ///< floor(λ/2) parents
  Eigen::VectorXd weights;    ///< μ weights ∝ ln((λ+1)/2) − ln i, summing to 1, decreasing
  double mu_eff = 0;          ///< (Σw)² / Σw²
  double c_sigma = 0;         ///< (μ_eff+2)/(n+μ_eff+5)
  double d_sigma = 0;         ///< 1 + 2·max(0, sqrt((μ_eff−1)/(n+1)) − 1) + c_σ
  double c_c = 0;             ///< (4+μ_eff/n)/(n+4+2μ_eff/n)
  double c_1 = 0;             ///< 2/((n+1.3)²+μ_eff)
  double c_mu = 0;            ///< min(1−c_1, 2(μ_eff−2+1/μ_eff)/((n+2)²+μ_eff))
  double chi_n = 0;           ///< E‖N(0,I)‖ ≈ sqrt(n)(1 − 1/(4n) + 1/(21n²))
  double injected_limit = 0;  ///< sqrt(n) + 2n/(n+2): the Mahalanobis clip of injected points
};

/// The default population size 4 + floor(3 ln n).
int defaultPopulationSize(int n);

/// The tutorial's defaults for dimension `n` ≥ 1 and population `lambda` ≥ 2.
/// Throws std::invalid_argument otherwise.
CmaesConstants cmaesConstants(int n, int lambda);

/// How to build a Cmaes (Box2D-style def struct: every field has a default).
struct CmaesParams {
  int lambda = 0;              ///< population size; 0 means defaultPopulationSize(n)
  std::optional<double> c_1;   ///< overrides the rank-one learning rate
  std::optional<double> c_mu;  ///< overrides the rank-μ learning rate
  std::optional<double> c_c;   ///< overrides the cumulation constant of p_c
  /// Learn only the diagonal of C (sep-CMA, Ros & Hansen 2008): O(n) per sample, and, unless
  /// overridden, c_1 and c_μ are multiplied by (n+2)/3 as sep-CMA prescribes (c_μ then capped
  /// at 1 − c_1).
  bool diagonal = false;
  /// Multiplies the learning rates in use, c_1 and c_μ (the tutorial's, or sep-CMA's in
  /// diagonal mode; c_μ then capped at 1 − c_1); explicit c_1 / c_mu overrides are taken as
  /// they are. Must be positive.
  double rate_scale = 1.0;
  Eigen::VectorXd lower;  ///< box lower bounds (size n, entries may be −inf); empty: none
  Eigen::VectorXd upper;  ///< box upper bounds (size n, entries may be +inf); empty: none
};

/// Everything CMA-ES carries from one generation to the next.
struct CmaesState {
  Eigen::VectorXd mean;
  double sigma = 1;
  Eigen::MatrixXd covariance;  ///< C (diagonal in diagonal mode)
  Eigen::VectorXd p_sigma;     ///< conjugate evolution path (step size)
  Eigen::VectorXd p_c;         ///< evolution path (rank-one update)
  int generation = 0;          ///< number of tell() calls so far
};

/// Indices of `fitness` from best (smallest) to worst. NaN and ±inf rank below every finite
/// value (an evaluation that broke is the worst possible); ties keep index order.
std::vector<int> rankByFitness(std::span<const double> fitness);

/// n standard-normal values drawn in order from `rng`.
Eigen::VectorXd standardNormal(Rng& rng, int n);

/// The CMA evolution strategy. A plain value: copy it to fork an optimization. Like the
/// tutorial, it puts no limit on σ: a caller that keeps a converged strategy running must stop
/// or reset σ before σ·max(D) underflows (the planner's per-frame budget is a few generations).
class Cmaes {
 public:
  /// Starts at `mean` with step size `sigma` > 0, C = I and zero paths.
  /// Throws std::invalid_argument on non-finite input, bad sizes, bad bounds or rates.
  Cmaes(const Eigen::VectorXd& mean, double sigma, const CmaesParams& params = {});

  /// The dimension n.
  int dimension() const { return constants_.n; }
  /// The population size λ that tell() expects.
  int populationSize() const { return constants_.lambda; }
  /// The constants in use (the tutorial's, with the params' overrides applied).
  const CmaesConstants& constants() const { return constants_; }
  /// The params this strategy was built with (lambda filled in).
  const CmaesParams& params() const { return params_; }

  /// m + σ·C^{1/2}·z for a standard-normal z, not repaired. C^{1/2} = B·D·Bᵀ, the symmetric
  /// square root rather than B·D: the same N(m, σ²C), but it does not depend on the signs and
  /// order the eigensolver picks for B, and a rotated problem f(Rx) sampled with rotated draws
  /// Rᵀz reproduces the unrotated run exactly (up to rounding).
  Eigen::VectorXd sample(const Eigen::VectorXd& z) const;
  /// repair(sample(standardNormal(rng, n))): one candidate drawn from `rng`.
  Eigen::VectorXd candidate(Rng& rng) const;
  /// `count` candidates; candidate i is candidate(rng_for(i)), so it depends only on its own
  /// stream (typically Rng(seed, frame, generation, i)).
  std::vector<Eigen::VectorXd> ask(int count, const std::function<Rng(int index)>& rng_for) const;
  /// `x` clamped into the box (unchanged without bounds).
  Eigen::VectorXd repair(const Eigen::VectorXd& x) const;
  /// ‖C^{-1/2}(x − m)‖/σ: how many standard deviations of the search distribution x lies from m.
  double mahalanobisNorm(const Eigen::VectorXd& x) const;

  /// Updates the distribution from one evaluated generation of exactly λ candidates and
  /// returns their ranking (rankByFitness). `injected[i]` marks candidates that did not come
  /// from ask() (empty: none); they, and repaired ones, are clipped as the file comment says.
  /// Throws std::invalid_argument on wrong sizes or a non-finite candidate.
  std::vector<int> tell(const std::vector<Eigen::VectorXd>& candidates, const std::vector<double>& fitness,
                        const std::vector<bool>& injected = {});

  /// The mean m.
  const Eigen::VectorXd& mean() const { return state_.mean; }
  /// The step size σ.
  double sigma() const { return state_.sigma; }
  /// The covariance matrix C.
  const Eigen::MatrixXd& covariance() const { return state_.covariance; }
  /// B: the eigenvectors of C, one per column (the identity in diagonal mode).
  const Eigen::MatrixXd& eigenvectors() const { return b_; }
  /// D: the square roots of C's eigenvalues, in the order of B's columns.
  const Eigen::VectorXd& axisLengths() const { return d_; }
  /// The conjugate evolution path p_σ.
  const Eigen::VectorXd& pathSigma() const { return state_.p_sigma; }
  /// The evolution path p_c.
  const Eigen::VectorXd& pathC() const { return state_.p_c; }
  /// The number of tell() calls so far (the g of the h_σ test).
  int generation() const { return state_.generation; }
  /// The whole state (mean, σ, C, paths, generation).
  const CmaesState& state() const { return state_; }

  /// Moves the mean, keeping σ, C, the paths and the generation (a time-shifted plan).
  void setMean(const Eigen::VectorXd& mean);
  /// Sets σ > 0.
  void setSigma(double sigma);
  /// Sets C (symmetrized; must be positive definite, and diagonal in diagonal mode) and
  /// recomputes B and D.
  void setCovariance(const Eigen::MatrixXd& covariance);
  /// Sets the whole state at once, validated as the setters above, and recomputes B and D.
  void setState(const CmaesState& state);

 private:
  void decompose();
  void checkVector(const Eigen::VectorXd& v, const char* what) const;
  static void checkSigma(double sigma);
  Eigen::MatrixXd checkedCovariance(const Eigen::MatrixXd& covariance) const;

  CmaesParams params_;
  CmaesConstants constants_;
  CmaesState state_;
  Eigen::MatrixXd b_;           // eigenvectors of C
  Eigen::VectorXd d_;           // sqrt of eigenvalues
  Eigen::MatrixXd sqrt_c_;      // C^{1/2} = B·D·Bᵀ
  Eigen::MatrixXd inv_sqrt_c_;  // C^{-1/2} = B·D^{-1}·Bᵀ
};

}  // namespace kumite
