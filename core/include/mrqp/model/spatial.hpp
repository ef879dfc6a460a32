#pragma once
/// @file
/// Spatial algebra on fixed-size Eigen types.
///
/// Conventions (those of Pinocchio and Featherstone's "spatial vectors" in Plücker form):
/// - `SE3 aMb` maps coordinates in frame b to frame a: `x_a = R x_b + p`.
/// - A motion (twist) is `[v; w]`: linear velocity of the point at the frame origin, then
///   angular velocity, both in that frame's coordinates.
/// - A force (wrench) is `[f; n]`: force, then moment about the frame origin.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mrqp {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix3Xd = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Skew-symmetric matrix of `v`, such that `skew(v) * x == v.cross(x)`.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Rigid transform: rotation R and translation p, mapping child to parent coordinates.
class SE3 {
 public:
  SE3() : R_(Eigen::Matrix3d::Identity()), p_(Eigen::Vector3d::Zero()) {}
  SE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) : R_(R), p_(p) {}

  static SE3 identity() { return SE3(); }
  /// From roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)) and translation.
  static SE3 fromRpyXyz(const Eigen::Vector3d& rpy, const Eigen::Vector3d& xyz);

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& translation() const { return p_; }
  Eigen::Matrix3d& rotation() { return R_; }
  Eigen::Vector3d& translation() { return p_; }

  /// Composition: (aMb * bMc) = aMc.
  SE3 operator*(const SE3& m) const { return SE3(R_ * m.R_, R_ * m.p_ + p_); }
  /// Inverse transform bMa.
  SE3 inverse() const { return SE3(R_.transpose(), -(R_.transpose() * p_)); }

  /// Point in the child frame to the parent frame.
  Eigen::Vector3d actPoint(const Eigen::Vector3d& x) const { return R_ * x + p_; }
  /// Point in the parent frame to the child frame.
  Eigen::Vector3d actInvPoint(const Eigen::Vector3d& x) const { return R_.transpose() * (x - p_); }

  /// Motion in the child frame to the parent frame.
  Vector6d actMotion(const Vector6d& m) const {
    Vector6d out;
    out.tail<3>().noalias() = R_ * m.tail<3>();
    out.head<3>().noalias() = R_ * m.head<3>();
    out.head<3>() += p_.cross(out.tail<3>());
    return out;
  }
  /// Motion in the parent frame to the child frame.
  Vector6d actInvMotion(const Vector6d& m) const {
    Vector6d out;
    out.head<3>().noalias() = R_.transpose() * (m.head<3>() - p_.cross(m.tail<3>()));
    out.tail<3>().noalias() = R_.transpose() * m.tail<3>();
    return out;
  }
  /// Force in the child frame to the parent frame.
  Vector6d actForce(const Vector6d& f) const {
    Vector6d out;
    out.head<3>().noalias() = R_ * f.head<3>();
    out.tail<3>().noalias() = R_ * f.tail<3>();
    out.tail<3>() += p_.cross(out.head<3>());
    return out;
  }
  /// Force in the parent frame to the child frame.
  Vector6d actInvForce(const Vector6d& f) const {
    Vector6d out;
    out.head<3>().noalias() = R_.transpose() * f.head<3>();
    out.tail<3>().noalias() = R_.transpose() * (f.tail<3>() - p_.cross(f.head<3>()));
    return out;
  }

  /// The 6×6 motion transform matrix (adjoint) of this transform.
  Matrix6d toActionMatrix() const;
  /// Homogeneous 4×4 matrix.
  Eigen::Matrix4d toHomogeneous() const;
  /// Whether both parts agree with `other` to `tol`.
  bool isApprox(const SE3& other, double tol = 1e-12) const {
    return R_.isApprox(other.R_, tol) && (p_ - other.p_).norm() <= tol * (1 + p_.norm());
  }

 private:
  Eigen::Matrix3d R_;
  Eigen::Vector3d p_;
};

/// Spatial cross product of motions: `v × m` (derivative of m moving with v).
inline Vector6d crossMotion(const Vector6d& v, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = v.tail<3>().cross(m.head<3>()) + v.head<3>().cross(m.tail<3>());
  out.tail<3>() = v.tail<3>().cross(m.tail<3>());
  return out;
}

/// Spatial cross product of a motion with a force: `v ×* f`.
inline Vector6d crossForce(const Vector6d& v, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = v.tail<3>().cross(f.head<3>());
  out.tail<3>() = v.tail<3>().cross(f.tail<3>()) + v.head<3>().cross(f.head<3>());
  return out;
}

/// Spatial inertia of a rigid body: mass, centre of mass `c` (in the body frame) and
/// rotational inertia `Ic` about the centre of mass (body-frame axes).
class Inertia {
 public:
  Inertia() : mass_(0), com_(Eigen::Vector3d::Zero()), Ic_(Eigen::Matrix3d::Zero()) {}
  Inertia(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& Ic)
      : mass_(mass), com_(com), Ic_(Ic) {}

  static Inertia zero() { return Inertia(); }
  /// Solid box of full side lengths `size`, centred at the frame origin.
  static Inertia box(double mass, const Eigen::Vector3d& size);
  /// Solid cylinder along z of `radius` and `length`, centred at the frame origin.
  static Inertia cylinder(double mass, double radius, double length);
  /// Solid sphere centred at the frame origin.
  static Inertia sphere(double mass, double radius);

  double mass() const { return mass_; }
  const Eigen::Vector3d& com() const { return com_; }
  const Eigen::Matrix3d& inertiaAboutCom() const { return Ic_; }

  /// Momentum `I v` of the body moving with twist `v` (both in the body frame).
  Vector6d operator*(const Vector6d& v) const {
    Vector6d f;
    f.head<3>() = mass_ * (v.head<3>() - com_.cross(v.tail<3>()));
    f.tail<3>().noalias() = Ic_ * v.tail<3>();
    f.tail<3>() += com_.cross(f.head<3>());
    return f;
  }
  /// The same inertia expressed in the parent frame of `m`.
  Inertia transformedBy(const SE3& m) const {
    return Inertia(mass_, m.actPoint(com_), m.rotation() * Ic_ * m.rotation().transpose());
  }
  /// Inertia of the union of two bodies expressed in the same frame.
  Inertia operator+(const Inertia& o) const;
  Inertia& operator+=(const Inertia& o) { return *this = *this + o; }
  /// The 6×6 matrix form (for tests and readers; algorithms use the compact form).
  Matrix6d matrix() const;
  /// Rotational inertia about the frame origin.
  Eigen::Matrix3d inertiaAboutOrigin() const;

 private:
  double mass_;
  Eigen::Vector3d com_;
  Eigen::Matrix3d Ic_;
};

/// SE3 exponential: the transform reached after unit time at constant body twist `v`.
SE3 exp6(const Vector6d& v);
/// Inverse of exp6 for rotations of angle < π: the body twist `v` with exp6(v) == m.
Vector6d log6(const SE3& m);
/// Rotation exponential (Rodrigues): rotation by angle |w| about w.
Eigen::Matrix3d exp3(const Eigen::Vector3d& w);
/// Rotation logarithm: axis-angle vector of R (angle in [0, π]).
Eigen::Vector3d log3(const Eigen::Matrix3d& R);
/// Rotation of roll-pitch-yaw angles (URDF convention: Rz(y) Ry(p) Rx(r)).
Eigen::Matrix3d rpyToMatrix(const Eigen::Vector3d& rpy);
/// Roll-pitch-yaw angles of a rotation (pitch in [-pi/2, pi/2]).
Eigen::Vector3d matrixToRpy(const Eigen::Matrix3d& R);

}  // namespace mrqp
