// `mrqp inspect LOG`: what an .lcmlog holds: channels with their types, message counts,
// rates, time span and decode failures, the run's entities, the FSM timeline and contact
// events. Malformed messages are counted, never fatal.

#ifdef MRQP_HAVE_LCM

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <nlohmann/json.hpp>
#include <optional>

#include "command.hpp"
#include "mrqp/lcm/lcm_log.hpp"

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

int run(const InspectOptions& o) {
  LcmLogReader reader(o.file);
  std::map<std::string, ChannelStats> channels;
  long events = 0;
  std::int64_t first = 0, last = 0;
  std::vector<TimelineEntry> timeline, contactEvents;
  std::string lastState;
  bool haveState = false;
  std::optional<mrqp_lcm::run_info_t> info;
  long runs = 0;
  std::int64_t runStart = 0;

  LcmLogEvent e;
  mrqp_lcm::fsm_state_t fsm;
  mrqp_lcm::contact_event_t event;
  mrqp_lcm::run_info_t ri;
  while (reader.next(e)) {
    // Min and max rather than first and last: appended or merged logs need not be sorted.
    first = events == 0 ? e.timestamp : std::min(first, e.timestamp);
    last = events == 0 ? e.timestamp : std::max(last, e.timestamp);
    ++events;
    ChannelStats& c = channels[e.channel];
    c.first = c.messages == 0 ? e.timestamp : std::min(c.first, e.timestamp);
    c.last = c.messages == 0 ? e.timestamp : std::max(c.last, e.timestamp);
    ++c.messages;
    c.bytes += e.size;
    const LcmMessageCheck check = checkLcmMessage(e.data, e.size);
    switch (check.result) {
      case LcmMessageCheck::Result::Ok:
        ++c.types[check.type];
        break;
      case LcmMessageCheck::Result::Truncated:
        ++c.truncated;
        continue;
      case LcmMessageCheck::Result::Foreign:
        ++c.foreign;
        continue;
      case LcmMessageCheck::Result::BadSchema:
        ++c.badSchema;
        continue;
    }
    const std::string_view type = check.type;
    if (type == "run_info_t" && decodeLcm(e.data, e.size, ri)) {
      if (!info || ri.start_utime != runStart) ++runs;
      runStart = ri.start_utime;
      info = ri;
    } else if (type == "fsm_state_t" && decodeLcm(e.data, e.size, fsm)) {
      if (!haveState || fsm.state != lastState)
        timeline.push_back({fsm.time, static_cast<long>(fsm.tick),
                            fsm.state.empty() ? std::string("(no FSM state)") : fsm.state});
      for (const std::string& t : fsm.transitions)
        timeline.push_back({fsm.time, static_cast<long>(fsm.tick), "transition: " + t});
      lastState = fsm.state;
      haveState = true;
    } else if (type == "contact_event_t" && decodeLcm(e.data, e.size, event)) {
      contactEvents.push_back(
          {event.time, static_cast<long>(event.tick),
           fmt::format("{} {} ({})", event.make ? "make" : "break", event.contact, event.source)});
    }
  }

  long totalFailures = 0;
  for (const auto& [name, c] : channels) totalFailures += c.failures();
  const double span = events > 1 ? (last - first) * 1e-6 : 0.0;

  if (o.json) {
    using nlohmann::json;
    json j;
    j["file"] = o.file;
    j["events"] = events;
    j["first_utime"] = first;
    j["last_utime"] = last;
    j["duration"] = span;
    j["decode_failures"] = totalFailures;
    j["runs"] = runs;
    json chans = json::object();
    for (const auto& [name, c] : channels)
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
    if (info) {
      json ents = json::array();
      for (const auto& en : info->entities)
        ents.push_back({{"name", en.name}, {"kind", en.kind}, {"nq", en.nq}, {"nv", en.nv}});
      j["run"] = {{"scenario", info->scenario},
                  {"dt", info->dt},
                  {"prefix", info->channel_prefix},
                  {"robot", info->robot},
                  {"entities", ents}};
    }
    auto list = [](const std::vector<TimelineEntry>& v) {
      json a = json::array();
      for (const auto& t : v) a.push_back({{"time", t.time}, {"tick", t.tick}, {"what", t.what}});
      return a;
    };
    j["fsm_timeline"] = list(timeline);
    j["contact_events"] = list(contactEvents);
    std::cout << j.dump(2) << "\n";
    return kExitSuccess;
  }

  std::cout << fmt::format("{}: {} messages on {} channels over {:.3f} s", o.file, events,
                           channels.size(), span);
  if (totalFailures > 0) std::cout << fmt::format(", {} could not be decoded", totalFailures);
  std::cout << "\n";
  if (info) {
    std::cout << fmt::format("run: scenario '{}', dt {} s, channel prefix {}{}\n", info->scenario,
                             info->dt, info->channel_prefix,
                             runs > 1 ? fmt::format(" ({} runs in this log)", runs) : "");
    for (int i = 0; i < info->num_entities; ++i) {
      const auto& en = info->entities[static_cast<std::size_t>(i)];
      std::cout << fmt::format("  entity {} '{}' ({}{}): nq {}, nv {}\n", i, en.name, en.kind,
                               i == info->robot ? ", controlled" : "", en.nq, en.nv);
    }
  } else {
    std::cout << "run: no run_info message (not a telemetry log, or it lost its header)\n";
  }
  std::size_t width = 7;
  for (const auto& [name, c] : channels) width = std::max(width, name.size());
  std::cout << fmt::format("{:<{}}  {:<20} {:>9} {:>10} {:>11} {:>9}\n", "channel", width, "type",
                           "messages", "rate (Hz)", "bytes", "failures");
  for (const auto& [name, c] : channels) {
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
  auto print = [&](const char* title, const std::vector<TimelineEntry>& v) {
    if (v.empty()) return;
    std::cout << title << "\n";
    const std::size_t n = std::min<std::size_t>(v.size(), static_cast<std::size_t>(o.maxTimeline));
    for (std::size_t i = 0; i < n; ++i)
      std::cout << fmt::format("  {:9.3f} s  tick {:<7} {}\n", v[i].time, v[i].tick, v[i].what);
    if (v.size() > n) std::cout << fmt::format("  ... {} more (--max-timeline)\n", v.size() - n);
  };
  print("FSM timeline:", timeline);
  print("contact events:", contactEvents);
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
