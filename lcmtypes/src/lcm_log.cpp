#include "mrqp/lcm/lcm_log.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/mocap_frame_t.hpp>
#include <mrqp_lcm/robot_command_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <mrqp_lcm/transition_t.hpp>

#include "mrqp/error.hpp"

namespace mrqp {

LcmLogReader::LcmLogReader(const std::filesystem::path& file) {
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      throw DataError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
    // Every event starts with LCM's sync word 0xEDA1DA01; an empty log is still a log.
    unsigned char magic[4] = {};
    in.read(reinterpret_cast<char*>(magic), 4);
    if (in.gcount() == 4 &&
        !(magic[0] == 0xED && magic[1] == 0xA1 && magic[2] == 0xDA && magic[3] == 0x01))
      throw DataError(
          fmt::format("{}: not an LCM log (no event sync word at the start)", file.string()));
  }
  log_ = std::make_unique<lcm::LogFile>(file.string(), "r");
  if (!log_->good()) throw DataError(fmt::format("{}: cannot open as an LCM log", file.string()));
}

LcmLogReader::~LcmLogReader() = default;

bool LcmLogReader::next(LcmLogEvent& event) {
  const lcm::LogEvent* e = log_->readNextEvent();
  if (!e) return false;
  event.timestamp = e->timestamp;
  event.channel = e->channel;
  event.data = static_cast<const std::uint8_t*>(e->data);
  event.size = e->datalen;
  return true;
}

namespace {

template <class Message>
bool check(const void* data, int size, std::int64_t hash, LcmMessageCheck& out) {
  if (hash != Message::getHash()) return false;
  out.type = Message::getTypeName();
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
   check<transition_t>(data, size, hash, out) || check<mocap_frame_t>(data, size, hash, out));
  return out;
}

}  // namespace mrqp
