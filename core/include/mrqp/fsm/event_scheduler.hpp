#pragma once
/// @file
/// The demonstration's clock and its contact events: which event is due, how far the
/// demonstration has played (it pauses while a transition runs: "buffering"), when it is
/// over, and, for a live source, the frames that keep arriving.

#include <memory>
#include <string>

#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/human_motion.hpp"
#include "mrqp/mocap/mocap_source.hpp"

namespace mrqp {

/// Plays the demonstration and hands out its events in order.
class EventScheduler {
 public:
  EventScheduler(HumanMotion motion, ContactEventFile events, double speed, double settleTime,
                 double liveTimeout);

  /// The next event when it is due at demonstration time `demoTime`, else null.
  const ContactEvent* due(double demoTime) const;
  /// Index of the next event in the file.
  int nextId() const { return static_cast<int>(next_); }
  /// The event handed out by due() is over.
  void advance() { ++next_; }
  /// Moves the demonstration on by one control tick `dt` (nothing is due); returns the new
  /// demonstration time. Sets finished() once the last frame and event are past and
  /// `settleTime` has elapsed.
  double play(double demoTime, double dt);
  bool finished() const { return finished_; }

  /// Takes the frames from a live source (LCM): appended as they arrive and buffered while a
  /// transition pauses the demonstration; the demonstration never runs past the last frame
  /// received. `startTime`: the source time of the first frame (already in the motion, at 0).
  void setLiveSource(std::unique_ptr<MocapSource> source, double startTime);
  /// Takes what a live source sent; returns a failure message when it has been silent too
  /// long, else "".
  std::string pollLive(double dt, double demoTime);
  bool isLive() const { return static_cast<bool>(live_); }
  MocapStreamStats liveStats() const;
  long liveWaitTicks() const { return liveWaits_; }

  const HumanMotion& motion() const { return motion_; }
  double speed() const { return speed_; }

 private:
  HumanMotion motion_;
  ContactEventFile events_;
  double speed_, settleTime_, liveTimeout_;
  std::size_t next_ = 0;
  bool finished_ = false;
  double afterEnd_ = 0;
  std::unique_ptr<MocapSource> live_;
  double liveT0_ = 0, liveSilent_ = 0;
  long liveWaits_ = 0;
};

}  // namespace mrqp
