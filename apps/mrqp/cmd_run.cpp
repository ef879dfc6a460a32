// `mrqp run CONFIG`: a scenario in closed loop with a physics simulator, with progress, a
// summary, snapshots and summary.json in --out. Exit 0 on success, 1 on failure, 2 on bad input.

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>

#include "command.hpp"
#include "mrqp/error.hpp"
#include "mrqp/run/report.hpp"
#include "mrqp/run/run.hpp"

namespace mrqp::app {
namespace {

struct RunCommandOptions {
  std::string config;
  std::vector<std::string> set;
  std::vector<std::string> pluginPaths;
  std::string out;
  std::string backend;
  bool quiet = false, noSnapshots = false, video = false, noReport = false;
  double dumpQpAt = -1;
  bool live = false;
  std::string liveUrl, liveChannel = "MRQP_MOCAP";
};

// SIGINT / SIGTERM: the run stops at the next tick and writes its outputs, marked interrupted.
// A second signal does what it does by default (SA_RESETHAND), for a run that must die now.
std::atomic<bool> gInterrupted{false};

void onSignal(int) {
  gInterrupted.store(true);
}

void catchInterruptions() {
  struct sigaction sa {};
  sa.sa_handler = &onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// One run per output folder at a time: an flock on <out>/.mrqp-run.lock, released by the
// kernel however the run ends (no stale lock). Returns the descriptor, held until exit.
int lockOutput(const std::filesystem::path& out) {
  const std::filesystem::path file = out / ".mrqp-run.lock";
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw ConfigError(fmt::format("--out {}: cannot create {}", out.string(), file.string()));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    std::string pid;
    std::ifstream(file) >> pid;
    ::close(fd);
    throw ConfigError(fmt::format(
        "--out {}: another mrqp run is writing there (pid {}); choose another folder or wait",
        out.string(), pid.empty() ? "unknown" : pid));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) {
    const ssize_t written = ::write(fd, pid.data(), pid.size());
    (void)written;  // the pid is only a hint for the message above
  }
  return fd;
}

int run(const RunCommandOptions& o) {
  std::vector<std::string> set = o.set;
  if (!o.backend.empty()) set.push_back("sim.backend=" + o.backend);
  if (o.live) {
    // The demonstration's frames from LCM (e.g. `mrqp mocap-play demos/box_lift.bvh`); the
    // events and the retargeting map stay those of the config.
    std::string source = "demonstration.source={type: lcm, channel: '" + o.liveChannel + "'";
    if (!o.liveUrl.empty()) source += ", url: '" + o.liveUrl + "'";
    set.push_back(source + "}");
    if (!o.quiet)
      std::cout << fmt::format("live: waiting for mocap frames on channel {} ({})\n", o.liveChannel,
                               o.liveUrl.empty() ? "LCM_DEFAULT_URL or LCM's default" : o.liveUrl);
  }
  auto scenario = loadScenario(o.config, set, {o.pluginPaths.begin(), o.pluginPaths.end()});
  if (o.video) scenario->video().enabled = true;
  const std::filesystem::path out = o.out.empty() ? std::filesystem::path("out") / scenario->name()
                                                  : std::filesystem::path(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out))
    throw ConfigError(fmt::format("--out {}: cannot create the output folder there ({})",
                                  out.string(), ec ? ec.message() : "a file is in the way"));
  const int lock = lockOutput(out);
  (void)lock;  // held until the process exits
  catchInterruptions();
  RunOptions ro;
  ro.out = out;
  ro.interrupt = &gInterrupted;
  ro.log = o.quiet ? nullptr : &std::cout;
  ro.snapshots = !o.noSnapshots;
  if (o.dumpQpAt >= 0) ro.dumpQpAt = o.dumpQpAt;
  if (!o.quiet)
    std::cout << fmt::format(
        "running '{}' for {:.2f} s with {} (controller {:.1f} ms, physics {:.1f} ms), output in "
        "{}\n",
        scenario->name(), scenario->duration(), scenario->sim().backend,
        1000 * scenario->controller().options().dt, 1000 * scenario->sim().dt, out.string());
  RunSummary summary = runScenario(*scenario, ro);
  summary.overrides = set;
  writeSummary(out / "summary.json", summary);
  bool report = scenario->report().enabled && !o.noReport;
  try {
    if (report) writeRunReport(out / "report.html", summary);
  } catch (const Error& e) {
    std::cerr << "mrqp run: no report: " << e.what() << "\n";  // the run's outcome stands
    report = false;
  }
  if (!o.quiet) {
    printSummary(std::cout, summary);
    std::cout << "  summary: " << (out / "summary.json").string() << "\n";
    if (!summary.video.empty()) std::cout << "  video: " << summary.video << "\n";
    if (report) std::cout << "  report: " << (out / "report.html").string() << "\n";
  } else if (!summary.success) {
    std::cerr << "mrqp run: " << summary.reason << "\n";  // quiet: only why it failed
  }
  if (summary.reason == "interrupted") return kExitInterrupted;
  return summary.success ? kExitSuccess : kExitFailure;
}

void addRunCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run a scenario (configs/*.yaml) in closed loop with a physics simulator");
  cmd->add_option("config", o->config, "Scenario YAML (e.g. configs/stand.yaml)")
      ->required()
      ->transform(scenarioArgument());
  cmd->add_option(
      "--set", o->set,
      "Override a config key, e.g. --set sim.backend=ode --set objects.box.mass=8 (repeatable)");
  cmd->add_option(
      "--plugin-path", o->pluginPaths,
      "Extra folder to search for plugins, like plugin_paths: in the YAML (repeatable)");
  cmd->add_option("--out", o->out, "Output folder (default out/<scenario>)");
  cmd->add_option("--backend", o->backend, "Shorthand for --set sim.backend=...")
      ->check(CLI::IsMember({"bullet", "ode"}));
  cmd->add_option(
      "--dump-qp", o->dumpQpAt,
      "Also write the QP of the tick at this time (s) to --out (a failing QP is always written)");
  cmd->add_flag(
      "--live", o->live,
      "Take the demonstration's frames from LCM (mrqp mocap-play, or a live mocap system) "
      "instead of the config's file");
  cmd->add_option("--live-url", o->liveUrl, "LCM URL for --live (default: LCM_DEFAULT_URL)");
  cmd->add_option("--live-channel", o->liveChannel, "Channel of the mocap frames for --live")
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet,
                "Print nothing on success (on failure only the reason, on stderr)");
  cmd->add_flag("--no-snapshots", o->noSnapshots, "Skip rendering PNG snapshots");
  cmd->add_flag("--video", o->video,
                "Also render the whole run into --out/video.mp4 (H.264; settings: video: in the "
                "YAML)");
  cmd->add_flag("--no-report", o->noReport, "Do not write --out/report.html");
  cmd->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace

MRQP_COMMAND(20, addRunCommand);

}  // namespace mrqp::app
