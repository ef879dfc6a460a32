// Decodes mrqp's LCM messages with nothing but the installed generated headers and liblcm
// (target mrqp::lcmtypes): encodes and decodes a com_t, then, given a log of a run, decodes
// its MRQP_RUN_INFO and MRQP_COM messages.
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <mrqp_lcm/com_t.hpp>
#include <mrqp_lcm/run_info_t.hpp>
#include <vector>

int main(int argc, char** argv) {
  mrqp_lcm::com_t sent{};
  sent.schema_version = mrqp_lcm::com_t::SCHEMA_VERSION;
  sent.tick = 42;
  sent.com[2] = 0.71;
  sent.num_vertices = 2;
  sent.support_polygon = {{0.1, -0.1}, {0.1, 0.1}};
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(sent.getEncodedSize()));
  if (sent.encode(buffer.data(), 0, static_cast<int>(buffer.size())) < 0) return 1;
  mrqp_lcm::com_t got;
  if (got.decode(buffer.data(), 0, static_cast<int>(buffer.size())) < 0 || got.tick != 42 ||
      got.com[2] != 0.71 || got.support_polygon.size() != 2 || got.support_polygon[1][1] != 0.1) {
    std::cerr << "com_t: encoded and decoded, it differs\n";
    return 1;
  }
  std::cout << "com_t (" << buffer.size() << " bytes): ok\n";
  if (argc < 2) return 0;

  lcm::LogFile log(argv[1], "r");
  if (!log.good()) {
    std::cerr << argv[1] << ": cannot be read\n";
    return 1;
  }
  int coms = 0;
  std::string scenario;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (e->channel == "MRQP_RUN_INFO") {
      mrqp_lcm::run_info_t info;
      if (info.decode(e->data, 0, e->datalen) < 0) return 1;
      scenario = info.scenario;
    } else if (e->channel == "MRQP_COM") {
      mrqp_lcm::com_t com;
      if (com.decode(e->data, 0, e->datalen) < 0 || com.schema_version != com.SCHEMA_VERSION) {
        std::cerr << argv[1] << ": a MRQP_COM message does not decode\n";
        return 1;
      }
      ++coms;
    }
  }
  if (scenario.empty() || coms == 0) {
    std::cerr << argv[1] << ": no MRQP_RUN_INFO or no MRQP_COM message\n";
    return 1;
  }
  std::cout << argv[1] << ": scenario " << scenario << ", " << coms << " MRQP_COM messages: ok\n";
  return 0;
}
