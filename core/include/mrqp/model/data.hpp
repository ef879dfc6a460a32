#pragma once
/// @file
/// The per-tick workspace of the algorithms: everything they compute, preallocated.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "mrqp/model/model.hpp"
#include "mrqp/model/spatial.hpp"

namespace mrqp {

namespace detail {
struct DataAccess;
}

/// Workspace for one Model. Constructing it allocates everything the algorithms in
/// algorithms.hpp need; after that they run without heap allocation. Results stay valid
/// until the next algorithm call that recomputes them. One Data per thread.
class Data {
 public:
  explicit Data(const Model& model);

  /// World placement of body `i` (after forwardKinematics).
  const SE3& bodyPlacement(int i) const { return oMi_[static_cast<std::size_t>(i)]; }
  /// Placement of body `i` in its parent body.
  const SE3& bodyPlacementInParent(int i) const { return liMi_[static_cast<std::size_t>(i)]; }
  /// World placement of frame `f` (after updateFramePlacements or updateFramePlacement).
  const SE3& framePlacement(int f) const { return oMf_[static_cast<std::size_t>(f)]; }
  /// Twist of body `i` in its own frame (after forwardKinematics with v).
  const Vector6d& bodyVelocity(int i) const { return v_[static_cast<std::size_t>(i)]; }
  /// Spatial acceleration of body `i` in its own frame (after forwardKinematics with v, a;
  /// with a = 0 this is the bias acceleration). Gravity is not included.
  const Vector6d& bodyAcceleration(int i) const { return a_[static_cast<std::size_t>(i)]; }
  /// Motion subspace of every velocity index in the world frame at the world origin
  /// (after computeJointJacobians): column k is the twist produced by unit v_k.
  const Matrix6Xd& jointJacobians() const { return J_; }
  /// Joint-space inertia matrix (after crba), symmetric.
  const Eigen::MatrixXd& massMatrix() const { return M_; }
  /// Coriolis, centrifugal and gravity torques (after nonLinearEffects).
  const Eigen::VectorXd& nonLinearEffects() const { return nle_; }
  /// Gravity torques (after computeGeneralizedGravity).
  const Eigen::VectorXd& gravityTorques() const { return g_; }
  /// Joint torques (after rnea).
  const Eigen::VectorXd& tau() const { return tau_; }
  /// Joint accelerations (after forwardDynamics, aba or forwardDynamicsCrba).
  const Eigen::VectorXd& qdd() const { return qdd_; }
  /// Centre of mass, its velocity, and its acceleration (after centerOfMass); the
  /// acceleration computed with a = 0 is the CoM bias acceleration.
  const Eigen::Vector3d& com() const { return com_; }
  const Eigen::Vector3d& comVelocity() const { return vcom_; }
  const Eigen::Vector3d& comAcceleration() const { return acom_; }
  /// CoM Jacobian (after jacobianCenterOfMass), 3 × nv.
  const Matrix3Xd& comJacobian() const { return Jcom_; }
  /// Mass of the subtree rooted at body `i`.
  double subtreeMass(int i) const { return subtreeMass_[static_cast<std::size_t>(i)]; }
  /// Number of velocity variables this workspace was built for.
  int nv() const { return static_cast<int>(nle_.size()); }

 private:
  friend struct detail::DataAccess;

  std::vector<SE3> liMi_, oMi_, oMf_;
  std::vector<Vector6d> v_, a_, ag_, f_;  // ag_: acceleration with gravity (RNEA)
  std::vector<double> subtreeMass_;
  std::vector<Eigen::Vector3d> subtreeMc_;  // mass-weighted subtree CoM in world frame
  std::vector<double> worldMass_;           // for world-frame CRBA: m, m c, I about origin
  std::vector<Eigen::Vector3d> worldH_;
  std::vector<Eigen::Matrix3d> worldI_;
  // Articulated-body algorithm (aba.cpp), body frames: articulated inertias, bias forces,
  // velocity-product accelerations c = v × S q̇, U = Ia S per 1-DoF joint; D⁻¹ and
  // u = τ − Sᵀ pA by velocity index.
  std::vector<Matrix6d> abaIa_;
  std::vector<Vector6d> abaPa_, abaC_, abaU_;
  Eigen::VectorXd abaDinv_, abaUtau_;
  Matrix6Xd J_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd nle_, g_, tau_, qdd_, rhs_, zeroV_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::Vector3d com_, vcom_, acom_;
  Matrix3Xd Jcom_;
};

}  // namespace mrqp
