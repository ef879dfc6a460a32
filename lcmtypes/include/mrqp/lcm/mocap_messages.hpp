#pragma once
/// @file
/// Human motion frames to and from mocap_frame_t, with the checks a receiver needs.

#include <cstdint>
#include <optional>
#include <string>

#include <mrqp_lcm/mocap_frame_t.hpp>

#include "mrqp/mocap/human_motion.hpp"

namespace mrqp {

/// Fills `msg` with `frame` (the 23 segments in MVNX order, quaternions w x y z).
void toMocapMessage(const HumanFrame& frame, const std::string& stream, double frameRate,
                    std::int64_t utime, mrqp_lcm::mocap_frame_t& msg);
/// The end-of-stream message: `framesSent` is the index after the last frame, so that a
/// receiver counts frames lost at the end as missing.
void toMocapEndMessage(const std::string& stream, long framesSent, std::int64_t utime,
                       mrqp_lcm::mocap_frame_t& msg);

/// What decoding raw bytes of the mocap channel gave.
enum class MocapDecode {
  Frame,      ///< A valid frame (in `frame`).
  End,        ///< An end-of-stream message.
  Truncated,  ///< The right fingerprint but too few bytes (or corrupt sizes).
  Foreign,    ///< Another type's fingerprint (or too short to hold one).
  BadSchema,  ///< schema_version differs from kLcmSchemaVersion.
  NotFinite,  ///< NaN or infinity in a provided segment or the time, or a zero quaternion.
};
/// "frame", "end", "truncated", ...
const char* toString(MocapDecode result);

/// Decodes one message of the mocap channel. On Frame, `frame` holds it; `msg` is scratch.
/// On End, frame.index holds the index after the last frame. Never throws.
MocapDecode decodeMocap(const void* data, int size, mrqp_lcm::mocap_frame_t& msg,
                        HumanFrame& frame);

}  // namespace mrqp
