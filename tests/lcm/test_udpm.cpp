// Telemetry over real UDP multicast on loopback: the standing humanoid publishes through the
// `lcm` sink while a second process counts and decodes every message.

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <sstream>

#include "lcm_test_util.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using testing::ChildProcess;
using testing::TempDir;

// The values the run itself had at one tick, to compare with what the receiver decoded.
struct Own {
  Eigen::VectorXd q, tau;
  Eigen::Vector3d com, multiCom;
  std::vector<std::pair<std::string, double>> forcesZ;
  int iterations = 0;
  double solve = 0, tickTime = 0, time = 0, demoTime = 0;
  std::string fsm;
};

double hex(const std::string& s) {
  return std::strtod(s.c_str(), nullptr);
}

TEST(LcmUdpm, SecondProcessReceivesEveryMessageWithTheRunsValues) {
  if (auto why = testing::multicastUnavailable()) GTEST_SKIP() << *why;
  TempDir tmp;
  const std::string url = testing::uniqueUdpmUrl(1);
  const std::string prefix = "MRQPT_";
  const int ticks = 400;
  const std::string output = (tmp / "received.txt").string();
  ChildProcess receiver({MRQP_LCM_RECEIVER, url, prefix, output, std::to_string(ticks)});
  ASSERT_TRUE(receiver.started());
  const auto ready = receiver.readLine(15);
  ASSERT_TRUE(ready && *ready == "ready") << "receiver did not start: " << receiver.wait(1).err;

  auto s = testing::standingScene(0.005);
  LcmLiveSink sink(url, prefix);
  sink.begin(describeRun(s->world, s->robot, 0.005, "standing"));
  TelemetryFrame frame;
  std::vector<Own> own;
  for (int k = 0; k < ticks; ++k) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
    captureTelemetry(*s->qp, s->robot, k, frame);
    frame.demoTime = 0.5 * frame.time;
    frame.fsmState = k < ticks / 2 ? "tracking" : "holding";
    frame.transitions.clear();
    if (k == ticks / 2) frame.transitions.push_back("tracking -> holding");
    const Entity& r = s->world.entity(s->robot);
    frame.jointTargets = r.q().tail(r.nv() - 6);
    sink.publish(frame);
    Own o;
    o.q = frame.entities[static_cast<std::size_t>(s->robot)].q;
    o.tau = frame.entities[static_cast<std::size_t>(s->robot)].tau;
    o.com = frame.com;
    o.multiCom = frame.multiCom;
    for (const auto& c : frame.contacts) o.forcesZ.emplace_back(c.name, c.wrench[2]);
    o.iterations = frame.solverIterations;
    o.solve = frame.solveSeconds;
    o.tickTime = frame.tickSeconds;
    o.time = frame.time;
    o.demoTime = frame.demoTime;
    o.fsm = frame.fsmState;
    own.push_back(std::move(o));
    s->qp->integrate(0.005);
    // Loopback UDP drops what the receiver's socket buffer cannot hold: a little pacing
    // keeps a slow CI machine below that (a real run is paced by its control period).
    std::this_thread::sleep_for(std::chrono::microseconds(300));
  }
  sink.end();
  EXPECT_EQ(sink.failures(), 0);
  const testing::ProcessResult rx = receiver.wait(30);
  ASSERT_EQ(rx.status, 0) << rx.err;

  std::map<std::string, long> counts;
  std::map<std::string, long> bad;
  std::map<long, std::vector<std::string>> state, com, contacts, solver, fsm, command;
  long infoLines = 0;
  std::istringstream in(testing::readFile(output));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> w;
    for (std::string t; ls >> t;) w.push_back(t);
    if (w.empty()) continue;
    if (w[0] == "COUNT")
      counts[w[1]] = std::stol(w[2]);
    else if (w[0] == "BAD")
      bad[w[1]] = std::stol(w[2]);
    else if (w[0] == "I")
      ++infoLines;
    else {
      const long tick = std::stol(w[1]);
      auto& table = w[0] == "S"   ? state
                    : w[0] == "C" ? com
                    : w[0] == "W" ? contacts
                    : w[0] == "V" ? solver
                    : w[0] == "F" ? fsm
                                  : command;
      if (w[0] == "T") continue;
      EXPECT_TRUE(table.emplace(tick, w).second) << "tick " << tick << " received twice: " << line;
    }
  }

  // Counts: exactly what the sink sent, on every channel; nothing failed to decode.
  EXPECT_TRUE(bad.empty()) << bad.size() << " channels had decode failures";
  EXPECT_EQ(counts, sink.encoder().counts());
  for (const char* ch : {"STATE_robot", "COMMAND", "CONTACTS", "COM", "TASKS", "FSM", "SOLVER"})
    EXPECT_EQ(counts[prefix + ch], ticks) << ch;
  EXPECT_GE(counts[prefix + "RUN_INFO"], 1);
  EXPECT_EQ(infoLines, counts[prefix + "RUN_INFO"]);
  EXPECT_EQ(counts.count(prefix + "STATE_ground"), 0u) << "the ground has no DoF: no state channel";

  // Values: bit for bit those of the run.
  ASSERT_EQ(state.size(), static_cast<std::size_t>(ticks));
  for (long k : {0L, 1L, 199L, 200L, 399L}) {
    const Own& o = own[static_cast<std::size_t>(k)];
    const auto& sw = state.at(k);
    ASSERT_EQ(sw[2], "robot");
    const int nq = std::stoi(sw[3]);
    ASSERT_EQ(nq, o.q.size());
    for (int i = 0; i < nq; ++i)
      EXPECT_EQ(hex(sw[static_cast<std::size_t>(4 + i)]), o.q[i]) << "q " << i << " tick " << k;
    const int nv = std::stoi(sw[static_cast<std::size_t>(4 + nq)]);
    ASSERT_EQ(nv, o.tau.size());
    for (int i = 0; i < nv; ++i)
      EXPECT_EQ(hex(sw[static_cast<std::size_t>(5 + nq + i)]), o.tau[i])
          << "tau " << i << " tick " << k;
    EXPECT_EQ(hex(sw[static_cast<std::size_t>(5 + nq + nv)]), o.time);
    EXPECT_EQ(hex(sw[static_cast<std::size_t>(6 + nq + nv)]), o.demoTime);
    const auto& cw = com.at(k);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(hex(cw[static_cast<std::size_t>(2 + i)]), o.com[i]);
      EXPECT_EQ(hex(cw[static_cast<std::size_t>(5 + i)]), o.multiCom[i]);
    }
    EXPECT_GE(std::stoi(cw[8]), 4) << "support polygon of two soles";
    const auto& ww = contacts.at(k);
    ASSERT_EQ(std::stoul(ww[2]), o.forcesZ.size());
    for (std::size_t c = 0; c < o.forcesZ.size(); ++c) {
      EXPECT_EQ(ww[3 + 2 * c], o.forcesZ[c].first);
      EXPECT_EQ(hex(ww[4 + 2 * c]), o.forcesZ[c].second);
    }
    const auto& vw = solver.at(k);
    EXPECT_EQ(std::stoi(vw[2]), 0) << "optimal";
    EXPECT_EQ(std::stoi(vw[3]), o.iterations);
    EXPECT_EQ(hex(vw[4]), o.solve);
    EXPECT_EQ(hex(vw[5]), o.tickTime);
    EXPECT_EQ(fsm.at(k)[3], o.fsm);
    EXPECT_EQ(std::stoi(fsm.at(k)[2]), k == ticks / 2 ? 1 : 0);
    EXPECT_EQ(std::stoi(command.at(k)[2]), 6) << "commands start after the floating base";
  }
}

}  // namespace
}  // namespace mrqp
