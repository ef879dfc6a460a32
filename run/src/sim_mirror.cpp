#include "sim_mirror.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cmath>

#include "mrqp/model/algorithms.hpp"

namespace mrqp {
namespace {

// Position servos: kp = effort limit / saturation (the error at which a joint gives its
// full torque; per joint by glob, the last matching pattern wins), kd critically damped on
// the joint's own inertia.
void servoGains(const Scenario& sc, const Entity& e, SimEntityOptions& eo) {
  eo.control = JointControl::Position;
  const Model& m = e.model();
  const int first = m.firstActuatedDof(), nj = m.nv() - first;
  Data d(m);
  const Eigen::MatrixXd& M = crba(m, d, e.q());
  eo.kp.resize(nj);
  eo.kd.resize(nj);
  for (int j = 0; j < nj; ++j) {
    double sat = sc.sim().servo.saturation;
    for (const auto& [pattern, v] : sc.sim().servo.joints)
      if (fnmatch(pattern.c_str(), m.dofName(first + j).c_str(), 0) == 0) sat = v;
    const double effort =
        std::isfinite(m.effortLimit()[first + j]) ? m.effortLimit()[first + j] : 100.0;
    eo.kp[j] = effort / sat;
    eo.kd[j] = 2 * std::sqrt(eo.kp[j] * std::max(M(first + j, first + j), 1e-4));
  }
}

void springs(const Entity& e, SimEntityOptions& eo) {
  eo.control = JointControl::Passive;
  const int first = e.model().firstActuatedDof(), nj = e.nv() - first;
  eo.springStiffness = Eigen::VectorXd::Zero(nj);
  eo.springDamping = Eigen::VectorXd::Zero(nj);
  eo.springRest = Eigen::VectorXd::Zero(nj);
  for (const JointSpring& s : e.springs()) {
    eo.springStiffness[s.dof - first] = s.stiffness;
    eo.springDamping[s.dof - first] = s.damping;
    eo.springRest[s.dof - first] = s.rest;
  }
}

}  // namespace

SimMirror buildSimulator(Scenario& sc) {
  SimOptions so;
  so.timeStep = sc.sim().dt;
  so.groundFriction = sc.sim().groundFriction;
  so.contactPatchRadius = sc.sim().contactPatchRadius;
  so.solverIterations = sc.sim().solverIterations;
  SimMirror m;
  m.sim = makeSimulator(sc.sim().backend, so);
  World& w = sc.world();
  m.index.assign(static_cast<std::size_t>(w.numEntities()), -1);
  for (int i = 0; i < w.numEntities(); ++i) {
    if (i == sc.ground()) continue;
    const Entity& e = w.entity(i);
    SimEntityOptions eo;
    switch (e.kind()) {
      case EntityKind::Robot:
        servoGains(sc, e, eo);
        break;
      case EntityKind::Object:
        eo.control = JointControl::Passive;
        break;
      case EntityKind::Articulated:
        springs(e, eo);
        break;
      case EntityKind::Environment:
        eo.isStatic = true;
        break;
    }
    // Contacts the scenario declares carry their friction into the simulator too.
    for (const Contact& c : w.contacts())
      if (c.entityA == i || c.entityB == i) eo.friction = std::max(eo.friction, c.friction);
    m.index[static_cast<std::size_t>(i)] =
        m.sim->addEntity(e.name(), sc.simModel(i), e.q(), e.v(), eo);
  }
  return m;
}

}  // namespace mrqp
