// `mrqp mocap-play FILE`: publishes a recorded demonstration (BVH, MVNX, or an .lcmlog of
// mocap frames) as mocap_frame_t messages, in real time or faster, for the `lcm` mocap
// source. Loss, duplicates and reordering can be injected to exercise receivers.

#ifdef MRQP_HAVE_LCM

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <random>
#include <thread>

#include "command.hpp"
#include "motion_file.hpp"
#include "mrqp/error.hpp"
#include "mrqp/lcm/lcm_common.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/mocap_messages.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/mvnx.hpp"

namespace mrqp::app {
namespace {

namespace fs = std::filesystem;

struct PlayOptions {
  std::string file;
  std::string mapping;
  std::string url;
  std::string channel = kDefaultMocapChannel;
  std::string logChannel;
  double speed = 1.0;
  bool noRealtime = false;
  double drop = 0, duplicate = 0, reorder = 0;
  unsigned seed = 1;
  double start = 0;
  double end = -1;
  bool quiet = false;
};

// Mocap frames recorded in an LCM log (e.g. by lcm-logger while a player ran), in index
// order without repeats.
HumanMotion readMocapLog(const PlayOptions& o) {
  LcmLogReader reader(o.file);
  LcmLogEvent e;
  mrqp_lcm::mocap_frame_t msg;
  HumanFrame frame;
  std::map<long, HumanFrame> frames;
  std::string name = fs::path(o.file).stem().string();
  double rate = 0;
  long bad = 0;
  std::map<std::string, long> channels;
  while (reader.next(e)) {
    if (!o.logChannel.empty() && e.channel != o.logChannel) continue;
    const MocapDecode r = decodeMocap(e.data, e.size, msg, frame);
    if (r == MocapDecode::Foreign) continue;  // other channels of the log
    if (r != MocapDecode::Frame) {
      if (r != MocapDecode::End) ++bad;
      continue;
    }
    ++channels[e.channel];
    if (!msg.stream.empty()) name = msg.stream;
    if (msg.frame_rate > 0) rate = msg.frame_rate;
    frames.emplace(frame.index, frame);
  }
  if (reader.damage())
    std::cerr << "mocap-play: warning: " << reader.damage()->message(o.file)
              << "; playing the frames before it\n";
  if (channels.size() > 1)
    throw ConfigError(
        fmt::format("{} holds mocap frames on {} channels: choose one with --log-channel", o.file,
                    channels.size()));
  if (frames.empty())
    throw DataError(fmt::format("{}: no mocap_frame_t message{}", o.file,
                                o.logChannel.empty() ? "" : " on channel " + o.logChannel));
  if (bad > 0)
    std::cerr << fmt::format("mocap-play: {}: skipped {} malformed mocap messages\n", o.file, bad);
  std::vector<HumanFrame> v;
  v.reserve(frames.size());
  for (auto& [index, f] : frames) v.push_back(std::move(f));
  return HumanMotion(name, rate, std::move(v));
}

HumanMotion load(const PlayOptions& o) {
  const fs::path file(o.file);
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".lcmlog" || ext == ".lcm" || ext == ".log") {
    if (!o.mapping.empty()) throw ConfigError("--mapping applies to BVH files only");
    return readMocapLog(o);
  }
  if (auto motion = readMotionFile(file, o.mapping)) return std::move(*motion);
  throw ConfigError(fmt::format("{}: expected a .bvh, .mvnx or .lcmlog file", o.file));
}

class Publisher {
 public:
  Publisher(lcm::LCM& lcm, std::string channel) : lcm_(lcm), channel_(std::move(channel)) {}
  void send(const mrqp_lcm::mocap_frame_t& msg) {
    const int size = msg.getEncodedSize();
    buffer_.resize(static_cast<std::size_t>(size));
    msg.encode(buffer_.data(), 0, size);
    if (lcm_.publish(channel_, buffer_.data(), static_cast<unsigned>(size)) != 0) ++failures;
    ++messages;
  }
  long messages = 0, failures = 0;

 private:
  lcm::LCM& lcm_;
  std::string channel_;
  std::vector<std::uint8_t> buffer_;
};

int run(const PlayOptions& o) {
  for (auto [name, p] :
       {std::pair{"--drop", o.drop}, {"--duplicate", o.duplicate}, {"--reorder", o.reorder}})
    if (!(p >= 0 && p <= 1))
      throw ConfigError(fmt::format("{}: expected a probability in [0, 1], got {}", name, p));
  const HumanMotion motion = load(o);
  const auto& all = motion.frames();
  if (all.empty()) throw DataError(fmt::format("{}: no frames", o.file));
  const double t0 = all.front().time;
  std::vector<const HumanFrame*> frames;
  for (const HumanFrame& f : all) {
    const double t = f.time - t0;
    if (t + 1e-9 < o.start || (o.end >= 0 && t > o.end + 1e-9)) continue;
    frames.push_back(&f);
  }
  if (frames.empty())
    throw ConfigError(fmt::format("--start/--end: no frame of {} ({:.3f} s long) lies in [{}, {}]",
                                  o.file, motion.duration(), o.start, o.end));
  double rate = motion.frameRate();
  if (rate <= 0 && frames.size() > 1)
    rate = (frames.size() - 1) / std::max(1e-9, frames.back()->time - frames.front()->time);

  auto lcm = openLcm(o.url, "mocap-play");
  Publisher pub(*lcm, o.channel);
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  long dropped = 0, duplicated = 0, reordered = 0;
  const bool tty = isatty(STDERR_FILENO);
  const auto wallStart = std::chrono::steady_clock::now();
  auto lastProgress = wallStart;
  const double firstTime = frames.front()->time;
  mrqp_lcm::mocap_frame_t msg, held;
  bool holding = false;
  HumanFrame renumbered;

  auto sendFrame = [&](const mrqp_lcm::mocap_frame_t& m) {
    pub.send(m);
    if (o.duplicate > 0 && u(rng) < o.duplicate) {
      pub.send(m);
      ++duplicated;
    }
  };
  const long n = static_cast<long>(frames.size());
  for (long i = 0; i < n; ++i) {
    const HumanFrame& f = *frames[static_cast<std::size_t>(i)];
    if (!o.noRealtime) {
      const double due = (f.time - firstTime) / o.speed;
      std::this_thread::sleep_until(wallStart +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(due)));
    }
    // Indices are the stream's own, from 0: a receiver tells gaps by them.
    renumbered = f;
    renumbered.index = i;
    toMocapMessage(renumbered, motion.name(), rate, wallMicros(), msg);
    // The first frame always goes out, so that receivers learn where the stream starts.
    if (i > 0 && o.drop > 0 && u(rng) < o.drop) {
      ++dropped;
    } else if (holding) {
      sendFrame(msg);
      sendFrame(held);
      holding = false;
      ++reordered;
    } else if (i + 1 < n && o.reorder > 0 && u(rng) < o.reorder) {
      held = msg;
      holding = true;
    } else {
      sendFrame(msg);
    }
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet &&
        (now - lastProgress > std::chrono::milliseconds(tty ? 200 : 2000) || i + 1 == n)) {
      lastProgress = now;
      const std::string line = fmt::format(
          "mocap-play: frame {}/{}  t {:.2f} s  sent {}  dropped {}  duplicated {}  reordered {}",
          i + 1, n, f.time - firstTime, pub.messages, dropped, duplicated, reordered);
      std::cerr << (tty ? "\r" + line : line + "\n") << std::flush;
    }
  }
  if (holding) {  // the last frame was held back and never overtaken
    sendFrame(held);
  }
  // Three end messages: over UDP one may be lost, and receivers ignore repeats.
  toMocapEndMessage(motion.name(), n, wallMicros(), msg);
  for (int k = 0; k < 3; ++k) pub.send(msg);
  if (!o.quiet && tty) std::cerr << "\n";
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  std::cout << fmt::format(
      "mocap-play: sent {} frames of '{}' ({} messages) in {:.2f} s on {} channel {}: dropped {}, "
      "duplicated {}, reordered {}\n",
      n - dropped, motion.name(), pub.messages, wall, effectiveLcmUrl(o.url), o.channel, dropped,
      duplicated, reordered);
  if (pub.failures > 0) {
    std::cerr << fmt::format("mocap-play: LCM failed to send {} messages\n", pub.failures);
    return kExitFailure;
  }
  return kExitSuccess;
}

void addMocapPlayCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlayOptions>();
  CLI::App* cmd = app.add_subcommand("mocap-play",
                                     "Publish a demonstration (BVH, MVNX or .lcmlog) as mocap "
                                     "frames over LCM for the 'lcm' mocap source");
  cmd->add_option("file", o->file, "BVH, MVNX, or an LCM log holding mocap_frame_t messages")
      ->required()
      ->check(CLI::ExistingFile);
  addMappingOption(*cmd, o->mapping);
  cmd->add_option("--url", o->url,
                  "LCM URL (default: LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  cmd->add_option("--channel", o->channel, "Channel to publish on")->capture_default_str();
  cmd->add_option("--log-channel", o->logChannel,
                  "For an .lcmlog input: the channel holding the frames");
  cmd->add_option("--speed", o->speed, "Playback speed factor (2 = twice as fast)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--no-realtime", o->noRealtime, "Send as fast as possible");
  cmd->add_option("--start", o->start, "Play from this time of the recording (s)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--end", o->end, "Play up to this time of the recording (s)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--drop", o->drop, "Probability of not sending a frame (never the first)");
  cmd->add_option("--duplicate", o->duplicate, "Probability of sending a frame twice");
  cmd->add_option("--reorder", o->reorder, "Probability of sending a frame after the next one");
  cmd->add_option("--seed", o->seed, "Seed of the injected faults")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(50, addMocapPlayCommand);

}  // namespace mrqp::app

#endif  // MRQP_HAVE_LCM
