#pragma once
/// @file
/// The telemetry sinks: `lcm` (live, on an LCM URL) and `lcm-log` (an .lcmlog file that
/// lcm-logplayer replays and lcm-spy decodes).

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/control/telemetry.hpp"
#include "mrqp/lcm/async_writer.hpp"
#include "mrqp/lcm/telemetry_encoder.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace lcm {
class LogFile;
}

namespace mrqp {

/// Publishes every frame live on `url` (udpm://, memq://...). Message utime fields are the
/// wall clock. With `background` (the default) a thread makes the system calls, so that a
/// tick pays only for encoding (AsyncLcmWriter); messages then leave up to 2 ms later.
class LcmLiveSink final : public TelemetrySink {
 public:
  /// Opens the URL now (Error with advice when it fails, see openLcm).
  LcmLiveSink(const std::string& url, std::string prefix = kDefaultTelemetryPrefix,
              double infoPeriod = 1.0, bool background = true);
  ~LcmLiveSink() override;
  void begin(const TelemetryInfo& info) override;
  void publish(const TelemetryFrame& frame) override;
  /// Waits until every message was sent.
  void end() override;
  std::string describe() const override;

  /// Returns once every message published so far has been handed to LCM.
  void flush();
  const TelemetryEncoder& encoder() const { return encoder_; }
  /// Messages LCM refused to send (publish returned an error).
  long failures() const { return failures_; }
  /// Messages dropped because sending fell far behind the controller.
  long dropped() const;
  /// The connection (tests subscribe on it with memq://).
  lcm::LCM& connection() { return *lcm_; }

 private:
  class Writer;
  std::string url_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::atomic<long> failures_{0};
  std::unique_ptr<Writer> direct_;
  std::unique_ptr<AsyncLcmWriter> background_;  // after lcm_: stopped before it closes
  TelemetryEncoder encoder_;
};

/// Writes every frame into an LCM log file. Log timestamps are the run's start (wall
/// clock) plus the controller time, so lcm-logplayer replays at the robot's pace whatever
/// the speed of the run; message utime fields carry the same value. With `background` (the
/// default) a thread does the writing (AsyncLcmWriter).
class LcmLogSink final : public TelemetrySink {
 public:
  /// Creates the folder if needed and opens `file` for writing (Error naming the file and
  /// the system's reason when it cannot).
  explicit LcmLogSink(std::filesystem::path file, std::string prefix = kDefaultTelemetryPrefix,
                      double infoPeriod = 1.0, bool background = true);
  ~LcmLogSink() override;
  void begin(const TelemetryInfo& info) override;
  void publish(const TelemetryFrame& frame) override;
  /// Writes what is queued and closes the file; throws Error when messages were lost.
  void end() override;
  std::string describe() const override;

  const TelemetryEncoder& encoder() const { return encoder_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  class Writer;
  std::filesystem::path file_;
  std::unique_ptr<Writer> direct_;
  std::unique_ptr<AsyncLcmWriter> background_;  // after direct_: stopped before the file closes
  TelemetryEncoder encoder_;
  std::int64_t start_ = 0;
  bool closed_ = false;
};

/// The keys of the `lcm` sink type.
std::shared_ptr<const Schema> lcmLiveSinkSchema();
/// The keys of the `lcm-log` sink type.
std::shared_ptr<const Schema> lcmLogSinkSchema();
/// The `lcm` sink of a YAML node (errors located at the offending key).
std::unique_ptr<TelemetrySink> makeLcmLiveSink(const ConfigNode& node,
                                               const TelemetryContext& context);
/// The `lcm-log` sink of a YAML node: `<context.outputDirectory>/<file>`.
std::unique_ptr<TelemetrySink> makeLcmLogSink(const ConfigNode& node,
                                              const TelemetryContext& context);

}  // namespace mrqp
