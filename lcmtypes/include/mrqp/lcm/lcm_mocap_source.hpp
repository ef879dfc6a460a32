#pragma once
/// @file
/// The `lcm` mocap source: mocap_frame_t messages from a player or a live system, buffered
/// and put back in order (MocapReorderBuffer).

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <mrqp_lcm/mocap_frame_t.hpp>

#include "mrqp/config/config.hpp"
#include "mrqp/lcm/lcm_common.hpp"
#include "mrqp/lcm/mocap_messages.hpp"
#include "mrqp/lcm/mocap_reorder.hpp"
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp {

/// Where the frames come from and how they are buffered.
struct LcmMocapOptions {
  std::string url;  ///< "" = LCM_DEFAULT_URL or LCM's default.
  std::string channel = kDefaultMocapChannel;
  std::string name;      ///< Stream name (default "lcm:<channel>").
  double frameRate = 0;  ///< Nominal rate for MocapInfo (0 = unknown).
  MocapBufferOptions buffer;
};

/// Receives mocap frames on a channel in a background thread. Frame times are the sender's
/// source times (MocapInfo: sourceStart 0, speed 1). Malformed messages (truncated, foreign
/// type, other schema, NaN) are counted in stats().malformed and dropped, never thrown.
class LcmMocapSource final : public MocapSource {
 public:
  /// Opens the URL and subscribes (Error with advice when the URL cannot be opened).
  explicit LcmMocapSource(LcmMocapOptions options);
  ~LcmMocapSource() override;
  LcmMocapSource(const LcmMocapSource&) = delete;
  LcmMocapSource& operator=(const LcmMocapSource&) = delete;

  const MocapInfo& info() const override { return info_; }
  bool isLive() const override { return true; }
  /// The next frame in index order, waiting up to `timeoutSeconds`; nullopt when none came
  /// in time or the stream is finished().
  std::optional<HumanFrame> next(double timeoutSeconds = 0.0) override;
  MocapStreamStats stats() const override;

  /// Whether the sender ended the stream (stream_end) and every frame was delivered.
  bool finished() const override;
  /// Malformed messages by reason ("truncated", "foreign", "schema mismatch", "not finite").
  std::map<std::string, long> malformedByReason() const;
  /// Frames dropped because the consumer fell behind by the buffer capacity (also missing).
  long overflowed() const;
  /// The connection: with memq:// a test publishes on it to reach the source.
  lcm::LCM& connection() { return *lcm_; }
  const std::string& channel() const { return options_.channel; }

 private:
  void onMessage(const void* data, int size);
  void loop();
  static double now();

  LcmMocapOptions options_;
  MocapInfo info_;
  std::unique_ptr<lcm::LCM> lcm_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  MocapReorderBuffer buffer_;
  std::map<std::string, long> malformed_;
  mrqp_lcm::mocap_frame_t scratchMsg_;
  HumanFrame scratchFrame_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  friend struct LcmMocapSourceHandler;
};

/// The keys of the `lcm` mocap source type.
std::shared_ptr<const Schema> lcmMocapSourceSchema();
/// The `lcm` mocap source of a YAML node (errors located at the offending key).
std::unique_ptr<MocapSource> makeLcmMocapSource(const ConfigNode& node);

}  // namespace mrqp
