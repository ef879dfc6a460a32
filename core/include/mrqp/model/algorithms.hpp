#pragma once
/// @file
/// Rigid-body algorithms as free functions `f(const Model&, Data&, ...)`.
///
/// None of them allocates once Data is built. Vectors are `q` (size nq), `v`, `a`, `tau`
/// (size nv). With a floating base, q = [x y z qx qy qz qw, joints], v = [body twist, joints].

#include <Eigen/Core>
#include <random>
#include <vector>

#include "mrqp/model/data.hpp"
#include "mrqp/model/model.hpp"

namespace mrqp {

/// Coordinates of a Jacobian or a velocity of a frame.
enum class ReferenceFrame {
  Local,              ///< The frame's own axes, at its origin.
  LocalWorldAligned,  ///< World axes, at the frame's origin.
};

/// Body placements.
void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q);
/// Body placements and twists.
void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v);
/// Body placements, twists and spatial accelerations (a = 0 gives the bias accelerations
/// `Jdot qdot`).
void forwardKinematics(const Model& model, Data& data, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v, const Eigen::VectorXd& a);

/// World placements of every frame, from the current body placements.
void updateFramePlacements(const Model& model, Data& data);
/// World placement of one frame, from the current body placements.
const SE3& updateFramePlacement(const Model& model, Data& data, int frame);

/// Forward kinematics plus the world motion subspace of every joint (Data::jointJacobians).
void computeJointJacobians(const Model& model, Data& data, const Eigen::VectorXd& q);
/// The motion subspaces from the current body placements (forwardKinematics already run).
void computeJointJacobians(const Model& model, Data& data);

/// 6 × nv Jacobian of frame `frame` ([linear; angular]), after computeJointJacobians.
/// Columns outside the frame's support are zero.
void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf,
                   Eigen::Ref<Matrix6Xd> J);
/// Twist of frame `frame` ([linear velocity of its origin; angular]), after
/// forwardKinematics with v and updateFramePlacement(s).
Vector6d frameVelocity(const Model& model, const Data& data, int frame, ReferenceFrame rf);
/// Classical acceleration of frame `frame`: the acceleration of its origin point and its
/// angular acceleration, after forwardKinematics with v and a. With a = 0 it is the
/// bias acceleration `Jdot qdot` of the frame Jacobian in the same reference frame.
Vector6d frameClassicalAcceleration(const Model& model, const Data& data, int frame,
                                    ReferenceFrame rf);

/// 6 × nv world-aligned Jacobian of a point moving with body `body`, at world position
/// `point` (after computeJointJacobians): linear velocity of that material point, angular
/// velocity of the body. Columns outside the body's support are zero.
void pointJacobian(const Model& model, const Data& data, int body, const Eigen::Vector3d& point,
                   Eigen::Ref<Matrix6Xd> J);
/// Classical acceleration (world axes) of the material point of body `body` at world
/// position `point`, and the body's angular acceleration, after forwardKinematics with v, a;
/// with a = 0 it is the bias `Jdot qdot` of pointJacobian.
Vector6d pointClassicalAcceleration(const Model& model, const Data& data, int body,
                                    const Eigen::Vector3d& point);
/// Twist (world axes) of the material point of body `body` at world position `point`.
Vector6d pointVelocity(const Model& model, const Data& data, int body,
                       const Eigen::Vector3d& point);

/// Joint-space inertia matrix M(q) by the composite-rigid-body algorithm (full, symmetric).
const Eigen::MatrixXd& crba(const Model& model, Data& data, const Eigen::VectorXd& q);
/// Inverse dynamics τ = M(q) a + N(q, v) by the recursive Newton–Euler algorithm.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const Eigen::VectorXd& a);
/// N(q, v): Coriolis, centrifugal and gravity torques.
const Eigen::VectorXd& nonLinearEffects(const Model& model, Data& data, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& v);
/// Gravity torques G(q).
const Eigen::VectorXd& computeGeneralizedGravity(const Model& model, Data& data,
                                                 const Eigen::VectorXd& q);
/// Joint torques (size nv, zero on a floating base) that hold `q` at rest with 6-D wrenches
/// on the frames `frames`: τ = G − Jᵀf, where f is the least-norm set of wrenches that
/// carries the floating base's share of G (a fixed base needs none: τ = G). Allocates; a
/// check for contact events, not for the control tick.
Eigen::VectorXd staticTorques(const Model& model, Data& data, const Eigen::VectorXd& q,
                              const std::vector<int>& frames);
/// Forward dynamics a = M⁻¹ (τ − N), by the articulated-body algorithm (aba) into
/// Data::qdd. Leaves body placements and twists as forwardKinematics(q, v) would; M and N
/// are not formed.
const Eigen::VectorXd& forwardDynamics(const Model& model, Data& data, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& v, const Eigen::VectorXd& tau);
/// Featherstone's articulated-body algorithm, O(nv): a = M⁻¹ (τ − N) into Data::qdd, in
/// three passes (twists and bias forces, articulated inertias from the leaves, accelerations
/// from the root), with gravity. Leaves body placements and twists as forwardKinematics(q, v).
const Eigen::VectorXd& aba(const Model& model, Data& data, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& v, const Eigen::VectorXd& tau);
/// Forward dynamics through the mass matrix: N by nonLinearEffects, M by crba (both left in
/// Data), then a Cholesky solve into Data::qdd. The reference aba is checked against; slower.
const Eigen::VectorXd& forwardDynamicsCrba(const Model& model, Data& data, const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& v, const Eigen::VectorXd& tau);

/// Centre of mass (and its velocity / acceleration when v / a are given; with a = 0 the
/// acceleration is the CoM bias acceleration `Jcom_dot v`).
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q);
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v);
const Eigen::Vector3d& centerOfMass(const Model& model, Data& data, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v, const Eigen::VectorXd& a);
/// CoM and its 3 × nv Jacobian (Data::comJacobian), forward kinematics included.
const Matrix3Xd& jacobianCenterOfMass(const Model& model, Data& data, const Eigen::VectorXd& q);

/// Everything a whole-body controller needs at (q, v), sharing the passes: placements,
/// twists, bias accelerations, frame placements, joint Jacobians, M, N, CoM, its velocity,
/// bias acceleration and Jacobian.
void computeAllTerms(const Model& model, Data& data, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v);

/// Kinetic energy ½ vᵀ M v (after crba at q).
double kineticEnergy(const Model& model, Data& data, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v);
/// Potential energy in the model's gravity field (zero at the world origin height).
double potentialEnergy(const Model& model, Data& data, const Eigen::VectorXd& q);

/// q ⊕ v: the configuration reached from q after unit time at velocity v (SE3 exponential
/// of the base twist, sum elsewhere). `qOut` may alias `q`.
void integrate(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               Eigen::VectorXd& qOut);
/// Convenience form of integrate returning a new vector.
Eigen::VectorXd integrate(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
/// q1 ⊖ q0: the velocity v with integrate(q0, v) == q1 (SE3 logarithm for the base).
void difference(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                Eigen::VectorXd& vOut);
/// Normalizes the base quaternion of q in place.
void normalize(const Model& model, Eigen::VectorXd& q);
/// A random configuration: joints uniform in their limits (over at most one turn, around 0
/// when the range allows: ±π when unlimited), base
/// position in [−1, 1]³ and a uniformly random orientation.
Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng);

}  // namespace mrqp
