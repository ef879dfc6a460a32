#include "mrqp/run/runner.hpp"

#include <fmt/format.h>

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/control/telemetry.hpp"
#include "mrqp/error.hpp"
#include "mrqp/fsm/retargeting_fsm.hpp"
#include "mrqp/model/algorithms.hpp"
#include "mrqp/qp/qp_file.hpp"
#include "mrqp/sim/renderer.hpp"
#include "mrqp/sim/simulator.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

double tiltOf(const Eigen::VectorXd& q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);
  return std::acos(std::clamp(quat.normalized().toRotationMatrix()(2, 2), -1.0, 1.0));
}

// The simulator's mirror of the world: one sim entity per world entity except the ground.
struct SimMirror {
  std::unique_ptr<Simulator> sim;
  std::vector<int> index;  // world entity -> sim entity (-1 for the ground)
};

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
      case EntityKind::Robot: {
        eo.control = JointControl::Position;
        const Model& m = e.model();
        const int first = m.firstActuatedDof(), nj = m.nv() - first;
        Data d(m);
        const Eigen::MatrixXd& M = crba(m, d, e.q());
        eo.kp.resize(nj);
        eo.kd.resize(nj);
        for (int j = 0; j < nj; ++j) {
          double sat = sc.sim().servoSaturation;
          for (const auto& [pattern, v] : sc.sim().servoJoints)
            if (fnmatch(pattern.c_str(), m.dofName(first + j).c_str(), 0) == 0) sat = v;
          const double effort =
              std::isfinite(m.effortLimit()[first + j]) ? m.effortLimit()[first + j] : 100.0;
          eo.kp[j] = effort / sat;
          eo.kd[j] = 2 * std::sqrt(eo.kp[j] * std::max(M(first + j, first + j), 1e-4));
        }
        break;
      }
      case EntityKind::Object:
        eo.control = JointControl::Passive;
        break;
      case EntityKind::Articulated: {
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
        break;
      }
      case EntityKind::Environment:
        eo.isStatic = true;
        break;
    }
    // Contacts the scenario declares carry their friction into the simulator too.
    for (const Contact& c : w.contacts())
      if (c.entityA == i || c.entityB == i) eo.friction = std::max(eo.friction, c.friction);
    m.index[static_cast<std::size_t>(i)] =
        m.sim->addEntity(e.name(), e.modelPointer(), e.q(), e.v(), eo);
  }
  return m;
}

// Distance from an object to the nearest surface of the robot (for "dropped").
double distanceToRobot(const Model& robot, Data& rd, const Eigen::VectorXd& qr,
                       const Eigen::Vector3d& p) {
  forwardKinematics(robot, rd, qr);
  double best = std::numeric_limits<double>::infinity();
  for (const Surface& s : robot.surfaces())
    best = std::min(best, (updateFramePlacement(robot, rd, s.frame).translation() - p).norm());
  return best;
}

// Closed grippers in the simulator (SimSettings::gripStiffness): each grasp contact of the
// robot on a simulated object couples the gripper's body and the object's body with a
// spring-damper at the grip point, latched when the contact appears. Applied before every
// physics step, since the hand it pulls on is light.
class SimGrips {
 public:
  SimGrips(const Scenario& sc, const SimMirror& mirror) : sc_(sc), mirror_(mirror) {}

  void apply(const World& w, int robot) {
    const SimSettings& set = sc_.sim();
    if (set.gripStiffness <= 0 && set.gripAngularStiffness <= 0) return;
    Simulator& sim = *mirror_.sim;
    const int simRobot = mirror_.index[static_cast<std::size_t>(robot)];
    for (auto it = grips_.begin(); it != grips_.end();) {
      if (w.findContact(it->first)) {
        ++it;
        continue;
      }
      sim.setExternalWrench(it->second.simB, it->second.bodyB, Vector6d::Zero());
      sim.setExternalWrench(simRobot, it->second.bodyA, Vector6d::Zero());
      it = grips_.erase(it);
    }
    bool robotKnown = false;
    const Model& rm = w.entity(robot).model();
    for (const Contact& c : w.contacts()) {
      if (c.entityA != robot || c.kind != ContactKind::Grasp ||
          w.entity(c.entityB).kind() == EntityKind::Environment)
        continue;
      const int simB = mirror_.index[static_cast<std::size_t>(c.entityB)];
      if (simB < 0) continue;
      if (!robotKnown) {
        sim.state(simRobot, qa_, va_);
        if (!da_) da_ = std::make_unique<Data>(rm);
        forwardKinematics(rm, *da_, qa_, va_);
        robotKnown = true;
      }
      const Model& bm = w.entity(c.entityB).model();
      sim.state(simB, qb_, vb_);
      Data db(bm);
      forwardKinematics(bm, db, qb_, vb_);
      const int frame = rm.surface(c.surfaceA).frame;
      const int bodyA = rm.frame(frame).body;
      const SE3& oA = da_->bodyPlacement(bodyA);
      const SE3& oB = db.bodyPlacement(c.bodyB);
      auto [it, fresh] = grips_.try_emplace(c.name);
      Grip& g = it->second;
      if (fresh) {
        const Eigen::Vector3d p = (oA * rm.frame(frame).placement).translation();
        g = {bodyA,
             c.bodyB,
             simB,
             oA.actInvPoint(p),
             oB.actInvPoint(p),
             oA.rotation().transpose() * oB.rotation()};
      }
      const Eigen::Vector3d pa = oA.actPoint(g.pointA), pb = oB.actPoint(g.pointB);
      const Vector6d va = pointVelocity(rm, *da_, bodyA, pa);
      const Vector6d vb = pointVelocity(bm, db, c.bodyB, pb);
      // On B: back to where A holds it; A gets the opposite.
      const Eigen::Vector3d f =
          -set.gripStiffness * (pb - pa) - set.gripDamping * (vb.head<3>() - va.head<3>());
      const Eigen::Vector3d m =
          -set.gripAngularStiffness *
              log3(oB.rotation() * (oA.rotation() * g.rotationAB).transpose()) -
          set.gripAngularDamping * (vb.tail<3>() - va.tail<3>());
      Vector6d wb, wa;
      wb << f, m + (pb - oB.translation()).cross(f);
      wa << -f, -m - (pa - oA.translation()).cross(f);
      sim.setExternalWrench(simB, c.bodyB, wb);
      sim.setExternalWrench(simRobot, bodyA, wa);
    }
  }

 private:
  struct Grip {
    int bodyA = 0, bodyB = 0, simB = -1;
    Eigen::Vector3d pointA, pointB;  // the grip point in each body's frame
    Eigen::Matrix3d rotationAB;      // B's body in A's
  };
  const Scenario& sc_;
  const SimMirror& mirror_;
  std::map<std::string, Grip> grips_;
  std::unique_ptr<Data> da_;
  Eigen::VectorXd qa_, va_, qb_, vb_;
};

}  // namespace

RunSummary runScenario(Scenario& sc, const RunOptions& opt) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunSummary sum;
  sum.scenario = sc.name();
  sum.backend = sc.sim().backend;
  std::ostream* log = opt.log;
  if (!opt.out.empty()) fs::create_directories(opt.out);

  try {
    sc.runSetup(log);
  } catch (const Error& e) {
    sum.reason = e.what();
    sum.events.push_back(sum.reason);
    return sum;
  }

  World& w = sc.world();
  MultiRobotQp& qp = sc.controller();
  std::unique_ptr<RetargetingFsm> fsm;
  if (sc.config().has("demonstration")) {
    fsm = loadRetargeting(sc.config()["demonstration"], w, qp, sc.registry(), sc.robot());
    fsm->start();
  }
  SimMirror mirror = buildSimulator(sc);
  Simulator& sim = *mirror.sim;
  SimGrips grips(sc, mirror);
  if (fsm)
    // The simulated object, carried over to the controller's frame through the robot's base
    // (the controller's robot is its own integration, a few mm from the simulated one).
    fsm->setObjectEstimator(
        [&sim, &mirror, &w, robot = sc.robot()](int e, Eigen::VectorXd& q, Eigen::VectorXd& v) {
          if (w.entity(e).kind() != EntityKind::Object || !w.entity(e).model().hasFloatingBase())
            return false;
          Eigen::VectorXd qr, vr;
          sim.state(mirror.index[static_cast<std::size_t>(e)], q, v);
          sim.state(mirror.index[static_cast<std::size_t>(robot)], qr, vr);
          const Eigen::VectorXd& qc = w.entity(robot).q();
          const SE3 simBase(Eigen::Quaterniond(qr[6], qr[3], qr[4], qr[5]).toRotationMatrix(),
                            qr.head<3>());
          const SE3 ctrlBase(Eigen::Quaterniond(qc[6], qc[3], qc[4], qc[5]).toRotationMatrix(),
                             qc.head<3>());
          const SE3 obj(Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix(), q.head<3>());
          const SE3 est = ctrlBase * simBase.inverse() * obj;
          const Eigen::Quaterniond r(est.rotation());
          q.head<3>() = est.translation();
          q.segment<4>(3) << r.x(), r.y(), r.z(), r.w();
          v.setZero();
          return true;
        });
  if (fsm)
    fsm->setTouchSensor([&sim, &mirror](int a, int b) {
      const int sa = mirror.index[static_cast<std::size_t>(a)],
                sb = mirror.index[static_cast<std::size_t>(b)];
      double force = 0;
      for (const ContactReport& c : sim.contacts())
        if ((c.entityA == sa && c.entityB == sb) || (c.entityA == sb && c.entityB == sa))
          force += std::abs(c.force.dot(c.normal));
      return force;
    });
  const int robot = sc.robot();
  const int simRobot = mirror.index[static_cast<std::size_t>(robot)];
  const Model& rm = w.entity(robot).model();
  const int first = rm.firstActuatedDof(), nj = rm.nv() - first;
  Data simData(rm);
  const double dtc = qp.options().dt;
  const int ratio = static_cast<int>(std::lround(dtc / sc.sim().dt));
  double duration = sc.duration();
  if (opt.stopAt) duration = std::min(duration, *opt.stopAt);
  const int steps = static_cast<int>(std::lround(duration / dtc));

  Eigen::VectorXd qs, vs, targets(nj), velocities(nj), ff(nj);
  sim.state(simRobot, qs, vs);
  sum.baseHeightStart = rm.hasFloatingBase() ? qs[2] : 0;
  std::vector<Eigen::Vector3d> heldStart;
  for (int h : sc.heldObjects()) {
    Eigen::VectorXd qo, vo;
    sim.state(mirror.index[static_cast<std::size_t>(h)], qo, vo);
    heldStart.push_back(qo.head<3>());
  }

  std::vector<double> solveTimes, tickTimes;
  solveTimes.reserve(static_cast<std::size_t>(steps));
  tickTimes.reserve(static_cast<std::size_t>(steps));
  std::vector<double> peak(static_cast<std::size_t>(nj), 0.0);
  std::vector<double> peakHolding(static_cast<std::size_t>(nj), 0.0);
  std::map<std::string, std::pair<double, double>> trackSumMax;  // sum of squares, max
  std::map<std::string, int> trackCount;
  // Opened goals: the simulated joint's configuration index and the largest angle it reached
  // (a door on a spring swings shut after the release, so the end state says nothing).
  std::vector<int> openedJoint(sc.goals().size(), -1);
  std::vector<double> openedMax(sc.goals().size(), -std::numeric_limits<double>::infinity());
  for (std::size_t gi = 0; gi < sc.goals().size(); ++gi)
    if (sc.goals()[gi].kind == Goal::Kind::Opened) {
      const Model& om = w.entity(w.entityId(sc.goals()[gi].entity)).model();
      openedJoint[gi] = om.body(*om.findJoint(sc.goals()[gi].joint)).idxQ;
    }
  // Per robot contact: sums of the planned and simulated normal force, all ticks and the
  // ticks in which the robot holds an object.
  struct LoadSums {
    int ticks = 0, heldTicks = 0;
    double planned = 0, plannedMax = 0, sim = 0, simMax = 0, plannedHeld = 0, simHeld = 0;
  };
  std::map<std::string, LoadSums> loads;
  std::vector<Eigen::Vector2d> pts, hull;
  pts.reserve(256);
  hull.reserve(257);
  sum.minSupportMargin = std::numeric_limits<double>::infinity();

  std::vector<double> snapTimes = sc.snapshots().times;
  snapTimes.insert(snapTimes.end(), opt.extraSnapshots.begin(), opt.extraSnapshots.end());
  std::sort(snapTimes.begin(), snapTimes.end());
  std::size_t nextSnap = 0;
  std::unique_ptr<Renderer> renderer;

  auto render = [&](double t) {
    if (!opt.snapshots || opt.out.empty()) return;
    if (!renderer) renderer = std::make_unique<Renderer>();
    Scene scene;
    for (int i = 0; i < w.numEntities(); ++i) {
      const int si = mirror.index[static_cast<std::size_t>(i)];
      if (si < 0 || w.entity(i).model().visuals().empty()) continue;
      Eigen::VectorXd q, v;
      sim.state(si, q, v);
      scene.entities.push_back({w.entity(i).modelPointer(), q, std::nullopt});
    }
    if (sc.snapshots().forces)
      for (const ContactReport& c : sim.contacts())
        if (c.force.norm() > 1.0)
          scene.arrows.push_back({c.point, c.force * 0.002, Eigen::Vector4d(1.0, 0.35, 0.1, 1.0)});
    if (sc.snapshots().com) {
      scene.com = centerOfMass(rm, simData, qs);
      for (const auto& p : hull) scene.supportPolygon.emplace_back(p.x(), p.y(), 0.0);
    }
    Camera cam;
    cam.eye = sc.snapshots().eye;
    cam.target = sc.snapshots().target;
    cam.fovYDegrees = sc.snapshots().fovY;
    cam.width = sc.snapshots().width;
    cam.height = sc.snapshots().height;
    const fs::path file = opt.out / fmt::format("snapshot_{:06.2f}s.png", t);
    writePng(file, renderer->render(scene, cam));
    sum.snapshots.push_back(file.string());
  };

  int consecutiveFailures = 0;
  bool failed = false;
  double lastProgress = -1;
  // Telemetry sinks (YAML `telemetry:`): the run's description, then every tick.
  std::vector<std::unique_ptr<TelemetrySink>> sinks;
  for (const ConfigNode& node : sc.telemetry()) {
    sinks.push_back(sc.registry().createTelemetrySink(node, TelemetryContext{opt.out}));
    if (log) *log << "telemetry: " << sinks.back()->describe() << "\n";
  }
  TelemetryFrame frame;
  if (!sinks.empty()) {
    const TelemetryInfo info = describeRun(w, robot, dtc, sc.name());
    for (auto& sink : sinks) sink->begin(info);
  }
  std::vector<std::string> tickTransitions;
  std::size_t shownLines = 0;
  std::vector<TransitionRecord> tickRecords;
  std::vector<std::unique_ptr<Data>> objectData(static_cast<std::size_t>(w.numEntities()));
  std::map<std::string, SE3> graspStart;  // a grasp's surface on the object at lift-off
  for (int k = 0; k < steps && !failed; ++k) {
    tickTransitions.clear();
    const double t = k * dtc;
    w.setTime(t);
    for (const Disturbance& d : sc.disturbances()) {
      const int e = w.entityId(d.entity);
      const int body = *w.entity(e).model().findBodyOfLink(d.body);
      if (std::abs(t - d.time) < 0.5 * dtc) {
        Vector6d wr;
        wr << d.force, d.moment;
        sim.setExternalWrench(mirror.index[static_cast<std::size_t>(e)], body, wr);
        sum.events.push_back(fmt::format("t = {:.2f} s: push of {:.0f} N on {}/{} for {} s", t,
                                         d.force.norm(), d.entity, d.body, d.duration));
      }
      if (std::abs(t - (d.time + d.duration)) < 0.5 * dtc)
        sim.setExternalWrench(mirror.index[static_cast<std::size_t>(e)], body, Vector6d::Zero());
    }

    if (fsm) {
      // The simulated robot's CoM against the controller's own: the stabilizer's input.
      const Entity& re0 = w.entity(robot);
      const Eigen::Vector3d simCom = centerOfMass(rm, simData, qs);
      Data& ctrlData = const_cast<Entity&>(re0).data();
      const Eigen::Vector3d ctrlCom = centerOfMass(rm, ctrlData, re0.q());
      fsm->setComError((simCom - ctrlCom).head<2>());
      fsm->update(dtc);
      tickRecords = fsm->takeRecords();
      for (; shownLines < fsm->timeline().size(); ++shownLines) {
        const std::string& tr = fsm->timeline()[shownLines];
        sum.events.push_back(tr);
        if (!sinks.empty()) tickTransitions.push_back(tr);
        if (log) *log << "  " << tr << "\n";
      }
      if (!fsm->failure().empty()) {
        sum.reason = fsm->failure();
        failed = true;
        break;
      }
      if (fsm->finished()) break;
    }
    const auto t0 = Clock::now();
    const TickReport& r = qp.tick();
    const bool ok = r.status == QpStatus::Optimal;
    if (!sinks.empty()) {
      // Before integrate(): the states and kinematics the QP solved for.
      captureTelemetry(qp, robot, k, frame);
      frame.demoTime = fsm ? fsm->demoTime() : 0.0;
      frame.fsmState = fsm ? fsm->state() : std::string();
      frame.transitions = tickTransitions;
      frame.records = tickRecords;
      for (auto& sink : sinks) sink->publish(frame);
    }
    if (ok) {
      consecutiveFailures = 0;
      qp.integrate(dtc);
    } else {
      ++sum.qpFailures;
      ++consecutiveFailures;
      if (sum.firstFailure.empty()) {
        sum.firstFailure = r.failure;
        sum.events.push_back(
            fmt::format("t = {:.3f} s: {} (holding the last setpoints)", t, r.failure));
        if (opt.dumpQpOnFailure && !opt.out.empty()) {
          QpFile f{qp.assembler().problem(), qp.assembler().description(), qp.solution(),
                   fmt::format("{}: failing tick at t = {:.3f} s", sc.name(), t)};
          writeQpFile(opt.out / "failed_qp.json", f);
        }
      }
      if (consecutiveFailures >= 20) {
        sum.reason =
            fmt::format("QP failure: {} consecutive failed ticks from t = {:.3f} s: {}",
                        consecutiveFailures, t - (consecutiveFailures - 1) * dtc, r.failure);
        failed = true;
      }
    }
    if (opt.dumpQpAt && std::abs(t - *opt.dumpQpAt) < 0.5 * dtc && !opt.out.empty()) {
      QpFile f{qp.assembler().problem(), qp.assembler().description(), qp.solution(),
               fmt::format("{}: tick at t = {:.3f} s", sc.name(), t)};
      writeQpFile(opt.out / fmt::format("qp_{:.3f}s.json", t), f);
    }
    const auto t1 = Clock::now();
    tickTimes.push_back(std::chrono::duration<double>(t1 - t0).count());
    solveTimes.push_back(r.solveSeconds);

    // Setpoints: the controller's own integrated joint state (HRP-style position control),
    // with the QP torques as feed-forward.
    const Entity& re = w.entity(robot);
    for (int j = 0; j < nj; ++j) {
      targets[j] = re.q()[rm.body(rm.dofBody(first + j)).idxQ];
      velocities[j] = re.v()[first + j];
      ff[j] = sc.sim().feedforward && ok ? re.tau()[first + j] : 0.0;
    }
    sim.setJointTargets(simRobot, targets, velocities);
    sim.setJointTorques(simRobot, ff);
    for (int s = 0; s < ratio; ++s) {
      grips.apply(w, robot);
      sim.step();
    }

    sim.state(simRobot, qs, vs);
    const Eigen::VectorXd applied = sim.appliedTorques(simRobot);
    for (int j = 0; j < nj && j < applied.size(); ++j)
      peak[static_cast<std::size_t>(j)] =
          std::max(peak[static_cast<std::size_t>(j)], std::abs(applied[j]));
    bool grasping = false;
    for (const Contact& c : w.contacts())
      grasping = grasping ||
                 (c.entityA == robot && (w.entity(c.entityB).kind() == EntityKind::Object ||
                                         w.entity(c.entityB).kind() == EntityKind::Articulated));
    for (int j = 0; j < nj && j < applied.size() && grasping; ++j)
      peakHolding[static_cast<std::size_t>(j)] =
          std::max(peakHolding[static_cast<std::size_t>(j)], std::abs(applied[j]));
    for (std::size_t gi = 0; gi < openedJoint.size(); ++gi) {
      if (openedJoint[gi] < 0) continue;
      Eigen::VectorXd qo, vo;
      sim.state(mirror.index[static_cast<std::size_t>(w.entityId(sc.goals()[gi].entity))], qo, vo);
      openedMax[gi] = std::max(openedMax[gi], qo[openedJoint[gi]]);
    }
    {
      bool holding = false;
      for (const Contact& c : w.contacts())
        holding =
            holding || (c.entityA == robot && w.entity(c.entityB).kind() == EntityKind::Object);
      for (int ci = 0; ci < static_cast<int>(w.contacts().size()); ++ci) {
        const Contact& c = w.contact(ci);
        if (c.entityA != robot) continue;
        // The force on the robot along its surface's inward normal (−z of the surface frame).
        const double planned = ok ? -qp.contactWrench(ci).head<3>().dot(
                                        w.contactKinematics(ci).frameA.rotation().col(2))
                                  : 0.0;
        const int body = rm.frame(rm.surface(c.surfaceA).frame).body;
        const int simB = mirror.index[static_cast<std::size_t>(c.entityB)];
        double measured = 0;
        for (const ContactReport& r : sim.contacts())
          if ((r.entityA == simRobot && r.linkA == body && r.entityB == simB) ||
              (r.entityB == simRobot && r.linkB == body && r.entityA == simB))
            measured += std::abs(r.force.dot(r.normal));
        LoadSums& l = loads[c.name];
        ++l.ticks;
        l.planned += planned;
        l.plannedMax = std::max(l.plannedMax, planned);
        l.sim += measured;
        l.simMax = std::max(l.simMax, measured);
        if (holding) {
          ++l.heldTicks;
          l.plannedHeld += planned;
          l.simHeld += measured;
        }
      }
    }
    for (const auto& task : qp.tasks()) {
      const double e =
          task->error().size() == 6 && task->rows().dimensionWeights().head<3>().isZero()
              ? task->error().tail<3>().norm()
          : task->error().size() >= 3 ? task->error().head<3>().norm()
                                      : task->error().norm();
      auto& [ss, mx] = trackSumMax[task->name()];
      ss += e * e;
      mx = std::max(mx, e);
      ++trackCount[task->name()];
    }
    supportPolygon(w, robot, pts, hull);
    const Eigen::Vector3d com = centerOfMass(rm, simData, qs);
    if (!hull.empty())
      sum.minSupportMargin = std::min(sum.minSupportMargin, polygonMargin(hull, com.head<2>()));
    const double time = (k + 1) * dtc;
    if (rm.hasFloatingBase()) {
      // A fall is the simulated robot leaving the motion the controller plans: its base
      // lower than planned (squats are planned), or tilted away from the planned attitude.
      const Eigen::VectorXd& qp0 = w.entity(robot).q();
      const double tilt = tiltOf(qs);
      const Eigen::Quaterniond qsim(qs[6], qs[3], qs[4], qs[5]),
          qplan(qp0[6], qp0[3], qp0[4], qp0[5]);
      const double tiltError = qsim.angularDistance(qplan);
      sum.maxTilt = std::max(sum.maxTilt, tilt);
      sum.maxBaseError = std::max(sum.maxBaseError, (qs.head<3>() - qp0.head<3>()).norm());
      if (qs[2] < qp0[2] - sc.fallDrop() || tiltError > sc.fallTilt()) {
        sum.reason = fmt::format(
            "fell at t = {:.2f} s: base height {:.3f} m (planned {:.3f} m), attitude {:.1f} deg "
            "from the planned one",
            time, qs[2], qp0[2], tiltError * 180 / std::numbers::pi);
        failed = true;
      }
    }
    for (std::size_t h = 0; h < sc.heldObjects().size() && !failed; ++h) {
      Eigen::VectorXd qo, vo;
      sim.state(mirror.index[static_cast<std::size_t>(sc.heldObjects()[h])], qo, vo);
      const double d = distanceToRobot(rm, simData, qs, qo.head<3>());
      if (qo[2] < heldStart[h].z() - 0.25 || d > 0.5) {
        sum.reason =
            fmt::format("dropped {} at t = {:.2f} s (height {:.3f} m, {:.2f} m from the robot)",
                        w.entity(sc.heldObjects()[h]).name(), time, qo[2], d);
        failed = true;
      }
    }
    // Planned grasps (robot surface on an object) must hold in the simulator too.
    for (const Contact& c : w.contacts()) {
      if (failed || c.entityA != robot || w.entity(c.entityB).kind() != EntityKind::Object)
        continue;
      // Only objects the robot alone carries can be dropped (not one resting on a table).
      if (w.restsOnEnvironment(c.entityB)) continue;
      Eigen::VectorXd qo, vo;
      sim.state(mirror.index[static_cast<std::size_t>(c.entityB)], qo, vo);
      const Model& om = w.entity(c.entityB).model();
      auto& odp = objectData[static_cast<std::size_t>(c.entityB)];
      if (!odp) odp = std::make_unique<Data>(om);  // once per object, not per tick
      Data& od = *odp;
      forwardKinematics(om, od, qo);
      forwardKinematics(rm, simData, qs);
      const SE3 onObject = updateFramePlacement(om, od, om.surface(c.surfaceB).frame);
      const SE3 held = updateFramePlacement(rm, simData, rm.surface(c.surfaceA).frame);
      const double gap = (onObject.translation() - held.translation()).norm();
      const SE3 rel = onObject.inverse() * held;
      const SE3& start = graspStart.try_emplace(c.name, rel).first->second;
      auto& slip = sum.graspSlip[c.name];
      const double moved = (rel.translation() - start.translation()).norm();
      if (moved > slip.translation) {
        slip.translation = moved;
        slip.time = time;
      }
      slip.rotation =
          std::max(slip.rotation, log3(rel.rotation() * start.rotation().transpose()).norm());
      if (gap > 0.1) {
        sum.reason = fmt::format(
            "dropped {} at t = {:.2f} s: its surface {} is {:.2f} m from the robot's {}",
            w.entity(c.entityB).name(), time, om.surface(c.surfaceB).name, gap,
            rm.surface(c.surfaceA).name);
        failed = true;
      }
    }
    while (nextSnap < snapTimes.size() && time + 1e-9 >= snapTimes[nextSnap])
      render(snapTimes[nextSnap++]);
    if (log && time - lastProgress >= 1.0 - 1e-9) {
      lastProgress = time;
      *log << fmt::format(
          "  t = {:5.2f} / {:.2f} s   base {:.3f} m   CoM margin {:6.1f} mm   solve p50 {:5.0f} "
          "us{}\n",
          time, duration, rm.hasFloatingBase() ? qs[2] : 0.0,
          hull.empty() ? 0.0 : 1000 * polygonMargin(hull, com.head<2>()),
          1e6 * percentile(std::vector<double>(
                               solveTimes.end() - std::min<std::size_t>(solveTimes.size(), 200),
                               solveTimes.end()),
                           0.5),
          sum.qpFailures ? fmt::format("   QP failures {}", sum.qpFailures) : "");
    }
    sum.simulatedTime = time;
  }
  for (auto& sink : sinks) sink->end();
  sum.baseHeightEnd = rm.hasFloatingBase() ? qs[2] : 0;
  if (!failed) render(sum.simulatedTime);
  if (fsm) {
    sum.demoTime = fsm->demoTime();
    sum.live = fsm->isLive();
    sum.liveStats = fsm->liveStats();
    sum.liveWaitTicks = fsm->liveWaitTicks();
    sum.transitions = fsm->records();
    for (const FsmPhase& p : fsm->phases()) {
      RunSummary::Phase ph{p.name, p.start, p.end, {}};
      for (const auto& l : p.tracking)
        ph.tracking.push_back({l.surface, {std::sqrt(l.rms / std::max(1, l.samples)), l.max}});
      sum.phases.push_back(ph);
    }
    for (const std::string& s : fsm->map().tracked()) {
      const auto ex = fsm->freeExcursionX(s);
      if (ex.first != 0 || ex.second != 0) sum.freeExcursionX[s] = ex;
    }
    if (!failed && !fsm->finished()) {
      sum.reason = fmt::format(
          "the demonstration did not finish within {} s (demo time {:.2f} of {:.2f} s, {})",
          duration, fsm->demoTime(), fsm->demoDuration(), fsm->state());
      failed = true;
    }
  }

  // Goals, judged on the simulated state.
  bool goalsMet = true;
  for (const Goal& g : sc.goals()) {
    RunSummary::GoalResult gr{g.text, false, 0};
    const int e = w.entityId(g.entity);
    Eigen::VectorXd qe, ve;
    sim.state(mirror.index[static_cast<std::size_t>(e)], qe, ve);
    if (g.kind == Goal::Kind::Reach) {
      const Model& m = w.entity(e).model();
      Data d(m);
      forwardKinematics(m, d, qe);
      gr.value = (updateFramePlacement(m, d, m.frameId(g.frame)).translation() - g.target).norm();
      gr.met = gr.value <= g.tolerance;
    } else if (g.kind == Goal::Kind::Holding) {
      gr.value = distanceToRobot(rm, simData, qs, qe.head<3>());
      gr.met = !failed || sum.reason.find("dropped") == std::string::npos;
      gr.met = gr.met && gr.value <= g.tolerance;
    } else if (g.kind == Goal::Kind::Opened) {
      const std::size_t gi = static_cast<std::size_t>(&g - sc.goals().data());
      gr.value = std::isfinite(openedMax[gi]) ? openedMax[gi] : qe[openedJoint[gi]];
      gr.met = gr.value >= g.angle;
    } else {
      // Where the object's Bottom is in the frame of the goal's surface, in the simulator.
      const int se = w.entityId(g.surfaceEntity);
      const Model& sm = w.entity(se).model();
      Eigen::VectorXd qsurf, vsurf;
      const int ssi = mirror.index[static_cast<std::size_t>(se)];
      if (ssi >= 0)
        sim.state(ssi, qsurf, vsurf);
      else
        qsurf = w.entity(se).q();
      Data d(sm);
      forwardKinematics(sm, d, qsurf);
      const Surface& ts = sm.surface(sm.surfaceId(g.surface));
      const SE3 top = updateFramePlacement(sm, d, ts.frame);
      const Model& om = w.entity(e).model();
      Data od(om);
      forwardKinematics(om, od, qe);
      gr.position =
          top.actInvPoint(updateFramePlacement(om, od, om.frameId("Bottom")).translation());
      if (g.kind == Goal::Kind::Lifted) {
        // Height above the surface's plane (anywhere over it or not: a bag brought back over
        // the table's edge is still lifted off it).
        gr.value = gr.position.z();
        gr.met = gr.value >= g.height;
        if (!g.gripper.empty()) {
          forwardKinematics(rm, simData, qs);
          const double gap =
              (updateFramePlacement(om, od, om.surface(om.surfaceId(g.grip)).frame).translation() -
               updateFramePlacement(rm, simData, rm.surface(rm.surfaceId(g.gripper)).frame)
                   .translation())
                  .norm();
          gr.met = gr.met && gap <= g.tolerance;
        }
      } else {
        gr.value = std::abs(gr.position.z());
        gr.met = gr.value <= g.tolerance && std::abs(gr.position.x()) <= ts.size.x() / 2 &&
                 std::abs(gr.position.y()) <= ts.size.y() / 2 && ve.head<3>().norm() < 0.1;
      }
    }
    goalsMet = goalsMet && gr.met;
    sum.goals.push_back(gr);
  }

  for (const auto& [name, l] : loads) {
    RunSummary::ContactLoad& cl = sum.contactLoads[name];
    cl.seconds = l.ticks * dtc;
    cl.plannedMean = l.planned / std::max(1, l.ticks);
    cl.plannedMax = l.plannedMax;
    cl.simMean = l.sim / std::max(1, l.ticks);
    cl.simMax = l.simMax;
    cl.heldSeconds = l.heldTicks * dtc;
    cl.plannedMeanHeld = l.plannedHeld / std::max(1, l.heldTicks);
    cl.simMeanHeld = l.simHeld / std::max(1, l.heldTicks);
  }

  sum.solveP50 = percentile(solveTimes, 0.5);
  sum.solveP90 = percentile(solveTimes, 0.9);
  sum.solveP99 = percentile(solveTimes, 0.99);
  sum.solveMax = solveTimes.empty() ? 0 : *std::max_element(solveTimes.begin(), solveTimes.end());
  sum.tickP50 = percentile(tickTimes, 0.5);
  sum.tickP99 = percentile(tickTimes, 0.99);
  for (int j = 0; j < nj; ++j)
    sum.torques.push_back(
        {rm.dofName(first + j), peak[static_cast<std::size_t>(j)], rm.effortLimit()[first + j]});
  std::sort(sum.torques.begin(), sum.torques.end(), [](const TorquePeak& a, const TorquePeak& b) {
    return a.peak / a.limit > b.peak / b.limit;
  });
  for (int j = 0; j < nj; ++j)
    sum.torquesHolding.push_back({rm.dofName(first + j), peakHolding[static_cast<std::size_t>(j)],
                                  rm.effortLimit()[first + j]});
  std::sort(
      sum.torquesHolding.begin(), sum.torquesHolding.end(),
      [](const TorquePeak& a, const TorquePeak& b) { return a.peak / a.limit > b.peak / b.limit; });
  for (const auto& [name, sm] : trackSumMax) {
    const Task* t = qp.findTask(name);
    const double fin =
        t ? (t->error().size() >= 3 ? t->error().head<3>().norm() : t->error().norm()) : 0.0;
    sum.tracking.push_back(
        {name, std::sqrt(sm.first / std::max(1, trackCount[name])), sm.second, fin});
  }
  if (!failed) {
    sum.success = goalsMet;
    sum.reason = goalsMet ? "completed" : "goals not met";
  }
  sum.wallSeconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  return sum;
}

void writeSummary(const fs::path& file, const RunSummary& s) {
  using nlohmann::json;
  json j;
  j["scenario"] = s.scenario;
  j["backend"] = s.backend;
  j["success"] = s.success;
  j["reason"] = s.reason;
  j["simulated_time_s"] = s.simulatedTime;
  j["wall_time_s"] = s.wallSeconds;
  j["base_height_start_m"] = s.baseHeightStart;
  j["base_height_end_m"] = s.baseHeightEnd;
  j["max_tilt_rad"] = s.maxTilt;
  j["max_base_deviation_m"] = s.maxBaseError;
  j["min_support_margin_m"] =
      std::isfinite(s.minSupportMargin) ? json(s.minSupportMargin) : json(nullptr);
  j["qp_failures"] = s.qpFailures;
  j["first_qp_failure"] = s.firstFailure;
  j["solve_time_s"] = {
      {"p50", s.solveP50}, {"p90", s.solveP90}, {"p99", s.solveP99}, {"max", s.solveMax}};
  j["tick_time_s"] = {{"p50", s.tickP50}, {"p99", s.tickP99}};
  json tr = json::array();
  for (const auto& t : s.tracking)
    tr.push_back({{"task", t.name}, {"rms", t.rms}, {"max", t.max}, {"final", t.final}});
  j["tracking"] = tr;
  json tq = json::array();
  for (const auto& t : s.torques)
    tq.push_back({{"joint", t.joint}, {"peak_Nm", t.peak}, {"limit_Nm", t.limit}});
  j["peak_torques"] = tq;
  json tqh = json::array();
  for (const auto& t : s.torquesHolding)
    tqh.push_back({{"joint", t.joint}, {"peak_Nm", t.peak}, {"limit_Nm", t.limit}});
  j["peak_torques_holding"] = tqh;
  json goals = json::array();
  for (const auto& g : s.goals)
    goals.push_back({{"goal", g.text},
                     {"met", g.met},
                     {"value", g.value},
                     {"position", {g.position.x(), g.position.y(), g.position.z()}}});
  j["goals"] = goals;
  j["snapshots"] = s.snapshots;
  j["events"] = s.events;
  json transitions = json::array();
  for (const TransitionRecord& t : s.transitions)
    transitions.push_back({{"time_s", t.time},
                           {"demo_time_s", t.demoTime},
                           {"event_id", t.eventId},
                           {"event", t.eventId >= 0 ? t.eventText() : std::string()},
                           {"kind", toString(t.kind)},
                           {"phase", toString(t.phase)},
                           {"pair", t.pair},
                           {"contact", t.contact},
                           {"event_time_s", t.eventTime},
                           {"reason", t.reason},
                           {"supports", t.supports},
                           {"subject", t.subject},
                           {"value", t.value},
                           {"unit", t.unit},
                           {"text", t.text}});
  j["transitions"] = transitions;
  j["demo_time_s"] = s.demoTime;
  json phases = json::array();
  for (const auto& p : s.phases) {
    json links = json::object();
    for (const auto& [surface, e] : p.tracking)
      links[surface] = {{"rms_m", e.first}, {"max_m", e.second}};
    phases.push_back(
        {{"phase", p.name}, {"start_s", p.start}, {"end_s", p.end}, {"tracking", links}});
  }
  j["phases"] = phases;
  json ex = json::object();
  for (const auto& [surface, mm] : s.freeExcursionX)
    ex[surface] = {{"min_x_m", mm.first}, {"max_x_m", mm.second}};
  j["free_excursion_x"] = ex;
  json slips = json::object();
  for (const auto& [name, sl] : s.graspSlip)
    slips[name] = {{"max_translation_m", sl.translation},
                   {"max_rotation_rad", sl.rotation},
                   {"max_translation_time_s", sl.time}};
  j["grasp_slip"] = slips;
  if (s.live) {
    const MocapStreamStats& m = s.liveStats;
    j["live_mocap"] = {{"received", m.received},
                       {"delivered", m.delivered},
                       {"duplicates", m.duplicates},
                       {"reordered", m.reordered},
                       {"late", m.late},
                       {"missing", m.missing},
                       {"malformed", m.malformed},
                       {"wait_ticks", s.liveWaitTicks}};
  }
  json loads = json::object();
  for (const auto& [name, l] : s.contactLoads)
    loads[name] = {{"seconds", l.seconds},
                   {"planned_mean_N", l.plannedMean},
                   {"planned_max_N", l.plannedMax},
                   {"sim_mean_N", l.simMean},
                   {"sim_max_N", l.simMax},
                   {"held_seconds", l.heldSeconds},
                   {"planned_mean_held_N", l.plannedMeanHeld},
                   {"sim_mean_held_N", l.simMeanHeld}};
  j["contact_loads"] = loads;
  std::ofstream out(file);
  if (!out) throw DataError(fmt::format("{}: cannot write the summary", file.string()));
  out << j.dump(2) << "\n";
}

void printSummary(std::ostream& out, const RunSummary& s) {
  out << fmt::format("\n{}: {} ({})\n", s.scenario, s.success ? "SUCCESS" : "FAILURE", s.reason);
  out << fmt::format("  simulated {:.2f} s with {} in {:.1f} s of wall time\n", s.simulatedTime,
                     s.backend, s.wallSeconds);
  out << fmt::format(
      "  base height {:.3f} -> {:.3f} m, max tilt {:.1f} deg, max base deviation from the plan "
      "{:.1f} mm, "
      "min CoM support margin {:.1f} mm\n",
      s.baseHeightStart, s.baseHeightEnd, s.maxTilt * 180 / std::numbers::pi, 1000 * s.maxBaseError,
      std::isfinite(s.minSupportMargin) ? 1000 * s.minSupportMargin : 0.0);
  out << fmt::format(
      "  QP solve time p50 {:.0f} us, p90 {:.0f} us, p99 {:.0f} us, max {:.0f} us; {} failed "
      "ticks\n",
      1e6 * s.solveP50, 1e6 * s.solveP90, 1e6 * s.solveP99, 1e6 * s.solveMax, s.qpFailures);
  if (!s.tracking.empty()) {
    out << "  tracking (task: rms / max / final error):\n";
    for (const auto& t : s.tracking)
      out << fmt::format("    {:<24} {:.4f} / {:.4f} / {:.4f}\n", t.name, t.rms, t.max, t.final);
  }
  out << "  peak torques against limits:\n";
  for (std::size_t i = 0; i < s.torques.size() && i < 6; ++i)
    out << fmt::format("    {:<14} {:7.2f} / {:6.1f} N m ({:.0f} %)\n", s.torques[i].joint,
                       s.torques[i].peak, s.torques[i].limit,
                       100 * s.torques[i].peak / s.torques[i].limit);
  if (!s.torquesHolding.empty() && s.torquesHolding[0].peak > 0) {
    out << "  peak torques while holding:\n";
    for (std::size_t i = 0; i < s.torquesHolding.size() && i < 6; ++i)
      out << fmt::format("    {:<14} {:7.2f} / {:6.1f} N m ({:.0f} %)\n", s.torquesHolding[i].joint,
                         s.torquesHolding[i].peak, s.torquesHolding[i].limit,
                         100 * s.torquesHolding[i].peak / s.torquesHolding[i].limit);
  }
  for (const auto& g : s.goals) {
    out << fmt::format("  goal: {} -> {} ({:.4f})", g.text, g.met ? "met" : "NOT met", g.value);
    if (!g.position.isZero())
      out << fmt::format(", Bottom at ({:.3f}, {:.3f}, {:.3f}) m in the surface's frame",
                         g.position.x(), g.position.y(), g.position.z());
    out << "\n";
  }
  if (!s.phases.empty()) {
    out << "  per-phase tracking of E2/E3 links (rms / max position error, m):\n";
    for (const auto& p : s.phases) {
      std::string links;
      for (const auto& [surface, e] : p.tracking)
        links += fmt::format("  {} {:.3f}/{:.3f}", surface, e.first, e.second);
      out << fmt::format("    [{:6.2f}, {:6.2f}] s {}:{}\n", p.start, p.end, p.name, links);
    }
  }
  if (s.live) {
    const MocapStreamStats& m = s.liveStats;
    out << fmt::format(
        "  live mocap: {} frames received, {} delivered, {} duplicates, {} reordered, {} late, "
        "{} missing, {} malformed; waited for frames {} ticks\n",
        m.received, m.delivered, m.duplicates, m.reordered, m.late, m.missing, m.malformed,
        s.liveWaitTicks);
  }
  for (const auto& [surface, mm] : s.freeExcursionX)
    out << fmt::format("  free {} moved from {:+.3f} to {:+.3f} m along x\n", surface, mm.first,
                       mm.second);
  for (const auto& [name, sl] : s.graspSlip)
    out << fmt::format(
        "  grasp {} slipped on the carried object: {:.1f} mm (largest at t = {:.2f} s), {:.1f} "
        "deg\n",
        name, 1000 * sl.translation, sl.time, sl.rotation * 180 / std::numbers::pi);
  if (!s.contactLoads.empty()) {
    out << "  robot contact loads (normal force, N: planned by the QP / simulated):\n";
    for (const auto& [name, l] : s.contactLoads) {
      out << fmt::format("    {:<18} {:6.2f} s  mean {:6.1f} / {:6.1f}  max {:6.1f} / {:6.1f}",
                         name, l.seconds, l.plannedMean, l.simMean, l.plannedMax, l.simMax);
      if (l.heldSeconds > 0)
        out << fmt::format("  holding an object {:.2f} s: mean {:.1f} / {:.1f}", l.heldSeconds,
                           l.plannedMeanHeld, l.simMeanHeld);
      out << "\n";
    }
  }
  for (const auto& e : s.events) out << "  event: " << e << "\n";
  for (const auto& f : s.snapshots) out << "  snapshot: " << f << "\n";
}

}  // namespace mrqp
