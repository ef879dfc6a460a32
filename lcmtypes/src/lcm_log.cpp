#include "mrqp/lcm/lcm_log.hpp"

#include <fmt/format.h>

#include <lcm/lcm_coretypes.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/estimate_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/mocap_frame_t.hpp>
#include <mrqp_lcm/robot_command_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <mrqp_lcm/transition_t.hpp>

#include "big_endian.hpp"
#include "mrqp/error.hpp"

namespace mrqp {

namespace {

constexpr std::uint32_t kSyncWord = 0xEDA1DA01;
// LCM refuses channel names longer than 63 characters when publishing; logs written by other
// tools stay far below this.
constexpr std::int32_t kMaxChannelBytes = 1024;
// Consecutive events more than a year apart are a damaged timestamp, not a recording.
constexpr std::int64_t kMaxTimestampJumpUs = 366LL * 24 * 3600 * 1000000;

using detail::readBigEndian;
constexpr auto kHeader = static_cast<std::int64_t>(kLcmEventHeaderBytes);

}  // namespace

std::string LcmLogDamage::message(const std::filesystem::path& file) const {
  return fmt::format("{}: damaged at byte {} after {} good events: {}", file.string(), offset,
                     eventsRead, what);
}

LcmLogReader::LcmLogReader(const std::filesystem::path& file) : in_(file, std::ios::binary) {
  if (!in_)
    throw DataError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
  std::error_code ec;
  fileSize_ = static_cast<std::int64_t>(std::filesystem::file_size(file, ec));
  if (ec) throw DataError(fmt::format("{}: cannot read: {}", file.string(), ec.message()));
  // Every event starts with LCM's sync word 0xEDA1DA01; an empty log is still a log.
  std::uint8_t magic[4] = {};
  in_.read(reinterpret_cast<char*>(magic), 4);
  if (in_.gcount() == 4 && readBigEndian(magic, 4) != static_cast<std::int32_t>(kSyncWord))
    throw DataError(
        fmt::format("{}: not an LCM log (no event sync word at the start)", file.string()));
  if (fileSize_ > 0 && fileSize_ < kHeader)
    throw DataError(
        fmt::format("{}: too short to be an LCM log ({} bytes; an event takes at least {})",
                    file.string(), fileSize_, kHeader));
  in_.clear();
  in_.seekg(0);
}

bool LcmLogReader::stop(std::string what) {
  damage_ = LcmLogDamage{offset_, events_, std::move(what)};
  return false;
}

bool LcmLogReader::next(LcmLogEvent& event) {
  if (damage_ || offset_ >= fileSize_) return false;
  // sync word, event number, timestamp, channel length, data length
  std::uint8_t header[kLcmEventHeaderBytes];
  const std::int64_t left = fileSize_ - offset_;
  if (left < kHeader)
    return stop(
        fmt::format("an event header takes {} bytes, {} remain (truncated log)", kHeader, left));
  in_.read(reinterpret_cast<char*>(header), kHeader);
  if (in_.gcount() != kHeader) return stop("the file could not be read here");
  if (readBigEndian(header, 4) != static_cast<std::int32_t>(kSyncWord))
    return stop("no event sync word (0xEDA1DA01)");
  const std::int64_t eventNumber = readBigEndian(header + 4, 8);
  const std::int64_t timestamp = readBigEndian(header + 12, 8);
  const std::int64_t channelBytes = readBigEndian(header + 20, 4);
  const std::int64_t dataBytes = readBigEndian(header + 24, 4);
  if (eventNumber < 0) return stop(fmt::format("negative event number {}", eventNumber));
  if (timestamp < 0) return stop(fmt::format("negative timestamp {} us", timestamp));
  if (events_ > 0 && (timestamp - lastTimestamp_ > kMaxTimestampJumpUs ||
                      lastTimestamp_ - timestamp > kMaxTimestampJumpUs))
    return stop(fmt::format("timestamp {} us is more than a year from the previous event's {} us",
                            timestamp, lastTimestamp_));
  if (channelBytes < 1 || channelBytes > kMaxChannelBytes)
    return stop(
        fmt::format("channel name length {} (expected 1 to {})", channelBytes, kMaxChannelBytes));
  if (dataBytes < 0) return stop(fmt::format("negative data length {}", dataBytes));
  if (channelBytes + dataBytes > left - kHeader)
    return stop(fmt::format("the event declares {} + {} bytes, {} remain (truncated log)",
                            channelBytes, dataBytes, left - kHeader));
  event.channel.resize(static_cast<std::size_t>(channelBytes));
  in_.read(event.channel.data(), channelBytes);
  for (const char c : event.channel)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e)
      return stop("the channel name has non-printable bytes");
  data_.resize(static_cast<std::size_t>(dataBytes));
  in_.read(reinterpret_cast<char*>(data_.data()), dataBytes);
  if (!in_) return stop("the file could not be read here");
  event.timestamp = timestamp;
  event.data = data_.data();
  event.size = static_cast<int>(dataBytes);
  event.offset = offset_;
  offset_ += kHeader + channelBytes + dataBytes;
  lastTimestamp_ = timestamp;
  ++events_;
  return true;
}

namespace {

template <class Message>
bool check(const void* data, int size, std::int64_t hash, LcmMessageCheck& out) {
  if (hash != Message::getHash()) return false;
  out.type = Message::getTypeName();
  if (auto problem = checkLcmWire(out.type, data, size)) {
    out.result = LcmMessageCheck::Result::Truncated;
    out.problem = std::move(*problem);
    return true;
  }
  Message msg;
  bool decoded = false;
  try {
    decoded = msg.decode(data, 0, size) >= 0;
  } catch (const std::exception&) {
    decoded = false;
  }
  if (!decoded)
    out.result = LcmMessageCheck::Result::Truncated;
  else if (msg.schema_version != Message::SCHEMA_VERSION)
    out.result = LcmMessageCheck::Result::BadSchema;
  else
    out.result = LcmMessageCheck::Result::Ok;
  return true;
}

}  // namespace

LcmMessageCheck checkLcmMessage(const void* data, int size) {
  LcmMessageCheck out;
  std::int64_t hash = 0;
  if (size < 8 || __int64_t_decode_array(data, 0, size, &hash, 1) != 8) return out;
  using namespace mrqp_lcm;
  (check<run_info_t>(data, size, hash, out) || check<entity_state_t>(data, size, hash, out) ||
   check<robot_command_t>(data, size, hash, out) ||
   check<contact_wrenches_t>(data, size, hash, out) || check<com_t>(data, size, hash, out) ||
   check<task_errors_t>(data, size, hash, out) || check<fsm_state_t>(data, size, hash, out) ||
   check<solver_stats_t>(data, size, hash, out) || check<contact_event_t>(data, size, hash, out) ||
   check<transition_t>(data, size, hash, out) || check<mocap_frame_t>(data, size, hash, out) ||
   check<estimate_t>(data, size, hash, out));
  return out;
}

}  // namespace mrqp
