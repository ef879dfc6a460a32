#pragma once
/// @file
/// Reading .lcmlog files and telling which mrqp_lcm type a message is.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mrqp {

/// Bytes of the smallest LCM log event (sync word, event number, timestamp, the two lengths).
inline constexpr std::uintmax_t kLcmEventHeaderBytes = 28;

/// One event of a log (data valid until the next call to LcmLogReader::next).
struct LcmLogEvent {
  std::int64_t timestamp = 0;  ///< Microseconds.
  std::string channel;
  const std::uint8_t* data = nullptr;
  int size = 0;
  std::int64_t offset = 0;  ///< Byte offset of the event in the log file.
};

/// Where and why a log stops being readable: its events are read up to there.
struct LcmLogDamage {
  std::int64_t offset = 0;  ///< Byte offset of the first bad event.
  long eventsRead = 0;      ///< Good events before it.
  std::string what;         ///< What is wrong with it.
  /// "FILE: damaged at byte N after K good events: WHAT".
  std::string message(const std::filesystem::path& file) const;
};

/// Reads an LCM log event by event, checking each event's header (sync word, lengths against
/// the bytes that remain, channel name, timestamp) before reading it: nothing is allocated
/// from a length that the file cannot hold. Reading stops at the first bad event.
class LcmLogReader {
 public:
  /// Opens `file`; throws DataError naming it when it cannot be read or is not an LCM log.
  explicit LcmLogReader(const std::filesystem::path& file);
  /// The next event; false at the end of the file or at damage (then damage() says where).
  bool next(LcmLogEvent& event);
  /// Set when reading stopped before the end of the file.
  const std::optional<LcmLogDamage>& damage() const { return damage_; }

 private:
  bool stop(std::string what);

  std::ifstream in_;
  std::int64_t fileSize_ = 0, offset_ = 0, lastTimestamp_ = 0;
  long events_ = 0;
  std::vector<std::uint8_t> data_;
  std::optional<LcmLogDamage> damage_;
};

/// What a message is, from its fingerprint and a decode with the matching type.
struct LcmMessageCheck {
  enum class Result { Ok, Truncated, Foreign, BadSchema } result = Result::Foreign;
  const char* type = nullptr;  ///< mrqp_lcm type name, when the fingerprint is one of ours.
  std::string problem;         ///< Why it is Truncated (from checkLcmWire).
};
/// Checks one encoded message against every published mrqp_lcm type. Never throws.
LcmMessageCheck checkLcmMessage(const void* data, int size);

/// Follows an encoded message of the mrqp_lcm type `type` (e.g. "entity_state_t") through
/// its definition, checking every string and array length against the bytes that remain,
/// without allocating for them. Nothing when it is complete; otherwise the byte offset and
/// the reason. Decoding what it refuses could allocate gigabytes or read past the buffer.
std::optional<std::string> checkLcmWire(std::string_view type, const void* data, int size);

/// Decodes `data` as Message: false when the fingerprint, a length or the schema is wrong.
template <class Message>
bool decodeLcm(const void* data, int size, Message& msg) {
  if (checkLcmWire(Message::getTypeName(), data, size)) return false;
  try {
    if (msg.decode(data, 0, size) < 0) return false;
  } catch (const std::exception&) {
    return false;  // a corrupt array length makes the generated code allocate absurdly
  }
  return msg.schema_version == Message::SCHEMA_VERSION;
}

}  // namespace mrqp
