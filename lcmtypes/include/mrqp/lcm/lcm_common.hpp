#pragma once
/// @file
/// What every LCM speaker of mrqp shares: channel names, the schema version, opening a URL
/// with a message a user can act on, and the writer interface of live and log output.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace lcm {
class LCM;
}

namespace mrqp {

/// The `schema_version` every mrqp_lcm message carries (bumped with any field, unit or
/// channel change; receivers drop messages with another value).
inline constexpr int kLcmSchemaVersion = 1;
/// Default prefix of the telemetry channels.
inline constexpr const char* kDefaultTelemetryPrefix = "MRQP_";
/// Default channel of mocap frames.
inline constexpr const char* kDefaultMocapChannel = "MRQP_MOCAP";

/// The telemetry channel names for one prefix (docs/lcm.md lists them).
struct TelemetryChannels {
  explicit TelemetryChannels(std::string prefix = kDefaultTelemetryPrefix);
  std::string prefix;  ///< e.g. "MRQP_".
  /// `<prefix>RUN_INFO`, `<prefix>COMMAND`, ... (one per message type).
  std::string runInfo, command, contacts, com, tasks, fsm, solver, contactEvent, transition,
      estimate;
  /// `<prefix>STATE_<entity>`.
  std::string state(std::string_view entity) const;
};

/// Wall clock in microseconds since the Unix epoch (LCM's utime convention).
std::int64_t wallMicros();

/// Opens LCM at `url` ("" = LCM_DEFAULT_URL or LCM's default). Throws Error naming the URL
/// and `what` needs it; for udpm:// it says how to add a multicast route and that memq://
/// and the lcm-log sink need none.
std::unique_ptr<lcm::LCM> openLcm(const std::string& url, std::string_view what);
/// The URL an empty `url` stands for (LCM_DEFAULT_URL, else LCM's built-in default).
std::string effectiveLcmUrl(const std::string& url);

/// Where encoded messages go: a live LCM connection or a log file.
class LcmWriter {
 public:
  virtual ~LcmWriter() = default;
  /// Sends one encoded message; `utime` is the log timestamp (ignored when live).
  virtual void write(const std::string& channel, const std::uint8_t* data, int size,
                     std::int64_t utime) = 0;
};

}  // namespace mrqp
