// `mrqp inspect LOG`: what an .lcmlog holds: channels with their types, message counts,
// rates, time span and decode failures, the run's entities, the FSM timeline and contact
// events. Malformed messages are counted, never fatal.

#ifdef MRQP_HAVE_LCM

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "command.hpp"
#include "mrqp/lcm/telemetry_log.hpp"

namespace mrqp::app {
namespace {

struct InspectOptions {
  std::string file;
  bool json = false;
  int maxTimeline = 200;
};

struct ChannelStats {
  long messages = 0;
  long bytes = 0;
  std::int64_t first = 0, last = 0;
  std::map<std::string, long> types;  // decoded messages per mrqp_lcm type
  long truncated = 0, foreign = 0, badSchema = 0;
  std::string mainType() const {
    std::string best;
    long n = -1;
    for (const auto& [t, c] : types)
      if (c > n) best = t, n = c;
    return best;
  }
  // Messages of another type than the channel's own count as foreign too.
  long otherType() const {
    long n = 0;
    const std::string main = mainType();
    for (const auto& [t, c] : types)
      if (t != main) n += c;
    return n;
  }
  long failures() const { return truncated + foreign + badSchema + otherType(); }
  double rate() const {
    return messages > 1 && last > first ? (messages - 1) / ((last - first) * 1e-6) : 0.0;
  }
};

struct TimelineEntry {
  double time;
  long tick;
  std::string what;
};

// Everything `mrqp inspect` reports about one log.
struct LogSummary {
  std::map<std::string, ChannelStats> channels;
  long events = 0;
  std::int64_t first = 0, last = 0;
  std::vector<TimelineEntry> timeline, contactEvents;
  std::optional<mrqp_lcm::run_info_t> info;
  long runs = 0;
  std::optional<LcmLogDamage> damage;  // where reading stopped early
  std::string firstBad;                // offset and reason of the first undecodable message

  long failures() const {
    long n = 0;
    for (const auto& [name, c] : channels) n += c.failures();
    return n;
  }
  double span() const { return events > 1 ? (last - first) * 1e-6 : 0.0; }
};

// Fills a LogSummary from the events of a log.
class Summarizer final : public TelemetryLogVisitor {
 public:
  LogSummary summary;

  void onEvent(const LcmLogEvent& e, const LcmMessageCheck& check) override {
    LogSummary& s = summary;
    // Min and max rather than first and last: appended or merged logs need not be sorted.
    s.first = s.events == 0 ? e.timestamp : std::min(s.first, e.timestamp);
    s.last = s.events == 0 ? e.timestamp : std::max(s.last, e.timestamp);
    ++s.events;
    ChannelStats& c = s.channels[e.channel];
    c.first = c.messages == 0 ? e.timestamp : std::min(c.first, e.timestamp);
    c.last = c.messages == 0 ? e.timestamp : std::max(c.last, e.timestamp);
    ++c.messages;
    c.bytes += e.size;
    switch (check.result) {
      case LcmMessageCheck::Result::Ok:
        ++c.types[check.type];
        break;
      case LcmMessageCheck::Result::Truncated:
        ++c.truncated;
        if (s.firstBad.empty())
          s.firstBad = fmt::format("event at byte {} on {}: {}", e.offset, e.channel,
                                   check.problem.empty() ? "truncated" : check.problem);
        break;
      case LcmMessageCheck::Result::Foreign:
        ++c.foreign;
        break;
      case LcmMessageCheck::Result::BadSchema:
        ++c.badSchema;
        break;
    }
  }

  void onRunInfo(const LcmLogEvent&, const mrqp_lcm::run_info_t& ri) override {
    // A new start time is a new run appended to the same log.
    if (!summary.info || ri.start_utime != runStart_) ++summary.runs;
    runStart_ = ri.start_utime;
    summary.info = ri;
  }

  void onFsmState(const LcmLogEvent&, const mrqp_lcm::fsm_state_t& fsm) override {
    const auto tick = static_cast<long>(fsm.tick);
    if (!haveState_ || fsm.state != lastState_)
      summary.timeline.push_back(
          {fsm.time, tick, fsm.state.empty() ? std::string("(no FSM state)") : fsm.state});
    for (const std::string& t : fsm.transitions)
      summary.timeline.push_back({fsm.time, tick, "transition: " + t});
    lastState_ = fsm.state;
    haveState_ = true;
  }

  void onContactEvent(const LcmLogEvent&, const mrqp_lcm::contact_event_t& event) override {
    summary.contactEvents.push_back(
        {event.time, static_cast<long>(event.tick),
         fmt::format("{} {} ({})", event.make ? "make" : "break", event.contact, event.source)});
  }

 private:
  std::string lastState_;
  bool haveState_ = false;
  std::int64_t runStart_ = 0;
};

nlohmann::json runJson(const mrqp_lcm::run_info_t& info) {
  nlohmann::json ents = nlohmann::json::array();
  for (const auto& en : info.entities)
    ents.push_back({{"name", en.name}, {"kind", en.kind}, {"nq", en.nq}, {"nv", en.nv}});
  return {{"scenario", info.scenario},
          {"dt", info.dt},
          {"prefix", info.channel_prefix},
          {"robot", info.robot},
          {"entities", ents}};
}

void printJson(const InspectOptions& o, const LogSummary& s) {
  using nlohmann::json;
  json j;
  j["file"] = o.file;
  j["events"] = s.events;
  j["first_utime"] = s.first;
  j["last_utime"] = s.last;
  j["duration"] = s.span();
  j["decode_failures"] = s.failures();
  if (!s.firstBad.empty()) j["first_decode_failure"] = s.firstBad;
  if (s.damage)
    j["damage"] = {{"offset", s.damage->offset},
                   {"events_read", s.damage->eventsRead},
                   {"what", s.damage->what}};
  j["runs"] = s.runs;
  json chans = json::object();
  for (const auto& [name, c] : s.channels)
    chans[name] = {{"type", c.mainType()},
                   {"messages", c.messages},
                   {"bytes", c.bytes},
                   {"rate", c.rate()},
                   {"first_utime", c.first},
                   {"last_utime", c.last},
                   {"decode_failures", c.failures()},
                   {"truncated", c.truncated},
                   {"foreign", c.foreign + c.otherType()},
                   {"schema_mismatch", c.badSchema}};
  j["channels"] = chans;
  if (s.info) j["run"] = runJson(*s.info);
  auto list = [](const std::vector<TimelineEntry>& v) {
    json a = json::array();
    for (const auto& t : v) a.push_back({{"time", t.time}, {"tick", t.tick}, {"what", t.what}});
    return a;
  };
  j["fsm_timeline"] = list(s.timeline);
  j["contact_events"] = list(s.contactEvents);
  std::cout << j.dump(2) << "\n";
}

void printRun(const LogSummary& s) {
  if (!s.info) {
    std::cout << "run: no run_info message (not a telemetry log, or it lost its header)\n";
    return;
  }
  const mrqp_lcm::run_info_t& info = *s.info;
  std::cout << fmt::format("run: scenario '{}', dt {} s, channel prefix {}{}\n", info.scenario,
                           info.dt, info.channel_prefix,
                           s.runs > 1 ? fmt::format(" ({} runs in this log)", s.runs) : "");
  for (int i = 0; i < info.num_entities; ++i) {
    const auto& en = info.entities[static_cast<std::size_t>(i)];
    std::cout << fmt::format("  entity {} '{}' ({}{}): nq {}, nv {}\n", i, en.name, en.kind,
                             i == info.robot ? ", controlled" : "", en.nq, en.nv);
  }
}

void printChannels(const LogSummary& s) {
  std::size_t width = 7;
  for (const auto& [name, c] : s.channels) width = std::max(width, name.size());
  std::cout << fmt::format("{:<{}}  {:<20} {:>9} {:>10} {:>11} {:>9}\n", "channel", width, "type",
                           "messages", "rate (Hz)", "bytes", "failures");
  for (const auto& [name, c] : s.channels) {
    std::cout << fmt::format("{:<{}}  {:<20} {:>9} {:>10.1f} {:>11} {:>9}", name, width,
                             c.mainType().empty() ? "?" : c.mainType(), c.messages, c.rate(),
                             c.bytes, c.failures());
    if (c.failures() > 0) {
      std::vector<std::string> why;
      if (c.truncated) why.push_back(fmt::format("{} truncated", c.truncated));
      if (c.foreign + c.otherType())
        why.push_back(fmt::format("{} foreign", c.foreign + c.otherType()));
      if (c.badSchema) why.push_back(fmt::format("{} other schema_version", c.badSchema));
      std::cout << "  (" << fmt::format("{}", fmt::join(why, ", ")) << ")";
    }
    std::cout << "\n";
  }
}

void printTimeline(const char* title, const std::vector<TimelineEntry>& v, int maxEntries) {
  if (v.empty()) return;
  std::cout << title << "\n";
  const std::size_t n = std::min<std::size_t>(v.size(), static_cast<std::size_t>(maxEntries));
  for (std::size_t i = 0; i < n; ++i)
    std::cout << fmt::format("  {:9.3f} s  tick {:<7} {}\n", v[i].time, v[i].tick, v[i].what);
  if (v.size() > n) std::cout << fmt::format("  ... {} more (--max-timeline)\n", v.size() - n);
}

void printText(const InspectOptions& o, const LogSummary& s) {
  std::cout << fmt::format("{}: {} messages on {} channels over {:.3f} s", o.file, s.events,
                           s.channels.size(), s.span());
  if (s.failures() > 0) std::cout << fmt::format(", {} could not be decoded", s.failures());
  std::cout << "\n";
  if (!s.firstBad.empty()) std::cout << "first undecodable: " << s.firstBad << "\n";
  if (s.damage)
    std::cout << fmt::format("damaged: reading stopped at byte {}: {}\n", s.damage->offset,
                             s.damage->what);
  printRun(s);
  printChannels(s);
  printTimeline("FSM timeline:", s.timeline, o.maxTimeline);
  printTimeline("contact events:", s.contactEvents, o.maxTimeline);
}

int run(const InspectOptions& o) {
  Summarizer summarizer;
  summarizer.summary.damage = readTelemetryLog(o.file, summarizer);
  if (o.json)
    printJson(o, summarizer.summary);
  else
    printText(o, summarizer.summary);
  // What was read is printed; the damage is an input error all the same.
  if (summarizer.summary.damage) {
    std::cerr << "mrqp inspect: " << summarizer.summary.damage->message(o.file) << "\n";
    return kExitBadInput;
  }
  return kExitSuccess;
}

void addInspectCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<InspectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inspect",
      "Summarize an .lcmlog: channels, types, counts, rates, decode failures, FSM timeline");
  cmd->add_option("log", o->file, "LCM log file (e.g. out/run/run.lcmlog)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", o->json, "Print JSON instead of text");
  cmd->add_option("--max-timeline", o->maxTimeline, "Timeline entries printed (text output)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(60, addInspectCommand);

}  // namespace mrqp::app

#endif  // MRQP_HAVE_LCM
