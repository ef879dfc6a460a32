// Reads a run's log with the installed mrqp_lcm library (target mrqp::lcm): every event must
// be one of mrqp's messages and decode.
#include <iostream>
#include <map>
#include <mrqp/lcm/lcm_log.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  try {
    mrqp::LcmLogReader reader(argv[1]);
    mrqp::LcmLogEvent e;
    std::map<std::string, int> types;
    while (reader.next(e)) {
      const mrqp::LcmMessageCheck check = mrqp::checkLcmMessage(e.data, e.size);
      if (check.result != mrqp::LcmMessageCheck::Result::Ok) {
        std::cerr << argv[1] << ": the message on " << e.channel
                  << " is not a valid mrqp_lcm one\n";
        return 1;
      }
      ++types[check.type];
    }
    if (types.empty()) return 1;
    for (const auto& [type, n] : types) std::cout << type << ": " << n << "\n";
  } catch (const std::exception& err) {
    std::cerr << err.what() << "\n";
    return 1;
  }
  return 0;
}
