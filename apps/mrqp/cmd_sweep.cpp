// `mrqp sweep CONFIG --grid KEY=V1,V2 [--random N --seed S --range KEY=LO:HI] [-j JOBS]
// [--shard K/N] --out DIR`: many runs of a scenario, each its own `mrqp run` process, with a
// progress line per run, DIR/sweep.csv (one row per run: the overrides, outcome, reason and
// the main summary figures) and DIR/sweep.png (success and a figure against each swept key).
// `--shard K/N` runs one of N disjoint slices (a cluster job array); `--merge` joins the
// shards' tables. Exit 0 when every run ended with a summary, 1 when one did not (it crashed
// or its input was refused), 2 on bad input. docs/sweeps.md.

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/run/report.hpp"
#include "mrqp/run/sweep.hpp"
#include "processes.hpp"

namespace fs = std::filesystem;

namespace mrqp::app {
namespace {

struct SweepOptions {
  std::string config, out, shard;
  SweepSpec spec;
  std::vector<std::string> set, figures, pluginPaths;
  int jobs = 1;
  bool merge = false, quiet = false;
};

fs::path runDir(const SweepOptions& o, int index) {
  return fs::path(o.out) / "runs" / fmt::format("{:04d}", index);
}

std::string overridesText(const SweepRun& run) {
  std::string out;
  for (const auto& [k, v] : run.values) out += fmt::format("{}{}={}", out.empty() ? "" : " ", k, v);
  return out;
}

std::vector<std::string> runArgs(const SweepOptions& o, const SweepRun& run) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  std::vector<std::string> args{ec ? std::string("mrqp") : self.string(),
                                "run",
                                o.config,
                                "--quiet",
                                "--no-snapshots",
                                "--out",
                                runDir(o, run.index).string()};
  for (const std::string& s : o.set) args.insert(args.end(), {"--set", s});
  for (const auto& [k, v] : run.values) args.insert(args.end(), {"--set", k + "=" + v});
  for (const std::string& p : o.pluginPaths) args.insert(args.end(), {"--plugin-path", p});
  return args;
}

// Runs `runs`, at most o.jobs at a time, printing a line as each ends.
std::vector<SweepRow> execute(const SweepOptions& o, const std::vector<SweepRun>& runs,
                              const std::vector<std::string>& figures) {
  using Clock = std::chrono::steady_clock;
  struct Running {
    SweepRun run;
    Clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::vector<SweepRow> rows;
  std::size_t next = 0;
  while (next < runs.size() || !running.empty()) {
    while (next < runs.size() && static_cast<int>(running.size()) < o.jobs) {
      const SweepRun& r = runs[next++];
      fs::create_directories(runDir(o, r.index));
      const pid_t pid = startProcess(runArgs(o, r), runDir(o, r.index) / "log.txt");
      if (pid < 0) throw Error("mrqp sweep: cannot start a run (fork failed)");
      running.emplace(pid, Running{r, Clock::now()});
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    auto it = running.find(pid);
    if (pid < 0 || it == running.end()) continue;
    const Running done = it->second;
    running.erase(it);
    const std::string exit =
        fmt::format("the run ended with {} without a summary (see {})", describeStatus(status),
                    (runDir(o, done.run.index) / "log.txt").string());
    rows.push_back(readSweepRow(done.run, runDir(o, done.run.index), figures, exit));
    if (o.quiet) continue;
    const double s = std::chrono::duration<double>(Clock::now() - done.start).count();
    std::cout << fmt::format("[{:>3}/{}] run {:04d} ({}): {}: {} ({:.1f} s)\n", rows.size(),
                             runs.size(), done.run.index, overridesText(done.run),
                             rows.back().outcome, rows.back().reason, s)
              << std::flush;
  }
  std::sort(rows.begin(), rows.end(),
            [](const SweepRow& a, const SweepRow& b) { return a.run.index < b.run.index; });
  return rows;
}

// sweep.png from sweep.csv (matplotlib); says why when it cannot.
void plot(const SweepOptions& o, const std::vector<std::string>& keys) {
  try {
    std::vector<std::string> args{
        findPython("mrqp sweep's plot"), findScript("plot_sweep.py", "MRQP_SWEEP_SCRIPT").string(),
        (fs::path(o.out) / "sweep.csv").string(), (fs::path(o.out) / "sweep.png").string()};
    for (const std::string& k : keys) args.insert(args.end(), {"--key", k});
    if (!o.figures.empty()) args.insert(args.end(), {"--figure", o.figures.front()});
    if (runProcess(args, false) != 0)
      std::cerr << "mrqp sweep: the plot failed (sweep.csv is written)\n";
  } catch (const Error& e) {
    std::cerr << "mrqp sweep: no sweep.png: " << e.what() << "\n";
  }
}

// sweep/report.html: the success map and a link to each run's report.
void report(const SweepOptions& o, const SweepPlan& plan, const std::vector<std::string>& figures,
            const std::vector<SweepRow>& rows) {
  SweepReport r{o.config, plan.keys, figures, rows, {}, fs::path(o.out) / "sweep.png"};
  for (const SweepRow& row : rows)
    r.runDirs.push_back(fs::relative(runDir(o, row.run.index), o.out));
  try {
    writeSweepReport(fs::path(o.out) / "report.html", r);
    if (!o.quiet) std::cout << "report: " << (fs::path(o.out) / "report.html").string() << "\n";
  } catch (const Error& e) {
    std::cerr << "mrqp sweep: no report.html: " << e.what() << "\n";
  }
}

void writePlan(const SweepOptions& o, const SweepPlan& plan) {
  nlohmann::json runs = nlohmann::json::array();
  for (const SweepRun& r : plan.runs) {
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, v] : r.values) values[k] = v;
    runs.push_back({{"index", r.index}, {"set", values}});
  }
  std::ofstream out(fs::path(o.out) / "sweep.json");
  out << nlohmann::json{{"config", o.config}, {"set", o.set}, {"keys", plan.keys}, {"runs", runs}}
             .dump(2)
      << "\n";
  if (!out) throw DataError(fmt::format("{}: cannot write sweep.json", o.out));
}

// The shards' tables of o.out joined into sweep.csv, checked complete.
int merge(const SweepOptions& o, const SweepPlan& plan) {
  std::vector<std::vector<std::string>> rows, header;
  for (const auto& e : fs::directory_iterator(o.out)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("sweep.shard-", 0) != 0 || e.path().extension() != ".csv") continue;
    auto table = readCsv(e.path());
    if (table.empty()) continue;
    if (!header.empty() && table.front() != header.front())
      throw DataError(fmt::format("{}: its header differs from the other shards'", name));
    header = {table.front()};
    rows.insert(rows.end(), table.begin() + 1, table.end());
  }
  std::sort(rows.begin(), rows.end(),
            [](const auto& a, const auto& b) { return std::stoi(a[0]) < std::stoi(b[0]); });
  for (std::size_t i = 0; i < plan.runs.size(); ++i)
    if (i >= rows.size() || std::stoi(rows[i][0]) != static_cast<int>(i))
      throw DataError(fmt::format(
          "{}: run {} is missing from the shards' tables (sweep.shard-*.csv)", o.out, i));
  if (rows.size() != plan.runs.size())
    throw DataError(fmt::format("{}: the shards hold {} rows for {} runs", o.out, rows.size(),
                                plan.runs.size()));
  std::ofstream out(fs::path(o.out) / "sweep.csv");
  for (const auto& table : {header, rows})
    for (const auto& row : table) {
      for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << csvField(row[i]);
      out << "\n";
    }
  if (!o.quiet) std::cout << fmt::format("merged {} runs into {}/sweep.csv\n", rows.size(), o.out);
  plot(o, plan.keys);
  // The report reads each run's summary.json again (the shards' folders are all under --out).
  const std::vector<std::string> figures = sweepFigureColumns(o.figures);
  std::vector<SweepRow> summaries;
  for (const SweepRun& r : plan.runs)
    summaries.push_back(readSweepRow(r, runDir(o, r.index), figures, "no summary.json"));
  report(o, plan, figures, summaries);
  return kExitSuccess;
}

int run(const SweepOptions& o) {
  if (o.jobs < 1) throw ConfigError("-j: expected at least 1 job");
  const SweepPlan plan = planSweep(o.spec);
  fs::create_directories(o.out);
  if (o.merge) return merge(o, plan);
  writePlan(o, plan);
  std::vector<SweepRun> runs = plan.runs;
  std::string table = "sweep.csv";
  if (!o.shard.empty()) {
    const auto [k, n] = parseShard(o.shard);
    runs = shardOf(plan.runs, k, n);
    table = fmt::format("sweep.shard-{}-of-{}.csv", k, n);
  }
  if (!o.quiet)
    std::cout << fmt::format("sweep of {}: {} runs{}, {} at a time, in {}\n", o.config, runs.size(),
                             o.shard.empty() ? ""
                                             : fmt::format(" (shard {} of {} in all)", o.shard,
                                                           plan.runs.size()),
                             o.jobs, o.out)
              << std::flush;
  const std::vector<std::string> figures = sweepFigureColumns(o.figures);
  const std::vector<SweepRow> rows = execute(o, runs, figures);
  writeSweepCsv(fs::path(o.out) / table, plan.keys, figures, rows);
  int ok = 0, errors = 0;
  for (const SweepRow& r : rows) {
    ok += r.outcome == "success";
    errors += r.outcome == "error";
  }
  if (!o.quiet)
    std::cout << fmt::format("{} of {} runs succeeded, {} failed, {} ended without a summary; {}\n",
                             ok, rows.size(), rows.size() - ok - errors, errors,
                             (fs::path(o.out) / table).string());
  if (o.shard.empty()) {
    plot(o, plan.keys);
    report(o, plan, figures, rows);
  }
  return errors ? kExitFailure : kExitSuccess;
}

void addSweepCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a scenario over a grid of --set values and random draws, each run its own "
      "process; a table and a plot of the outcomes (docs/sweeps.md)");
  cmd->add_option("config", o->config, "Scenario YAML, or the name of an installed one")
      ->required()
      ->transform(scenarioArgument());
  cmd->add_option("--grid", o->spec.grids, "KEY=V1,V2,...: every value (repeatable)");
  cmd->add_option("--random", o->spec.random, "N random draws of the --range keys");
  cmd->add_option("--seed", o->spec.seed, "Seed of the random draws")->capture_default_str();
  cmd->add_option("--range", o->spec.ranges, "KEY=LO:HI: drawn uniformly (repeatable)");
  cmd->add_option("--set", o->set, "KEY=VALUE for every run (repeatable)");
  cmd->add_option("-j,--jobs", o->jobs, "Runs at a time")->capture_default_str();
  cmd->add_option("--shard", o->shard, "K/N: run only the K-th of N disjoint slices");
  cmd->add_flag("--merge", o->merge, "Join the shards' tables in --out into sweep.csv");
  cmd->add_option("--figure", o->figures,
                  "A summary.json value to tabulate, as a dotted path (e.g. "
                  "free_excursion_x.RightFoot.min_x_m); the first is plotted (repeatable)");
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--plugin-path", o->pluginPaths, "Extra plugin folder for the runs");
  cmd->add_flag("--quiet", o->quiet, "No progress lines");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(25, addSweepCommand);

}  // namespace mrqp::app
