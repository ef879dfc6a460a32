#include "mrqp/mocap/mocap_source.hpp"

#include <fmt/format.h>

#include <cmath>

#include "mrqp/error.hpp"

namespace mrqp {

HumanMotion readAll(MocapSource& source) {
  std::vector<HumanFrame> frames;
  while (auto f = source.next()) frames.push_back(*f);
  return HumanMotion(source.info().name, source.info().frameRate, std::move(frames));
}

MotionPlayback::MotionPlayback(HumanMotion motion, std::string origin, const PlaybackWindow& window)
    : motion_(std::move(motion)) {
  if (!(window.speed > 0) || !std::isfinite(window.speed))
    throw Error(fmt::format("{}: playback speed must be > 0, got {}", origin, window.speed));
  if (!(window.start >= 0))
    throw Error(fmt::format("{}: start must be >= 0 s, got {}", origin, window.start));
  end_ = window.end.value_or(motion_.duration());
  if (motion_.frames().empty()) throw Error(fmt::format("{}: the recording has no frames", origin));
  if (window.start > motion_.duration())
    throw Error(fmt::format("{}: start {} s is past the end of the recording ({} s)", origin,
                            window.start, motion_.duration()));
  if (!(end_ >= window.start))
    throw Error(fmt::format("{}: end {} s is before start {} s", origin, end_, window.start));
  info_.name = motion_.name();
  info_.frameRate = motion_.frameRate() * window.speed;
  info_.origin = std::move(origin);
  info_.sourceStart = window.start;
  info_.speed = window.speed;
  const double t0 = motion_.frames().front().time;
  // Skips frames before the window; a tolerance keeps a frame that sits exactly on `start`.
  while (cursor_ < motion_.frames().size() &&
         motion_.frames()[cursor_].time - t0 < window.start - 1e-9)
    ++cursor_;
}

std::optional<HumanFrame> MotionPlayback::next(double /*timeoutSeconds*/) {
  const auto& frames = motion_.frames();
  if (cursor_ >= frames.size()) return std::nullopt;
  const double t = frames[cursor_].time - frames.front().time;
  if (t > end_ + 1e-9) return std::nullopt;
  HumanFrame f = frames[cursor_++];
  f.time = streamTime(info_, t);
  checkFrameFinite(f, info_.origin);
  return f;
}

}  // namespace mrqp
