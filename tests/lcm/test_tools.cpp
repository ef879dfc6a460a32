// The inspection tools: `mrqp inspect`, `mrqp plot` and `scripts/lcm-spy --check`.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/mocap_frame_t.hpp>
#include <nlohmann/json.hpp>
#include <regex>

#include "lcm_test_util.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using testing::TempDir;

const std::string kMrqp = std::string(MRQP_BINARY_DIR) + "/bin/mrqp";
constexpr double kDt = 0.005;

// A 1 s telemetry log of the standing humanoid whose FSM changes state at tick 100, with
// a pushed CoM target so that the second run differs from the first.
// From tick `breakAt` on, the telemetry says the left foot's contact is broken (a contact
// event); -1: never.
void writeLog(const std::filesystem::path& file, double push, int breakAt = -1) {
  auto s = testing::standingScene(kDt);
  LcmLogSink sink(file);
  sink.begin(describeRun(s->world, s->robot, kDt, "standing"));
  TelemetryFrame f;
  for (int k = 0; k < 200; ++k) {
    if (k == 50 && push != 0) {
      Task* com = s->qp->findTask("com");
      const Eigen::Vector3d c =
          s->world.entity(s->robot).data().com() + Eigen::Vector3d(push, 0, 0);
      com->setTarget(c, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    }
    s->qp->tick();
    captureTelemetry(*s->qp, s->robot, k, f);
    if (breakAt >= 0 && k >= breakAt)
      std::erase_if(f.contacts, [](const auto& c) { return c.name == "LeftFoot/ground"; });
    f.fsmState = k < 100 ? "tracking" : "removing LeftFoot/ground";
    f.transitions.clear();
    if (k == 100) f.transitions.push_back("tracking -> removing LeftFoot/ground");
    sink.publish(f);
    s->qp->integrate(kDt);
  }
  sink.end();
}

// Appends malformed messages: a truncated com_t and a mocap frame on the COM channel, and
// three stray bytes on a channel of their own.
void appendMalformed(const std::filesystem::path& file) {
  std::int64_t end = 0;
  {
    LcmLogReader reader(file);
    for (LcmLogEvent e; reader.next(e);) end = e.timestamp;
  }
  lcm::LogFile log(file.string(), "a");
  ASSERT_TRUE(log.good());
  auto write = [&](const std::string& channel, std::vector<std::uint8_t> data) {
    lcm::LogEvent e;
    e.eventnum = 0;
    e.timestamp = end;
    e.channel = channel;
    e.datalen = static_cast<std::int32_t>(data.size());
    e.data = data.data();
    ASSERT_EQ(log.writeEvent(&e), 0);
  };
  mrqp_lcm::com_t com{};
  com.schema_version = 1;
  com.num_vertices = 3;
  com.support_polygon.assign(3, std::vector<double>(2, 0.0));
  std::vector<std::uint8_t> b(static_cast<std::size_t>(com.getEncodedSize()));
  com.encode(b.data(), 0, static_cast<int>(b.size()));
  b.resize(b.size() - 20);
  write("MRQP_COM", b);
  mrqp_lcm::mocap_frame_t m{};
  m.schema_version = 1;
  std::vector<std::uint8_t> mb(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(mb.data(), 0, static_cast<int>(mb.size()));
  write("MRQP_COM", mb);
  write("JUNK", {1, 2, 3});
}

TEST(MrqpInspect, CountsChannelsRatesFailuresAndTheFsmTimeline) {
  TempDir tmp;
  const auto log = tmp / "run.lcmlog";
  writeLog(log, 0);
  appendMalformed(log);
  auto r = testing::runCommand({kMrqp, "inspect", log.string(), "--json"}, 30);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["decode_failures"], 3);
  const auto& ch = j["channels"];
  for (const char* name : {"MRQP_STATE_robot", "MRQP_COMMAND", "MRQP_CONTACTS", "MRQP_TASKS",
                           "MRQP_FSM", "MRQP_SOLVER"}) {
    EXPECT_EQ(ch[name]["messages"], 200) << name;
    EXPECT_EQ(ch[name]["decode_failures"], 0) << name;
    EXPECT_NEAR(ch[name]["rate"].get<double>(), 200.0, 1e-6) << name;
  }
  EXPECT_EQ(ch["MRQP_STATE_robot"]["type"], "entity_state_t");
  EXPECT_EQ(ch["MRQP_COM"]["messages"], 202);
  EXPECT_EQ(ch["MRQP_COM"]["type"], "com_t");
  EXPECT_EQ(ch["MRQP_COM"]["truncated"], 1);
  EXPECT_EQ(ch["MRQP_COM"]["foreign"], 1);
  EXPECT_EQ(ch["JUNK"]["foreign"], 1);
  EXPECT_EQ(ch["MRQP_RUN_INFO"]["messages"], 1);
  EXPECT_EQ(j["run"]["scenario"], "standing");
  EXPECT_EQ(j["run"]["entities"][0]["name"], "robot");
  const auto& t = j["fsm_timeline"];
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0]["what"], "tracking");
  EXPECT_EQ(t[1]["tick"], 100);
  EXPECT_EQ(t[1]["what"], "removing LeftFoot/ground");
  EXPECT_EQ(t[2]["what"], "transition: tracking -> removing LeftFoot/ground");
  EXPECT_NEAR(t[2]["time"].get<double>(), 0.5, 1e-9);

  r = testing::runCommand({kMrqp, "inspect", log.string()}, 30);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3 could not be decoded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 truncated, 1 foreign"), std::string::npos) << r.out;
  // The first message that could not be decoded is named by its byte offset and the reason.
  EXPECT_TRUE(std::regex_search(
      r.out, std::regex("first undecodable: event at byte [0-9]+ on MRQP_COM: byte [0-9]+: ")))
      << r.out;
  EXPECT_NE(r.out.find("FSM timeline:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("entity 0 'robot' (robot, controlled)"), std::string::npos) << r.out;

  { std::ofstream(tmp / "bad.lcmlog") << "not a log at all"; }
  r = testing::runCommand({kMrqp, "inspect", (tmp / "bad.lcmlog").string()}, 30);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not an LCM log"), std::string::npos) << r.err;
}

// LCM reads a file shorter than one event as an empty log: inspect must not call it one.
TEST(MrqpInspect, AFileTooShortToBeALogIsAnErrorNamingIt) {
  TempDir tmp;
  for (const std::string& bytes : {std::string("abc"), std::string()}) {
    const auto file = tmp / fmt::format("short{}.lcmlog", bytes.size());
    { std::ofstream(file, std::ios::binary) << bytes; }
    const auto r = testing::runCommand({kMrqp, "inspect", file.string()}, 30);
    EXPECT_EQ(r.status, 2) << r.out << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_NE(r.err.find(fmt::format("{}: too short to be an LCM log ({} bytes", file.string(),
                                     bytes.size())),
              std::string::npos)
        << r.err;
  }
}

bool haveMatplotlib() {
  for (const char* py : {"python3", "/usr/bin/python3"})
    if (testing::runCommand({py, "-c", "import matplotlib"}, 30).status == 0) return true;
  return false;
}

TEST(MrqpPlot, WritesAPngOfTwoRunsOverlaid) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no python3 with matplotlib (python3-matplotlib)";
  TempDir tmp;
  writeLog(tmp / "a.lcmlog", 0);
  writeLog(tmp / "b.lcmlog", 0.02);
  const auto png = tmp / "plots" / "torques.png";
  auto r = testing::runCommand(
      {kMrqp, "plot", (tmp / "a.lcmlog").string(), "--log", (tmp / "b.lcmlog").string(), "--signal",
       "R_KNEE_P,com.x", "--signal", "contact:LeftFoot/ground.fz,contact:LeftFoot/ground.sensed_fz",
       "--label", "still", "--label", "pushed", "--out", png.string(), "--title", "standing"},
      60);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  ASSERT_TRUE(std::filesystem::exists(png));
  const std::string bytes = testing::readFile(png);
  EXPECT_GT(bytes.size(), 5000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_NE(r.out.find("4 signals x 2 logs"), std::string::npos) << r.out;

  r = testing::runCommand({kMrqp, "plot", (tmp / "a.lcmlog").string(), "--signal", "NO_SUCH_JOINT",
                           "--out", (tmp / "x.png").string()},
                          60);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("has no DoF 'NO_SUCH_JOINT'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("R_KNEE_P"), std::string::npos) << "lists the DoFs: " << r.err;
}

// Overlaid runs are told apart by what they were run with: the --set overrides (from the
// summary.json beside each log) in which they differ label the legend.
TEST(MrqpPlot, LabelsOverlaidRunsByTheirDifferingOverrides) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no python3 with matplotlib (python3-matplotlib)";
  TempDir tmp;
  for (const auto& [dir, mass] : {std::pair{"light", "0.35"}, std::pair{"heavy", "8"}}) {
    std::filesystem::create_directories(tmp / dir);
    writeLog(tmp / dir / "run.lcmlog", 0);
    std::ofstream(tmp / dir / "summary.json")
        << fmt::format(R"({{"overrides": ["sim.backend=bullet", "objects.box.mass={}"]}})", mass);
  }
  const auto r = testing::runCommand({kMrqp, "plot", (tmp / "light/run.lcmlog").string(), "--log",
                                      (tmp / "heavy/run.lcmlog").string(), "--signal", "R_KNEE_P",
                                      "--out", (tmp / "mass.png").string()},
                                     60);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 signal x 2 logs: objects.box.mass=0.35 / objects.box.mass=8"),
            std::string::npos)
      << r.out;
}

// The plot explains its curves: the first log's contact events become labelled lines and its
// FSM phases other than tracking shaded spans (events.csv, kept by --keep-csv, lists what was
// drawn); --no-events leaves them out.
TEST(MrqpPlot, DrawsTheContactEventsAndPhasesOfTheFirstLog) {
  if (!haveMatplotlib()) GTEST_SKIP() << "no python3 with matplotlib (python3-matplotlib)";
  TempDir tmp;
  writeLog(tmp / "a.lcmlog", 0, 150);
  const auto png = tmp / "events.png";
  auto r = testing::runCommand(
      {kMrqp, "plot", (tmp / "a.lcmlog").string(), "--signal",
       "contact:LeftFoot/ground.fz,R_KNEE_P", "--out", png.string(), "--keep-csv"},
      60);
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const auto kept = r.out.find("CSV files kept in ");
  ASSERT_NE(kept, std::string::npos) << r.out;
  std::string dir = r.out.substr(kept + 18);
  dir = dir.substr(0, dir.find('\n'));
  const std::string events = testing::readFile(std::filesystem::path(dir) / "events.csv");
  EXPECT_NE(
      events.find(fmt::format("event,{:.6f},{:.6f},break LeftFoot/ground", 150 * kDt, 150 * kDt)),
      std::string::npos)
      << events;
  EXPECT_NE(events.find(
                fmt::format("phase,{:.6f},{:.6f},removing LeftFoot/ground", 100 * kDt, 199 * kDt)),
            std::string::npos)
      << events;
  EXPECT_EQ(events.find("tracking"), std::string::npos) << "plain tracking is not shaded";
  std::filesystem::remove_all(dir);
  r = testing::runCommand({kMrqp, "plot", (tmp / "a.lcmlog").string(), "--signal", "R_KNEE_P",
                           "--out", (tmp / "plain.png").string(), "--no-events", "--keep-csv"},
                          60);
  ASSERT_EQ(r.status, 0) << r.err;
  dir = r.out.substr(r.out.find("CSV files kept in ") + 18);
  dir = dir.substr(0, dir.find('\n'));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(dir) / "events.csv"));
  std::filesystem::remove_all(dir);
}

TEST(LcmSpyScript, CheckStartsLcmSpyHeadlessAndItFindsTheTypes) {
  if (testing::runCommand({"sh", "-c", "command -v xvfb-run"}, 10).status != 0)
    GTEST_SKIP() << "xvfb-run is missing (packages xvfb xauth)";
  if (testing::runCommand({"sh", "-c", "command -v lcm-spy"}, 10).status != 0)
    GTEST_SKIP() << "lcm-spy is missing (package liblcm-java)";
  const auto r = testing::runCommand({std::string(MRQP_SOURCE_DIR) + "/scripts/lcm-spy", "--check"},
                                     50, {"MRQP_LCMTYPES_JAR=" + std::string(MRQP_LCMTYPES_JAR)});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex("found [0-9]+ LCM types"))) << r.out;
  EXPECT_NE(r.out.find("mrqp_lcm.entity_state_t"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mrqp_lcm.mocap_frame_t"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace mrqp
