#pragma once
/// @file
/// The buffer between a live mocap stream and its consumer: frames in index order, with
/// duplicates, late frames and gaps counted (MocapStreamStats).

#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "mrqp/mocap/mocap_source.hpp"

namespace mrqp {

/// How long out-of-order frames may wait, and how much the buffer holds.
struct MocapBufferOptions {
  /// Frames that may be waiting behind a gap before the gap is given up (counted missing).
  int window = 8;
  /// Seconds a gap may wait for its frame before it is given up.
  double gapTimeout = 0.1;
  /// In-order frames held for a consumer that paused (the paper's buffering); beyond it new
  /// frames are dropped and counted missing.
  std::size_t capacity = 20000;
  /// Largest plausible jump of the frame index from the newest frame received: beyond it a
  /// frame is counted implausible and dropped, never taken as the new head of the stream.
  long maxIndexJump = 1000;
  /// Largest plausible jump of the source time from the newest frame received (s).
  double maxTimeJump = 10;
};

/// Puts frames of a stream back in index order. Not thread-safe (LcmMocapSource locks).
///
/// A frame is handed out once every frame before it was, or once the gap before it is given
/// up (window or timeout). A repeated index is a duplicate; an index older than one already
/// handed out is late; both are dropped. The stream's first frame is awaited the same way,
/// unless its index is 0, so that a stream whose first two frames swapped still starts at 0.
class MocapReorderBuffer {
 public:
  explicit MocapReorderBuffer(MocapBufferOptions options = {});

  /// A decoded frame arrived at `now` (seconds, any monotonic clock).
  void push(const HumanFrame& frame, double now);
  /// A message that could not be used arrived (truncated, foreign, NaN).
  void malformed() { ++stats_.malformed; }
  /// The sender said the stream is over after `framesSent` indices (0 .. framesSent-1):
  /// everything waiting is handed out and indices never received are counted missing.
  void end(long framesSent, double now);

  /// The next frame in order, if one is ready at `now`.
  std::optional<HumanFrame> pop(double now);
  /// When waiting frames will be handed out even if their gap stays open (nullopt: none wait).
  std::optional<double> releaseTime() const;
  /// Whether the stream ended and every frame was handed out.
  bool finished() const { return ended_ && ready_.empty() && pending_.empty(); }
  bool ended() const { return ended_; }
  /// Frames ready for the consumer.
  std::size_t readyCount() const { return ready_.size(); }
  /// Frames dropped because the consumer fell `capacity` frames behind (also in missing).
  long overflowed() const { return overflowed_; }
  const MocapStreamStats& stats() const { return stats_; }

 private:
  struct Pending {
    HumanFrame frame;
    double arrival;
  };
  void release(double now, bool flush);
  bool seen(long index) const;
  bool plausible(const HumanFrame& frame) const;
  void markSeen(long index);

  MocapBufferOptions options_;
  std::map<long, Pending> pending_;
  std::deque<HumanFrame> ready_;
  std::vector<long> seenRing_;
  long next_ = -1;  // next index to hand out; -1 before the first
  long highest_ = -1;
  double highestTime_ = 0;  // source time of the frame with index highest_
  bool anySeen_ = false;
  bool ended_ = false;
  long overflowed_ = 0;
  MocapStreamStats stats_;
};

}  // namespace mrqp
