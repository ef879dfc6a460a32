// Telemetry capture from the controller, its LCM encoding (memq://, in one process), the
// sink plugins and their errors, and the log sink.

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_event_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <thread>

#include "allocation_counter.hpp"
#include "lcm_test_util.hpp"
#include "mrqp/control/support_polygon.hpp"
#include "mrqp/lcm/async_writer.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/lcm_sinks.hpp"
#include "scenes.hpp"

namespace mrqp {
namespace {

using testing::TempDir;

constexpr double kDt = 0.005;

// The standing humanoid holding a 3 kg box between its hands.
std::unique_ptr<testing::Scene> boxScene() {
  return testing::boxHoldScene(kDt);
}

TEST(TelemetryCapture, DescribesEveryEntityWithItsDofNames) {
  auto s = testing::standingScene(kDt);
  const TelemetryInfo info = describeRun(s->world, s->robot, kDt, "standing");
  EXPECT_EQ(info.scenario, "standing");
  EXPECT_EQ(info.dt, kDt);
  EXPECT_EQ(info.robot, s->robot);
  ASSERT_EQ(info.entities.size(), 2u);
  const auto& r = info.entities[static_cast<std::size_t>(s->robot)];
  EXPECT_EQ(r.name, "robot");
  EXPECT_EQ(r.kind, "robot");
  EXPECT_EQ(r.nv, s->world.entity(s->robot).nv());
  EXPECT_EQ(r.nq, r.nv + 1);
  ASSERT_EQ(r.dofNames.size(), static_cast<std::size_t>(r.nv));
  EXPECT_EQ(r.dofNames[0], "root.vx");
  EXPECT_EQ(r.dofNames[6], s->world.entity(s->robot).model().dofName(6));
  EXPECT_EQ(info.entities[static_cast<std::size_t>(s->ground)].kind, "environment");
  EXPECT_EQ(info.entities[static_cast<std::size_t>(s->ground)].nv, 0);
}

TEST(TelemetryCapture, FillsStateForcesComPolygonTasksAndSolverStats) {
  auto s = testing::standingScene(kDt);
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
  TelemetryFrame f;
  captureTelemetry(*s->qp, s->robot, 7, f);
  const Entity& r = s->world.entity(s->robot);
  EXPECT_EQ(f.tick, 7);
  EXPECT_EQ(f.time, s->world.time());
  ASSERT_EQ(f.entities.size(), 2u);
  EXPECT_EQ(f.entities[0].q, r.q());
  EXPECT_EQ(f.entities[0].v, r.v());
  EXPECT_EQ(f.entities[0].qdd, r.qdd());
  EXPECT_EQ(f.entities[0].tau, r.tau());
  EXPECT_EQ(f.entities[1].q.size(), 0);

  // Standing still: the soles carry the robot's weight.
  ASSERT_EQ(f.contacts.size(), 2u);
  EXPECT_EQ(f.contacts[0].name, "LeftFoot/ground");
  double fz = 0;
  for (const auto& c : f.contacts) {
    EXPECT_EQ(c.wrench, s->qp->contactWrench(&c - f.contacts.data()));
    fz += c.wrench[2];
  }
  EXPECT_NEAR(fz, r.mass() * 9.81, 0.02 * r.mass() * 9.81);
  EXPECT_EQ(f.contacts[0].point, s->world.contactKinematics(0).frameA.translation());

  EXPECT_EQ(f.com, r.data().com());
  EXPECT_EQ(f.multiCom, f.com) << "no object touches the robot";
  EXPECT_LT((f.comReference - f.com).norm(), 1e-6) << "the CoM task latched the current CoM";
  ASSERT_GE(f.supportPolygon.size(), 4u);
  EXPECT_GT(polygonMargin(f.supportPolygon, f.com.head<2>()), 0.01);

  ASSERT_EQ(f.tasks.size(), 2u);
  EXPECT_EQ(f.tasks[0].name, "com");
  EXPECT_EQ(f.tasks[0].error.size(), 3);
  EXPECT_EQ(f.tasks[1].name, "posture");
  EXPECT_EQ(f.tasks[1].error, s->qp->tasks()[1]->error());
  EXPECT_EQ(f.tasks[1].errorSpeed, s->qp->tasks()[1]->errorSpeed());

  EXPECT_EQ(f.solverStatus, QpStatus::Optimal);
  EXPECT_EQ(f.solverIterations, s->qp->lastReport().iterations);
  EXPECT_GT(f.solveSeconds, 0);
  EXPECT_GE(f.tickSeconds, f.solveSeconds);
}

TEST(TelemetryCapture, MultiRobotComAddsTheCarriedBoxAndTheTaskReferenceFollowsIt) {
  auto s = boxScene();
  ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal) << s->qp->lastReport().failure;
  TelemetryFrame f;
  captureTelemetry(*s->qp, s->robot, 0, f);
  const Entity& r = s->world.entity(s->robot);
  const Entity& box = s->world.entity(2);
  const Eigen::Vector3d expected =
      (r.mass() * r.data().com() + box.mass() * box.data().com()) / (r.mass() + box.mass());
  EXPECT_LT((f.multiCom - expected).norm(), 1e-12);
  EXPECT_GT((f.multiCom - f.com).norm(), 1e-3);
  EXPECT_LT((f.comReference - f.multiCom).norm(), 1e-6)
      << "the CoM task tracks the multi-robot CoM";
  EXPECT_EQ(f.contacts.size(), 4u);
  EXPECT_EQ(f.entities.size(), 3u);
  EXPECT_EQ(f.entities[2].q, box.q());
}

// A writer that keeps nothing: measures encoding alone.
struct NullWriter final : LcmWriter {
  void write(const std::string&, const std::uint8_t*, int size, std::int64_t) override {
    bytes += size;
  }
  long bytes = 0;
};

TEST(TelemetryCapture, CaptureAndEncodingAllocateNothingOnceWarm) {
  auto s = boxScene();
  TelemetryEncoder encoder("MRQP_");
  NullWriter out;
  TelemetryFrame f;
  encoder.begin(describeRun(s->world, s->robot, kDt, "box"), 0, out);
  f.fsmState = "tracking";
  for (int k = 0; k < 5; ++k) {
    s->qp->tick();
    captureTelemetry(*s->qp, s->robot, k, f);
    encoder.publish(f, k * 5000, out);
    s->qp->integrate(kDt);
  }
  long ticks = 0;
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    for (int k = 5; k < 205; ++k) {
      counter.pause();
      s->qp->tick();
      counter.resume();
      captureTelemetry(*s->qp, s->robot, k, f);
      encoder.publish(f, k * 5000, out);  // crosses a run_info period too
      counter.pause();
      s->qp->integrate(kDt);
      ++ticks;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "over " << ticks << " ticks";
  EXPECT_EQ(encoder.counts().at("MRQP_RUN_INFO"), 2);
  EXPECT_GT(out.bytes, 0);
}

// Receives every message published on a memq:// connection, raw.
struct Collector {
  std::map<std::string, std::vector<std::vector<std::uint8_t>>> messages;
  static void handle(const lcm::ReceiveBuffer* rb, const std::string& channel, Collector* c) {
    const auto* d = static_cast<const std::uint8_t*>(rb->data);
    c->messages[channel].emplace_back(d, d + rb->data_size);
  }
};

template <class M>
M decodeAs(const std::vector<std::uint8_t>& bytes) {
  M m;
  EXPECT_GE(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  return m;
}

TEST(LcmLiveSink, MemqDeliversEveryChannelWithTheFramesValues) {
  auto s = boxScene();
  // run_info is sent again every info period of wall time: an hour, so that a slow machine
  // (the sanitized build took over a second for these ticks) sends it once, as the test says.
  LcmLiveSink sink("memq://", "X_", 3600.0);
  Collector c;
  sink.connection().subscribeFunction("X_.*", &Collector::handle, &c)->setQueueCapacity(100000);
  sink.begin(describeRun(s->world, s->robot, kDt, "box"));
  TelemetryFrame f;
  std::vector<TelemetryFrame> frames;
  const int ticks = 30;
  for (int k = 0; k < ticks; ++k) {
    ASSERT_EQ(s->qp->tick().status, QpStatus::Optimal);
    captureTelemetry(*s->qp, s->robot, k, f);
    f.fsmState = "tracking";
    f.jointTorques = s->world.entity(s->robot).tau().tail(s->world.entity(s->robot).nv() - 6);
    if (k == 20) f.contacts.pop_back();  // as if a contact broke: an event
    // As a run's telemetry observer would from the simulator's reports.
    for (std::size_t i = 0; i < f.contacts.size(); ++i) {
      f.contacts[i].sensed = true;
      f.contacts[i].sensedForce = Eigen::Vector3d(k, static_cast<double>(i), -1.5);
    }
    sink.publish(f);
    frames.push_back(f);
    sink.flush();  // the background thread has handed everything to LCM
    while (sink.connection().handleTimeout(0) > 0) {
    }
    s->qp->integrate(kDt);
  }
  sink.end();
  while (sink.connection().handleTimeout(0) > 0) {
  }
  EXPECT_NE(sink.describe().find("memq://"), std::string::npos);
  std::map<std::string, long> received;
  for (const auto& [ch, v] : c.messages) received[ch] = static_cast<long>(v.size());
  EXPECT_EQ(received, sink.encoder().counts());
  EXPECT_EQ(received["X_STATE_robot"], ticks);
  EXPECT_EQ(received["X_STATE_box"], ticks);
  EXPECT_EQ(received["X_RUN_INFO"], 1);

  const auto info = decodeAs<mrqp_lcm::run_info_t>(c.messages["X_RUN_INFO"][0]);
  EXPECT_EQ(info.schema_version, mrqp_lcm::run_info_t::SCHEMA_VERSION);
  EXPECT_EQ(info.scenario, "box");
  EXPECT_EQ(info.channel_prefix, "X_");
  ASSERT_EQ(info.num_entities, 3);
  EXPECT_EQ(info.entities[2].name, "box");
  EXPECT_EQ(info.entities[0].dof_names[6], s->world.entity(0).model().dofName(6));

  const int k = 11;
  const TelemetryFrame& fk = frames[k];
  const auto box = decodeAs<mrqp_lcm::entity_state_t>(c.messages["X_STATE_box"][k]);
  EXPECT_EQ(box.tick, k);
  EXPECT_EQ(box.entity_index, 2);
  ASSERT_EQ(box.nq, 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(box.q[static_cast<std::size_t>(i)], fk.entities[2].q[i]);
  const auto w = decodeAs<mrqp_lcm::contact_wrenches_t>(c.messages["X_CONTACTS"][k]);
  ASSERT_EQ(w.num_contacts, 4);
  EXPECT_EQ(w.contacts[3].name, fk.contacts[3].name);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(w.contacts[3].force[i], fk.contacts[3].wrench[i]);
    EXPECT_EQ(w.contacts[3].torque[i], fk.contacts[3].wrench[3 + i]);
    EXPECT_EQ(w.contacts[3].point[i], fk.contacts[3].point[i]);
    EXPECT_EQ(w.contacts[3].sensed_force[i], fk.contacts[3].sensedForce[i]);
  }
  EXPECT_TRUE(w.contacts[3].sensed);
  EXPECT_EQ(w.contacts[3].sensed_force[0], 11.0);
  const auto com = decodeAs<mrqp_lcm::com_t>(c.messages["X_COM"][k]);
  EXPECT_EQ(com.multi_com[2], fk.multiCom.z());
  EXPECT_EQ(com.com_reference[0], fk.comReference.x());
  EXPECT_EQ(com.num_vertices, static_cast<int>(fk.supportPolygon.size()));
  EXPECT_EQ(com.support_polygon[1][1], fk.supportPolygon[1].y());
  EXPECT_NEAR(com.support_margin, polygonMargin(fk.supportPolygon, fk.com.head<2>()), 1e-15);
  const auto tasks = decodeAs<mrqp_lcm::task_errors_t>(c.messages["X_TASKS"][k]);
  ASSERT_EQ(tasks.num_tasks, 2);
  EXPECT_EQ(tasks.tasks[1].name, "com");
  EXPECT_EQ(tasks.tasks[1].error_norm, fk.tasks[1].error.norm());
  const auto solver = decodeAs<mrqp_lcm::solver_stats_t>(c.messages["X_SOLVER"][k]);
  EXPECT_EQ(solver.status_name, "optimal");
  EXPECT_EQ(solver.iterations, fk.solverIterations);

  // The contact dropped at tick 20 is announced once; it comes back at 21: made again.
  ASSERT_EQ(received["X_CONTACT_EVENT"], 2);
  const auto broke = decodeAs<mrqp_lcm::contact_event_t>(c.messages["X_CONTACT_EVENT"][0]);
  EXPECT_FALSE(broke.make);
  EXPECT_EQ(broke.tick, 20);
  EXPECT_EQ(broke.contact, frames[19].contacts.back().name);
  EXPECT_EQ(broke.source, "controller");
  EXPECT_TRUE(decodeAs<mrqp_lcm::contact_event_t>(c.messages["X_CONTACT_EVENT"][1]).make);
}

TEST(AsyncLcmWriter, WritesInOrderOffTheCallingThreadAndDropsWhenFarBehind) {
  std::vector<std::pair<std::string, std::string>> written;
  std::thread::id writer;
  std::atomic<bool> slow{false};
  {
    AsyncLcmWriter w(
        [&](const std::string& channel, const std::uint8_t* data, int size, std::int64_t utime) {
          writer = std::this_thread::get_id();
          if (slow) std::this_thread::sleep_for(std::chrono::milliseconds(20));
          written.emplace_back(channel, std::string(reinterpret_cast<const char*>(data),
                                                    static_cast<std::size_t>(size)) +
                                            "@" + std::to_string(utime));
        },
        4000);
    for (int i = 0; i < 50; ++i) {
      const std::string payload = "message " + std::to_string(i);
      w.write(i % 2 ? "A_CHANNEL_WITH_A_LONG_NAME" : "B",
              reinterpret_cast<const std::uint8_t*>(payload.data()),
              static_cast<int>(payload.size()), i);
    }
    w.flush();
    ASSERT_EQ(written.size(), 50u);
    EXPECT_EQ(written[7],
              (std::pair<std::string, std::string>{"A_CHANNEL_WITH_A_LONG_NAME", "message 7@7"}));
    EXPECT_EQ(written[8].first, "B");
    EXPECT_NE(writer, std::this_thread::get_id());
    EXPECT_EQ(w.dropped(), 0);
    // An output stuck for 20 ms per message with a 4000-byte queue: most of 200 are dropped.
    slow = true;
    const std::string big(100, 'x');
    for (int i = 0; i < 200; ++i)
      w.write("C", reinterpret_cast<const std::uint8_t*>(big.data()), 100, i);
    EXPECT_GT(w.dropped(), 100);
    slow = false;
  }  // the destructor writes what is queued
  EXPECT_GE(written.size(), 51u);
}

ConfigNode yaml(const std::string& text) {
  return ConfigNode::loadString(text, "sinks.yaml");
}

std::string sinkError(PluginRegistry& registry, const std::string& text,
                      const TelemetryContext& ctx) {
  try {
    registry.createTelemetrySink(yaml(text), ctx);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(LcmSinkPlugins, RegistryBuildsBothTypesAndReportsBadUrlsAndFolders) {
  PluginRegistry registry;
  registry.load("telemetry_lcm");
  TempDir tmp;
  const TelemetryContext ctx{tmp.path() / "out"};
  auto live = registry.createTelemetrySink(yaml("type: lcm\nurl: memq://\nprefix: P_\n"), ctx);
  EXPECT_NE(live->describe().find("memq:// prefix P_"), std::string::npos) << live->describe();
  auto log = registry.createTelemetrySink(yaml("type: lcm-log\nfile: a/run.lcmlog\n"), ctx);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out/a/run.lcmlog"));
  EXPECT_NE(log->describe().find("run.lcmlog"), std::string::npos);

  const std::string route = sinkError(registry, "type: lcm\nurl: udpm://10.1.2.3:7667\n", ctx);
  EXPECT_NE(route.find("sinks.yaml:2:"), std::string::npos) << route;
  EXPECT_NE(route.find("ip route add 224.0.0.0/4 dev lo"), std::string::npos) << route;
  EXPECT_NE(route.find("memq://"), std::string::npos) << route;
  EXPECT_NE(route.find("lcm-log"), std::string::npos) << route;
  const std::string provider = sinkError(registry, "type: lcm\nurl: bogus://x\n", ctx);
  EXPECT_NE(provider.find("bogus://x"), std::string::npos) << provider;
  EXPECT_NE(provider.find("expected udpm://"), std::string::npos) << provider;
  const std::string typo = sinkError(registry, "type: lcm\nurll: memq://\n", ctx);
  EXPECT_NE(typo.find("urll"), std::string::npos) << typo;

  // An output folder that cannot exist: its parent is a file.
  { std::ofstream(tmp / "plain_file") << "x"; }
  const std::string folder =
      sinkError(registry, "type: lcm-log\n", TelemetryContext{tmp.path() / "plain_file" / "out"});
  EXPECT_NE(folder.find("cannot create the folder"), std::string::npos) << folder;
  EXPECT_NE(folder.find("plain_file"), std::string::npos) << folder;
  const std::string period = sinkError(registry, "type: lcm-log\ninfo_period: 0\n", ctx);
  EXPECT_NE(period.find("info_period"), std::string::npos) << period;
}

TEST(LcmLogSink, LogHoldsEveryMessageStampedWithControllerTime) {
  TempDir tmp;
  auto s = testing::standingScene(kDt);
  const int ticks = 400;
  std::map<std::string, long> sent;
  {
    LcmLogSink sink(tmp / "run.lcmlog");
    sink.begin(describeRun(s->world, s->robot, kDt, "standing"));
    TelemetryFrame f;
    for (int k = 0; k < ticks; ++k) {
      s->qp->tick();
      captureTelemetry(*s->qp, s->robot, k, f);
      sink.publish(f);
      s->qp->integrate(kDt);
    }
    sink.end();
    sent = sink.encoder().counts();
  }
  EXPECT_EQ(sent.at("MRQP_RUN_INFO"), 2) << "at the start and after 1 s of controller time";
  LcmLogReader reader(tmp / "run.lcmlog");
  LcmLogEvent e;
  std::map<std::string, long> counts;
  std::int64_t first = -1, last = 0;
  long failures = 0;
  while (reader.next(e)) {
    ++counts[e.channel];
    if (first < 0) first = e.timestamp;
    last = e.timestamp;
    if (checkLcmMessage(e.data, e.size).result != LcmMessageCheck::Result::Ok) ++failures;
  }
  EXPECT_EQ(counts, sent);
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(last - first, std::llround((ticks - 1) * kDt * 1e6));
}

TEST(LcmLog, ReaderRejectsAFileThatIsNoLog) {
  TempDir tmp;
  { std::ofstream(tmp / "x.lcmlog") << "hello, not a log"; }
  try {
    LcmLogReader r(tmp / "x.lcmlog");
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("not an LCM log"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LcmLogReader(tmp / "missing.lcmlog"), DataError);
}

}  // namespace
}  // namespace mrqp
