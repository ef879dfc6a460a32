#pragma once
/// @file
/// Takes the system calls of sending telemetry off the control thread: messages are copied
/// into a buffer and written by a background thread.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "mrqp/lcm/lcm_common.hpp"

namespace mrqp {

/// An LcmWriter that queues messages for a background thread, which hands them to `output`
/// in order. write() copies into buffers that keep their capacity, so once a run's message
/// sizes are known the control thread neither allocates nor makes system calls. When the
/// output falls `maxPendingBytes` behind, new messages are dropped and counted.
class AsyncLcmWriter final : public LcmWriter {
 public:
  /// Writes one message (channel, data, size, utime); called on the background thread.
  using Output = std::function<void(const std::string&, const std::uint8_t*, int, std::int64_t)>;

  explicit AsyncLcmWriter(Output output, std::size_t maxPendingBytes = 32u << 20);
  /// Writes what is queued, then stops the thread.
  ~AsyncLcmWriter() override;
  AsyncLcmWriter(const AsyncLcmWriter&) = delete;
  AsyncLcmWriter& operator=(const AsyncLcmWriter&) = delete;

  void write(const std::string& channel, const std::uint8_t* data, int size,
             std::int64_t utime) override;
  /// Returns once every message queued so far was handed to the output.
  void flush();
  /// Messages dropped because the output was too slow.
  long dropped() const;

 private:
  struct Record {
    std::size_t channel, channelSize, data, dataSize;
    std::int64_t utime;
  };
  struct Batch {
    std::vector<std::uint8_t> bytes;
    std::vector<Record> records;
  };
  void loop();

  Output output_;
  std::size_t maxPending_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, written_;
  Batch pending_, sending_;
  std::string channel_;  // reused on the background thread
  long queued_ = 0, done_ = 0, dropped_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace mrqp
