#include "mrqp/lcm/telemetry_log.hpp"

#include <fmt/format.h>

#include <string_view>
#include <system_error>

#include "mrqp/error.hpp"

namespace mrqp {
namespace {

// One reused message of each type: decoding into it keeps its vectors' capacity.
struct Messages {
  mrqp_lcm::run_info_t runInfo;
  mrqp_lcm::entity_state_t entityState;
  mrqp_lcm::robot_command_t robotCommand;
  mrqp_lcm::contact_wrenches_t contactWrenches;
  mrqp_lcm::com_t com;
  mrqp_lcm::task_errors_t taskErrors;
  mrqp_lcm::fsm_state_t fsmState;
  mrqp_lcm::solver_stats_t solverStats;
  mrqp_lcm::contact_event_t contactEvent;
  mrqp_lcm::transition_t transition;
  mrqp_lcm::mocap_frame_t mocapFrame;
  mrqp_lcm::estimate_t estimate;
};

// Decodes `e` as Message and calls `handler` when `type` is Message's name; true if it was.
template <class Message, class Handler>
bool dispatch(std::string_view type, const LcmLogEvent& e, Message& msg, Handler handler) {
  if (type != Message::getTypeName()) return false;
  if (decodeLcm(e.data, e.size, msg)) handler(e, msg);
  return true;
}

void decodeEvent(const LcmLogEvent& e, std::string_view type, Messages& m, TelemetryLogVisitor& v) {
  using V = TelemetryLogVisitor;
  auto call = [&v](auto member) {
    return [&v, member](const auto& ev, const auto& msg) { (v.*member)(ev, msg); };
  };
  (dispatch(type, e, m.runInfo, call(&V::onRunInfo)) ||
   dispatch(type, e, m.entityState, call(&V::onEntityState)) ||
   dispatch(type, e, m.robotCommand, call(&V::onRobotCommand)) ||
   dispatch(type, e, m.contactWrenches, call(&V::onContactWrenches)) ||
   dispatch(type, e, m.com, call(&V::onCom)) ||
   dispatch(type, e, m.taskErrors, call(&V::onTaskErrors)) ||
   dispatch(type, e, m.fsmState, call(&V::onFsmState)) ||
   dispatch(type, e, m.solverStats, call(&V::onSolverStats)) ||
   dispatch(type, e, m.contactEvent, call(&V::onContactEvent)) ||
   dispatch(type, e, m.transition, call(&V::onTransition)) ||
   dispatch(type, e, m.mocapFrame, call(&V::onMocapFrame)) ||
   dispatch(type, e, m.estimate, call(&V::onEstimate)));
}

}  // namespace

std::optional<LcmLogDamage> readTelemetryLog(const std::filesystem::path& file,
                                             TelemetryLogVisitor& visitor) {
  // The reader names a missing, foreign or too short file; an empty one it reads as an empty
  // log, which is no telemetry log at all.
  LcmLogReader reader(file);
  std::error_code ec;
  if (std::filesystem::file_size(file, ec) == 0 && !ec)
    throw DataError(
        fmt::format("{}: too short to be an LCM log (0 bytes; an event takes at "
                    "least {})",
                    file.string(), kLcmEventHeaderBytes));
  Messages messages;
  LcmLogEvent e;
  while (reader.next(e)) {
    const LcmMessageCheck check = checkLcmMessage(e.data, e.size);
    visitor.onEvent(e, check);
    if (check.result == LcmMessageCheck::Result::Ok) decodeEvent(e, check.type, messages, visitor);
  }
  return reader.damage();
}

}  // namespace mrqp
