#include "mrqp/run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "mrqp/error.hpp"

namespace fs = std::filesystem;

namespace mrqp {
namespace {

std::pair<std::string, std::string> splitKey(const std::string& text, const char* option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw Error(fmt::format("{} '{}': expected KEY={}", option, text,
                            std::string(option) == "--grid" ? "V1,V2,..." : "LO:HI"));
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<std::string> splitList(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string part; std::getline(in, part, sep);) out.push_back(part);
  return out;
}

double number(const std::string& s, const std::string& option) {
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw Error(fmt::format("--range '{}': '{}' is not a number", option, s));
}

// A value of summary.json at a dotted path ("goals.0.value"), as text; "" when absent.
std::string figureAt(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* at = &j;
  for (const std::string& part : splitList(path, '.')) {
    if (at->is_object() && at->contains(part))
      at = &(*at)[part];
    else if (at->is_array() && !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit) &&
             std::stoul(part) < at->size())
      at = &(*at)[std::stoul(part)];
    else
      return "";
  }
  if (at->is_string()) return at->get<std::string>();
  if (at->is_number()) return fmt::format("{}", at->get<double>());
  return at->is_null() ? "" : at->dump();
}

}  // namespace

SweepPlan planSweep(const SweepSpec& spec) {
  SweepPlan plan;
  std::vector<std::vector<std::string>> gridValues;
  for (const std::string& g : spec.grids) {
    auto [key, values] = splitKey(g, "--grid");
    plan.keys.push_back(key);
    gridValues.push_back(splitList(values, ','));
  }
  std::vector<std::pair<double, double>> bounds;
  for (const std::string& r : spec.ranges) {
    auto [key, range] = splitKey(r, "--range");
    const auto parts = splitList(range, ':');
    if (parts.size() != 2) throw Error(fmt::format("--range '{}': expected KEY=LO:HI", r));
    const double lo = number(parts[0], r), hi = number(parts[1], r);
    if (lo > hi) throw Error(fmt::format("--range '{}': LO is above HI", r));
    plan.keys.push_back(key);
    bounds.emplace_back(lo, hi);
  }
  for (std::size_t i = 0; i < plan.keys.size(); ++i)
    if (std::count(plan.keys.begin(), plan.keys.end(), plan.keys[i]) > 1)
      throw Error(fmt::format("key '{}' is swept twice", plan.keys[i]));
  if (spec.random > 0 && bounds.empty())
    throw Error("--random needs at least one --range KEY=LO:HI to draw from");
  if (spec.random == 0 && !bounds.empty()) throw Error("--range needs --random N (how many draws)");
  // Every combination of the grids (odometer order, the first grid slowest), then the draws.
  std::mt19937_64 rng(spec.seed);
  std::vector<std::size_t> at(gridValues.size(), 0);
  const int draws = std::max(1, spec.random);
  while (true) {
    for (int d = 0; d < draws; ++d) {
      SweepRun run;
      run.index = static_cast<int>(plan.runs.size());
      for (std::size_t g = 0; g < gridValues.size(); ++g)
        run.values.emplace_back(plan.keys[g], gridValues[g][at[g]]);
      for (std::size_t r = 0; r < bounds.size(); ++r) {
        std::uniform_real_distribution<double> u(bounds[r].first, bounds[r].second);
        run.values.emplace_back(plan.keys[gridValues.size() + r], fmt::format("{:.6g}", u(rng)));
      }
      plan.runs.push_back(std::move(run));
    }
    std::size_t g = gridValues.size();
    while (g > 0 && ++at[g - 1] == gridValues[g - 1].size()) at[--g] = 0;
    if (g == 0) break;
  }
  return plan;
}

std::pair<int, int> parseShard(const std::string& text) {
  const auto parts = splitList(text, '/');
  try {
    if (parts.size() == 2) {
      const int k = std::stoi(parts[0]), n = std::stoi(parts[1]);
      if (n > 0 && k >= 0 && k < n && std::to_string(k) == parts[0] &&
          std::to_string(n) == parts[1])
        return {k, n};
    }
  } catch (const std::exception&) {
  }
  throw Error(fmt::format("--shard '{}': expected K/N with 0 <= K < N (e.g. 0/4)", text));
}

std::vector<SweepRun> shardOf(const std::vector<SweepRun>& runs, int k, int n) {
  std::vector<SweepRun> out;
  for (const SweepRun& r : runs)
    if (r.index % n == k) out.push_back(r);
  return out;
}

std::vector<std::string> sweepFigureColumns(const std::vector<std::string>& extra) {
  std::vector<std::string> columns{"simulated_time_s",     "demo_time_s",  "wall_time_s",
                                   "min_support_margin_m", "max_tilt_rad", "max_base_deviation_m",
                                   "qp_failures"};
  for (const std::string& e : extra)
    if (std::find(columns.begin(), columns.end(), e) == columns.end()) columns.push_back(e);
  return columns;
}

SweepRow readSweepRow(const SweepRun& run, const fs::path& dir,
                      const std::vector<std::string>& figures, const std::string& exitText) {
  SweepRow row{run, "error", exitText, std::vector<std::string>(figures.size())};
  std::ifstream in(dir / "summary.json");
  if (!in) return row;
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    row.reason = fmt::format("summary.json unreadable: {}", e.what());
    return row;
  }
  row.outcome = j.value("success", false) ? "success" : "failure";
  row.reason = j.value("reason", std::string());
  for (std::size_t i = 0; i < figures.size(); ++i) row.figures[i] = figureAt(j, figures[i]);
  return row;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void writeSweepCsv(const fs::path& file, const std::vector<std::string>& keys,
                   const std::vector<std::string>& figures, const std::vector<SweepRow>& rows) {
  std::ofstream out(file);
  if (!out) throw DataError(fmt::format("{}: cannot write the table", file.string()));
  out << "index";
  for (const std::string& k : keys) out << "," << csvField(k);
  out << ",outcome,reason";
  for (const std::string& f : figures) out << "," << csvField(f);
  out << "\n";
  for (const SweepRow& r : rows) {
    out << r.run.index;
    for (const auto& [k, v] : r.run.values) out << "," << csvField(v);
    out << "," << r.outcome << "," << csvField(r.reason);
    for (const std::string& f : r.figures) out << "," << csvField(f);
    out << "\n";
  }
}

std::vector<std::vector<std::string>> readCsv(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw DataError(fmt::format("{}: cannot read the table", file.string()));
  std::vector<std::vector<std::string>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    if (quoted) throw DataError(fmt::format("{}:{}: unclosed quote", file.string(), number));
    if (!rows.empty() && fields.size() != rows.front().size())
      throw DataError(fmt::format("{}:{}: {} fields, the header has {}", file.string(), number,
                                  fields.size(), rows.front().size()));
    rows.push_back(std::move(fields));
  }
  return rows;
}

}  // namespace mrqp
