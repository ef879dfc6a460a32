#pragma once
/// @file
/// The `start`, `end` and `speed` keys shared by the file sources.

#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>

#include "mrqp/config/config.hpp"
#include "mrqp/config/schema.hpp"
#include "mrqp/mocap/mocap_source.hpp"

namespace mrqp::mocap_plugin {

/// Declares start, end and speed (members of C) in a file source's binding.
template <class C>
Binding<C>& playbackFields(Binding<C>& b) {
  return b
      .field("start", &C::start,
             {.doc = "source time of the first frame played", .unit = "s", .min = 0.0})
      .field("end", &C::end,
             {.doc = "source time of the last frame played", .unit = "s", .defaultText = "the end"})
      .field("speed", &C::speed,
             {.doc = "playback speed factor (0.5 plays at half speed)",
              .min = 0.0,
              .exclusiveMin = true});
}

/// Plays `motion` within `window`, failing at the offending key of `c`.
inline std::unique_ptr<MocapSource> playback(HumanMotion motion, const std::string& origin,
                                             const ConfigNode& c, const PlaybackWindow& w) {
  const double duration = motion.duration();
  if (motion.frames().empty()) c["file"].fail(fmt::format("{} holds no frames", origin));
  if (w.start > duration)
    c["start"].fail(fmt::format("{} s is past the end of the recording ({} s)", w.start, duration));
  if (w.end && *w.end < w.start)
    c["end"].fail(fmt::format("{} s is before start ({} s)", *w.end, w.start));
  return std::make_unique<MotionPlayback>(std::move(motion), origin, w);
}

}  // namespace mrqp::mocap_plugin
