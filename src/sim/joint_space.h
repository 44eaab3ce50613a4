#pragma once
// One fighter's joint space: its mass matrix from the bones' current frames, and the
// backward-Euler solve that turns the drives of a substep into joint torques.
//
// Why: explicit PD torques on the light distal links (wrists, forearm and shoulder twist)
// diverge unless the substep is tiny (kumite-bench substeps: 6 per frame at least). Taking
// back H * qddot with qddot from (M + H) qddot = tau + g makes every spring and damper
// implicit, so the substep is chosen for accuracy and contacts, not for stability.
//
// Coordinates: 0 is the rail; an actuated bone's coordinates start at 1 + first_dof (ball
// joints: angular velocity of the child relative to the parent in the child frame, as
// Bullet's spherical joints; hinges: the angle).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <vector>

#include "actuators.h"
#include "kumite/sim/model.h"

namespace kumite::detail {

/// Where a bone is, in world coordinates.
struct BoneFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< bone frame to world
  Eigen::Vector3d com = Eigen::Vector3d::Zero();           ///< centre of mass
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();         ///< joint pivot (the bone frame's origin)
};

/// Coordinates of one fighter: the rail plus every actuated DOF.
constexpr int kCoords = 1 + kActuatedDof;
/// A joint-space matrix (fixed size: no allocation in the step).
using CoordMatrix = Eigen::Matrix<double, kCoords, kCoords>;
/// A joint-space vector.
using CoordVector = Eigen::Matrix<double, kCoords, 1>;

/// Mass matrix, gravity and the implicit drive solve of one fighter.
class JointSpace {
 public:
  /// Sizes the workspace for `model` (which must outlive this).
  explicit JointSpace(const Model& model);

  /// First coordinate of bone `bone`.
  int offset(int bone) const { return offset_[static_cast<std::size_t>(bone)]; }

  /// Mass matrix and gravity's generalized force at `frames` (one per bone).
  void update(const std::vector<BoneFrame>& frames, const Eigen::Vector3d& gravity);
  /// The mass matrix of the last update().
  const CoordMatrix& massMatrix() const { return mass_; }
  /// Gravity's generalized force of the last update().
  const CoordVector& gravityForce() const { return gravity_; }

  /// Joint torques for one substep `h` from `drives` (one per bone): backward Euler on
  /// every drive, muscles clamped to their limits (a clamped coordinate is then a constant
  /// torque and the solve is repeated), joint limits unclamped. The result is indexed by
  /// coordinate and valid until the next call.
  const CoordVector& solve(const std::vector<JointDrive>& drives);

 private:
  // One column of a bone's Jacobian: an ancestor coordinate that moves it.
  struct Column {
    int bone = 0, axis = 0, coord = 0;
  };
  const Model& model_;
  std::vector<int> offset_;
  std::vector<Eigen::Vector3d> inertia_;    // per bone, principal moments
  std::vector<std::vector<Column>> chain_;  // per bone, root first
  CoordMatrix mass_, system_, work_;
  CoordVector gravity_, rhs_, accel_, torque_;
  CoordVector muscle_, muscle_h_, muscle_max_, held_;
  std::array<bool, kCoords> clamped_{};
  Eigen::LLT<CoordMatrix> llt_, first_llt_;  // first_llt_ factors first_matrix_, the unclamped system
  CoordMatrix first_matrix_;
  bool first_factored_ = false;
};

}  // namespace kumite::detail
