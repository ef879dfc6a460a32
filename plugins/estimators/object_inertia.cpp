// estimator: object_inertia — the inertial parameters of a held object (mass, centre of mass,
// rotational inertia) by recursive least squares on its Newton-Euler equations, from the
// forces the hands apply and the object's sensed motion (docs/estimators.md).
//
// In the object's frame, with a = R^T (a_origin - g) its proper acceleration, w and dw its
// angular velocity and acceleration, the wrench the hands apply about the frame origin is
// linear in the ten parameters pi = [m, m c, I_origin (xx xy xz yy yz zz)]:
//   f   = m a + (dw x + w x w x) (m c)
//   tau = -(a x)(m c) + L(dw) I + w x L(w) I,   L(w) I = I_origin w
// The estimate is the posterior of a Gaussian prior (the controller's belief) after these
// observations (a Kalman filter on constant parameters). While the plan lifts the object
// but it is sensed still resting on something, the hands carry less than its weight: the
// belief is raised above what they carry (a probe) until it comes free.

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "mrqp/control/estimator.hpp"
#include "mrqp/control/world.hpp"
#include "mrqp/error.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace {

using mrqp::InertiaEstimate;
using mrqp::ObjectObservation;
using Vector10d = Eigen::Matrix<double, 10, 1>;
using Matrix10d = Eigen::Matrix<double, 10, 10>;
using Regressor = Eigen::Matrix<double, 6, 10>;

struct Config {
  std::string object;
  double forceStd = 3.0;         // N, per axis, of one tick's summed hand force
  double torqueStd = 0.5;        // N m
  double priorMassStd = 20.0;    // kg
  double priorComStd = 0.1;      // m
  double priorInertiaStd = 0.2;  // kg m^2
  int minSamples = 5;
  double publishStd = 0.05;     // relative mass std below which the QP takes the estimate
  double publishStdKg = 0.05;   // or absolute: a light object's few grams do not matter
  double publishMass = 0.01;    // relative change that publishes
  double publishCom = 0.002;    // m
  double inertiaExcited = 0.2;  // relative std of the diagonal below which inertia is taken
  double probeGain = 1.5;
  double probeShare = 0.9;    // of the believed weight the hands must carry to probe
  double probePeriod = 0.05;  // s the object must stay resting meanwhile
};

const mrqp::Binding<Config>& binding() {
  static const mrqp::Binding<Config> b = [] {
    mrqp::Binding<Config> s("object_inertia",
                            "a held object's mass, centre of mass and (when excited) rotational "
                            "inertia from the hands' forces and its motion");
    s.field("object", &Config::object, {.doc = "the free object to estimate", .required = true})
        .field("force_std", &Config::forceStd,
               mrqp::positive("noise of one tick's summed hand force, per axis", "N"))
        .field("torque_std", &Config::torqueStd,
               mrqp::positive("noise of one tick's hand moment about the object's frame, per axis",
                              "N m"))
        .field("prior_mass_std", &Config::priorMassStd,
               mrqp::positive("how far the controller's mass may be off (prior standard deviation)",
                              "kg"))
        .field("prior_com_std", &Config::priorComStd,
               mrqp::positive("how far its centre of mass may be off, per axis", "m"))
        .field("prior_inertia_std", &Config::priorInertiaStd,
               mrqp::positive("how far each rotational inertia entry may be off", "kg m^2"))
        .field(
            "min_samples", &Config::minSamples,
            {.doc = "free-flying observations before the first estimate is published", .min = 1.0})
        .field("publish_std", &Config::publishStd,
               {.doc = "the QP takes estimates whose mass standard deviation is below this "
                       "fraction of the mass, or below publish_std_kg",
                .min = 0.0,
                .exclusiveMin = true})
        .field("publish_std_kg", &Config::publishStdKg,
               {.doc = "... or below this (a light object is taken before its relative "
                       "uncertainty is small)",
                .unit = "kg",
                .min = 0.0})
        .field("publish_mass", &Config::publishMass,
               {.doc = "relative mass change that publishes a new estimate to the QP", .min = 0.0})
        .field(
            "publish_com", &Config::publishCom,
            {.doc = "centre-of-mass change that publishes a new estimate", .unit = "m", .min = 0.0})
        .field("inertia_excited", &Config::inertiaExcited,
               {.doc = "the rotational inertia is taken from the data once the relative "
                       "standard deviation of its diagonal is below this (else it is the "
                       "prior's, scaled with the mass)",
                .min = 0.0,
                .exclusiveMin = true})
        .field("probe_gain", &Config::probeGain,
               {.doc = "planned free but sensed resting although the hands carry its believed "
                       "weight: the mass believed is raised to this times what they carry",
                .min = 1.0})
        .field("probe_share", &Config::probeShare,
               {.doc = "the share of the believed weight the hands must carry for the probe",
                .min = 0.0,
                .exclusiveMin = true})
        .field("probe_period", &Config::probePeriod,
               mrqp::positive("how long the object must stay resting meanwhile (a light one comes "
                              "free within a few ticks)",
                              "s"));
    return s;
  }();
  return b;
}

// I_origin w as a matrix acting on the six independent entries [xx xy xz yy yz zz].
Eigen::Matrix<double, 3, 6> inertiaMap(const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 3, 6> L;
  L << w.x(), w.y(), w.z(), 0, 0, 0,  //
      0, w.x(), 0, w.y(), w.z(), 0,   //
      0, 0, w.x(), 0, w.y(), w.z();
  return L;
}

Eigen::Matrix<double, 6, 1> packInertia(const Eigen::Matrix3d& I) {
  Eigen::Matrix<double, 6, 1> p;
  p << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2);
  return p;
}

Eigen::Matrix3d unpackInertia(const Eigen::Matrix<double, 6, 1>& p) {
  Eigen::Matrix3d I;
  I << p[0], p[1], p[2], p[1], p[3], p[4], p[2], p[4], p[5];
  return I;
}

class ObjectInertiaEstimator final : public mrqp::InertiaEstimator {
 public:
  ObjectInertiaEstimator(const Config& c, const mrqp::ConfigNode& n,
                         const mrqp::EstimatorContext& ctx)
      : c_(c), dt_(ctx.dt) {
    const auto id = ctx.world->findEntity(c.object);
    if (!id) n["object"].fail(fmt::format("no object '{}' in the scenario", c.object));
    const mrqp::Entity& e = ctx.world->entity(*id);
    if (e.kind() != mrqp::EntityKind::Object || e.model().numBodies() != 2)
      n["object"].fail(
          fmt::format("'{}' is not a free object of one body (a box, a bag)", c.object));
    object_ = *id;
    gravity_ = e.model().gravity();
    prior_ = e.model().body(1).inertia;
    setPrior();
  }

  int object() const override { return object_; }
  const InertiaEstimate& belief() const override { return belief_; }

  std::string describe() const override {
    return fmt::format("mass {:.3f} ± {:.3f} kg, CoM [{:.3f} {:.3f} {:.3f}] m from {} samples",
                       belief_.inertia.mass(), belief_.massStd, belief_.inertia.com().x(),
                       belief_.inertia.com().y(), belief_.inertia.com().z(), belief_.samples);
  }

  bool observe(const ObjectObservation& o) override {
    const Eigen::Matrix3d& R = o.pose.rotation();
    const Eigen::Vector3d v = R * o.twist.head<3>(), w = R * o.twist.tail<3>();
    const bool first = !hasPrevious_;
    const Eigen::Vector3d a = (v - vPrev_) / dt_, dw = (w - wPrev_) / dt_;
    vPrev_ = v;
    wPrev_ = w;
    hasPrevious_ = true;
    if (!o.held) freeThisHold_ = false;
    if (!o.sensedSupported || !o.held) restingSince_ = -1;
    if (!o.held || o.forces.empty() || first) return false;
    // Resting on something while the plan carries it: before it first comes free in these
    // hands, it is too heavy for what they carry (a probe); later, it is being set down.
    if (o.sensedSupported) return o.plannedSupported || freeThisHold_ ? false : probe(o);
    freeThisHold_ = true;
    update(o, R, a, w, dw);
    return publishable();
  }

 private:
  void setPrior() {
    const double m = prior_.mass();
    const Eigen::Vector3d c = prior_.com();
    theta_[0] = m;
    theta_.segment<3>(1) = m * c;
    theta_.tail<6>() = packInertia(prior_.inertiaAboutOrigin());
    P_.setZero();
    P_(0, 0) = c_.priorMassStd * c_.priorMassStd;
    // m c ranges with the mass as well as with c.
    const double h = c_.priorComStd * (m + c_.priorMassStd);
    for (int i = 1; i < 4; ++i) P_(i, i) = h * h;
    for (int i = 4; i < 10; ++i) P_(i, i) = c_.priorInertiaStd * c_.priorInertiaStd;
    belief_.inertia = prior_;
    belief_.massStd = c_.priorMassStd;
    belief_.comStd.setConstant(c_.priorComStd);
    published_ = prior_;
  }

  // A Kalman update of the constant parameters with one tick's wrench.
  void update(const ObjectObservation& o, const Eigen::Matrix3d& R, const Eigen::Vector3d& a,
              const Eigen::Vector3d& w, const Eigen::Vector3d& dw) {
    const Eigen::Vector3d origin = o.pose.translation();
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();
    for (const mrqp::SensedForce& s : o.forces) {
      f += s.force;
      tau += (s.point - origin).cross(s.force);
    }
    const Eigen::Vector3d ab = R.transpose() * (a - gravity_), wb = R.transpose() * w,
                          dwb = R.transpose() * dw;
    Regressor Y = Regressor::Zero();
    Y.block<3, 1>(0, 0) = ab;
    Y.block<3, 3>(0, 1) = mrqp::skew(dwb) + mrqp::skew(wb) * mrqp::skew(wb);
    Y.block<3, 3>(3, 1) = -mrqp::skew(ab);
    Y.block<3, 6>(3, 4) = inertiaMap(dwb) + mrqp::skew(wb) * inertiaMap(wb);
    Eigen::Matrix<double, 6, 1> y;
    y << R.transpose() * f, R.transpose() * tau;
    Eigen::Matrix<double, 6, 6> S = Y * P_ * Y.transpose();
    S.diagonal().head<3>().array() += c_.forceStd * c_.forceStd;
    S.diagonal().tail<3>().array() += c_.torqueStd * c_.torqueStd;
    const Eigen::Matrix<double, 10, 6> PYt = P_ * Y.transpose();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(S);
    const Eigen::Matrix<double, 10, 6> K = ldlt.solve(PYt.transpose()).transpose();
    theta_ += K * (y - Y * theta_);
    P_ -= K * PYt.transpose();
    P_ = 0.5 * (P_ + P_.transpose()).eval();
    ++belief_.samples;
    refreshBelief();
  }

  // The estimate as an Inertia: the rotational inertia from the data once excited, else the
  // prior's scaled with the mass (a uniform density).
  void refreshBelief() {
    const double m = std::max(theta_[0], 1e-3);
    const Eigen::Vector3d c = theta_.segment<3>(1) / m;
    const Eigen::Matrix3d shift =
        m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
    Eigen::Matrix3d Ic = unpackInertia(theta_.tail<6>()) - shift;
    const Eigen::Vector3d diag = Ic.diagonal();
    constexpr int kDiagonal[3] = {4, 7, 9};  // xx, yy, zz in theta_
    bool excited = true;
    for (int d = 0; d < 3; ++d)
      excited = excited && diag[d] > 0 &&
                std::sqrt(P_(kDiagonal[d], kDiagonal[d])) < c_.inertiaExcited * diag[d];
    excited =
        excited && Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Ic).eigenvalues().minCoeff() > 0;
    if (!excited) Ic = prior_.inertiaAboutCom() * (prior_.mass() > 0 ? m / prior_.mass() : 1.0);
    belief_.inertia = mrqp::Inertia(m, c, Ic);
    belief_.inertiaEstimated = excited;
    belief_.massStd = std::sqrt(P_(0, 0));
    for (int i = 0; i < 3; ++i) belief_.comStd[i] = std::sqrt(P_(1 + i, 1 + i)) / m;
  }

  bool publishable() {
    if (belief_.samples < c_.minSamples) return false;
    const mrqp::Inertia& b = belief_.inertia;
    if (belief_.massStd > std::max(c_.publishStd * b.mass(), c_.publishStdKg)) return false;
    const bool moved =
        std::abs(b.mass() - published_.mass()) > c_.publishMass * published_.mass() ||
        (b.com() - published_.com()).norm() > c_.publishCom;
    if (moved) published_ = b;
    return moved;
  }

  // The plan carries the object and the hands hold up its believed weight, yet it stays
  // resting on something: it weighs more than they carry. Raise the mass (the prior moves
  // with it) to probe. A light object comes free within a few ticks of carried weight.
  bool probe(const ObjectObservation& o) {
    // The weight they carry: their force against gravity, in kg.
    double up = 0;
    for (const mrqp::SensedForce& s : o.forces) up -= s.force.dot(gravity_);
    const double carried = up / gravity_.squaredNorm();
    if (carried < c_.probeShare * belief_.inertia.mass()) {
      restingSince_ = -1;
      return false;
    }
    if (restingSince_ < 0) restingSince_ = o.time;
    if (o.time - restingSince_ < c_.probePeriod) return false;
    restingSince_ = -1;
    const double scale = c_.probeGain * carried / prior_.mass();
    prior_ = mrqp::Inertia(c_.probeGain * carried, prior_.com(), scale * prior_.inertiaAboutCom());
    const long samples = belief_.samples;
    setPrior();
    belief_.samples = samples;
    return true;
  }

  Config c_;
  double dt_;
  int object_ = -1;
  mrqp::Inertia prior_, published_;
  Vector10d theta_ = Vector10d::Zero();
  Matrix10d P_ = Matrix10d::Zero();
  InertiaEstimate belief_;
  Eigen::Vector3d vPrev_ = Eigen::Vector3d::Zero(), wPrev_ = Eigen::Vector3d::Zero();
  bool hasPrevious_ = false;
  bool freeThisHold_ = false;  // a free-flying observation since the hold began
  double restingSince_ = -1;   // carrying the believed weight, still resting, since (s)
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
};

}  // namespace

MRQP_PLUGIN("estimators") {
  registrar.addEstimator(
      {"object_inertia", binding().schema()->doc(), binding().schema()},
      [](const mrqp::ConfigNode& n,
         const mrqp::EstimatorContext& ctx) -> std::unique_ptr<mrqp::InertiaEstimator> {
        return std::make_unique<ObjectInertiaEstimator>(binding().load(n), n, ctx);
      });
}
