#include "mrqp/lcm/mocap_reorder.hpp"

#include <algorithm>
#include <cmath>

namespace mrqp {
namespace {
// Duplicates are recognized among this many recent indices.
constexpr std::size_t kSeenRing = 8192;
// A first frame can be compared with nothing: an index beyond a year at 1 kHz is corrupt.
constexpr long kMaxFirstIndex = 365L * 24 * 3600 * 1000;
}  // namespace

MocapReorderBuffer::MocapReorderBuffer(MocapBufferOptions options)
    : options_(options), seenRing_(kSeenRing, -1) {
  options_.window = std::max(options_.window, 0);
}

bool MocapReorderBuffer::seen(long index) const {
  const auto slot = static_cast<std::size_t>(index % static_cast<long>(kSeenRing) +
                                             static_cast<long>(kSeenRing)) %
                    kSeenRing;
  return seenRing_[slot] == index;
}

void MocapReorderBuffer::markSeen(long index) {
  const auto slot = static_cast<std::size_t>(index % static_cast<long>(kSeenRing) +
                                             static_cast<long>(kSeenRing)) %
                    kSeenRing;
  seenRing_[slot] = index;
}

bool MocapReorderBuffer::plausible(const HumanFrame& frame) const {
  if (frame.index < 0) return false;
  if (!anySeen_) return frame.index <= kMaxFirstIndex;
  const long jump = frame.index > highest_ ? frame.index - highest_ : highest_ - frame.index;
  return jump <= options_.maxIndexJump &&
         std::abs(frame.time - highestTime_) <= options_.maxTimeJump;
}

void MocapReorderBuffer::push(const HumanFrame& frame, double now) {
  ++stats_.received;
  if (!plausible(frame)) {
    ++stats_.implausible;
    return;
  }
  const long index = frame.index;
  if (seen(index)) {
    ++stats_.duplicates;
    return;
  }
  markSeen(index);
  if (next_ >= 0 && index < next_) {
    ++stats_.late;  // its gap was already given up and counted missing
    return;
  }
  if (anySeen_ && index < highest_) ++stats_.reordered;
  if (!anySeen_ || index > highest_) {
    highest_ = index;
    highestTime_ = frame.time;
  }
  anySeen_ = true;
  pending_.emplace(index, Pending{frame, now});
  release(now, false);
}

void MocapReorderBuffer::end(long framesSent, double now) {
  if (ended_) return;
  // A count the frames received cannot back is corrupt: end after the newest frame instead.
  const long newest = anySeen_ ? highest_ : -1;
  if (framesSent < 0 || framesSent - 1 - newest > options_.maxIndexJump ||
      (framesSent <= newest && anySeen_)) {
    ++stats_.implausible;
    framesSent = newest + 1;
  }
  ended_ = true;
  release(now, true);
  const long first = next_ >= 0 ? next_ : 0;
  if (framesSent > first) stats_.missing += framesSent - first;
  next_ = std::max(next_, framesSent);
}

void MocapReorderBuffer::release(double now, bool flush) {
  while (!pending_.empty()) {
    auto head = pending_.begin();
    const bool inOrder = next_ >= 0 ? head->first == next_ : head->first == 0;
    const bool giveUp = flush || pending_.size() > static_cast<std::size_t>(options_.window) ||
                        now - head->second.arrival >= options_.gapTimeout;
    if (!inOrder && !giveUp) break;
    if (next_ >= 0 && head->first > next_) stats_.missing += head->first - next_;
    next_ = head->first + 1;
    if (ready_.size() >= options_.capacity) {
      ++overflowed_;
      ++stats_.missing;
    } else {
      ready_.push_back(std::move(head->second.frame));
    }
    pending_.erase(head);
  }
}

std::optional<HumanFrame> MocapReorderBuffer::pop(double now) {
  release(now, false);
  if (ready_.empty()) return std::nullopt;
  HumanFrame f = std::move(ready_.front());
  ready_.pop_front();
  ++stats_.delivered;
  return f;
}

std::optional<double> MocapReorderBuffer::releaseTime() const {
  if (pending_.empty()) return std::nullopt;
  return pending_.begin()->second.arrival + options_.gapTimeout;
}

}  // namespace mrqp
