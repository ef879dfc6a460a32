#include "mrqp/lcm/async_writer.hpp"

#include <chrono>
#include <cstring>

namespace mrqp {
namespace {
// How long queued messages may wait for the thread: the control thread never notifies it
// (a wake-up costs a system call per tick), so this is the telemetry's added latency.
constexpr auto kPeriod = std::chrono::milliseconds(2);
}  // namespace

AsyncLcmWriter::AsyncLcmWriter(Output output, std::size_t maxPendingBytes)
    : output_(std::move(output)), maxPending_(maxPendingBytes) {
  pending_.bytes.reserve(1 << 16);
  pending_.records.reserve(256);
  thread_ = std::thread([this] { loop(); });
}

AsyncLcmWriter::~AsyncLcmWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void AsyncLcmWriter::write(const std::string& channel, const std::uint8_t* data, int size,
                           std::int64_t utime) {
  std::lock_guard lock(mutex_);
  const std::size_t n = static_cast<std::size_t>(size);
  if (pending_.bytes.size() + channel.size() + n > maxPending_) {
    ++dropped_;
    return;
  }
  Record r{pending_.bytes.size(), channel.size(), pending_.bytes.size() + channel.size(), n, utime};
  pending_.bytes.insert(pending_.bytes.end(), channel.begin(), channel.end());
  pending_.bytes.insert(pending_.bytes.end(), data, data + n);
  pending_.records.push_back(r);
  ++queued_;
}

void AsyncLcmWriter::flush() {
  std::unique_lock lock(mutex_);
  const long target = queued_;
  wake_.notify_one();
  written_.wait(lock, [&] { return done_ >= target; });
}

long AsyncLcmWriter::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void AsyncLcmWriter::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, kPeriod,
                   [&] { return stop_ || (!pending_.records.empty() && done_ < queued_); });
    if (pending_.records.empty()) {
      if (stop_) return;
      continue;
    }
    // Swapping keeps both buffers' capacity: no allocation on either side once warm.
    std::swap(pending_, sending_);
    lock.unlock();
    for (const Record& r : sending_.records) {
      channel_.assign(reinterpret_cast<const char*>(sending_.bytes.data() + r.channel),
                      r.channelSize);
      output_(channel_, sending_.bytes.data() + r.data, static_cast<int>(r.dataSize), r.utime);
    }
    const long n = static_cast<long>(sending_.records.size());
    sending_.records.clear();
    sending_.bytes.clear();
    lock.lock();
    done_ += n;
    written_.notify_all();
  }
}

}  // namespace mrqp
