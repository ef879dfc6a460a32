// sweep/report.html: the success map over the swept keys, the table of runs linking each
// run's report.html, and sweep.png.

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>

#include "html.hpp"
#include "mrqp/error.hpp"
#include "mrqp/run/report.hpp"

namespace mrqp {
namespace {

using report::escape;

std::string valueOf(const SweepRun& run, const std::string& key) {
  for (const auto& [k, v] : run.values)
    if (k == key) return v;
  return "";
}

struct Cell {
  int runs = 0, successes = 0, errors = 0;
  const char* cls() const {
    if (errors == runs) return "cell-error";
    if (successes == runs) return "cell-ok";
    return successes == 0 ? "cell-fail" : "cell-mixed";
  }
};

// Values of `key` in their first-seen order (the order of the --grid).
std::vector<std::string> valuesOf(const SweepReport& r, const std::string& key) {
  std::vector<std::string> out;
  for (const SweepRow& row : r.rows) {
    const std::string v = valueOf(row.run, key);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  return out;
}

// Rows = the first key's values, columns = the second's (one column when there is one key).
std::string successMap(const SweepReport& r) {
  if (r.keys.empty() || r.keys.size() > 2) return "";
  const std::vector<std::string> rowsV = valuesOf(r, r.keys[0]);
  const std::vector<std::string> colsV =
      r.keys.size() == 2 ? valuesOf(r, r.keys[1]) : std::vector<std::string>{""};
  std::map<std::pair<std::string, std::string>, Cell> cells;
  for (const SweepRow& row : r.rows) {
    Cell& c =
        cells[{valueOf(row.run, r.keys[0]), r.keys.size() == 2 ? valueOf(row.run, r.keys[1]) : ""}];
    ++c.runs;
    c.successes += row.outcome == "success";
    c.errors += row.outcome == "error";
  }
  std::string html = "<h2>Success map</h2>\n<table id=\"success-map\"><tr><th>" +
                     escape(r.keys[0]) + (r.keys.size() == 2 ? " \\ " + escape(r.keys[1]) : "") +
                     "</th>";
  for (const std::string& c : colsV) html += "<th>" + escape(c.empty() ? "runs" : c) + "</th>";
  html += "</tr>\n";
  for (const std::string& rv : rowsV) {
    html += "<tr><th>" + escape(rv) + "</th>";
    for (const std::string& cv : colsV) {
      auto it = cells.find({rv, cv});
      html += it == cells.end() ? std::string("<td></td>")
                                : fmt::format("<td class=\"{}\">{} / {}</td>", it->second.cls(),
                                              it->second.successes, it->second.runs);
    }
    html += "</tr>\n";
  }
  return html + "</table>\n<p class=\"meta\">successes / runs in each cell.</p>\n";
}

std::string runTable(const SweepReport& r, const std::filesystem::path& folder) {
  std::string html = "<h2>Runs</h2>\n<table id=\"runs\"><tr><th>run</th>";
  for (const std::string& k : r.keys) html += "<th>" + escape(k) + "</th>";
  html += "<th>outcome</th><th>reason</th>";
  for (const std::string& f : r.figures) html += "<th>" + escape(f) + "</th>";
  html += "</tr>\n";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const SweepRow& row = r.rows[i];
    const std::string name = fmt::format("{:04d}", row.run.index);
    const bool linked =
        i < r.runDirs.size() && std::filesystem::exists(folder / r.runDirs[i] / "report.html");
    html += "<tr><td>" +
            (linked ? fmt::format("<a href=\"{}\">{}</a>",
                                  escape((r.runDirs[i] / "report.html").string()), name)
                    : name) +
            "</td>";
    for (const std::string& k : r.keys) html += "<td>" + escape(valueOf(row.run, k)) + "</td>";
    html += fmt::format("<td class=\"{}\">{}</td><td>{}</td>",
                        row.outcome == "success" ? "cell-ok" : "cell-fail", escape(row.outcome),
                        escape(row.reason));
    for (const std::string& f : row.figures) html += "<td class=\"num\">" + escape(f) + "</td>";
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

}  // namespace

void writeSweepReport(const std::filesystem::path& file, const SweepReport& r) {
  int ok = 0;
  for (const SweepRow& row : r.rows) ok += row.outcome == "success";
  std::ofstream out(file);
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>mrqp sweep: "
      << escape(r.config) << "</title>\n"
      << report::styleSheet() << "</head><body>\n"
      << "<h1>Sweep of " << escape(r.config) << "</h1>\n"
      << fmt::format("<div id=\"outcome\" class=\"{}\">{} of {} runs succeeded</div>\n",
                     ok == static_cast<int>(r.rows.size()) ? "success" : "failure", ok,
                     r.rows.size())
      << successMap(r);
  const std::string png = report::dataUri(r.plot, "image/png");
  if (!png.empty()) out << "<h2>Plot</h2>\n<img alt=\"sweep.png\" src=\"" << png << "\">\n";
  out << runTable(r, file.parent_path()) << report::selfCheckScript() << "</body></html>\n";
  out.close();
  if (!out) throw DataError(fmt::format("{}: cannot write the report", file.string()));
}

}  // namespace mrqp
