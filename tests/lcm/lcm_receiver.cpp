// The second process of the UDP multicast test: subscribes to every channel of a prefix,
// decodes what arrives and writes counts and chosen values (as exact hexadecimal floats).
//
//   lcm_receiver URL PREFIX OUTPUT TICKS
//
// Prints "ready" once subscribed; stops when TICKS solver messages arrived (plus a short
// grace period), after 5 s without traffic, or after 60 s.

#include <chrono>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/contact_wrenches_t.hpp>
#include <mrqp_lcm/entity_state_t.hpp>
#include <mrqp_lcm/fsm_state_t.hpp>
#include <mrqp_lcm/robot_command_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/solver_stats_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <optional>
#include <string>

namespace {

struct Receiver {
  std::string prefix;
  FILE* out = nullptr;
  std::map<std::string, long> counts, failures;
  long solverMessages = 0;

  template <class M>
  bool decode(const lcm::ReceiveBuffer* rb, const std::string& channel, M& m) {
    bool ok = false;
    try {
      ok = m.decode(rb->data, 0, static_cast<int>(rb->data_size)) >= 0 &&
           m.schema_version == M::SCHEMA_VERSION;
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok) ++failures[channel];
    return ok;
  }

  void handle(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    ++counts[channel];
    const std::string suffix = channel.substr(prefix.size());
    if (suffix.rfind("STATE_", 0) == 0) {
      mrqp_lcm::entity_state_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "S %lld %s %d", static_cast<long long>(m.tick), m.entity.c_str(), m.nq);
      for (double v : m.q) std::fprintf(out, " %a", v);
      std::fprintf(out, " %d", m.nv);
      for (double v : m.tau) std::fprintf(out, " %a", v);
      std::fprintf(out, " %a %a\n", m.time, m.demo_time);
    } else if (suffix == "COM") {
      mrqp_lcm::com_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "C %lld %a %a %a %a %a %a %d\n", static_cast<long long>(m.tick), m.com[0],
                   m.com[1], m.com[2], m.multi_com[0], m.multi_com[1], m.multi_com[2],
                   m.num_vertices);
    } else if (suffix == "CONTACTS") {
      mrqp_lcm::contact_wrenches_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "W %lld %d", static_cast<long long>(m.tick), m.num_contacts);
      for (const auto& c : m.contacts) std::fprintf(out, " %s %a", c.name.c_str(), c.force[2]);
      std::fprintf(out, "\n");
    } else if (suffix == "SOLVER") {
      mrqp_lcm::solver_stats_t m;
      if (!decode(rb, channel, m)) return;
      ++solverMessages;
      std::fprintf(out, "V %lld %d %d %a %a\n", static_cast<long long>(m.tick), m.status,
                   m.iterations, m.solve_time, m.tick_time);
    } else if (suffix == "FSM") {
      mrqp_lcm::fsm_state_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "F %lld %d %s\n", static_cast<long long>(m.tick), m.num_transitions,
                   m.state.c_str());
    } else if (suffix == "TASKS") {
      mrqp_lcm::task_errors_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "T %lld %d", static_cast<long long>(m.tick), m.num_tasks);
      for (const auto& t : m.tasks) std::fprintf(out, " %s %a", t.name.c_str(), t.error_norm);
      std::fprintf(out, "\n");
    } else if (suffix == "COMMAND") {
      mrqp_lcm::robot_command_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "P %lld %d %d", static_cast<long long>(m.tick), m.first_dof,
                   m.num_position);
      for (double v : m.position) std::fprintf(out, " %a", v);
      std::fprintf(out, "\n");
    } else if (suffix == "RUN_INFO") {
      mrqp_lcm::run_info_t m;
      if (!decode(rb, channel, m)) return;
      std::fprintf(out, "I %d %d", m.robot, m.num_entities);
      for (const auto& e : m.entities) std::fprintf(out, " %s %d", e.name.c_str(), e.nv);
      std::fprintf(out, "\n");
    }
  }
};

void onMessage(const lcm::ReceiveBuffer* rb, const std::string& channel, Receiver* r) {
  r->handle(rb, channel);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: lcm_receiver URL PREFIX OUTPUT TICKS\n");
    return 2;
  }
  lcm::LCM lcm(argv[1]);
  if (!lcm.good()) {
    std::fprintf(stderr, "lcm_receiver: cannot open %s\n", argv[1]);
    return 3;
  }
  Receiver r;
  r.prefix = argv[2];
  r.out = std::fopen(argv[3], "w");
  if (!r.out) return 4;
  const long ticks = std::atol(argv[4]);
  lcm::Subscription* sub = lcm.subscribeFunction(r.prefix + ".*", &onMessage, &r);
  sub->setQueueCapacity(1000000);
  lcm.handleTimeout(1);  // makes sure the socket joined the group before "ready"
  std::printf("ready\n");
  std::fflush(stdout);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto lastMessage = Clock::now();
  std::optional<Clock::time_point> done;
  while (Clock::now() - start < std::chrono::seconds(60)) {
    if (lcm.handleTimeout(50) > 0) lastMessage = Clock::now();
    if (!done && r.solverMessages >= ticks) done = Clock::now();
    if (done && Clock::now() - *done > std::chrono::milliseconds(300)) break;
    if (Clock::now() - lastMessage > std::chrono::seconds(5)) break;
  }
  for (const auto& [channel, n] : r.counts)
    std::fprintf(r.out, "COUNT %s %ld\n", channel.c_str(), n);
  for (const auto& [channel, n] : r.failures)
    std::fprintf(r.out, "BAD %s %ld\n", channel.c_str(), n);
  std::fclose(r.out);
  std::printf("done\n");
  return 0;
}
