#pragma once
/// @file
/// TelemetryInfo and TelemetryFrame to mrqp_lcm messages, encoded into reused buffers.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/estimate_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/robot_command_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <mrqp_lcm/transition_t.hpp>

#include "mrqp/control/telemetry.hpp"
#include "mrqp/lcm/lcm_common.hpp"

namespace mrqp {

/// The mrqp_lcm solver status of a QpStatus.
std::int8_t toLcmStatus(QpStatus status);

/// Turns a run into messages on the telemetry channels (docs/lcm.md): run_info once at
/// begin() and again every `infoPeriod` seconds of message time, then every frame as one
/// message per channel, plus contact events when the frame's contact set changes. Message
/// structs and the byte buffer are reused: once sizes are stable nothing is allocated.
class TelemetryEncoder {
 public:
  explicit TelemetryEncoder(std::string prefix = kDefaultTelemetryPrefix, double infoPeriod = 1.0);

  const TelemetryChannels& channels() const { return channels_; }
  /// Sends run_info at `utime` (microseconds) and remembers the run.
  void begin(const TelemetryInfo& info, std::int64_t utime, LcmWriter& out);
  /// Sends every message of `frame`, stamped `utime`, and run_info when it is due.
  void publish(const TelemetryFrame& frame, std::int64_t utime, LcmWriter& out);
  /// Messages sent per channel since begin().
  const std::map<std::string, long>& counts() const { return counts_; }
  /// Messages sent in total.
  long total() const { return total_; }

  /// The run_info message of the current run.
  const mrqp_lcm::run_info_t& runInfo() const { return info_; }

 private:
  template <class Message>
  void send(const std::string& channel, const Message& msg, std::int64_t utime, LcmWriter& out);
  void sendContactEvents(const TelemetryFrame& frame, std::int64_t utime, LcmWriter& out);
  void sendTransitions(const TelemetryFrame& frame, std::int64_t utime, LcmWriter& out);

  TelemetryChannels channels_;
  std::int64_t infoPeriodMicros_;
  std::int64_t lastInfo_ = 0;
  mrqp_lcm::run_info_t info_;
  std::vector<std::string> stateChannels_;  // per entity; "" for entities without DoF
  std::vector<mrqp_lcm::entity_state_t> states_;
  mrqp_lcm::robot_command_t command_;
  mrqp_lcm::contact_wrenches_t contacts_;
  mrqp_lcm::com_t com_;
  mrqp_lcm::task_errors_t tasks_;
  mrqp_lcm::fsm_state_t fsm_;
  mrqp_lcm::solver_stats_t solver_;
  mrqp_lcm::contact_event_t event_;
  mrqp_lcm::transition_t transition_;
  mrqp_lcm::estimate_t estimate_;
  std::vector<std::string> previousContacts_;
  bool haveContacts_ = false;
  std::vector<std::uint8_t> buffer_;
  std::map<std::string, long> counts_;
  long total_ = 0;
};

}  // namespace mrqp
