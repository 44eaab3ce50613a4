#pragma once
// A plan: the joint targets of one fighter over the planning horizon, as a cubic spline of
// n_spline_points control points (the paper: 3 points × (16 joint targets + 1 time) = 51
// parameters). This header is the one place that defines what a plan means; the network
// sends what it implies (the actions of the next frames), so the meaning is wire format too.
//
// Meaning, exactly:
// - A plan belongs to a start frame s. Time τ is measured in seconds from the start of
//   frame s. The spline passes through the start point (τ = 0, value = `start`, the targets
//   the actuators held during frame s−1) and the control points P_1..P_n at knot times
//   0 < t_1 < t_2 < … < t_n.
// - Parameters are stored as (P_k, d_k) pairs where d_k = t_k − t_{k−1} > 0 (t_0 = 0): the
//   vector is [P_1 (16 values, rad), d_1 (s), P_2, d_2, …]. Every decode clamps each d_k to
//   [min_interval, max_interval], so knots stay positive and ordered whatever the
//   optimizer proposes.
// - Interpolation is cubic Hermite per joint with Catmull–Rom tangents for non-uniform
//   knots: the tangent at an inner point is (P_{k+1} − P_{k−1}) / (t_{k+1} − t_{k−1}), at
//   the start point the one-sided slope towards P_1, and zero at P_n. Before τ = 0 the value
//   is `start`; after t_n it is P_n (the targets are held).
// - The action for frame s + i is the spline at τ = (i + 1)·dt, the target reached by the
//   end of that frame, quantized by Action.
// - Shifting by one frame (shifted()): the start becomes the value at τ = dt, and every knot
//   time drops by dt; a first point whose knot would come within min_interval of the new
//   start is removed, and P_n is repeated max_interval after the last knot so the point
//   count stays n.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "kumite/sim/action.h"
#include "kumite/sim/model.h"

namespace kumite {

/// Limits on a plan's knot intervals.
struct PlanTiming {
  double dt = 1.0 / 30;            ///< frame time, s
  double min_interval = 1.0 / 30;  ///< smallest d_k, s
  double max_interval = 0.6;       ///< largest d_k, s
};

/// A joint-target spline of one fighter (see the header comment for the exact meaning).
class Plan {
 public:
  /// Joint targets of one point.
  using Targets = std::array<double, kActuatedDof>;

  /// A plan holding `hold` from the start: every point equals it, knots evenly spread
  /// over `horizon` seconds.
  static Plan constant(const Targets& hold, int points, double horizon, const PlanTiming& timing);
  /// A plan from `start` and a parameter vector of points × 17 values (decoded, knots clamped).
  static Plan fromParams(const Targets& start, const Eigen::VectorXd& params, const PlanTiming& timing);

  /// The parameter vector [P_1, d_1, P_2, d_2, …].
  Eigen::VectorXd params() const;
  /// Number of parameters (points × 17).
  int paramCount() const { return static_cast<int>(points_.size()) * (kActuatedDof + 1); }
  /// Number of control points.
  int pointCount() const { return static_cast<int>(points_.size()); }

  /// Targets at τ seconds after the start of the start frame.
  Targets at(double tau) const;
  /// Joint targets of the action for frame start + i (the spline at (i + 1)·dt).
  Targets targetsForFrame(int i) const { return at((i + 1) * timing_.dt); }
  /// The quantized action for frame start + i with body commands `body`.
  Action actionForFrame(int i, BodyCommand body) const { return Action::fromTargets(targetsForFrame(i), body); }
  /// The plan one frame later (see the header comment).
  Plan shifted() const;

  /// The start value (targets held during the frame before the start).
  const Targets& start() const { return start_; }
  /// Knot time t_k of point k (0-based), s.
  double knotTime(int k) const { return times_[static_cast<std::size_t>(k)]; }
  /// Point k's targets.
  const Targets& point(int k) const { return points_[static_cast<std::size_t>(k)]; }
  /// The timing limits.
  const PlanTiming& timing() const { return timing_; }

 private:
  Targets start_{};
  std::vector<Targets> points_;
  std::vector<double> times_;  // absolute knot times t_k, increasing
  PlanTiming timing_;
};

/// Shifts a parameter vector (or a CMA-ES mean) the way Plan::shifted() shifts a plan's
/// knots: d_1 drops by dt; when point 1 is removed its block is dropped and the last block
/// repeated. Returns the index permutation applied to blocks (for carrying covariances):
/// new block b came from old block source[b].
std::vector<int> shiftParams(Eigen::VectorXd& params, const PlanTiming& timing, int points);

}  // namespace kumite
