#include "mrqp/model/spatial.hpp"

#include <algorithm>
#include <cmath>

namespace mrqp {

SE3 SE3::fromRpyXyz(const Eigen::Vector3d& rpy, const Eigen::Vector3d& xyz) {
  Eigen::Matrix3d R = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
  return SE3(R, xyz);
}

Matrix6d SE3::toActionMatrix() const {
  Matrix6d X;
  X.topLeftCorner<3, 3>() = R_;
  X.topRightCorner<3, 3>() = skew(p_) * R_;
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = R_;
  return X;
}

Eigen::Matrix4d SE3::toHomogeneous() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = R_;
  T.topRightCorner<3, 1>() = p_;
  return T;
}

Inertia Inertia::box(double mass, const Eigen::Vector3d& s) {
  Eigen::Vector3d d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
                    s.x() * s.x() + s.y() * s.y());
  return Inertia(mass, Eigen::Vector3d::Zero(), (mass / 12.0 * d).asDiagonal());
}

Inertia Inertia::cylinder(double mass, double r, double len) {
  double ixy = mass * (3 * r * r + len * len) / 12.0;
  return Inertia(mass, Eigen::Vector3d::Zero(),
                 Eigen::Vector3d(ixy, ixy, mass * r * r / 2.0).asDiagonal());
}

Inertia Inertia::sphere(double mass, double r) {
  return Inertia(mass, Eigen::Vector3d::Zero(),
                 Eigen::Matrix3d::Identity() * (2.0 / 5.0 * mass * r * r));
}

Inertia Inertia::operator+(const Inertia& o) const {
  double m = mass_ + o.mass_;
  if (m <= 0) return Inertia(0, Eigen::Vector3d::Zero(), Ic_ + o.Ic_);
  Eigen::Vector3d c = (mass_ * com_ + o.mass_ * o.com_) / m;
  // Parallel-axis theorem: each part's inertia about the common CoM.
  Eigen::Vector3d d1 = com_ - c, d2 = o.com_ - c;
  Eigen::Matrix3d I = Ic_ + o.Ic_ - mass_ * skew(d1) * skew(d1) - o.mass_ * skew(d2) * skew(d2);
  return Inertia(m, c, I);
}

Matrix6d Inertia::matrix() const {
  Matrix6d M;
  Eigen::Matrix3d cx = skew(com_);
  M.topLeftCorner<3, 3>() = mass_ * Eigen::Matrix3d::Identity();
  M.topRightCorner<3, 3>() = -mass_ * cx;
  M.bottomLeftCorner<3, 3>() = mass_ * cx;
  M.bottomRightCorner<3, 3>() = Ic_ - mass_ * cx * cx;
  return M;
}

Eigen::Matrix3d Inertia::inertiaAboutOrigin() const {
  Eigen::Matrix3d cx = skew(com_);
  return Ic_ - mass_ * cx * cx;
}

Eigen::Matrix3d exp3(const Eigen::Vector3d& w) {
  double t2 = w.squaredNorm();
  double t = std::sqrt(t2);
  double a, b;  // R = I + a [w] + b [w]^2
  if (t < 1e-4) {
    a = 1 - t2 / 6 + t2 * t2 / 120;
    b = 0.5 - t2 / 24 + t2 * t2 / 720;
  } else {
    a = std::sin(t) / t;
    b = (1 - std::cos(t)) / t2;
  }
  Eigen::Matrix3d W = skew(w);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Vector3d log3(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d rpyToMatrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d matrixToRpy(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) < 1 - 1e-12)
    return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
  return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
}

SE3 exp6(const Vector6d& nu) {
  const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
  double t2 = w.squaredNorm();
  double t = std::sqrt(t2);
  // V = I + b [w] + c [w]^2 maps the linear part of the twist to the translation.
  double b, c;
  if (t < 1e-4) {
    b = 0.5 - t2 / 24 + t2 * t2 / 720;
    c = 1.0 / 6 - t2 / 120 + t2 * t2 / 5040;
  } else {
    b = (1 - std::cos(t)) / t2;
    c = (t - std::sin(t)) / (t2 * t);
  }
  Eigen::Matrix3d W = skew(w);
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + b * W + c * W * W;
  return SE3(exp3(w), V * v);
}

Vector6d log6(const SE3& m) {
  Eigen::Vector3d w = log3(m.rotation());
  double t2 = w.squaredNorm();
  double t = std::sqrt(t2);
  Eigen::Matrix3d W = skew(w);
  // Inverse of V from exp6.
  double k;
  if (t < 1e-4) {
    k = 1.0 / 12 + t2 / 720;
  } else {
    k = (1 - t * std::sin(t) / (2 * (1 - std::cos(t)))) / t2;
  }
  Eigen::Matrix3d Vinv = Eigen::Matrix3d::Identity() - 0.5 * W + k * W * W;
  Vector6d out;
  out.head<3>() = Vinv * m.translation();
  out.tail<3>() = w;
  return out;
}

}  // namespace mrqp
