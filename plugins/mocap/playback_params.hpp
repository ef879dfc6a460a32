#pragma once
/// @file
/// The `start`, `end` and `speed` parameters shared by the file sources.

#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "mrqp/config/config.hpp"
#include "mrqp/mocap/mocap_source.hpp"
#include "mrqp/plugin/plugin.hpp"

namespace mrqp::mocap_plugin {

/// ParamInfo of start, end and speed.
inline std::vector<ParamInfo> playbackParams() {
  return {
      ParamInfo{"start", "number", "0", "source time of the first frame played (s)"},
      ParamInfo{"end", "number", "", "source time of the last frame played (s); default: the end"},
      ParamInfo{"speed", "number", "1", "playback speed factor (0.5 plays at half speed)"},
  };
}

/// Plays `motion` with the window of `c`, failing at the offending key.
inline std::unique_ptr<MocapSource> playback(HumanMotion motion, const std::string& origin,
                                             const ConfigNode& c) {
  PlaybackWindow w;
  w.start = c.getNonNegative("start", 0.0);
  w.end = c.find<double>("end");
  w.speed = c.getPositive("speed", 1.0);
  const double duration = motion.duration();
  if (motion.frames().empty()) c["file"].fail(fmt::format("{} holds no frames", origin));
  if (w.start > duration)
    c["start"].fail(fmt::format("{} s is past the end of the recording ({} s)", w.start, duration));
  if (w.end && *w.end < w.start)
    c["end"].fail(fmt::format("{} s is before start ({} s)", *w.end, w.start));
  return std::make_unique<MotionPlayback>(std::move(motion), origin, w);
}

}  // namespace mrqp::mocap_plugin
