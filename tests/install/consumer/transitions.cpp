// Reads the state machine's transition records from a run's LCM log with the installed
// generated headers (target mrqp::lcmtypes): every MRQP_TRANSITION message, printed; and the
// entities of MRQP_RUN_INFO and the tasks of MRQP_TASKS, for the test to check. Usage:
//   consumer_transitions LOG [CONTACT PHASE]... [--entity NAME] [--task NAME]
// exits 1 unless every (CONTACT, PHASE) record, entity and task is in the log.
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <mrqp_lcm/task_errors_t.hpp>
#include <mrqp_lcm/transition_t.hpp>
#include <set>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::vector<std::pair<std::string, std::string>> wanted;
  std::set<std::string> entities, tasks, wantedEntities, wantedTasks;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], b = argv[i + 1];
    if (a == "--entity")
      wantedEntities.insert(b);
    else if (a == "--task")
      wantedTasks.insert(b);
    else
      wanted.emplace_back(a, b);
  }
  lcm::LogFile log(argv[1], "r");
  if (!log.good()) return 1;
  std::set<std::pair<std::string, std::string>> seen;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "MRQP_TRANSITION") {
      mrqp_lcm::transition_t t;
      if (t.decode(e->data, 0, e->datalen) < 0 || t.schema_version != t.SCHEMA_VERSION) return 1;
      std::cout << t.time << " s: " << t.kind << " " << t.contact << " [" << t.phase << ", "
                << t.reason << "] " << t.text << "\n";
      seen.emplace(t.contact, t.phase);
    } else if (e->channel == "MRQP_RUN_INFO") {
      mrqp_lcm::run_info_t info;
      if (info.decode(e->data, 0, e->datalen) < 0) return 1;
      for (const auto& en : info.entities) entities.insert(en.name);
    } else if (e->channel == "MRQP_TASKS") {
      mrqp_lcm::task_errors_t t;
      if (t.decode(e->data, 0, e->datalen) < 0) return 1;
      for (const auto& task : t.tasks) tasks.insert(task.name);
    }
  }
  int missing = 0;
  for (const auto& w : wanted)
    if (!seen.count(w)) {
      std::cerr << "no transition record " << w.first << " " << w.second << "\n";
      ++missing;
    }
  for (const std::string& n : wantedEntities)
    if (!entities.count(n)) {
      std::cerr << "no entity " << n << " in MRQP_RUN_INFO\n";
      ++missing;
    }
  for (const std::string& n : wantedTasks)
    if (!tasks.count(n)) {
      std::cerr << "no task " << n << " in MRQP_TASKS\n";
      ++missing;
    }
  return missing ? 1 : 0;
}
