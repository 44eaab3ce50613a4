#include "kumite/control/plan.h"

#include <algorithm>

namespace kumite {
namespace {

constexpr int kBlock = kActuatedDof + 1;

}  // namespace

Plan Plan::constant(const Targets& hold, int points, double horizon, const PlanTiming& timing) {
  Plan p;
  p.timing_ = timing;
  p.start_ = hold;
  const double step = std::clamp(horizon / points, timing.min_interval, timing.max_interval);
  for (int k = 0; k < points; ++k) {
    p.points_.push_back(hold);
    p.times_.push_back(step * (k + 1));
  }
  return p;
}

Plan Plan::fromParams(const Targets& start, const Eigen::VectorXd& params, const PlanTiming& timing) {
  Plan p;
  p.timing_ = timing;
  p.start_ = start;
  const int n = static_cast<int>(params.size()) / kBlock;
  double t = 0;
  for (int k = 0; k < n; ++k) {
    Targets q;
    for (int j = 0; j < kActuatedDof; ++j) q[static_cast<std::size_t>(j)] = params[k * kBlock + j];
    t += std::clamp(params[k * kBlock + kActuatedDof], timing.min_interval, timing.max_interval);
    p.points_.push_back(q);
    p.times_.push_back(t);
  }
  return p;
}

Eigen::VectorXd Plan::params() const {
  Eigen::VectorXd v(paramCount());
  double prev = 0;
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const auto base = static_cast<Eigen::Index>(k) * kBlock;
    for (int j = 0; j < kActuatedDof; ++j) v[base + j] = points_[k][static_cast<std::size_t>(j)];
    v[base + kActuatedDof] = times_[k] - prev;
    prev = times_[k];
  }
  return v;
}

Plan::Targets Plan::at(double tau) const {
  if (points_.empty() || tau <= 0) return start_;
  if (tau >= times_.back()) return points_.back();
  // Segment [k-1, k] with point -1 = the start at time 0.
  std::size_t k = 0;
  while (times_[k] < tau) ++k;
  const double t0 = k == 0 ? 0.0 : times_[k - 1], t1 = times_[k];
  const Targets& p0 = k == 0 ? start_ : points_[k - 1];
  const Targets& p1 = points_[k];
  const double h = t1 - t0, s = (tau - t0) / h;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  Targets out;
  for (std::size_t j = 0; j < out.size(); ++j) {
    // Tangent at p0: one-sided at the start, Catmull-Rom inside.
    double m0, m1;
    if (k == 0) {
      m0 = (p1[j] - p0[j]) / h;
    } else {
      const double tp = k >= 2 ? times_[k - 2] : 0.0;
      const double vp = k >= 2 ? points_[k - 2][j] : start_[j];
      m0 = (p1[j] - vp) / (t1 - tp);
    }
    if (k + 1 == points_.size()) {
      m1 = 0;
    } else {
      m1 = (points_[k + 1][j] - p0[j]) / (times_[k + 1] - t0);
    }
    out[j] = h00 * p0[j] + h10 * h * m0 + h01 * p1[j] + h11 * h * m1;
  }
  return out;
}

Plan Plan::shifted() const {
  Plan p = *this;
  p.start_ = at(timing_.dt);
  for (double& t : p.times_) t -= timing_.dt;
  if (!p.times_.empty() && p.times_.front() < timing_.min_interval) {
    p.points_.erase(p.points_.begin());
    p.times_.erase(p.times_.begin());
    p.points_.push_back(points_.back());
    p.times_.push_back((p.times_.empty() ? 0.0 : p.times_.back()) + timing_.max_interval);
  }
  return p;
}

std::vector<int> shiftParams(Eigen::VectorXd& params, const PlanTiming& timing, int points) {
  std::vector<int> source(static_cast<std::size_t>(points));
  for (int b = 0; b < points; ++b) source[static_cast<std::size_t>(b)] = b;
  if (points == 0) return source;
  params[kActuatedDof] -= timing.dt;
  if (params[kActuatedDof] >= timing.min_interval) return source;
  // Drop block 0: its remaining interval joins block 1's, the last block repeats.
  const double rest = std::max(0.0, params[kActuatedDof]);
  Eigen::VectorXd out = params;
  for (int b = 0; b + 1 < points; ++b) {
    out.segment(Eigen::Index{b} * kBlock, kBlock) = params.segment(Eigen::Index{b + 1} * kBlock, kBlock);
    source[static_cast<std::size_t>(b)] = b + 1;
  }
  if (points > 1) out[kActuatedDof] += rest;
  out.segment(Eigen::Index{points - 1} * kBlock, kBlock) = params.segment(Eigen::Index{points - 1} * kBlock, kBlock);
  out[(points - 1) * kBlock + kActuatedDof] = timing.max_interval;
  source[static_cast<std::size_t>(points - 1)] = points - 1;
  params = out;
  return source;
}

}  // namespace kumite
