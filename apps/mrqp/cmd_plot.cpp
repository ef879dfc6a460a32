// `mrqp plot LOG --signal SIGNAL[,...] [--log LOG2 ...] --out PNG`: signals of one or more
// telemetry logs over controller time, one panel per signal with the runs overlaid (the
// paper's joint-torque figures). The logs are decoded here; scripts/plot_signals.py draws
// them with matplotlib from CSV files in a temporary folder.

#ifdef MRQP_HAVE_LCM

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/lcm/telemetry_log.hpp"
#include "processes.hpp"

namespace mrqp::app {
namespace {

namespace fs = std::filesystem;

struct PlotOptions {
  std::string file;
  std::vector<std::string> logs;
  std::vector<std::string> signals;
  std::vector<std::string> labels;
  std::string out;
  std::string title;
  bool keepCsv = false;
  bool noEvents = false;
};

// A contact event of the controller (a vertical line) or an FSM phase (a shaded span).
struct Mark {
  double time = 0, end = 0;
  std::string label;
};

// What one signal reads from which messages.
struct Signal {
  std::string text;  // as the user wrote it
  enum class Kind { State, Command, Com, Contact, Task, Solver, Estimate } kind = Kind::State;
  std::string entity;  // State: "" = the robot
  std::string field;   // q, qdot, qdd, tau; com, com_reference, multi_com, support_margin; ...
  std::string name;    // DoF, contact or task name
  int component = 0;
  std::string unit;
};

const char* dofUnit(const std::string& field, bool linear) {
  if (field == "q") return linear ? "m" : "rad";
  if (field == "qdot") return linear ? "m/s" : "rad/s";
  if (field == "qdd") return linear ? "m/s²" : "rad/s²";
  return linear ? "N" : "N m";
}

int axis(const std::string& s, const std::string& signal) {
  if (s == "x") return 0;
  if (s == "y") return 1;
  if (s == "z") return 2;
  throw ConfigError(
      fmt::format("--signal {}: expected a component x, y or z, got '{}'", signal, s));
}

Signal parseSignal(const std::string& text) {
  Signal s;
  s.text = text;
  auto colon = text.find(':');
  const std::string head = colon == std::string::npos ? text : text.substr(0, colon);
  const std::string tail = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  auto dot = text.rfind('.');
  if (colon == std::string::npos && dot != std::string::npos) {
    const std::string base = text.substr(0, dot), comp = text.substr(dot + 1);
    if (base == "com" || base == "com_reference" || base == "multi_com") {
      s.kind = Signal::Kind::Com;
      s.field = base;
      s.component = axis(comp, text);
      s.unit = "m";
      return s;
    }
    if (base == "solver") {
      if (comp != "solve_time" && comp != "tick_time" && comp != "iterations")
        throw ConfigError(
            fmt::format("--signal {}: expected solver.solve_time, solver.tick_time or "
                        "solver.iterations",
                        text));
      s.kind = Signal::Kind::Solver;
      s.field = comp;
      s.unit = comp == "iterations" ? "" : "s";
      return s;
    }
  }
  if (text == "support_margin") {
    s.kind = Signal::Kind::Com;
    s.field = text;
    s.unit = "m";
    return s;
  }
  if (colon == std::string::npos) {  // a bare DoF name: the robot's torque
    s.field = "tau";
    s.name = text;
    return s;
  }
  if (head == "task") {
    s.kind = Signal::Kind::Task;
    s.name = tail;
    s.unit = "";
    return s;
  }
  if (head == "contact") {  // contact:LeftFoot/ground.fz
    auto d = tail.rfind('.');
    if (d == std::string::npos)
      throw ConfigError(fmt::format(
          "--signal {}: expected contact:NAME.fx|fy|fz|tx|ty|tz|sensed_fx|sensed_fy|sensed_fz",
          text));
    s.kind = Signal::Kind::Contact;
    s.name = tail.substr(0, d);
    const std::string c = tail.substr(d + 1);
    static const std::vector<std::string> comps{"fx", "fy",        "fz",        "tx",       "ty",
                                                "tz", "sensed_fx", "sensed_fy", "sensed_fz"};
    auto it = std::find(comps.begin(), comps.end(), c);
    if (it == comps.end())
      throw ConfigError(fmt::format(
          "--signal {}: expected fx, fy, fz, tx, ty, tz, sensed_fx, sensed_fy or sensed_fz after "
          "the contact name",
          text));
    s.component = static_cast<int>(it - comps.begin());
    s.unit = s.component >= 3 && s.component < 6 ? "N m" : "N";
    return s;
  }
  if (head == "estimate") {  // estimate:box.mass
    static const std::vector<std::string> comps{"mass",  "mass_std",  "com_x",     "com_y",
                                                "com_z", "com_std_x", "com_std_y", "com_std_z"};
    const auto d = tail.rfind('.');
    const std::string c = d == std::string::npos ? std::string() : tail.substr(d + 1);
    const auto it = std::find(comps.begin(), comps.end(), c);
    if (d == std::string::npos || it == comps.end())
      throw ConfigError(fmt::format(
          "--signal {}: expected estimate:OBJECT.mass|mass_std|com_x|com_y|com_z|com_std_x|"
          "com_std_y|com_std_z",
          text));
    s.kind = Signal::Kind::Estimate;
    s.name = tail.substr(0, d);
    s.component = static_cast<int>(it - comps.begin());
    s.unit = s.component < 2 ? "kg" : "m";
    return s;
  }
  if (head == "command" || head == "command_velocity" || head == "command_torque") {
    s.kind = Signal::Kind::Command;
    s.field = head;
    s.name = tail;
    return s;
  }
  // [ENTITY/]FIELD:DOF
  std::string field = head;
  if (auto slash = head.find('/'); slash != std::string::npos) {
    s.entity = head.substr(0, slash);
    field = head.substr(slash + 1);
  }
  if (field != "q" && field != "qdot" && field != "qdd" && field != "tau")
    throw ConfigError(
        fmt::format("--signal {}: unknown signal; expected DOF, [ENTITY/]q|qdot|qdd|tau:DOF, "
                    "command:DOF, com.x, com_reference.z, multi_com.y, support_margin, "
                    "contact:NAME.fz, task:NAME, estimate:OBJECT.mass or solver.solve_time",
                    text));
  s.field = field;
  s.name = tail;
  return s;
}

struct Series {
  std::vector<double> t, v;
};

// Samples every signal from the messages of one log. State and command signals name a DoF,
// resolved to an index and a channel once the log's run_info says which entities it has;
// messages before it are skipped.
class SignalReader final : public TelemetryLogVisitor {
 public:
  SignalReader(std::string file, std::vector<Signal>& signals)
      : file_(std::move(file)),
        signals_(signals),
        out_(signals.size()),
        channel_(signals.size()),
        dof_(signals.size(), -1) {}

  void onRunInfo(const LcmLogEvent&, const mrqp_lcm::run_info_t& ri) override {
    if (info_) return;  // the first run of an appended log is the one plotted
    info_ = ri;
    for (std::size_t i = 0; i < signals_.size(); ++i)
      if (signals_[i].kind == Signal::Kind::State || signals_[i].kind == Signal::Kind::Command)
        resolveDof(i);
  }

  void onEntityState(const LcmLogEvent& e, const mrqp_lcm::entity_state_t& state) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      if (signals_[i].kind != Signal::Kind::State || e.channel != channel_[i]) continue;
      const auto& f = signals_[i].field;
      const std::vector<double>& v = f == "q"      ? state.q
                                     : f == "qdot" ? state.qdot
                                     : f == "qdd"  ? state.qdd
                                                   : state.tau;
      // q has the base quaternion's extra coordinate: joints sit one index later (and
      // q:root.wx reads the quaternion's x).
      const bool floating = state.nq > state.nv;
      const int k =
          f == "q" && floating && dof_[i] >= 6 ? dof_[i] + (state.nq - state.nv) : dof_[i];
      if (k >= 0 && k < static_cast<int>(v.size()))
        add(i, state.time, v[static_cast<std::size_t>(k)]);
    }
  }

  void onRobotCommand(const LcmLogEvent&, const mrqp_lcm::robot_command_t& command) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      if (signals_[i].kind != Signal::Kind::Command) continue;
      const auto& f = signals_[i].field;
      const std::vector<double>& v = f == "command"            ? command.position
                                     : f == "command_velocity" ? command.velocity
                                                               : command.torque;
      const int k = dof_[i] - command.first_dof;
      if (k >= 0 && k < static_cast<int>(v.size()))
        add(i, command.time, v[static_cast<std::size_t>(k)]);
    }
  }

  void onCom(const LcmLogEvent&, const mrqp_lcm::com_t& com) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      const Signal& s = signals_[i];
      if (s.kind != Signal::Kind::Com) continue;
      add(i, com.time,
          s.field == "com"             ? com.com[s.component]
          : s.field == "com_reference" ? com.com_reference[s.component]
          : s.field == "multi_com"     ? com.multi_com[s.component]
                                       : com.support_margin);
    }
  }

  void onContactWrenches(const LcmLogEvent&,
                         const mrqp_lcm::contact_wrenches_t& contacts) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      const Signal& s = signals_[i];
      if (s.kind != Signal::Kind::Contact) continue;
      // A contact absent this tick (not made yet, or broken) carries no force.
      double value = 0;
      for (const auto& c : contacts.contacts)
        if (c.name == s.name)
          value = s.component < 3   ? c.force[s.component]
                  : s.component < 6 ? c.torque[s.component - 3]
                                    : c.sensed_force[s.component - 6];
      add(i, contacts.time, value);
    }
  }

  void onEstimate(const LcmLogEvent&, const mrqp_lcm::estimate_t& e) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      const Signal& s = signals_[i];
      if (s.kind != Signal::Kind::Estimate || e.object != s.name) continue;
      const int k = s.component;
      add(i, e.time,
          k == 0   ? e.mass
          : k == 1 ? e.mass_std
          : k < 5  ? e.com[k - 2]
                   : e.com_std[k - 5]);
    }
  }

  void onTaskErrors(const LcmLogEvent&, const mrqp_lcm::task_errors_t& tasks) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      if (signals_[i].kind != Signal::Kind::Task) continue;
      for (const auto& t : tasks.tasks)
        if (t.name == signals_[i].name) add(i, tasks.time, t.error_norm);
    }
  }

  // What explains the curves: the controller's contact events and its FSM phases.
  void onContactEvent(const LcmLogEvent&, const mrqp_lcm::contact_event_t& e) override {
    if (info_ && e.source == "controller")
      events_.push_back({e.time, e.time, (e.make ? "make " : "break ") + e.contact});
  }
  void onFsmState(const LcmLogEvent&, const mrqp_lcm::fsm_state_t& fsm) override {
    if (!info_) return;
    if (!phases_.empty()) phases_.back().end = fsm.time;
    if (phases_.empty() || phases_.back().label != fsm.state)
      phases_.push_back({fsm.time, fsm.time, fsm.state});
  }
  const std::vector<Mark>& events() const { return events_; }
  const std::vector<Mark>& phases() const { return phases_; }

  void onSolverStats(const LcmLogEvent&, const mrqp_lcm::solver_stats_t& solver) override {
    for (std::size_t i = 0; info_ && i < signals_.size(); ++i) {
      const Signal& s = signals_[i];
      if (s.kind != Signal::Kind::Solver) continue;
      add(i, solver.time,
          s.field == "solve_time"  ? solver.solve_time
          : s.field == "tick_time" ? solver.tick_time
                                   : static_cast<double>(solver.iterations));
    }
  }

  // The samples, once the whole log was read; DataError when a signal has none.
  std::vector<Series> take() {
    if (!info_)
      throw DataError(fmt::format("{}: no run_info message: not an mrqp telemetry log", file_));
    for (std::size_t i = 0; i < signals_.size(); ++i)
      if (out_[i].t.empty())
        throw DataError(
            fmt::format("{}: no sample of signal '{}' (task or contact name misspelt, or "
                        "the channel is absent)",
                        file_, signals_[i].text));
    return std::move(out_);
  }

 private:
  void add(std::size_t i, double t, double v) {
    out_[i].t.push_back(t);
    out_[i].v.push_back(v);
  }

  // The entity a State or Command signal reads (the robot unless it names one).
  const mrqp_lcm::entity_info_t& entityOf(const Signal& s) const {
    if (s.entity.empty()) return info_->entities[static_cast<std::size_t>(info_->robot)];
    for (const auto& en : info_->entities)
      if (en.name == s.entity) return en;
    throw ConfigError(fmt::format("--signal {}: {} has no entity '{}'", s.text, file_, s.entity));
  }

  // Signal i's DoF index, STATE channel and unit, from the run_info.
  void resolveDof(std::size_t i) {
    Signal& s = signals_[i];
    const auto& en = entityOf(s);
    auto it = std::find(en.dof_names.begin(), en.dof_names.end(), s.name);
    if (it == en.dof_names.end()) {
      std::string names;
      for (const auto& n : en.dof_names) names += (names.empty() ? "" : ", ") + n;
      throw ConfigError(fmt::format("--signal {}: entity '{}' in {} has no DoF '{}' (it has: {})",
                                    s.text, en.name, file_, s.name, names));
    }
    dof_[i] = static_cast<int>(it - en.dof_names.begin());
    channel_[i] = info_->channel_prefix + "STATE_" + en.name;
    const bool linear = s.name.rfind("root.v", 0) == 0;
    if (s.kind == Signal::Kind::Command)
      s.unit = s.field == "command" ? "rad" : s.field == "command_velocity" ? "rad/s" : "N m";
    else
      s.unit = dofUnit(s.field, linear);
  }

  std::string file_;
  std::vector<Signal>& signals_;
  std::vector<Series> out_;
  std::optional<mrqp_lcm::run_info_t> info_;
  std::vector<std::string> channel_;  // per signal: the STATE channel it reads
  std::vector<int> dof_;              // per signal: the DoF index
  std::vector<Mark> events_, phases_;
};

// Legend labels when none are given: the --set overrides in which the runs differ, read from
// the summary.json beside each log (e.g. "objects.box.mass=0.35" / "objects.box.mass=8"); the
// folder and file name when a log has no summary or the runs do not differ.
std::vector<std::string> defaultLabels(const std::vector<std::string>& logs) {
  std::vector<std::string> labels;
  for (const std::string& log : logs)
    labels.push_back(fs::path(log).parent_path().filename().string() + "/" +
                     fs::path(log).filename().string());
  std::vector<std::vector<std::string>> sets;
  for (const std::string& log : logs) {
    std::ifstream in(fs::path(log).parent_path() / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("overrides") || !j["overrides"].is_array()) return labels;
    std::vector<std::string> set;
    for (const auto& v : j["overrides"])
      if (v.is_string()) set.push_back(v.get<std::string>());
    sets.push_back(std::move(set));
  }
  auto inAll = [&](const std::string& kv) {
    return std::all_of(sets.begin(), sets.end(),
                       [&](const auto& s) { return std::find(s.begin(), s.end(), kv) != s.end(); });
  };
  std::vector<std::string> differing(logs.size());
  bool any = false;
  for (std::size_t l = 0; l < sets.size(); ++l)
    for (const std::string& kv : sets[l])
      if (!inAll(kv)) {
        differing[l] += (differing[l].empty() ? "" : ", ") + kv;
        any = true;
      }
  if (!any || logs.size() < 2) return labels;
  for (std::size_t l = 0; l < logs.size(); ++l)
    if (!differing[l].empty()) labels[l] = differing[l];
  return labels;
}

// The samples of every signal in one log, with its contact events and FSM phases.
struct LogSamples {
  std::vector<Series> series;
  std::vector<Mark> events, phases;
};
LogSamples readSignals(const std::string& file, std::vector<Signal>& signals) {
  SignalReader reader(file, signals);
  if (const auto damage = readTelemetryLog(file, reader))
    std::cerr << "mrqp plot: warning: " << damage->message(file) << "; plotting what precedes it\n";
  LogSamples s{reader.take(), reader.events(), reader.phases()};
  return s;
}

// The first log's events as lines and its phases other than plain tracking as shaded spans
// (the other logs' would clutter the panels), also written to events.csv for --keep-csv.
void addMarks(const LogSamples& s, const fs::path& dir, std::vector<std::string>& args) {
  std::ofstream f(dir / "events.csv");
  f << "kind,time,end,label\n";
  for (const Mark& m : s.events) {
    args.insert(args.end(), {"--event", fmt::format("{:.6f}", m.time), m.label});
    f << fmt::format("event,{:.6f},{:.6f},{}\n", m.time, m.end, m.label);
  }
  for (const Mark& m : s.phases) {
    if (m.label.empty() || m.label == "tracking" || m.end <= m.time) continue;
    args.insert(args.end(),
                {"--phase", fmt::format("{:.6f}", m.time), fmt::format("{:.6f}", m.end), m.label});
    f << fmt::format("phase,{:.6f},{:.6f},{}\n", m.time, m.end, m.label);
  }
}

int run(const PlotOptions& o) {
  std::vector<std::string> logs{o.file};
  logs.insert(logs.end(), o.logs.begin(), o.logs.end());
  if (!o.labels.empty() && o.labels.size() != logs.size())
    throw ConfigError(fmt::format("--label: {} labels for {} logs", o.labels.size(), logs.size()));
  std::vector<Signal> signals;
  for (const auto& list : o.signals) {
    std::size_t start = 0;
    while (start <= list.size()) {
      const auto comma = list.find(',', start);
      const std::string item =
          list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!item.empty()) signals.push_back(parseSignal(item));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (signals.empty()) throw ConfigError("--signal: no signal given");

  const std::string python = findPython("mrqp plot");
  const fs::path script = findScript("plot_signals.py", "MRQP_PLOT_SCRIPT");
  std::mt19937_64 rng(std::random_device{}());
  const fs::path dir = fs::temp_directory_path() / fmt::format("mrqp-plot-{:016x}", rng());
  fs::create_directories(dir);
  struct Cleanup {
    fs::path dir;
    bool keep;
    ~Cleanup() {
      std::error_code ec;
      if (!keep) fs::remove_all(dir, ec);
    }
  } cleanup{dir, o.keepCsv};

  const std::vector<std::string> labels = o.labels.empty() ? defaultLabels(logs) : o.labels;
  std::vector<std::string> args{python, script.string(), "--out", o.out};
  if (!o.title.empty()) args.insert(args.end(), {"--title", o.title});
  for (std::size_t l = 0; l < logs.size(); ++l) {
    std::vector<Signal> sigs = signals;
    const LogSamples samples = readSignals(logs[l], sigs);
    const std::vector<Series>& series = samples.series;
    if (l == 0 && !o.noEvents) addMarks(samples, dir, args);
    const std::string& label = labels[l];
    for (std::size_t i = 0; i < sigs.size(); ++i) {
      const fs::path csv = dir / fmt::format("log{}_signal{}.csv", l, i);
      std::ofstream f(csv);
      f << "time," << sigs[i].text << "\n";
      for (std::size_t k = 0; k < series[i].t.size(); ++k)
        f << fmt::format("{:.9g},{:.12g}\n", series[i].t[k], series[i].v[k]);
      if (!f) throw Error(fmt::format("mrqp plot: cannot write {}", csv.string()));
      args.insert(args.end(), {"--series", csv.string(), label, sigs[i].text, sigs[i].unit});
    }
  }
  if (const fs::path parent = fs::path(o.out).parent_path(); !parent.empty())
    fs::create_directories(parent);
  const int rc = runProcess(args, false);
  if (rc != 0)
    throw Error(
        fmt::format("mrqp plot: {} {} failed (exit status {})", python, script.string(), rc));
  std::error_code ec;
  if (!fs::is_regular_file(o.out, ec) || fs::file_size(o.out, ec) == 0)
    throw Error(fmt::format("mrqp plot: {} did not write {}", script.string(), o.out));
  std::cout << fmt::format(
      "wrote {} ({} signal{} x {} log{}{})\n", o.out, signals.size(),
      signals.size() == 1 ? "" : "s", logs.size(), logs.size() == 1 ? "" : "s",
      logs.size() == 1 ? "" : ": " + fmt::format("{}", fmt::join(labels, " / ")));
  if (o.keepCsv) std::cout << fmt::format("CSV files kept in {}\n", dir.string());
  return kExitSuccess;
}

void addPlotCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<PlotOptions>();
  CLI::App* cmd = app.add_subcommand(
      "plot",
      "Plot signals of telemetry logs over time into a PNG (runs overlaid, one panel per signal)");
  cmd->add_option("log", o->file, "LCM log of a run (e.g. out/box8/run.lcmlog)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--signal", o->signals,
                  "Signals, comma separated or repeated: DOF (the robot's torque), "
                  "[ENTITY/]q|qdot|qdd|tau:DOF, command:DOF, command_torque:DOF, com.x, "
                  "com_reference.z, multi_com.y, support_margin, contact:NAME.fz, task:NAME "
                  "(error norm), estimate:OBJECT.mass|mass_std|com_x..., "
                  "solver.solve_time|tick_time|iterations")
      ->required();
  cmd->add_option("--log", o->logs, "More logs to overlay (repeatable)")->check(CLI::ExistingFile);
  cmd->add_option("--label", o->labels,
                  "Legend label of each log, in order (default: the --set overrides the runs "
                  "differ in, from the summary.json beside each log; else folder/file)");
  cmd->add_option("--out", o->out, "PNG file to write")->required();
  cmd->add_option("--title", o->title, "Figure title");
  cmd->add_flag("--keep-csv", o->keepCsv, "Keep the decoded CSV files (printed)");
  cmd->add_flag("--no-events", o->noEvents,
                "Leave out the first log's contact events (lines) and FSM phases (shading)");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(70, addPlotCommand);

}  // namespace mrqp::app

#endif  // MRQP_HAVE_LCM
