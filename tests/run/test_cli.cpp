// The mrqp command line: --quiet, --plugin-path of run and render, an unknown command, and
// the doc `mrqp qp --help` names. Each runs the built binary and reads its exit status,
// stdout and stderr apart.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace fs = std::filesystem;

namespace mrqp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const fs::path kConfigs = fs::path(MRQP_SOURCE_DIR) / "configs";

struct Result {
  int status = -1;
  std::string out, err;
};

// A folder of its own under the temporary directory, removed at the end of the test.
struct TempFolder {
  fs::path path;
  explicit TempFolder(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// Runs `mrqp ARGS` through the shell (in `cwd` when given).
Result mrqp(const std::string& args, const fs::path& errFile, const fs::path& cwd = {}) {
  std::string cmd = std::string(MRQP_BIN) + " " + args + " 2>'" + errFile.string() + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  Result r;
  std::array<char, 4096> buf{};
  FILE* p = popen(cmd.c_str(), "r");
  while (p && fgets(buf.data(), static_cast<int>(buf.size()), p)) r.out += buf.data();
  const int status = p ? pclose(p) : -1;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream err;
  err << std::ifstream(errFile).rdbuf();
  r.err = err.str();
  return r;
}

// With its output redirected to a file, a run's lines are there as they are printed, not only
// at exit: the run is killed (no flushing at exit) after a few seconds of a longer scenario.
TEST(CliProgress, LinesReachAFileWhileTheRunGoesOn) {
  TempFolder tmp("mrqp_cli_progress");
  const fs::path log = tmp.path / "run.txt";
  const std::string cmd = "timeout -s KILL 5 " + std::string(MRQP_BIN) + " run '" +
                          (kConfigs / "box_lift.yaml").string() + "' --no-snapshots --out '" +
                          (tmp.path / "out").string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + 9) << "the box lift ended within 5 s";
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("running 'box_lift'"));
  EXPECT_THAT(text.str(), HasSubstr("/ 40.00 s   base")) << "a progress line: " << text.str();
}

// --video and the report: a short stand leaves video.mp4 and report.html (said on stdout),
// --no-report leaves none; an odd frame size is refused naming the key; a video that cannot be
// written ends the video, not the run, and the run's events say why.
TEST(CliVideoAndReport, OutputsAreWrittenSaidAndRefusedClearly) {
  TempFolder tmp("mrqp_cli_video");
  const std::string stand = "run " + (kConfigs / "stand.yaml").string() +
                            " --no-snapshots --set duration=0.5 --set video.width=160 --set "
                            "video.height=120";
  Result r = mrqp(stand + " --video --out " + (tmp.path / "a").string(), tmp.path / "err");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("  video: " + (tmp.path / "a" / "video.mp4").string()));
  EXPECT_THAT(r.out, HasSubstr("  report: " + (tmp.path / "a" / "report.html").string()));
  EXPECT_GT(fs::file_size(tmp.path / "a" / "video.mp4"), 1000u);
  EXPECT_GT(fs::file_size(tmp.path / "a" / "report.html"), 1000u);

  r = mrqp(stand + " --no-report --out " + (tmp.path / "b").string(), tmp.path / "err");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_FALSE(fs::exists(tmp.path / "b" / "report.html"));
  EXPECT_FALSE(fs::exists(tmp.path / "b" / "video.mp4"));

  r = mrqp(stand + " --video --set video.width=161 --out " + (tmp.path / "c").string(),
           tmp.path / "err");
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("video.width"));
  EXPECT_THAT(r.err, HasSubstr("H.264 needs an even width and height"));

  // A folder named video.mp4 stands where the file would go.
  fs::create_directories(tmp.path / "d" / "video.mp4");
  r = mrqp(stand + " --video --out " + (tmp.path / "d").string(), tmp.path / "err");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  std::stringstream summary;
  summary << std::ifstream(tmp.path / "d" / "summary.json").rdbuf();
  EXPECT_THAT(summary.str(), HasSubstr("video not written: "));
  EXPECT_THAT(summary.str(), HasSubstr("video.mp4"));
}

// Durations and periods no run can have, and output folders that cannot be made, are input
// errors naming the key or the folder (exit 2), not a run that "succeeds" in 0 s or an
// internal error.
TEST(CliBadRuns, ImpossibleDurationsAndOutputFoldersAreNamed) {
  TempFolder tmp("mrqp_cli_bad_runs");
  const std::string stand = "run " + (kConfigs / "stand.yaml").string() + " --no-snapshots";
  const std::string out = " --out " + (tmp.path / "out").string();
  for (const auto& [set, expected] : std::vector<std::pair<std::string, std::string>>{
           {"duration=.inf", "duration: expected a finite number, got .inf"},
           {"duration=1e300", "duration: expected a number in (0, 86400], got 1e+300"},
           {"sim.dt=1e-300", "sim.dt: expected a number in [1e-06, 0.1], got 1e-300"},
           {"duration=0.001",
            "the controller period (0.005 s) is longer than the scenario's "
            "duration (0.001 s)"}}) {
    const Result r = mrqp(stand + out + " --set " + set, tmp.path / "err");
    EXPECT_EQ(r.status, 2) << set << ": " << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr(expected)) << set;
    EXPECT_THAT(r.err, Not(HasSubstr("internal error"))) << set;
  }
  { std::ofstream(tmp.path / "a_file") << "x"; }
  for (const fs::path& bad : {tmp.path / "a_file", tmp.path / "a_file" / "under"}) {
    const Result r = mrqp(stand + " --set duration=0.1 --out " + bad.string(), tmp.path / "err");
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out << r.err;
    EXPECT_THAT(r.err, HasSubstr("--out " + bad.string() + ": cannot create the output folder"));
    EXPECT_THAT(r.err, Not(HasSubstr("internal error")));
  }
}

// An events file that makes a contact already holding, or names a surface the object lacks, is
// refused at load naming its own line (the run failed 25 s later, or blamed <retargeting>).
TEST(CliBadRuns, EventsFileContradictionsAreNamedOnTheirLine) {
  TempFolder tmp("mrqp_cli_events");
  const fs::path demos = fs::path(MRQP_SOURCE_DIR) / "demos";
  std::stringstream text;
  text << std::ifstream(demos / "box_lift.events.yaml").rdbuf();
  const std::string good = text.str();
  const std::string secondBreak = "  - {time: 5.000, type: break";
  ASSERT_NE(good.find(secondBreak), std::string::npos);
  std::string dup = good;
  dup.insert(dup.find(secondBreak),
             "  - {time: 4.800, type: make, pair: robot-object, link: LeftHand, object: box, "
             "surface: Left}\n");
  std::string surf = good;
  surf.replace(surf.find("surface: Left}"), 14, "surface: Lefty}");
  for (const auto& [name, body, expected] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"dup", dup,
            "dup.events.yaml:13:5: 'make robot-object LeftHand/box:Left at 4.8 s' makes a "
            "contact that already holds (made "},
           {"surf", surf,
            "surf.events.yaml:11:5: box has no surface 'Lefty' for this contact event (surfaces: "
            "Left, Right"}}) {
    const fs::path file = tmp.path / (name + ".events.yaml");
    std::ofstream(file) << body;
    const Result r = mrqp("run " + (kConfigs / "box_lift.yaml").string() +
                              " --no-snapshots --set demonstration.events=" + file.string() +
                              " --out " + (tmp.path / "out").string(),
                          tmp.path / "err");
    EXPECT_EQ(r.status, 2) << name << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(expected)) << name;
  }
}

// YAML values that are not finite numbers are refused where they enter, naming the key (an
// infinite ground friction used to run), and a retargeting map whose hand follows a segment
// the demonstration's mapping left out is refused naming both.
TEST(CliBadRuns, NonFiniteValuesAndMissingSegmentsAreNamed) {
  TempFolder tmp("mrqp_cli_nonfinite");
  const std::string stand = "run " + (kConfigs / "stand.yaml").string() + " --no-snapshots --out " +
                            (tmp.path / "out").string();
  for (const auto& [kv, expected] : std::vector<std::pair<std::string, std::string>>{
           {"sim.ground_friction=.inf", "sim.ground_friction: expected a finite number, got .inf"},
           {"sim.ground_friction=1e999", "sim.ground_friction: expected a number, got '1e999'"},
           {"controller.dt=.nan", "controller.dt: expected a number, got NaN"}}) {
    const Result r = mrqp(stand + " --set " + kv, tmp.path / "err");
    EXPECT_EQ(r.status, 2) << kv << ": " << r.err;
    EXPECT_THAT(r.err, HasSubstr(expected)) << kv;
  }
  std::ifstream in(fs::path(MRQP_SOURCE_DIR) / "demos/xsens23.mapping.yaml");
  std::ofstream mapping(tmp.path / "no_left_hand.mapping.yaml");
  for (std::string line; std::getline(in, line);)
    if (line != "  LeftHand: LeftHand") mapping << line << "\n";
  mapping.close();
  const Result r = mrqp("run " + (kConfigs / "box_lift.yaml").string() +
                            " --no-snapshots --set demonstration.source.mapping=" +
                            (tmp.path / "no_left_hand.mapping.yaml").string() + " --out " +
                            (tmp.path / "out").string(),
                        tmp.path / "err");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("demonstration.source: the demonstration has no LeftHand segment, "
                               "which the retargeting map's LeftHand follows"));
}

// mrqp model --q: a value that is not a finite number, or outside the joint's range, is an
// input error naming it (it used to print a NaN CoM, or a configuration the robot cannot take).
TEST(CliModel, QValuesAreFiniteAndWithinTheJointsRange) {
  TempFolder tmp("mrqp_cli_model");
  const std::string robot =
      "model " + (fs::path(MRQP_SOURCE_DIR) / "models/mrqp_humanoid/robot.yaml").string();
  const Result ok = mrqp(robot + " --q R_KNEE_P=1", tmp.path / "err");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("with --q"));
  EXPECT_THAT(ok.out, Not(HasSubstr("nan")));
  for (const auto& [q, expected] : std::vector<std::pair<std::string, std::string>>{
           {"R_KNEE_P=nan", "--q: 'R_KNEE_P=nan': value is not a finite number"},
           {"R_KNEE_P=inf", "--q: 'R_KNEE_P=inf': value is not a finite number"},
           {"R_KNEE_P=1x", "--q: 'R_KNEE_P=1x': value is not a number"},
           {"R_KNEE_P=9",
            "--q: 'R_KNEE_P=9': 9 is outside the range of joint 'R_KNEE_P', [0, 2.6]"}}) {
    const Result r = mrqp(robot + " --q " + q, tmp.path / "err");
    EXPECT_EQ(r.status, 2) << q << ": " << r.out;
    EXPECT_THAT(r.err, HasSubstr(expected)) << q;
  }
}

// A recording as a user brings it: `mrqp mapping --propose` writes a mapping that loads,
// `mrqp mocap-info` prints the soles through it, and a file of another rig's names is refused
// by mocap-play (it used to send frames with no segment) pointing at --propose.
TEST(CliRecordings, ProposeInspectAndRefuseAnUnmappedRig) {
  TempFolder tmp("mrqp_cli_recordings");
  const fs::path demo = fs::path(MRQP_SOURCE_DIR) / "demos/box_lift.bvh";
  const Result p =
      mrqp("mapping --propose " + demo.string() + " --out " + (tmp.path / "m.yaml").string(),
           tmp.path / "err");
  EXPECT_EQ(p.status, 0) << p.err;
  EXPECT_THAT(p.err, HasSubstr("orientation offsets from frame 0, an N-pose"));
  const Result info = mrqp("mocap-info " + demo.string() + " --mapping " +
                               (tmp.path / "m.yaml").string() + " --every 5 --grips",
                           tmp.path / "err");
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("LeftFoot"));
  EXPECT_THAT(info.out, HasSubstr("RightGripper"));
  EXPECT_THAT(info.out, HasSubstr("segments: Pelvis, L5"));
  EXPECT_THAT(info.out, Not(HasSubstr("nan")));
  // The demonstration under another rig's names.
  std::stringstream text;
  text << std::ifstream(demo).rdbuf();
  std::string renamed = text.str();
  for (const std::string key : {"JOINT ", "ROOT "})
    for (std::size_t at = 0; (at = renamed.find(key, at)) != std::string::npos; at += key.size())
      renamed.insert(at + key.size(), "X_");
  std::ofstream(tmp.path / "other.bvh") << renamed;
  const Result play = mrqp("mocap-play " + (tmp.path / "other.bvh").string() +
                               " --no-realtime --url 'udpm://239.255.76.67:7698?ttl=0' --quiet",
                           tmp.path / "err");
  EXPECT_EQ(play.status, 2);
  EXPECT_THAT(play.err, HasSubstr("no joint of the file"));
  EXPECT_THAT(play.err, HasSubstr("mrqp mapping --propose"));
}

// SIGINT during `mrqp run`: the run stops at the next tick, writes summary.json marked
// interrupted (never one that looks complete) and a readable LCM log, and exits 130. While it
// runs, a second run into the same --out is refused (a lock), not interleaved with it.
TEST(CliInterrupt, SigintLeavesMarkedOutputsAndTheFolderIsLockedMeanwhile) {
  TempFolder tmp("mrqp_cli_interrupt");
  const fs::path out = tmp.path / "out";
  const std::string config = (kConfigs / "box_lift.yaml").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout)) std::_Exit(126);
    ::execl(MRQP_BIN, MRQP_BIN, "run", config.c_str(), "--no-snapshots", "--out", out.c_str(),
            "--set", "telemetry=[{type: lcm-log}]", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Running once its log exists (the observers began), and a second more.
  for (int i = 0; i < 300 && !fs::exists(out / "run.lcmlog"); ++i) ::usleep(100000);
  ASSERT_TRUE(fs::exists(out / "run.lcmlog"));
  ::usleep(1000000);
  const Result second = mrqp("run " + (kConfigs / "stand.yaml").string() +
                                 " --no-snapshots --set duration=0.1 --out " + out.string(),
                             tmp.path / "err");
  EXPECT_EQ(second.status, 2) << second.out << second.err;
  EXPECT_THAT(second.err,
              HasSubstr("another mrqp run is writing there (pid " + std::to_string(pid) + ")"));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  std::stringstream summary;
  summary << std::ifstream(out / "summary.json").rdbuf();
  EXPECT_THAT(summary.str(), HasSubstr("\"reason\": \"interrupted\""));
  EXPECT_THAT(summary.str(), HasSubstr("\"success\": false"));
  const Result inspect = mrqp("inspect " + (out / "run.lcmlog").string(), tmp.path / "err");
  EXPECT_EQ(inspect.status, 0) << inspect.err;
  EXPECT_THAT(inspect.out, Not(HasSubstr("truncated")));
  // Once it ended, the folder is free again.
  const Result after = mrqp("run " + (kConfigs / "stand.yaml").string() +
                                " --no-snapshots --quiet --set duration=0.1 --out " + out.string(),
                            tmp.path / "err");
  EXPECT_EQ(after.status, 0) << after.err;
}

TEST(CliQuiet, RunPrintsNothingOnSuccessAndOnlyTheReasonOnFailure) {
  TempFolder tmp("mrqp_cli_quiet");
  const std::string stand = (kConfigs / "stand.yaml").string();
  Result ok = mrqp("run " + stand + " --out " + (tmp.path / "ok").string() +
                       " --no-snapshots --set duration=0.2 --quiet",
                   tmp.path / "err");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_EQ(ok.out, "");
  EXPECT_EQ(ok.err, "");
  EXPECT_TRUE(fs::exists(tmp.path / "ok/summary.json"));

  Result fell =
      mrqp("run " + stand + " --out " + (tmp.path / "fell").string() +
               " --no-snapshots --quiet --set duration=2 --set 'disturbances=[{time: 0.2, "
               "duration: 0.4, force: [500, 0, 0]}]'",
           tmp.path / "err");
  EXPECT_EQ(fell.status, 1) << fell.err;
  EXPECT_EQ(fell.out, "");
  EXPECT_THAT(fell.err, HasSubstr("mrqp run: fell at t = "));
  EXPECT_EQ(std::count(fell.err.begin(), fell.err.end(), '\n'), 1) << fell.err;
}

// A plugin whose registration throws (or is null) took `mrqp plugins` and `mrqp run` down with
// a signal: now `plugins` lists the rest and names it (exit 2), `run` refuses naming it, or,
// with plugin_errors: skip, runs and says so in the summary.
TEST(CliPluginPath, ABadPluginIsNamedAndTheOthersStillLoad) {
  const fs::path good = TEST_PLUGIN_GOOD_DIR;
  if (good.empty()) GTEST_SKIP() << "tests/plugin is not built (MRQP_SKIP_TEST_DIRS)";
  const fs::path bad = good.parent_path() / "throw", null = good.parent_path() / "nullreg";
  TempFolder tmp("mrqp_cli_bad_plugin");
  const Result plugins = mrqp("plugins --plugin-path " + bad.string() + " --plugin-path " +
                                  null.string() + " --plugin-path " + good.string(),
                              tmp.path / "err");
  EXPECT_EQ(plugins.status, 2) << plugins.err;
  EXPECT_THAT(plugins.err, HasSubstr("libmrqp_plugin_test_throw.so: plugin 'test_throw' failed "
                                     "while registering its types: cannot find my calibration"));
  EXPECT_THAT(plugins.err, HasSubstr("libmrqp_plugin_test_nullreg.so: plugin 'test_nullreg' has "
                                     "no registration function"));
  EXPECT_THAT(plugins.out, HasSubstr("test-echo"));
  EXPECT_THAT(plugins.out, HasSubstr("dense-active-set"));
  EXPECT_THAT(plugins.out, Not(HasSubstr("test-half-registered")));
  const std::string run =
      "run " + (kConfigs / "stand.yaml").string() + " --out " + (tmp.path / "run").string() +
      " --no-snapshots --quiet --set duration=0.02 --plugin-path " + bad.string();
  const Result refused = mrqp(run, tmp.path / "err");
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_THAT(refused.err, HasSubstr("plugin 'test_throw' failed while registering its types"));
  const Result skipped = mrqp(run + " --set plugin_errors=skip", tmp.path / "err");
  EXPECT_EQ(skipped.status, 0) << skipped.err;
  std::stringstream summary;
  summary << std::ifstream(tmp.path / "run/summary.json").rdbuf();
  EXPECT_THAT(summary.str(), HasSubstr("plugin library skipped (plugin_errors: skip): plugin "
                                       "library "));
}

TEST(CliPluginPath, RunAndRenderFindASolverInAPluginPathFolder) {
  const fs::path plugins = TEST_PLUGIN_GOOD_DIR;
  if (plugins.empty()) GTEST_SKIP() << "tests/plugin is not built (MRQP_SKIP_TEST_DIRS)";
  TempFolder tmp("mrqp_cli_plugin_path");
  const std::string run = "run " + (kConfigs / "stand.yaml").string() + " --out " +
                          (tmp.path / "run").string() +
                          " --no-snapshots --quiet --set duration=0.02 --set "
                          "'controller.solver={type: test-echo}'";
  // Without the folder the type is unknown, and the message says where plugins are found.
  Result missing = mrqp(run, tmp.path / "err");
  EXPECT_EQ(missing.status, 2) << missing.err;
  EXPECT_THAT(missing.err, HasSubstr("unknown solver type 'test-echo'"));
  EXPECT_THAT(missing.err, HasSubstr("MRQP_PLUGIN_PATH"));
  EXPECT_THAT(missing.err, HasSubstr("plugin_paths:"));
  // Relative to the working directory, not to the scenario's folder.
  Result found = mrqp(run + " --plugin-path " + plugins.filename().string(), tmp.path / "err",
                      plugins.parent_path());
  EXPECT_NE(found.status, 2) << found.err;
  EXPECT_THAT(found.err, Not(HasSubstr("unknown solver type")));
  EXPECT_TRUE(fs::exists(tmp.path / "run/summary.json"));

  Result render = mrqp("render " + (kConfigs / "stand.yaml").string() + " --time 0 --out " +
                           (tmp.path / "render").string() + " --plugin-path " + plugins.string() +
                           " --set 'controller.solver={type: test-echo}'",
                       tmp.path / "err");
  EXPECT_EQ(render.status, 0) << render.err;
  EXPECT_THAT(render.out, HasSubstr(".png"));
}

TEST(CliUnknownCommand, IsNamedWithExitStatus2) {
  TempFolder tmp("mrqp_cli_unknown");
  Result r = mrqp("frobnicate --out x", tmp.path / "err");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("unknown command 'frobnicate'"));
  EXPECT_THAT(r.err, HasSubstr("run"));  // lists the commands there are
  Result help = mrqp("--help", tmp.path / "err");
  EXPECT_EQ(help.status, 0) << help.err;
}

TEST(CliQpHelp, NamesADocThatHasTheQpFileSection) {
  TempFolder tmp("mrqp_cli_qp_help");
  Result r = mrqp("qp --help", tmp.path / "err");
  ASSERT_EQ(r.status, 0) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("docs/[a-z_]+\\.md"))) << r.out;
  const fs::path doc = fs::path(MRQP_SOURCE_DIR) / m.str();
  ASSERT_TRUE(fs::is_regular_file(doc)) << doc;
  std::stringstream text;
  text << std::ifstream(doc).rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("\n## QP files"));
  EXPECT_THAT(r.out, HasSubstr("section QP files"));
}

}  // namespace
}  // namespace mrqp
