#pragma once
/// @file
/// Reading an mrqp telemetry log: every event of an .lcmlog, checked against the mrqp_lcm
/// types, and those of a known type decoded and handed to a visitor (`mrqp inspect` counts
/// and times them, `mrqp plot` samples signals from them).

#include <cstdint>
#include <filesystem>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/estimate_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/mocap_frame_t.hpp>
#include <mrqp_lcm/robot_command_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <mrqp_lcm/transition_t.hpp>
#include <optional>

#include "mrqp/lcm/lcm_log.hpp"

namespace mrqp {

/// What readTelemetryLog calls for each event; every handler does nothing by default. The
/// messages are valid only during the call (they are reused for the next event).
class TelemetryLogVisitor {
 public:
  virtual ~TelemetryLogVisitor() = default;
  /// Every event first, with what its bytes are; the typed handler follows when Ok.
  virtual void onEvent(const LcmLogEvent& /*event*/, const LcmMessageCheck& /*check*/) {}
  /// A run_info_t (the run's header: entities, DoF names, channel prefix).
  virtual void onRunInfo(const LcmLogEvent&, const mrqp_lcm::run_info_t&) {}
  /// An entity_state_t (q, qdot, qdd, tau of one entity).
  virtual void onEntityState(const LcmLogEvent&, const mrqp_lcm::entity_state_t&) {}
  /// A robot_command_t (the setpoints and torques sent to the robot).
  virtual void onRobotCommand(const LcmLogEvent&, const mrqp_lcm::robot_command_t&) {}
  /// A contact_wrenches_t (the contact forces of one tick).
  virtual void onContactWrenches(const LcmLogEvent&, const mrqp_lcm::contact_wrenches_t&) {}
  /// A com_t (CoM, its reference, the multi-robot CoM, the support margin).
  virtual void onCom(const LcmLogEvent&, const mrqp_lcm::com_t&) {}
  /// A task_errors_t (every task's error of one tick).
  virtual void onTaskErrors(const LcmLogEvent&, const mrqp_lcm::task_errors_t&) {}
  /// An fsm_state_t (the retargeting FSM's state and transitions).
  virtual void onFsmState(const LcmLogEvent&, const mrqp_lcm::fsm_state_t&) {}
  /// A solver_stats_t (solve and tick times, iterations).
  virtual void onSolverStats(const LcmLogEvent&, const mrqp_lcm::solver_stats_t&) {}
  /// A contact_event_t (a contact made or broken).
  virtual void onContactEvent(const LcmLogEvent&, const mrqp_lcm::contact_event_t&) {}
  /// A transition_t (one step of a state machine transition).
  virtual void onTransition(const LcmLogEvent&, const mrqp_lcm::transition_t&) {}
  /// An estimate_t (an estimator's belief about one object).
  virtual void onEstimate(const LcmLogEvent&, const mrqp_lcm::estimate_t&) {}
  /// A mocap_frame_t (a demonstration frame).
  virtual void onMocapFrame(const LcmLogEvent&, const mrqp_lcm::mocap_frame_t&) {}
};

/// Reads `file` event by event, in file order, calling `visitor` for each. Throws DataError
/// naming the file when it cannot be read, is not an LCM log, or is too short to hold one
/// event (an empty file included). Malformed messages are reported to onEvent, never thrown.
/// A damaged log is read up to the damage, which is returned (nothing when the whole file was
/// read): callers say so.
[[nodiscard]] std::optional<LcmLogDamage> readTelemetryLog(const std::filesystem::path& file,
                                                           TelemetryLogVisitor& visitor);

}  // namespace mrqp
