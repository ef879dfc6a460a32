#pragma once
/// @file
/// The interface of mocap source plugins (BVH, Xsens MVNX, synthetic, LCM live).

#include <optional>
#include <string>
#include <vector>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// What a source says about its stream before the first frame.
struct MocapInfo {
  std::string name;      ///< Recording or stream name.
  double frameRate = 0;  ///< Nominal frames per second (0 when unknown).
  std::string origin;    ///< File path or URL, for messages.
  /// Frame times are `(source time - sourceStart) / speed`: map demonstration times (contact
  /// events) with streamTime() to compare them with frame times.
  double sourceStart = 0;
  double speed = 1;  ///< Playback speed factor (0.5 = half speed).
};

/// A demonstration (source) time in the stream's time: `(t - sourceStart) / speed`.
inline double streamTime(const MocapInfo& info, double sourceTime) {
  return (sourceTime - info.sourceStart) / info.speed;
}

/// What a live stream did so far (file sources report only `delivered`).
struct MocapStreamStats {
  long received = 0;    ///< Frames that arrived.
  long delivered = 0;   ///< Frames handed to the consumer, in order.
  long duplicates = 0;  ///< Repeated frame indices, dropped.
  long reordered = 0;   ///< Frames that arrived out of order and were put back in order.
  long late = 0;        ///< Frames older than one already delivered, dropped.
  long missing = 0;     ///< Frame indices never received (gaps).
  long malformed = 0;   ///< Truncated, foreign (wrong fingerprint) or NaN messages, dropped.
  /// Frames whose index or time jumped beyond the plausible window from the stream's newest
  /// frame (a corrupt packet, or another sender), dropped; also stream ends with such a count.
  long implausible = 0;
};

/// A stream of human motion frames. File sources are finite; live sources may block.
class MocapSource {
 public:
  virtual ~MocapSource() = default;
  /// Stream information (valid after construction).
  virtual const MocapInfo& info() const = 0;
  /// Whether frames arrive in real time (live) rather than from a finite recording.
  virtual bool isLive() const = 0;
  /// The next frame, or nullopt at the end of a recording (or, for live sources, when no
  /// frame arrived within `timeoutSeconds`). Throws DataError on malformed data.
  virtual std::optional<HumanFrame> next(double timeoutSeconds = 0.0) = 0;
  /// Counts of what the stream did (live sources fill all of them).
  virtual MocapStreamStats stats() const { return {}; }
  /// Live sources: whether the sender ended the stream and every frame was delivered.
  virtual bool finished() const { return false; }
};

/// Reads every frame of a finite source into a HumanMotion.
HumanMotion readAll(MocapSource& source);

/// Which part of a recording a file source plays, and how fast.
struct PlaybackWindow {
  double start = 0;           ///< Source time of the first frame played (s).
  std::optional<double> end;  ///< Source time of the last (default: the end).
  double speed = 1;           ///< Speed factor, > 0.
};

/// Plays a recorded HumanMotion as a finite source: the frames whose time (relative to the
/// first frame) lies in the window, re-timed as MocapInfo says. Every frame is checked for
/// non-finite values before it is returned.
class MotionPlayback final : public MocapSource {
 public:
  /// Throws Error when the window is empty or the speed not positive (callers with a
  /// ConfigNode check first, to name the key).
  MotionPlayback(HumanMotion motion, std::string origin, const PlaybackWindow& window);
  const MocapInfo& info() const override { return info_; }
  bool isLive() const override { return false; }
  std::optional<HumanFrame> next(double timeoutSeconds = 0.0) override;
  /// The whole recording (before windowing), for tools.
  const HumanMotion& motion() const { return motion_; }

 private:
  HumanMotion motion_;
  MocapInfo info_;
  double end_ = 0;
  std::size_t cursor_ = 0;
};

}  // namespace mrqp
