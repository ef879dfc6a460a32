#pragma once
/// @file
/// Reading .lcmlog files and telling which mrqp_lcm type a message is.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace lcm {
class LogFile;
}

namespace mrqp {

/// One event of a log (data valid until the next call to LcmLogReader::next).
struct LcmLogEvent {
  std::int64_t timestamp = 0;  ///< Microseconds.
  std::string channel;
  const std::uint8_t* data = nullptr;
  int size = 0;
};

/// Reads an LCM log event by event.
class LcmLogReader {
 public:
  /// Opens `file`; throws DataError naming it when it cannot be read or is not an LCM log.
  explicit LcmLogReader(const std::filesystem::path& file);
  ~LcmLogReader();
  /// The next event; false at the end (or at a corrupt tail, which LCM stops at).
  bool next(LcmLogEvent& event);

 private:
  std::unique_ptr<lcm::LogFile> log_;
};

/// What a message is, from its fingerprint and a decode with the matching type.
struct LcmMessageCheck {
  enum class Result { Ok, Truncated, Foreign, BadSchema } result = Result::Foreign;
  const char* type = nullptr;  ///< mrqp_lcm type name, when the fingerprint is one of ours.
};
/// Checks one encoded message against every published mrqp_lcm type. Never throws.
LcmMessageCheck checkLcmMessage(const void* data, int size);

/// Decodes `data` as Message: false when the fingerprint, the size or the schema is wrong.
template <class Message>
bool decodeLcm(const void* data, int size, Message& msg) {
  try {
    if (msg.decode(data, 0, size) < 0) return false;
  } catch (const std::exception&) {
    return false;  // a corrupt array length makes the generated code allocate absurdly
  }
  return msg.schema_version == Message::SCHEMA_VERSION;
}

}  // namespace mrqp
