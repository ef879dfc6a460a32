#include "mrqp/fsm/event_scheduler.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace mrqp {

EventScheduler::EventScheduler(HumanMotion motion, ContactEventFile events, double speed,
                               double settleTime, double liveTimeout)
    : motion_(std::move(motion)),
      events_(std::move(events)),
      speed_(speed),
      settleTime_(settleTime),
      liveTimeout_(liveTimeout) {}

const ContactEvent* EventScheduler::due(double demoTime) const {
  if (next_ >= events_.events.size()) return nullptr;
  const ContactEvent& e = events_.events[next_];
  return e.time / speed_ <= demoTime / speed_ + 1e-9 ? &e : nullptr;
}

double EventScheduler::play(double demoTime, double dt) {
  const double duration = motion_.duration();
  if (live_ && demoTime + dt * speed_ > duration && !live_->finished())
    ++liveWaits_;  // the stream is behind: hold the last frame received
  demoTime = std::min(demoTime + dt * speed_, duration);
  if (demoTime >= duration && next_ >= events_.events.size() && (!live_ || live_->finished())) {
    afterEnd_ += dt;
    if (afterEnd_ >= settleTime_) finished_ = true;
  }
  return demoTime;
}

void EventScheduler::setLiveSource(std::unique_ptr<MocapSource> source, double startTime) {
  live_ = std::move(source);
  liveT0_ = startTime;
  motion_.reserve(1 << 14);
}

std::string EventScheduler::pollLive(double dt, double demoTime) {
  bool any = false;
  while (auto f = live_->next(0.0)) {
    f->time -= liveT0_;  // the demonstration starts at 0, like a file's
    any = motion_.append(*f) || any;
  }
  liveSilent_ = any ? 0.0 : liveSilent_ + dt;
  if (!live_->finished() && liveSilent_ > liveTimeout_)
    return fmt::format("live mocap '{}': no frame for {:.1f} s (demo time {:.2f} s)",
                       live_->info().name, liveSilent_, demoTime);
  return {};
}

MocapStreamStats EventScheduler::liveStats() const {
  return live_ ? live_->stats() : MocapStreamStats{};
}

}  // namespace mrqp
