#include "mrqp/lcm/mocap_messages.hpp"

#include "mrqp/lcm/lcm_log.hpp"

#include <cmath>
#include <cstring>

#include <Eigen/Geometry>

#include "mrqp/lcm/lcm_common.hpp"

namespace mrqp {

void toMocapMessage(const HumanFrame& frame, const std::string& stream, double frameRate,
                    std::int64_t utime, mrqp_lcm::mocap_frame_t& msg) {
  msg.schema_version = kLcmSchemaVersion;
  msg.utime = utime;
  msg.stream = stream;
  msg.frame_rate = frameRate;
  msg.frame_index = frame.index;
  msg.source_time = frame.time;
  msg.stream_end = false;
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    const SE3& pose = frame.poses[s];
    const Eigen::Quaterniond q(pose.rotation());
    for (int k = 0; k < 3; ++k) msg.position[s][k] = pose.translation()[k];
    msg.orientation[s][0] = q.w();
    msg.orientation[s][1] = q.x();
    msg.orientation[s][2] = q.y();
    msg.orientation[s][3] = q.z();
    msg.valid[s] = frame.valid.test(s) ? 1 : 0;
  }
}

void toMocapEndMessage(const std::string& stream, long framesSent, std::int64_t utime,
                       mrqp_lcm::mocap_frame_t& msg) {
  msg.schema_version = kLcmSchemaVersion;
  msg.utime = utime;
  msg.stream = stream;
  msg.frame_index = framesSent;
  msg.source_time = 0;
  msg.stream_end = true;
  std::memset(msg.position, 0, sizeof msg.position);
  std::memset(msg.orientation, 0, sizeof msg.orientation);
  std::memset(msg.valid, 0, sizeof msg.valid);
}

const char* toString(MocapDecode result) {
  switch (result) {
    case MocapDecode::Frame:
      return "frame";
    case MocapDecode::End:
      return "end";
    case MocapDecode::Truncated:
      return "truncated";
    case MocapDecode::Foreign:
      return "foreign";
    case MocapDecode::BadSchema:
      return "schema mismatch";
    case MocapDecode::NotFinite:
      return "not finite";
  }
  return "?";
}

MocapDecode decodeMocap(const void* data, int size, mrqp_lcm::mocap_frame_t& msg,
                        HumanFrame& frame) {
  // The fingerprint tells a foreign type from a truncated message of ours.
  if (size < 8) return MocapDecode::Foreign;
  std::int64_t hash = 0;
  if (__int64_t_decode_array(data, 0, size, &hash, 1) != 8) return MocapDecode::Foreign;
  if (hash != mrqp_lcm::mocap_frame_t::getHash()) return MocapDecode::Foreign;
  if (checkLcmWire(mrqp_lcm::mocap_frame_t::getTypeName(), data, size))
    return MocapDecode::Truncated;
  try {
    if (msg.decode(data, 0, size) < 0) return MocapDecode::Truncated;
  } catch (const std::exception&) {
    return MocapDecode::Truncated;  // a corrupt length made the decoder allocate absurdly
  }
  if (msg.schema_version != kLcmSchemaVersion) return MocapDecode::BadSchema;
  frame.index = static_cast<long>(msg.frame_index);
  if (msg.stream_end) return MocapDecode::End;
  if (!std::isfinite(msg.source_time)) return MocapDecode::NotFinite;
  frame.time = msg.source_time;
  frame.valid.reset();
  for (std::size_t s = 0; s < kNumSegments; ++s) {
    if (!msg.valid[s]) {
      frame.poses[s] = SE3();
      continue;
    }
    const double* o = msg.orientation[s];
    const double* p = msg.position[s];
    Eigen::Quaterniond q(o[0], o[1], o[2], o[3]);
    const double norm = q.norm();
    if (!std::isfinite(norm) || norm < 1e-6 || !std::isfinite(p[0] + p[1] + p[2]))
      return MocapDecode::NotFinite;
    q.coeffs() /= norm;
    frame.poses[s] = SE3(q.toRotationMatrix(), Eigen::Vector3d(p[0], p[1], p[2]));
    frame.valid.set(s);
  }
  return MocapDecode::Frame;
}

}  // namespace mrqp
