// Fuzzing every reader of user files with mutated seeds (tests/fuzz/corpus, README there):
// each input must give a result or an mrqp::Error whose message names the file read, never a
// crash, another exception (bad_alloc, out_of_range, a YAML or JSON library's own), or a hang
// (ctest's timeout). Deterministic: the same seeds and mutations on every run. The input being
// read is kept in `<temp>/mrqp_fuzz_<pid>/<reader>/` so that a crash can be replayed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>

#include "mrqp/config/config.hpp"
#include "mrqp/error.hpp"
#include "mrqp/lcm/lcm_log.hpp"
#include "mrqp/lcm/mocap_messages.hpp"
#include "mrqp/lcm/telemetry_log.hpp"
#include "mrqp/mocap/bvh.hpp"
#include "mrqp/mocap/contact_events.hpp"
#include "mrqp/mocap/demo_scene.hpp"
#include "mrqp/mocap/mvnx.hpp"
#include "mrqp/model/urdf.hpp"
#include "mrqp/qp/qp_file.hpp"
#include "mrqp/run/scenario.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

const fs::path kCorpus = fs::path(MRQP_SOURCE_DIR) / "tests/fuzz/corpus";

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeBytes(const fs::path& p, const std::string& b) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << b;
}

// Mutations that reach past the first check of a reader: besides random bytes, text that
// parsers give meaning to (numbers at their limits, brackets, quotes, XML and YAML syntax).
const std::vector<std::string> kTokens = {"nan",
                                          "inf",
                                          "-inf",
                                          "-1",
                                          "0",
                                          "1e308",
                                          "-1e308",
                                          "1e-320",
                                          "99999999999999999999",
                                          "2147483647",
                                          "4294967296",
                                          ".nan",
                                          ".inf",
                                          "{",
                                          "}",
                                          "[",
                                          "]",
                                          "<",
                                          ">",
                                          "/>",
                                          "\"",
                                          "'",
                                          ":",
                                          "- ",
                                          "\n",
                                          "\t",
                                          "&",
                                          "*a",
                                          "&a ",
                                          "!!binary",
                                          "<a>",
                                          "</robot>",
                                          "JOINT",
                                          "Frames:",
                                          std::string(1, '\0'),
                                          std::string(300, 'x')};

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(std::string s) {
    const int n = 1 + static_cast<int>(pick(4));
    for (int k = 0; k < n; ++k) once(s);
    return s;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : rng_() % n; }
  void once(std::string& s) {
    if (s.empty()) {
      s = kTokens[pick(kTokens.size())];
      return;
    }
    const std::size_t at = pick(s.size());
    switch (pick(9)) {
      case 0:  // flip one bit
        s[at] = static_cast<char>(s[at] ^ (1 << pick(8)));
        break;
      case 1:  // a random byte
        s[at] = static_cast<char>(pick(256));
        break;
      case 2:  // delete a span
        s.erase(at, 1 + pick(32));
        break;
      case 3: {  // repeat a span
        const std::string span = s.substr(at, 1 + pick(64));
        s.insert(at, span);
        break;
      }
      case 4:  // truncate
        s.resize(at);
        break;
      case 5:  // insert a token
        s.insert(at, kTokens[pick(kTokens.size())]);
        break;
      case 6:  // replace a number by a token
        replaceNumber(s, at);
        break;
      case 7:  // drop a line
        editLine(s, at, false);
        break;
      default:  // repeat a line
        editLine(s, at, true);
        break;
    }
  }
  void replaceNumber(std::string& s, std::size_t at) {
    const std::size_t b = s.find_first_of("0123456789", at);
    if (b == std::string::npos) return;
    const std::size_t e = s.find_first_not_of("0123456789.eE+-", b);
    static const std::vector<std::string> numbers = {"nan",        "inf", "-1",    "1e308", "0",
                                                     "4294967295", "-0",  "1e999", "3.5"};
    s.replace(b, (e == std::string::npos ? s.size() : e) - b, numbers[pick(numbers.size())]);
  }
  static void editLine(std::string& s, std::size_t at, bool repeat) {
    const std::size_t b = s.rfind('\n', at) == std::string::npos ? 0 : s.rfind('\n', at) + 1;
    const std::size_t e = s.find('\n', at);
    const std::string line = s.substr(b, (e == std::string::npos ? s.size() : e + 1) - b);
    if (repeat)
      s.insert(b, line);
    else
      s.erase(b, line.size());
  }
  std::mt19937_64 rng_;
};

// A reader under test: the seed files it reads (copied into its folder; the first one is
// what it is called with), and the call.
struct Reader {
  std::string name;
  std::vector<std::string> files;
  int inputs;
  std::function<void(const fs::path&)> read;
  std::function<std::string(std::string)> prepare = [](std::string s) { return s; };
};

struct Outcome {
  long accepted = 0, refused = 0;
  std::vector<std::string> defects;
};

Outcome fuzz(const Reader& r, const fs::path& root) {
  const fs::path dir = root / r.name;
  fs::create_directories(dir);
  std::vector<std::string> seeds;
  for (const std::string& f : r.files) seeds.push_back(r.prepare(readBytes(kCorpus / f)));
  Outcome out;
  Mutator m(std::hash<std::string>{}(r.name));
  for (int i = 0; i < r.inputs; ++i) {
    // Input 0 is the seeds as they are (they must load); then one file mutated at a time.
    const std::size_t target = static_cast<std::size_t>(i) % seeds.size();
    for (std::size_t f = 0; f < seeds.size(); ++f)
      writeBytes(dir / r.files[f], i > 0 && f == target ? m.mutate(seeds[f]) : seeds[f]);
    const std::string what = fmt::format("{} input {} ({} mutated)", r.name, i, r.files[target]);
    try {
      r.read(dir / r.files.front());
      ++out.accepted;
    } catch (const Error& e) {
      ++out.refused;
      const std::string msg = e.what();
      if (i == 0) out.defects.push_back(what + ": the seed itself is refused: " + msg);
      bool named = false;
      for (const std::string& f : r.files) named = named || msg.find(f) != std::string::npos;
      if (!named) out.defects.push_back(what + ": the error names no file: " + msg);
    } catch (const std::exception& e) {
      out.defects.push_back(what + ": not an mrqp error: " + e.what());
    } catch (...) {
      out.defects.push_back(what + ": a non-standard exception");
    }
  }
  return out;
}

// Touches what the decoded messages hold, so that a bad decode would be read.
struct Touch final : TelemetryLogVisitor {
  double sum = 0;
  void onEntityState(const LcmLogEvent&, const mrqp_lcm::entity_state_t& m) override {
    for (double v : m.q) sum += v;
  }
  void onRunInfo(const LcmLogEvent&, const mrqp_lcm::run_info_t& m) override {
    sum += static_cast<double>(m.entities.size());
  }
  void onTaskErrors(const LcmLogEvent&, const mrqp_lcm::task_errors_t& m) override {
    sum += static_cast<double>(m.tasks.size());
  }
};

std::vector<Reader> readers() {
  const std::string models = (fs::path(MRQP_SOURCE_DIR) / "models").string();
  return {
      {"urdf", {"robot.urdf", "robot.surfaces.yaml"}, 1200, [](const fs::path& p) { loadUrdf(p); }},
      {"scenario",
       {"scenario.yaml"},
       600,
       [](const fs::path& p) { loadScenario(p, {}, {}); },
       [models](std::string s) {
         for (std::size_t at; (at = s.find("@MODELS@")) != std::string::npos;)
           s.replace(at, 8, models);
         return s;
       }},
      {"bvh",
       {"motion.bvh", "motion.mapping.yaml"},
       1200,
       [](const fs::path& p) {
         const BvhMapping map = loadBvhMapping(p.parent_path() / "motion.mapping.yaml");
         toHumanMotion(readBvh(p), map, "fuzz");
       }},
      {"mvnx", {"small.mvnx"}, 1000, [](const fs::path& p) { readMvnx(p); }},
      {"events", {"box.events.yaml"}, 1000, [](const fs::path& p) { loadContactEventFile(p); }},
      {"scene", {"box.scene.yaml"}, 1000, [](const fs::path& p) { loadDemoScene(p); }},
      {"qp", {"small.qp.json"}, 1000, [](const fs::path& p) { readQpFile(p); }},
      {"telemetry_log",
       {"telemetry.lcmlog"},
       800,
       [](const fs::path& p) {
         Touch t;
         if (auto damage = readTelemetryLog(p, t)) throw DataError(damage->message(p));
       }},
      {"mocap_log",
       {"mocap.lcmlog"},
       800,
       [](const fs::path& p) {
         LcmLogReader reader(p);
         LcmLogEvent e;
         mrqp_lcm::mocap_frame_t msg;
         HumanFrame frame;
         while (reader.next(e)) decodeMocap(e.data, e.size, msg, frame);
         if (reader.damage()) throw DataError(reader.damage()->message(p));
       }},
  };
}

// gtest prints a parameter that fails: its name, not its bytes.
void PrintTo(const Reader& r, std::ostream* os) {
  *os << r.name;
}

class Fuzz : public ::testing::TestWithParam<Reader> {};

TEST_P(Fuzz, EveryMutatedInputGivesAResultOrANamedError) {
  const Reader& r = GetParam();
  const fs::path root = fs::temp_directory_path() / fmt::format("mrqp_fuzz_{}", ::getpid());
  const Outcome o = fuzz(r, root);
  EXPECT_EQ(o.accepted + o.refused, r.inputs);
  EXPECT_GT(o.refused, 0) << "no mutation was refused: the mutations do not reach the reader";
  std::string defects;
  for (std::size_t i = 0; i < o.defects.size() && i < 20; ++i) defects += o.defects[i] + "\n";
  EXPECT_TRUE(o.defects.empty()) << o.defects.size() << " defects, the first:\n" << defects;
  RecordProperty("accepted", static_cast<int>(o.accepted));
  RecordProperty("refused", static_cast<int>(o.refused));
  std::error_code ec;
  if (o.defects.empty()) fs::remove_all(root / r.name, ec);
}

INSTANTIATE_TEST_SUITE_P(Readers, Fuzz, ::testing::ValuesIn(readers()),
                         [](const auto& info) { return info.param.name; });

TEST(Fuzz, TheCorpusFeedsAtLeast8000Inputs) {
  int n = 0;
  for (const Reader& r : readers()) n += r.inputs;
  EXPECT_GE(n, 8000);
}

}  // namespace
}  // namespace mrqp
