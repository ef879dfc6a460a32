#include "mrqp/lcm/telemetry_encoder.hpp"

#include <algorithm>
#include <cmath>

#include "mrqp/control/support_polygon.hpp"
#include "mrqp/qp/qp_problem.hpp"

namespace mrqp {
namespace {

template <class Vector>
void assign(std::vector<double>& out, const Vector& v) {
  out.assign(v.data(), v.data() + v.size());
}

void copy3(double (&out)[3], const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

}  // namespace

std::int8_t toLcmStatus(QpStatus status) {
  switch (status) {
    case QpStatus::Optimal:
      return mrqp_lcm::solver_stats_t::STATUS_OPTIMAL;
    case QpStatus::Infeasible:
      return mrqp_lcm::solver_stats_t::STATUS_INFEASIBLE;
    case QpStatus::MaxIterations:
      return mrqp_lcm::solver_stats_t::STATUS_MAX_ITERATIONS;
    case QpStatus::NotConvex:
      return mrqp_lcm::solver_stats_t::STATUS_NOT_CONVEX;
    case QpStatus::NumericalFailure:
      return mrqp_lcm::solver_stats_t::STATUS_NUMERICAL_FAILURE;
    case QpStatus::InvalidInput:
      return mrqp_lcm::solver_stats_t::STATUS_INVALID_INPUT;
    case QpStatus::Inaccurate:
      return mrqp_lcm::solver_stats_t::STATUS_INACCURATE;
  }
  return mrqp_lcm::solver_stats_t::STATUS_INVALID_INPUT;
}

TelemetryEncoder::TelemetryEncoder(std::string prefix, double infoPeriod)
    : channels_(std::move(prefix)),
      infoPeriodMicros_(static_cast<std::int64_t>(std::llround(infoPeriod * 1e6))) {
  buffer_.resize(64 * 1024);
}

template <class Message>
void TelemetryEncoder::send(const std::string& channel, const Message& msg, std::int64_t utime,
                            LcmWriter& out) {
  const int size = msg.getEncodedSize();
  if (buffer_.size() < static_cast<std::size_t>(size))
    buffer_.resize(static_cast<std::size_t>(size) * 2);
  msg.encode(buffer_.data(), 0, size);
  out.write(channel, buffer_.data(), size, utime);
  ++counts_[channel];
  ++total_;
}

void TelemetryEncoder::begin(const TelemetryInfo& info, std::int64_t utime, LcmWriter& out) {
  counts_.clear();
  total_ = 0;
  haveContacts_ = false;
  previousContacts_.clear();
  info_ = {};
  info_.schema_version = kLcmSchemaVersion;
  info_.utime = utime;
  info_.start_utime = utime;
  info_.scenario = info.scenario;
  info_.channel_prefix = channels_.prefix;
  info_.dt = info.dt;
  info_.robot = info.robot;
  info_.num_entities = static_cast<std::int32_t>(info.entities.size());
  info_.entities.resize(info.entities.size());
  stateChannels_.assign(info.entities.size(), std::string());
  states_.assign(info.entities.size(), mrqp_lcm::entity_state_t{});
  for (std::size_t i = 0; i < info.entities.size(); ++i) {
    const TelemetryInfo::EntityInfo& e = info.entities[i];
    mrqp_lcm::entity_info_t& m = info_.entities[i];
    m.name = e.name;
    m.kind = e.kind;
    m.nq = e.nq;
    m.nv = e.nv;
    m.dof_names = e.dofNames;
    m.dof_names.resize(static_cast<std::size_t>(e.nv));
    if (e.nv > 0) stateChannels_[i] = channels_.state(e.name);
    states_[i].schema_version = kLcmSchemaVersion;
    states_[i].entity = e.name;
    states_[i].entity_index = static_cast<std::int32_t>(i);
  }
  for (auto* header :
       {&command_.schema_version, &contacts_.schema_version, &com_.schema_version,
        &tasks_.schema_version, &fsm_.schema_version, &solver_.schema_version,
        &event_.schema_version, &transition_.schema_version, &estimate_.schema_version})
    *header = kLcmSchemaVersion;
  const std::size_t robot = static_cast<std::size_t>(std::max(0, info.robot));
  command_.robot = robot < info.entities.size() ? info.entities[robot].name : std::string();
  send(channels_.runInfo, info_, utime, out);
  lastInfo_ = utime;
}

void TelemetryEncoder::publish(const TelemetryFrame& f, std::int64_t utime, LcmWriter& out) {
  if (utime - lastInfo_ >= infoPeriodMicros_) {
    info_.utime = utime;
    send(channels_.runInfo, info_, utime, out);
    lastInfo_ = utime;
  }

  const std::size_t n = std::min(f.entities.size(), states_.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (stateChannels_[i].empty()) continue;
    const TelemetryFrame::EntityState& s = f.entities[i];
    mrqp_lcm::entity_state_t& m = states_[i];
    m.utime = utime;
    m.tick = f.tick;
    m.time = f.time;
    m.demo_time = f.demoTime;
    m.nq = static_cast<std::int32_t>(s.q.size());
    m.nv = static_cast<std::int32_t>(s.v.size());
    assign(m.q, s.q);
    assign(m.qdot, s.v);
    // The QP leaves qdd and tau empty for entities it does not solve for (single-robot
    // mode): send zeros of the right size so that the arrays always match nv.
    m.qdd.assign(static_cast<std::size_t>(m.nv), 0.0);
    m.tau.assign(static_cast<std::size_t>(m.nv), 0.0);
    if (s.qdd.size() == m.nv) assign(m.qdd, s.qdd);
    if (s.tau.size() == m.nv) assign(m.tau, s.tau);
    send(stateChannels_[i], m, utime, out);
  }

  command_.utime = utime;
  command_.tick = f.tick;
  command_.time = f.time;
  const std::size_t robot = static_cast<std::size_t>(std::max(0, info_.robot));
  const int nv = robot < info_.entities.size() ? info_.entities[robot].nv : 0;
  const auto longest =
      std::max({f.jointTargets.size(), f.jointVelocityTargets.size(), f.jointTorques.size()});
  command_.first_dof = static_cast<std::int32_t>(std::max<Eigen::Index>(0, nv - longest));
  command_.num_position = static_cast<std::int32_t>(f.jointTargets.size());
  command_.num_velocity = static_cast<std::int32_t>(f.jointVelocityTargets.size());
  command_.num_torque = static_cast<std::int32_t>(f.jointTorques.size());
  assign(command_.position, f.jointTargets);
  assign(command_.velocity, f.jointVelocityTargets);
  assign(command_.torque, f.jointTorques);
  send(channels_.command, command_, utime, out);

  contacts_.utime = utime;
  contacts_.tick = f.tick;
  contacts_.time = f.time;
  contacts_.num_contacts = static_cast<std::int32_t>(f.contacts.size());
  contacts_.contacts.resize(f.contacts.size());
  for (std::size_t c = 0; c < f.contacts.size(); ++c) {
    const TelemetryFrame::ContactState& s = f.contacts[c];
    mrqp_lcm::contact_wrench_t& m = contacts_.contacts[c];
    m.name = s.name;
    for (int k = 0; k < 3; ++k) {
      m.force[k] = s.wrench[k];
      m.torque[k] = s.wrench[3 + k];
      m.point[k] = s.point[k];
      m.sensed_force[k] = s.sensedForce[k];
    }
    m.sensed = s.sensed;
  }
  send(channels_.contacts, contacts_, utime, out);

  com_.utime = utime;
  com_.tick = f.tick;
  com_.time = f.time;
  copy3(com_.com, f.com);
  copy3(com_.com_reference, f.comReference);
  copy3(com_.multi_com, f.multiCom);
  com_.num_vertices = static_cast<std::int32_t>(f.supportPolygon.size());
  com_.support_polygon.resize(f.supportPolygon.size());
  for (std::size_t v = 0; v < f.supportPolygon.size(); ++v) {
    com_.support_polygon[v].resize(2);
    com_.support_polygon[v][0] = f.supportPolygon[v].x();
    com_.support_polygon[v][1] = f.supportPolygon[v].y();
  }
  com_.support_margin =
      f.supportPolygon.size() >= 3 ? polygonMargin(f.supportPolygon, f.com.head<2>()) : 0.0;
  send(channels_.com, com_, utime, out);

  tasks_.utime = utime;
  tasks_.tick = f.tick;
  tasks_.time = f.time;
  tasks_.num_tasks = static_cast<std::int32_t>(f.tasks.size());
  tasks_.tasks.resize(f.tasks.size());
  for (std::size_t t = 0; t < f.tasks.size(); ++t) {
    const TelemetryFrame::TaskState& s = f.tasks[t];
    mrqp_lcm::task_error_t& m = tasks_.tasks[t];
    m.name = s.name;
    m.dim = static_cast<std::int32_t>(s.error.size());
    assign(m.error, s.error);
    m.error_speed.assign(static_cast<std::size_t>(m.dim), 0.0);
    if (s.errorSpeed.size() == s.error.size()) assign(m.error_speed, s.errorSpeed);
    m.error_norm = s.error.norm();
  }
  send(channels_.tasks, tasks_, utime, out);

  for (const TelemetryFrame::EstimateState& s : f.estimates) {
    const InertiaEstimate& e = s.estimate;
    estimate_.utime = utime;
    estimate_.tick = f.tick;
    estimate_.time = f.time;
    estimate_.object = s.object;
    estimate_.mass = e.inertia.mass();
    estimate_.mass_std = e.massStd;
    copy3(estimate_.com, e.inertia.com());
    copy3(estimate_.com_std, e.comStd);
    const Eigen::Matrix3d& I = e.inertia.inertiaAboutCom();
    const double packed[6] = {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)};
    std::copy(packed, packed + 6, estimate_.inertia);
    estimate_.inertia_estimated = e.inertiaEstimated;
    estimate_.samples = e.samples;
    send(channels_.estimate, estimate_, utime, out);
  }

  fsm_.utime = utime;
  fsm_.tick = f.tick;
  fsm_.time = f.time;
  fsm_.demo_time = f.demoTime;
  fsm_.state = f.fsmState;
  fsm_.num_transitions = static_cast<std::int32_t>(f.transitions.size());
  fsm_.transitions.resize(f.transitions.size());
  std::copy(f.transitions.begin(), f.transitions.end(), fsm_.transitions.begin());
  send(channels_.fsm, fsm_, utime, out);

  solver_.utime = utime;
  solver_.tick = f.tick;
  solver_.time = f.time;
  solver_.status = toLcmStatus(f.solverStatus);
  solver_.status_name = toString(f.solverStatus);
  solver_.iterations = f.solverIterations;
  solver_.solve_time = f.solveSeconds;
  solver_.tick_time = f.tickSeconds;
  send(channels_.solver, solver_, utime, out);

  sendContactEvents(f, utime, out);
  sendTransitions(f, utime, out);
}

void TelemetryEncoder::sendTransitions(const TelemetryFrame& f, std::int64_t utime,
                                       LcmWriter& out) {
  mrqp_lcm::transition_t& m = transition_;
  for (const TransitionRecord& r : f.records) {
    m.utime = utime;
    m.tick = f.tick;
    m.time = r.time;
    m.demo_time = r.demoTime;
    m.event_id = r.eventId;
    m.kind = toString(r.kind);
    m.phase = toString(r.phase);
    m.pair = r.pair;
    m.contact = r.contact;
    m.event_time = r.eventTime;
    m.reason = r.reason;
    m.num_supports = static_cast<std::int32_t>(r.supports.size());
    m.supports = r.supports;
    m.subject = r.subject;
    m.value = r.value;
    m.unit = r.unit;
    m.text = r.text;
    send(channels_.transition, m, utime, out);
  }
}

void TelemetryEncoder::sendContactEvents(const TelemetryFrame& f, std::int64_t utime,
                                         LcmWriter& out) {
  const bool same = haveContacts_ && previousContacts_.size() == f.contacts.size() &&
                    std::equal(f.contacts.begin(), f.contacts.end(), previousContacts_.begin(),
                               [](const TelemetryFrame::ContactState& c, const std::string& name) {
                                 return c.name == name;
                               });
  if (same) return;
  if (haveContacts_) {
    // Contacts holding at the first frame are the initial set, not events.
    event_.utime = utime;
    event_.tick = f.tick;
    event_.time = f.time;
    event_.source = "controller";
    auto has = [&](const std::string& name) {
      return std::any_of(f.contacts.begin(), f.contacts.end(),
                         [&](const TelemetryFrame::ContactState& c) { return c.name == name; });
    };
    for (const std::string& name : previousContacts_) {
      if (has(name)) continue;
      event_.make = false;
      event_.contact = name;
      send(channels_.contactEvent, event_, utime, out);
    }
    for (const TelemetryFrame::ContactState& c : f.contacts) {
      if (std::find(previousContacts_.begin(), previousContacts_.end(), c.name) !=
          previousContacts_.end())
        continue;
      event_.make = true;
      event_.contact = c.name;
      send(channels_.contactEvent, event_, utime, out);
    }
  }
  previousContacts_.clear();
  for (const TelemetryFrame::ContactState& c : f.contacts) previousContacts_.push_back(c.name);
  haveContacts_ = true;
}

}  // namespace mrqp
